"""Oracle tests: the Rust simulator against an independent scipy reference (tests/reference_loop).

The reference is written from docs/MODEL.md §1–§6 alone and integrated by scipy's error-controlled
solvers (LSODA, rtol = atol = 1e-10, unless stated), so agreement checks the model equations,
the design quantities, the projection, the gain schedule's timing and the cost, and the
convergence study checks that what is left is RK4's own (4th-order) truncation error.

Measured discrepancies (Rust RK4 at its default dt vs the reference; 2-core machine):

- case 1, fixed k = 20, 1 s:  |ΔJ|/J = 2.3e-8, max|Δe|/max|e| = 7.8e-11,
  max|Δu|/max|u| = 4.7e-7, max|Δω̂| = 5.4e-4, max|Δθ̂| = 1.5e-5, max|Δσ̂| = 2.8e-6
  (reference 3.6 s, 4.1e5 RHS evaluations).
- case 2, fixed k = 20, 1 s:  |ΔJ|/J = 8.1e-8, e 8.6e-11, u 2.7e-7, ω̂ 4.5e-4, θ̂ 1.1e-5,
  σ̂ 2.5e-6 (reference 4.3 s).
  The reference's own error (LSODA 1e-10 vs DOP853 1e-12): J 3.4e-10, ω̂ 2.3e-6, u 1.7e-9.
- case 1, paper fuzzy gain (hand-picked MFs), 8 s:  |ΔJ|/J = 2.1e-9, max|Δk| = 1.7e-9 over
  all 801 samples, ω̂ 8.3e-6, u 5.4e-8 of peak (reference 16.5 s).
- case 3, fuzzy gain, 1 s (dt = 2e-6): |ΔJ|/J = 4.9e-10, max|Δk| = 3.2e-10, ω̂ 7.7e-7
  (reference 11 s).
- case 3, fuzzy gain, 8 s (slow): J 1.2e-8, k 4.1e-10, ω̂ 4.4e-6, u 1.0e-8 (reference 105 s).
- fixed k = 20, 8 s (slow): case 1 J 2.3e-8 (docs/MODEL.md §6 says ~3e-8), u 4.7e-7, ω̂ 5.4e-4;
  case 2 J 8.0e-8, u 2.7e-7, ω̂ 4.5e-4 (reference 13 s / 19 s on an idle machine), i.e. the
  re-adaptation of θ̂, σ̂ near t = π (u_ad crosses zero) is reproduced too.
- case 3, fixed gain, up to 0.11 s (just before the blow-up): x and u to 3.4e-8 of peak;
  the reference reaches |x|∞ = 1e6 at t = 0.119003 s, Rust flags it at 0.118998 s (slow:
  about 4–6 min, LSODA needs ~1.4e7 RHS calls near the blow-up).
- FLC: FuzzyGain.evaluate vs the independent exact-centroid Mamdani here: 5.3e-15.

The scheduled (fuzzy) references use reference_loop.mamdani_gain, not FuzzyGain.evaluate.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pytest
from reference_loop import (
    GAMMA,
    K_FIXED,
    OMEGA_A,
    SAMPLE_DT,
    design,
    divergence_time,
    mamdani_gain,
    paper_poles,
    run_fixed,
    run_scheduled,
)

import fuzzy_l1 as f


def peak_rel(a, b) -> float:
    """max|a − b| relative to max|b|."""
    return float(np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b)))


def scenario(case: int, **changes) -> f.Scenario:
    return dataclasses.replace(f.paper_scenario(case, integrator="rk4"), **changes)


# --------------------------------------------------------------------------------------------
# Design quantities and scenario constants
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", [1, 2, 3])
def test_design_matches_independent_computation(case):
    d = f.paper_scenario(case, integrator="rk4").describe()
    ref = design(paper_poles(case))
    np.testing.assert_allclose(d["km"], ref.km, rtol=1e-9, atol=0)
    np.testing.assert_allclose(d["Am"], ref.Am, rtol=1e-9, atol=0)
    np.testing.assert_allclose(d["P"], ref.P, rtol=1e-9, atol=0)
    assert d["kg"] == pytest.approx(ref.kg, rel=1e-9)
    # docs/MODEL.md §1 numbers: km = [|p|², −2 Re p].
    expected_km = [441.552049, 42.0] if case != 3 else [7056.552049, 168.0]
    np.testing.assert_allclose(ref.km, expected_km, rtol=1e-12)
    # c = [1, 0] and A has a double integrator: kg = |p|² = km[0].
    assert ref.kg == pytest.approx(expected_km[0], rel=1e-12)
    # P solves Amᵀ P + P Am = −I and is symmetric positive definite.
    np.testing.assert_allclose(ref.Am.T @ ref.P + ref.P @ ref.Am, -np.eye(2), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(ref.P) > 0)
    assert np.all(np.real(np.linalg.eigvals(ref.Am)) < 0)


def test_scenario_constants_are_the_ones_the_reference_uses():
    for case in (1, 2, 3):
        sc = f.paper_scenario(case, integrator="rk4")
        assert sc.l1.gamma == GAMMA
        assert sc.l1.omega_bounds == (0.1, 10.0)
        assert (sc.l1.theta_bound, sc.l1.sigma_bound, sc.l1.eps) == (10.0, 100.0, 0.1)
        assert sc.plant.input_channel.omega_a == OMEGA_A
        assert sc.schedule.k_fixed == K_FIXED
        assert (sc.schedule.kp, sc.schedule.kd, sc.schedule.ke) == (0.1, 0.05, 0.1)
        assert sc.schedule.gain_period == 1e-3
        assert sc.sample_dt == SAMPLE_DT
        assert (sc.gamma1, sc.gamma2) == (1.0, 1e-3)
        assert (sc.reference.kind, sc.reference.amplitude, sc.reference.omega) == (
            "cosine",
            1.0,
            0.5,
        )
        assert sc.t_end == 8.0
        assert sc.dt == (2e-6 if case == 3 else 1e-5)


# --------------------------------------------------------------------------------------------
# 1. Fixed gain, cases 1 and 2, 1 s: Rust RK4 (dt = 1e-5) vs LSODA
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def lsoda_fixed_1s():
    cache: dict[int, dict] = {}

    def get(case: int) -> dict:
        if case not in cache:
            t0 = time.perf_counter()
            cache[case] = run_fixed(case, 1.0)
            cache[case]["runtime"] = time.perf_counter() - t0
        return cache[case]

    return get


@pytest.mark.parametrize("case", [1, 2])
def test_fixed_gain_matches_lsoda(case, lsoda_fixed_1s):
    r = f.simulate(scenario(case, t_end=1.0))
    ref = lsoda_fixed_1s(case)
    assert not r.diverged
    np.testing.assert_allclose(r.t, ref["t"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(r.r, ref["r"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(r.y, r.x[:, 0], rtol=0, atol=0)
    np.testing.assert_allclose(r.e, r.r - r.y, rtol=0, atol=1e-15)
    assert np.all(r.k == K_FIXED)
    # Cost as defined in docs/MODEL.md §5, recomputed from the Rust samples.
    assert r.cost == pytest.approx(np.sum(r.e**2 + 1e-3 * r.u**2), rel=1e-12)
    # Measured (case 1 / case 2): 2.3e-8 / 8.1e-8.
    assert r.cost == pytest.approx(ref["cost"], rel=1e-6)
    # Measured: 7.8e-11 / 8.6e-11.
    assert peak_rel(r.e, ref["e"]) < 1e-6
    # Measured: 4.7e-7 / 2.7e-7.
    assert peak_rel(r.u, ref["u"]) < 1e-6
    assert peak_rel(r.u_ad, ref["u_ad"]) < 1e-6
    assert peak_rel(r.x, ref["x"]) < 1e-6
    # Measured: 5.4e-4 / 4.5e-4 (RK4's error on the fast adaptation mode; see convergence test).
    assert np.max(np.abs(r.omega_hat - ref["omega_hat"])) < 1e-3
    # Measured: 1.5e-5 / 1.1e-5 and 2.8e-6 / 2.5e-6.
    assert np.max(np.abs(r.theta_hat - ref["theta_hat"])) < 1e-4
    assert np.max(np.abs(r.sigma_hat - ref["sigma_hat"])) < 1e-4
    # Measured: 5.7e-6 / 4.8e-6.
    assert np.max(np.abs(r.x_hat - ref["x_hat"])) < 5e-5


# --------------------------------------------------------------------------------------------
# 2. Convergence as dt shrinks (RK4 is 4th order once ω_fast·dt is small)
# --------------------------------------------------------------------------------------------
# Fast adaptation mode ≈ 48 000 rad/s (docs/MODEL.md §6): ω·dt = 1.9 at 4e-5 (near RK4's imaginary-axis
# stability limit 2.83), so the largest steps are pre-asymptotic. Errors vs DOP853 (1e-12):
#
#   dt        |ΔJ|/J case1  case2     max|Δω̂| case1  case2     max|Δu|/max|u| case1
#   4e-5      3.4e-7       2.1e-6     1.77e-2       2.02e-2     1.5e-5
#   2e-5      1.2e-6       1.2e-7     6.9e-3        7.2e-3      5.1e-6
#   1e-5      2.2e-8       8.0e-8     5.4e-4        4.5e-4      4.7e-7
#   5e-6      3.1e-9       6.1e-9     3.2e-5        2.6e-5      3.0e-8
#   2.5e-6    2.1e-10      4.1e-10    1.95e-6       1.5e-6      1.9e-9
#   1.25e-6   6.2e-12      3.1e-11    1.23e-7       1.1e-7      1.2e-10
#
# ω̂ ratios per halving: 2.6, 12.7, 16.8, 16.5, 15.9 (case 1); 2.8, 15.9, 17.3, 17.3, 13.3
# (case 2) — 4th order from dt = 1e-5 down. J's signed error changes sign between 2e-5 and
# 1e-5 (case 1: +3.4e-7, +1.2e-6, −2.2e-8), so |ΔJ| is NOT monotone from 4e-5 to 2e-5 in
# case 1 (a cancellation in the pre-asymptotic range, not a defect: ω̂, u, e errors are
# monotone there); it is monotone from 2e-5 down in both cases.
CONV_DTS = [4e-5, 2e-5, 1e-5, 5e-6, 2.5e-6, 1.25e-6]


@pytest.fixture(scope="module")
def dop853_fixed_1s():
    cache: dict[int, dict] = {}

    def get(case: int) -> dict:
        if case not in cache:
            cache[case] = run_fixed(case, 1.0, method="DOP853", rtol=1e-12, atol=1e-12)
        return cache[case]

    return get


@pytest.mark.parametrize("case", [1, 2])
def test_rk4_converges_to_reference(case, dop853_fixed_1s):
    ref = dop853_fixed_1s(case)
    err_om, err_j, err_u = [], [], []
    for dt in CONV_DTS:
        r = f.simulate(scenario(case, t_end=1.0, dt=dt))
        assert not r.diverged
        err_om.append(np.max(np.abs(r.omega_hat - ref["omega_hat"])))
        err_j.append(abs(r.cost / ref["cost"] - 1))
        err_u.append(peak_rel(r.u, ref["u"]))
    err_om, err_j, err_u = map(np.array, (err_om, err_j, err_u))
    # Monotone decrease of ω̂ and u errors over the whole range.
    assert np.all(np.diff(err_om) < 0), err_om
    assert np.all(np.diff(err_u) < 0), err_u
    # J: monotone from 2e-5 down (see the table above for 4e-5), and small throughout.
    assert np.all(np.diff(err_j[1:]) < 0), err_j
    assert err_j[0] < 1e-5
    # Fourth order in the asymptotic range: ω̂ ratio per halving ≈ 16.
    ratios = err_om[:-1] / err_om[1:]
    assert np.all(ratios[2:] > 10) and np.all(ratios[2:] < 25), ratios
    # At the default dt, the errors meet docs/MODEL.md §6's claim (J within ~1e-7 of a stiff solver).
    i = CONV_DTS.index(1e-5)
    assert err_j[i] < 2e-7


@pytest.mark.parametrize("case", [1, 2])
def test_lsoda_reference_agrees_with_dop853(case, lsoda_fixed_1s, dop853_fixed_1s):
    """The two scipy solvers agree far better than the tolerances used against Rust."""
    a, b = lsoda_fixed_1s(case), dop853_fixed_1s(case)
    assert a["cost"] == pytest.approx(b["cost"], rel=1e-8)  # measured 3.4e-10
    assert np.max(np.abs(a["omega_hat"] - b["omega_hat"])) < 2e-5  # measured 2.3e-6
    assert peak_rel(a["u"], b["u"]) < 1e-7  # measured 1.7e-9


# --------------------------------------------------------------------------------------------
# 3. Fuzzy gain (hand-picked output MFs), gain held over each 1 ms interval
# --------------------------------------------------------------------------------------------
def check_fuzzy_against_reference(r, ref, j_rel, k_abs, om_abs, u_rel):
    assert not r.diverged
    assert r.cost == pytest.approx(ref["cost"], rel=j_rel)
    assert r.k.shape == ref["k"].shape
    assert np.max(np.abs(r.k - ref["k"])) < k_abs
    assert np.max(np.abs(r.omega_hat - ref["omega_hat"])) < om_abs
    assert peak_rel(r.u, ref["u"]) < u_rel
    assert peak_rel(r.e, ref["e"]) < u_rel


def independent_flc(params):
    p = np.array(params, dtype=float)
    return lambda e_n, de_n: mamdani_gain(p, e_n, de_n)


def flc_param_sets():
    rng = np.random.default_rng(20150)
    lo, hi = f.PAPER_BOUNDS[:, 0], f.PAPER_BOUNDS[:, 1]
    sets = [np.asarray(f.PAPER_REFERENCE_PARAMS, dtype=float), lo.copy(), hi.copy()]
    sets += [lo + rng.random(9) * (hi - lo) for _ in range(3)]
    return sets


@pytest.mark.parametrize("i", range(6))
def test_fuzzy_gain_matches_independent_mamdani(i):
    """FuzzyGain.evaluate vs reference_loop.mamdani_gain (exact centroid, written from
    docs/MODEL.md §3–§4) on a grid including every MF breakpoint. Measured max |Δ| = 5.3e-15."""
    p = flc_param_sets()[i]
    g = f.FuzzyGain.paper(p)
    grid = np.unique(np.concatenate([np.linspace(0.0, 1.0, 21), [0.08, 0.25, 0.5, 0.003, 0.999]]))
    worst = 0.0
    for a in grid:
        for b in grid:
            x, y = g.evaluate(float(a), float(b)), mamdani_gain(p, float(a), float(b))
            assert (x is None) == (y is None), (a, b, x, y)
            if x is not None:
                worst = max(worst, abs(x - y))
    assert worst < 1e-12


def test_fuzzy_gain_case1_8s_matches_scheduled_lsoda():
    sc = f.paper_scenario(1, integrator="rk4")
    g = f.FuzzyGain.paper(f.PAPER_REFERENCE_PARAMS)
    r = f.simulate(sc, f.PAPER_REFERENCE_PARAMS)
    # The reference schedule uses the independent FLC, not FuzzyGain.evaluate.
    ref = run_scheduled(1, sc.t_end, independent_flc(f.PAPER_REFERENCE_PARAMS))  # ≈ 20 s
    # Measured: J 2.1e-9, k 1.7e-9, ω̂ 8.3e-6, u 5.4e-8, e 2.0e-9.
    check_fuzzy_against_reference(r, ref, j_rel=1e-6, k_abs=1e-6, om_abs=1e-4, u_rel=1e-6)
    # The FuzzyGain object and the params array give the same run.
    r2 = f.simulate(sc, g)
    assert r2.cost == r.cost
    assert np.array_equal(r2.k, r.k)


def test_fuzzy_gain_case3_1s_matches_scheduled_lsoda():
    sc = f.paper_scenario(3, integrator="rk4")
    assert sc.dt == 2e-6
    sc = dataclasses.replace(sc, t_end=1.0)
    g = f.FuzzyGain.paper(f.PAPER_REFERENCE_PARAMS)
    r = f.simulate(sc, g)
    ref = run_scheduled(3, 1.0, independent_flc(f.PAPER_REFERENCE_PARAMS))  # ≈ 11 s
    # Measured: J 4.9e-10, k 3.2e-10, ω̂ 7.7e-7.
    check_fuzzy_against_reference(r, ref, j_rel=1e-6, k_abs=1e-6, om_abs=1e-4, u_rel=1e-6)


@pytest.mark.slow
def test_fuzzy_gain_case3_8s_matches_scheduled_lsoda():
    sc = f.paper_scenario(3, integrator="rk4")
    g = f.FuzzyGain.paper(f.PAPER_REFERENCE_PARAMS)
    r = f.simulate(sc, g)
    ref = run_scheduled(3, sc.t_end, independent_flc(f.PAPER_REFERENCE_PARAMS))
    check_fuzzy_against_reference(r, ref, j_rel=1e-6, k_abs=1e-6, om_abs=1e-4, u_rel=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("case", [1, 2])
def test_fixed_gain_8s_matches_lsoda(case):
    """docs/MODEL.md §6: at dt = 1e-5, J (8 s) is within ~3e-8 of LSODA (rtol = atol = 1e-10)."""
    sc = f.paper_scenario(case, integrator="rk4")
    r = f.simulate(sc)
    ref = run_fixed(case, sc.t_end)
    assert r.cost == pytest.approx(ref["cost"], rel=1e-6)
    assert peak_rel(r.u, ref["u"]) < 1e-6
    assert np.max(np.abs(r.omega_hat - ref["omega_hat"])) < 1e-3


def test_paper_costs_8s():
    """docs/MODEL.md §6 values (Rust only): case 1, 8 s, J ≈ 47.156 (fuzzy) and ≈ 339.844 (fixed)."""
    sc = f.paper_scenario(1, integrator="rk4")
    assert f.simulate(sc, f.PAPER_REFERENCE_PARAMS).cost == pytest.approx(47.156, rel=1e-4)
    assert f.simulate(sc).cost == pytest.approx(339.844, rel=1e-4)


def test_fuzzy_switch_property():
    """k ≠ k_fixed (the FLC output, ≤ 12) while |e| > 0.1 at an update, exactly 20 otherwise."""
    sc = f.paper_scenario(1, integrator="rk4")
    r = f.simulate(sc, f.PAPER_REFERENCE_PARAMS)
    # Every sample but the last is an update instant (the last shows the held gain).
    e, k = r.e[:-1], r.k[:-1]
    big = np.abs(e) > 0.1
    assert big.sum() >= 50 and (~big).sum() >= 50  # both regimes occur (measured 135 / 665)
    assert np.all(k[big] != K_FIXED)
    assert np.all((k[big] >= 0) & (k[big] <= 12))
    assert np.all(k[~big] == K_FIXED)
    assert r.metrics["no_rule_count"] == 0
    assert r.metrics["gain_updates"] == 8000
    # The first time |e| ≤ 0.1 at a sample, the gain is 20 from then on while it stays small.
    first_small = int(np.argmax(~big))
    assert first_small > 0 and k[first_small] == K_FIXED and k[first_small - 1] != K_FIXED


def test_gain_sequence_is_a_function_of_sampled_state():
    """r.k at the samples equals FuzzyGain.evaluate at the sampled e and ė (same instant)."""
    sc = f.paper_scenario(1, integrator="rk4")
    g = f.FuzzyGain.paper(f.PAPER_REFERENCE_PARAMS)
    r = f.simulate(sc, g)
    de = -0.5 * np.sin(0.5 * r.t) - r.x[:, 1]
    for i in range(len(r.t) - 1):
        if abs(r.e[i]) > 0.1:
            kf = g.evaluate(min(0.1 * abs(r.e[i]), 1.0), min(0.05 * abs(de[i]), 1.0))
            expected = K_FIXED if kf is None else kf
        else:
            expected = K_FIXED
        assert r.k[i] == pytest.approx(expected, rel=1e-12, abs=1e-12), i


# --------------------------------------------------------------------------------------------
# Case 3, fixed gain: the divergence is physical (the reference diverges too)
# --------------------------------------------------------------------------------------------
def test_case3_fixed_gain_matches_reference_until_blow_up():
    r = f.simulate(f.paper_scenario(3, integrator="rk4"))
    assert r.diverged
    ref = run_fixed(3, 0.11)  # ≈ 5 s; Rust has samples up to 0.11 s
    n = len(ref["t"])
    assert len(r.t) >= n
    np.testing.assert_allclose(r.t[:n], ref["t"], atol=1e-12)
    # Measured 3.2e-8 and 3.4e-8.
    assert peak_rel(r.x[:n], ref["x"]) < 1e-6
    assert peak_rel(r.u[:n], ref["u"]) < 1e-6
    # The reference is growing away: |x|∞ = 74 at 0.11 s (bounded runs stay below 10) and ω̂
    # sits on its upper bound.
    assert np.max(np.abs(ref["x"][-1])) > 50
    assert ref["omega_hat"][-1] == pytest.approx(10.0, abs=1e-6)


@pytest.mark.slow
def test_case3_fixed_gain_reference_divergence_time():
    """The reference crosses |x|∞ = 1e6 where Rust flags divergence (measured 0.119003 vs
    0.118998 s). About 4–6 minutes: LSODA needs ~1.4e7 RHS calls near the blow-up."""
    r = f.simulate(f.paper_scenario(3, integrator="rk4"))
    t_ref = divergence_time(3, 0.3)
    assert t_ref is not None
    assert r.t_diverged == pytest.approx(t_ref, abs=5e-5)
