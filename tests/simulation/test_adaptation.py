"""Behaviour of the L1 adaptation and of divergence handling (Rust simulator; docs/MODEL.md §2, §5, §8).

Observed values (dt per scenario, 8 s unless stated) that the thresholds below leave margin to:

- case 1, fixed k = 20: ω̂ ∈ [0.350, 1.800] (min at t = 0.01 s), max|θ̂| = 0.173,
  max|σ̂| = 0.383; max‖x̃‖∞ = 2.4e-3 (at the u_ad zero crossing near t = π, where ω̂ loses
  excitation and θ̂, σ̂ re-adapt), max‖x‖∞ = 8.09, ratio 3.0e-4; outside [0, 0.1] s and
  that crossing, ‖x̃‖∞ ≤ 3.1e-5. No clamps.
- case 2, fixed: ω̂ ∈ [0.351, 2.394], max|θ̂| = 0.337, max|σ̂| = 0.383, ratio 4.4e-4.
- case 3, fixed: diverges at t = 0.118998 s (|x|∞ > 1e6), cost 1.98513e12, 9720 clamps.
- case 3, fuzzy (hand-picked MFs): bounded, max|x|∞ = 2.11, max|u| = 122.5 (samples),
  peak|u| = 128.9 (every step), J = 148.12, ω̂ ∈ [0.426, 1.163]; ~2.2 s for 4e6 steps.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import fuzzy_l1 as f

OMEGA_SET = (0.1, 10.0)
THETA_BOUND = 10.0
SIGMA_BOUND = 100.0


@pytest.fixture(scope="module")
def fixed_8s():
    return {case: f.simulate(f.paper_scenario(case, integrator="rk4")) for case in (1, 2)}


def assert_estimates_in_sets(r):
    assert np.all(r.omega_hat >= OMEGA_SET[0]) and np.all(r.omega_hat <= OMEGA_SET[1])
    assert np.all(np.abs(r.theta_hat) <= THETA_BOUND)
    assert np.all(np.abs(r.sigma_hat) <= SIGMA_BOUND)


# --------------------------------------------------------------------------------------------
# Adaptation in the bounded cases
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", [1, 2])
def test_estimates_move_from_initial_values(case, fixed_8s):
    r = fixed_8s[case]
    assert r.omega_hat[0] == 1.0 and r.theta_hat[0] == 0.0 and r.sigma_hat[0] == 0.0
    # Observed (case 1 / 2): 0.650 / 1.394, 0.173 / 0.337, 0.383 / 0.383.
    assert np.max(np.abs(r.omega_hat - 1.0)) > 0.3
    assert np.max(np.abs(r.theta_hat)) > 0.05
    assert np.max(np.abs(r.sigma_hat)) > 0.1
    # Already within the first 2 s (observed max|θ̂| = 0.016 / 0.034 there).
    early = r.t <= 2.0
    assert np.max(np.abs(r.omega_hat[early] - 1.0)) > 0.3
    assert np.max(np.abs(r.theta_hat[early])) > 4e-3
    assert np.max(np.abs(r.sigma_hat[early])) > 0.1


@pytest.mark.parametrize("case", [1, 2])
def test_predictor_tracks_the_plant(case, fixed_8s):
    r = fixed_8s[case]
    xt = np.max(np.abs(r.x_hat - r.x), axis=1)
    xn = np.max(np.abs(r.x), axis=1)
    # Observed ratio 3.0e-4 / 4.4e-4.
    assert xt.max() < 2e-3 * xn.max()
    assert xn.max() > 1.0  # the plant does move (observed 8.09 / 9.04)
    # After the initial transient, x̃ is tiny except briefly at the u_ad zero crossing
    # (t ≈ π): observed 98.5 % of samples below 1e-4 (97th percentile 3.1e-5 / 3.4e-5).
    late = r.t >= 0.1
    assert np.mean(xt[late] < 1e-4) > 0.95


@pytest.mark.parametrize("case", [1, 2])
def test_estimates_stay_in_their_sets(case, fixed_8s):
    r = fixed_8s[case]
    assert_estimates_in_sets(r)
    # The projection alone keeps them inside (the clamp safety net never acts).
    assert r.metrics["clamp_count"] == 0
    # Observed min ω̂ = 0.350 / 0.351: the lower bound 0.1 is never approached.
    assert r.omega_hat.min() > 0.2


@pytest.mark.parametrize("case", [1, 2])
def test_bounded_cases_do_not_diverge(case, fixed_8s):
    for r in (
        fixed_8s[case],
        f.simulate(f.paper_scenario(case, integrator="rk4"), f.PAPER_REFERENCE_PARAMS),
    ):
        assert not r.diverged
        assert r.t_diverged is None
        assert len(r.t) == 801 and r.t[-1] == pytest.approx(8.0, abs=1e-12)
        assert np.isfinite(r.cost) and r.cost < 1e3
        assert r.cost == pytest.approx(np.sum(r.e**2 + 1e-3 * r.u**2), rel=1e-12)
        assert r.metrics["steps"] == 800_000


# --------------------------------------------------------------------------------------------
# Case 3: fixed gain diverges, fuzzy gain stays bounded
# --------------------------------------------------------------------------------------------
def test_case3_fixed_gain_diverges():
    sc = f.paper_scenario(3, integrator="rk4")
    r = f.simulate(sc)
    assert r.diverged
    td = r.t_diverged
    assert td is not None and np.isfinite(td)
    assert 0.1 < td < 0.2  # observed 0.118998 (docs/MODEL.md §8: "near t ≈ 0.11 s")
    # Stopped at a step boundary.
    assert td / sc.dt == pytest.approx(round(td / sc.dt), abs=1e-6)
    assert np.isfinite(r.cost)
    assert r.cost == pytest.approx(1e12 * (2.0 - td / sc.t_end), rel=1e-12)
    assert r.metrics["cost"] == r.cost
    # Samples stop before the divergence; what was recorded is finite, estimates inside their
    # sets (here the clamp safety net does act: observed 9720 clamps).
    assert r.t[-1] <= td
    for a in (r.x, r.u, r.omega_hat, r.theta_hat, r.sigma_hat):
        assert np.all(np.isfinite(a))
    assert_estimates_in_sets(r)
    assert r.metrics["clamp_count"] > 0


def test_divergence_penalty_orders_by_time():
    """Same divergence, longer nominal horizon ⇒ the penalty formula uses that T."""
    sc = dataclasses.replace(f.paper_scenario(3, integrator="rk4"), t_end=4.0)
    r = f.simulate(sc)
    assert r.diverged
    assert r.t_diverged == pytest.approx(
        f.simulate(f.paper_scenario(3, integrator="rk4")).t_diverged, abs=0
    )
    assert r.cost == pytest.approx(1e12 * (2.0 - r.t_diverged / 4.0), rel=1e-12)


def test_case3_fuzzy_gain_stays_bounded():
    r = f.simulate(
        f.paper_scenario(3, integrator="rk4"), f.PAPER_REFERENCE_PARAMS
    )  # 4e6 steps, ~2 s
    assert not r.diverged and r.t_diverged is None
    assert len(r.t) == 801
    assert np.max(np.abs(r.x)) < 5.0  # observed 2.11
    assert np.max(np.abs(r.u)) < 200.0  # observed 122.5
    assert r.metrics["peak_abs_u"] < 200.0  # observed 128.9 (docs/MODEL.md §8: ≈ 129 over 40 s)
    assert np.isfinite(r.cost) and r.cost < 300.0  # observed 148.12
    assert_estimates_in_sets(r)
    assert r.metrics["clamp_count"] == 0
    # Tracking is good again later (observed |e| ≤ 0.1 from t = 1.34 s on, ≤ 0.034 after 4 s).
    assert np.max(np.abs(r.e[r.t >= 4.0])) < 0.1


# --------------------------------------------------------------------------------------------
# Determinism
# --------------------------------------------------------------------------------------------
ARRAYS = ("t", "r", "y", "e", "u", "u_ad", "k", "x", "x_hat", "omega_hat", "theta_hat", "sigma_hat")


@pytest.mark.parametrize(
    ("case", "gain", "t_end"),
    [(1, None, 2.0), (2, "paper", 2.0), (3, None, 8.0), (3, "paper", 0.5)],
)
def test_simulation_is_deterministic(case, gain, t_end):
    sc = dataclasses.replace(f.paper_scenario(case, integrator="rk4"), t_end=t_end)
    g = f.PAPER_REFERENCE_PARAMS if gain == "paper" else None
    a, b = f.simulate(sc, g), f.simulate(sc, g)
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape, name
        assert x.tobytes() == y.tobytes(), name  # bit-identical
    assert a.cost == b.cost
    assert a.diverged == b.diverged and a.t_diverged == b.t_diverged
    assert a.metrics == b.metrics


def test_cost_batch_matches_simulate_bit_for_bit():
    sc = dataclasses.replace(f.paper_scenario(2, integrator="rk4"), t_end=2.0)
    params = np.array([f.PAPER_REFERENCE_PARAMS] * 4, dtype=float)
    params[1, 6] = 3.5
    params[2, 8] = 1.3
    params[3, 5] = 1.2
    costs = f.cost_batch(sc, params)
    serial = np.array([f.simulate(sc, p).cost for p in params])
    assert costs.tobytes() == serial.tobytes()
    assert f.cost_batch(sc, params, workers=1).tobytes() == costs.tobytes()
    assert len(set(costs.tolist())) == 4  # the perturbations do change the cost
