"""The analysis against python-control and scipy: impulse response with quadrature, the
margins of ``stability_margins``, and a Padé-approximated input delay around the margin."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from scipy.integrate import trapezoid

import fuzzy_l1
from fuzzy_l1 import _core

# (case, k, omega): stable reference loops of the paper cases in the plant's own form.
POINTS = [(1, 20.0, 1.0), (2, 5.0, 0.1), (3, 10.0, 1.0), (3, 18.0, 1.0)]


def ref_loop(case, k, omega, form="model"):
    sc = fuzzy_l1.paper_scenario(case)
    d = _core.reference_loop(sc.model, k, omega, form)
    return {key: np.asarray(v, float) for key, v in d.items()}


def impulse_l1(a, b, c, t_end, dt):
    """max_i ∫|h_i| by python-control's impulse response on a fine grid and trapezoids."""
    sys = control.ss(a, b[:, None], c, np.zeros((c.shape[0], 1)))
    t = np.arange(0.0, t_end + dt / 2, dt)
    resp = control.impulse_response(sys, T=t)
    y = np.atleast_2d(np.squeeze(resp.outputs))
    return max(trapezoid(np.abs(row), t) for row in y)


@pytest.mark.parametrize("case, k, omega", POINTS)
def test_l1_norm_against_impulse_quadrature(case, k, omega):
    lp = ref_loop(case, k, omega)
    value, lower, upper = fuzzy_l1.l1_norm(lp["a_closed"], lp["b_f"], lp["c_x"])
    slowest = -max(np.linalg.eigvals(lp["a_closed"]).real)
    fastest = max(abs(np.linalg.eigvals(lp["a_closed"])))
    ref = impulse_l1(lp["a_closed"], lp["b_f"], lp["c_x"], 30.0 / slowest, 0.02 / fastest)
    assert abs(ref - value) <= 1e-4 * value, (ref, value)
    assert (upper - lower) / upper <= 1e-6


def test_random_stable_systems_bracket_the_quadrature():
    rng = np.random.default_rng(7)
    for _ in range(5):
        n = int(rng.integers(2, 7))
        m = rng.normal(size=(n, n))
        a = m - (max(np.linalg.eigvals(m).real) + rng.uniform(0.3, 2.0)) * np.eye(n)
        b, c = rng.normal(size=n), rng.normal(size=(2, n))
        value, lower, upper = fuzzy_l1.l1_norm(a, b, c)
        slowest = -max(np.linalg.eigvals(a).real)
        fastest = max(abs(np.linalg.eigvals(a)))
        ref = impulse_l1(a, b, c, 40.0 / slowest, 0.01 / fastest)
        assert abs(ref - value) <= 1e-4 * value
        assert (upper - lower) / upper <= 1e-6


def loop_ss(lp):
    # Our loop transfer L = −C_o(sI − A_o)⁻¹B_o, closed by negative unit feedback.
    return control.ss(lp["a_open"], lp["b_open"][:, None], -lp["c_open"][None, :], [[0.0]])


@pytest.mark.parametrize("case, k, omega", POINTS)
def test_phase_margin_and_crossover_match_stability_margins(case, k, omega):
    lp = ref_loop(case, k, omega)
    gm, pm, sm, wpc, wgc, wms = control.stability_margins(loop_ss(lp))
    res = fuzzy_l1.analyze(
        fuzzy_l1.paper_scenario(case), k=[k], omega=[omega], check_lipschitz=False
    )
    assert math.degrees(res.phase_margin[0, 0]) == pytest.approx(pm, rel=1e-4)
    assert res.crossover[0, 0] == pytest.approx(wgc, rel=1e-4)


@pytest.mark.parametrize("case, k, omega", POINTS)
def test_pade_delay_loop_brackets_the_margin(case, k, omega):
    lp = ref_loop(case, k, omega)
    tdm = fuzzy_l1.delay_margin(fuzzy_l1.paper_scenario(case), k, omega)
    assert 0 < tdm < math.inf
    loop = loop_ss(lp)
    for factor, stable in [(0.98, True), (1.02, False)]:
        num, den = control.pade(factor * tdm, 8)
        closed = control.feedback(loop * control.tf(num, den), 1)
        assert (max(np.real(closed.poles())) < 0) == stable, factor


def test_standard_form_margins_match_python_control():
    lp = ref_loop(1, 20.0, 1.0, form="standard")
    gm, pm, sm, wpc, wgc, wms = control.stability_margins(loop_ss(lp))
    assert pm == pytest.approx(90.0, rel=1e-6) and wgc == pytest.approx(20.0, rel=1e-6)
