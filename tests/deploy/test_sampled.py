"""The sampled-data loop against the continuous one: first-order convergence of J, the
case-1 fuzzy figure, f32 against f64, case 3 bounded at 2 ms and unstable at 5 ms as the
check predicts, and one sample of delay."""

from __future__ import annotations

import dataclasses as dc

import numpy as np
import pytest

import fuzzy_l1 as fl

P = fl.PAPER_REFERENCE_PARAMS


def _scenario(case: int, t_end: float, **kw: float) -> fl.Scenario:
    sc = fl.paper_scenario(case, integrator="rk4", t_end=t_end)
    if "gain_period" in kw:
        sc = dc.replace(sc, schedule=dc.replace(sc.schedule, gain_period=kw["gain_period"]))
    if "dt" in kw:
        sc = dc.replace(sc, dt=kw["dt"])
    return sc


def _dj(sc: fl.Scenario, gain, ts: float, jc: float) -> float:
    r = fl.simulate(sc, gain, controller="discrete", sample_time=ts)
    assert not r.diverged
    return r.cost - jc


@pytest.mark.parametrize(
    ("case", "gain", "t_end", "steps"),
    [(1, None, 2.0, (1e-4, 2e-4, 4e-4)), (3, P, 0.5, (5e-5, 1e-4, 2e-4))],
)
def test_cost_converges_at_first_order(case: int, gain, t_end: float, steps) -> None:
    sc = _scenario(case, t_end)
    jc = fl.simulate(sc, gain).cost
    dj = [_dj(sc, gain, ts, jc) for ts in steps]
    ratios = [dj[i + 1] / dj[i] for i in range(len(dj) - 1)]
    assert all(1.6 <= q <= 2.6 for q in ratios), (dj, ratios)


def test_case1_fuzzy_within_a_tenth_of_a_percent() -> None:
    sc = _scenario(1, 8.0)
    jc = fl.simulate(sc, P).cost
    assert abs(47.15610944108255 - jc) < 1e-9
    for ts in (1e-3,):
        rel = _dj(sc, P, ts, jc) / jc
        assert 0 < rel < 1e-3, rel
    sc2 = _scenario(1, 8.0, gain_period=2e-3)
    jc2 = fl.simulate(sc2, P).cost
    assert abs(_dj(sc2, P, 2e-3, jc2)) / jc2 < 1e-3


@pytest.mark.parametrize("case", [1, 2])
@pytest.mark.parametrize("gain", [None, P])
def test_f32_cost_within_1e_4_of_f64(case: int, gain) -> None:
    sc = _scenario(case, 2.0)
    j64 = fl.simulate(sc, gain, controller="discrete", sample_time=1e-3).cost
    j32 = fl.simulate(sc, gain, controller="discrete", sample_time=1e-3, dtype="f32").cost
    assert j32 != j64 and abs(j32 - j64) <= 1e-4 * j64


def test_case3_fuzzy_bounded_at_2ms_and_unstable_at_5ms_as_checked() -> None:
    """At 5 ms the frozen loops are unstable and the run bursts (|u| ~ 1e5, J six orders
    above the 2 ms run) without crossing the ‖x‖∞ > 1e6 divergence limit in 8 s."""
    res = {}
    for ts in (2e-3, 5e-3):
        # The sampled-data plant is not stiff: dt = 1e-5 s is plenty between samples.
        sc = _scenario(3, 8.0, gain_period=ts, dt=1e-5)
        chk = fl.deploy(sc, P, sample_time=ts, allow_unstable=True).check()
        res[ts] = (chk, fl.simulate(sc, P, controller="discrete", sample_time=ts))
    chk, r = res[2e-3]
    assert chk.stable and chk.largest_stable_ts is not None and 2e-3 < chk.largest_stable_ts < 5e-3
    assert not r.diverged and np.abs(r.e[r.t >= 4.0]).max() < 0.05 and r.cost < 400
    chk, r5 = res[5e-3]
    assert not chk.stable
    assert r5.cost > 1e5 * r.cost and r5.metrics["max_abs_u"] > 1e4


def test_one_sample_of_delay_breaks_case3_at_2ms() -> None:
    sc = _scenario(3, 2.0, gain_period=2e-3, dt=1e-5)
    chk = fl.deploy(sc, P, sample_time=2e-3).check()
    assert chk.stable and not chk.stable_with_delay
    assert fl.simulate(sc, P, controller="discrete", sample_time=2e-3).diverged is False
    r = fl.simulate(sc, P, controller="discrete", sample_time=2e-3, delay_samples=1)
    assert r.diverged and np.isfinite(r.cost)


def test_discrete_run_is_a_normal_result() -> None:
    sc = _scenario(2, 1.0)
    r = fl.simulate(sc, P, controller="discrete", sample_time=1e-3)
    assert r.controller == "discrete" and r.sample_time == 1e-3
    assert r.x.shape == (101, 2) and np.all(r.omega_hat == 1.0)
    assert r.metrics["gain_updates"] == 1000 and r.metrics["n_samples"] == 101
    again = fl.simulate(sc, P, controller="discrete", sample_time=1e-3)
    assert again.cost == r.cost and np.array_equal(again.u, r.u)
