"""The discrete law's formulas against independent oracles: Φ against its series, E
against scipy's matrix exponential, the G / H identities, the deadbeat estimate under a
constant matched disturbance, the ZOH filter against the exact filter solution."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg as sla

import fuzzy_l1 as fl


def _ctl(case: int, ts: float, gain=None, dtype: str = "f64") -> fl.DiscreteController:
    return fl.deploy(fl.paper_scenario(case, integrator="rk4"), gain, sample_time=ts, dtype=dtype)


@pytest.mark.parametrize("case", [1, 3])
@pytest.mark.parametrize("ts", [1e-4, 1e-3, 2e-3])
def test_phi_matches_its_series_and_e_matches_scipy(case: int, ts: float) -> None:
    d = _ctl(case, ts).design
    am = d["am"]
    # Φ = Σ_k Am^k Ts^(k+1)/(k+1)!, summed until the terms vanish.
    series = np.zeros_like(am)
    term = np.eye(2) * ts
    for k in range(1, 80):
        series += term
        term = am @ term * ts / (k + 1)
    assert np.max(np.abs(d["phi"] - series)) <= 1e-12 * np.max(np.abs(series))
    assert np.max(np.abs(d["e"] - sla.expm(am * ts))) <= 1e-12


def test_g_and_h_are_the_stated_products() -> None:
    d = _ctl(1, 1e-3).design
    bbar, phi, e = d["bbar"], d["phi"], d["e"]
    b = np.array([0.0, 1.0])
    assert np.array_equal(bbar[:, 0], b)
    assert abs(bbar[:, 0] @ bbar[:, 1]) < 1e-15 and abs(np.linalg.norm(bbar[:, 1]) - 1) < 1e-15
    np.testing.assert_allclose(d["h"], phi @ bbar, rtol=1e-13, atol=1e-18)
    want_g = -np.linalg.solve(bbar, np.linalg.solve(phi, e))
    np.testing.assert_allclose(d["g"], want_g, rtol=1e-10)


def test_estimate_is_deadbeat_under_a_constant_matched_disturbance() -> None:
    """A plant that is exactly the predictor's model, x⁺ = E x + Φ b (u_ad + d): after one
    sample x̃ = −Φ b d, and from then on σ̂ = B̄⁻¹ E b d (matched and unmatched parts)."""
    ctl = _ctl(1, 1e-3)
    d = ctl.design
    e, phi, bbar = d["e"], d["phi"], d["bbar"]
    b = bbar[:, 0]
    dist = 0.37
    want_xt = -phi @ b * dist
    want_sigma = np.linalg.solve(bbar, e @ b * dist)
    x = np.zeros(2)
    xt = np.zeros(2)
    for step in range(5):
        ctl.step(x, math.cos(0.5e-3 * step), 0.0)
        t = ctl.telemetry
        if step >= 1:
            np.testing.assert_allclose(xt, want_xt, rtol=1e-9, atol=1e-15)
            np.testing.assert_allclose(t["sigma_m"], want_sigma[0], rtol=1e-7)
            np.testing.assert_allclose(t["sigma_um"], want_sigma[1:], rtol=1e-7, atol=1e-9)
        x = e @ x + phi @ b * (t["u_ad"] + dist)
        xt = t["x_hat"] - x


@pytest.mark.parametrize("k", [0.5, 20.0, 9.3])
def test_zoh_filter_is_the_exact_solution_with_held_input(k: float) -> None:
    ts = 1e-3
    a, bb, c = _ctl(1, ts).filter_step(k)
    # ξ̇ = −k ξ + k w, w held: ξ(Ts) = e^{−k Ts} ξ₀ + (1 − e^{−k Ts}) w.
    want = math.exp(-k * ts)
    assert abs(a[0][0] - want) <= 2e-16
    assert abs(bb[0] - (1 - want)) <= 2e-16
    assert c == [1.0]


def test_reset_and_telemetry() -> None:
    ctl = _ctl(1, 1e-3, fl.PAPER_REFERENCE_PARAMS)
    u1 = [ctl.step([0.01 * i, 0.0], 1.0, 0.0) for i in range(30)]
    assert ctl.telemetry["steps"] == 30 and ctl.telemetry["k"] != 20.0
    ctl.reset()
    assert ctl.telemetry["steps"] == 0 and ctl.telemetry["k"] == 20.0
    assert np.array_equal(ctl.telemetry["x_hat"], [0.0, 0.0])
    u2 = [ctl.step([0.01 * i, 0.0], 1.0, 0.0) for i in range(30)]
    assert u1 == u2
