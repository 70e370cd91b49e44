"""The multirate integrator against the independent scipy reference (tests/reference_loop):
stiff-solver cost J within 1e-6 relative on cases 1 and 2, fixed and fuzzy gain, and
agreement with RK4 at its reference step."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from reference_loop import mamdani_gain, run_fixed, run_scheduled

import fuzzy_l1 as f


def _mr(case: int, t_end: float) -> f.Scenario:
    return f.paper_scenario(case, t_end=t_end, integrator="multirate")


def _flc():
    p = np.asarray(f.PAPER_REFERENCE_PARAMS, dtype=float)
    return lambda e_n, de_n: mamdani_gain(p, e_n, de_n)


@pytest.mark.parametrize("case", [1, 2])
def test_fixed_gain_1s_matches_lsoda(case):
    ref = run_fixed(case, 1.0)  # LSODA, rtol = atol = 1e-10
    r = f.simulate(_mr(case, 1.0))
    assert not r.diverged
    assert r.cost == pytest.approx(ref["cost"], rel=1e-6)
    # The fast mode is damped differently than by the reference: ω̂ to 1e-2, u to 1e-4.
    assert np.max(np.abs(r.omega_hat - ref["omega_hat"])) < 2e-2
    assert np.max(np.abs(r.u - ref["u"])) / np.max(np.abs(ref["u"])) < 1e-4
    assert np.max(np.abs(r.e - ref["e"])) / np.max(np.abs(ref["e"])) < 1e-6


def test_fuzzy_gain_case1_8s_matches_scheduled_lsoda():
    ref = run_scheduled(1, 8.0, _flc())
    r = f.simulate(_mr(1, 8.0), f.PAPER_REFERENCE_PARAMS)
    assert r.cost == pytest.approx(ref["cost"], rel=1e-6)
    np.testing.assert_allclose(r.k, ref["k"], rtol=0, atol=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize("case", [1, 2])
def test_fixed_gain_8s_matches_lsoda(case):
    ref = run_fixed(case, 8.0)
    assert f.simulate(_mr(case, 8.0)).cost == pytest.approx(ref["cost"], rel=1e-6)


@pytest.mark.slow
def test_fuzzy_gain_case2_8s_matches_scheduled_lsoda():
    ref = run_scheduled(2, 8.0, _flc())
    r = f.simulate(_mr(2, 8.0), f.PAPER_REFERENCE_PARAMS)
    assert r.cost == pytest.approx(ref["cost"], rel=1e-6)


@pytest.mark.parametrize("case", [1, 2])
@pytest.mark.parametrize("fuzzy", [False, True])
def test_agrees_with_rk4_8s(case, fuzzy):
    gain = f.PAPER_REFERENCE_PARAMS if fuzzy else None
    rk4 = f.simulate(f.paper_scenario(case, integrator="rk4"), gain).cost
    mr = f.simulate(_mr(case, 8.0), gain).cost
    assert mr == pytest.approx(rk4, rel=3e-7)


def test_case3_fixed_gain_diverges_and_fuzzy_stays_bounded():
    sc = _mr(3, 8.0)
    assert sc.integrator.macro_step == 2e-4
    fixed = f.simulate(sc)
    assert fixed.diverged and 0.05 < fixed.t_diverged < 0.2
    assert np.isfinite(fixed.cost) and fixed.cost > 1e12
    fuzzy = f.simulate(sc, f.PAPER_REFERENCE_PARAMS)
    assert not fuzzy.diverged
    rk4 = f.simulate(f.paper_scenario(3, integrator="rk4"), f.PAPER_REFERENCE_PARAMS)
    assert fuzzy.cost == pytest.approx(rk4.cost, rel=1e-6)


def test_converges_as_the_start_up_step_shrinks():
    ref = run_fixed(1, 1.0)["cost"]
    errs = []
    for ratio in (1.0, 0.5, 0.25):
        integrator = f.Integrator(kind="multirate", startup_ratio=ratio)
        sc = dataclasses.replace(_mr(1, 1.0), integrator=integrator)
        errs.append(abs(f.simulate(sc).cost - ref) / ref)
    assert errs[0] > errs[1] > errs[2], errs


def test_bad_multirate_settings_are_typed_errors():
    for kw, field in (
        ({"ratio": 3.0}, "integrator.ratio"),
        ({"macro_step": 1.5e-4}, "integrator.macro_step"),
        ({"correctors": 0}, "integrator.correctors"),
        ({"startup_time": -1.0}, "integrator.startup_time"),
        ({"kind": "euler"}, "integrator.kind"),
    ):
        with pytest.raises(f.ConfigError) as info:
            f.paper_scenario(1, integrator=f.Integrator(**{"kind": "multirate", **kw}))
        assert info.value.field == field


def test_reference_step_mid_run_matches_rk4():
    # A jump of r re-enters the careful start-up phase and takes effect exactly at the
    # macro-step boundary it falls on. The step excites the fast mode again, and with the
    # fuzzy gain the schedule's |e| > ke switch amplifies small differences: RK4 itself
    # moves J by 2.5e-5 between dt = 1e-5 and 5e-6 there (measured: multirate vs RK4 at
    # 5e-6, 6.7e-7 fixed and 2.6e-5 fuzzy).
    ref = f.Reference(kind="step", value=0.5, start=2.0)
    rk4 = dataclasses.replace(
        f.paper_scenario(1, t_end=4.0, integrator="rk4"), reference=ref, dt=5e-6
    )
    mr = dataclasses.replace(rk4, integrator=f.Integrator(kind="multirate", fallback=False))
    for gain, rel in ((None, 5e-6), (f.PAPER_REFERENCE_PARAMS, 1e-4)):
        a, b = f.simulate(rk4, gain), f.simulate(mr, gain)
        assert not a.diverged and not b.diverged
        assert b.cost == pytest.approx(a.cost, rel=rel)


@pytest.mark.parametrize(
    ("num", "den"),
    [
        ((1.0,), (1.0, 2.0)),  # first order, not an integrator: the compact block with a pole
        ((100.0,), (1.0, 100.0, 0.0)),  # second order: the general right-hand side
        ((1.0, 50.0), (1.0, 70.0, 0.0)),  # second order with a zero
    ],
)
@pytest.mark.parametrize("case", [1, 2])
def test_other_filters_agree_with_fine_rk4(num, den, case):
    # The sub-step loop has a compact path for first-order filters and falls back to the
    # general right-hand side otherwise; both must track RK4 at half its reference step.
    base = f.paper_scenario(case, t_end=2.0, integrator="rk4")
    sc = dataclasses.replace(base, l1=dataclasses.replace(base.l1, filter_num=num, filter_den=den))
    rk4 = f.simulate(dataclasses.replace(sc, dt=5e-6), f.PAPER_REFERENCE_PARAMS)
    mr = f.simulate(
        dataclasses.replace(sc, integrator=f.Integrator(kind="multirate", fallback=False)),
        f.PAPER_REFERENCE_PARAMS,
    )
    assert not rk4.diverged and not mr.diverged
    assert mr.cost == pytest.approx(rk4.cost, rel=1e-7)
