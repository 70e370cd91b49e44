"""The reference-loop construction against the simulator, the known values of the paper
cases, and bad or unstable inputs."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from reference_loop import f_case1, f_case2, reference
from scipy.integrate import solve_ivp

import fuzzy_l1
from fuzzy_l1 import DesignError, _core


def with_k(sc, k, t_end=None):
    sc = dataclasses.replace(sc, schedule=dataclasses.replace(sc.schedule, k_fixed=k))
    return sc if t_end is None else dataclasses.replace(sc, t_end=t_end)


def simulate_reference_loop(case, k, t):
    """The LTI reference loop with the true nonlinearity (and, cases 2–3, the unmodeled block
    z = (s − 1)/(s² + 3s + 2) v, v = x₁ sin 0.2t + x₂) integrated by LSODA."""
    d = _core.reference_loop(fuzzy_l1.paper_scenario(case).model, k, 1.0, "model")
    a, bf, br = (np.asarray(d[key], float) for key in ("a_closed", "b_f", "b_r"))
    n = a.shape[0]

    def rhs(tt, s):
        x1, x2 = s[0], s[1]
        if case == 1:
            f, dz = f_case1(x1, x2), []
        else:
            z1, z2 = s[n], s[n + 1]
            v = x1 * np.sin(0.2 * tt) + x2
            z = -z1 + z2
            f = f_case2(x1, x2, z, tt)
            dz = [z2, v - 2.0 * z1 - 3.0 * z2]
        return np.concatenate([a @ s[:n] + bf * f + br * reference(tt), dz])

    s0 = np.zeros(n + (0 if case == 1 else 2))
    sol = solve_ivp(rhs, (0.0, t[-1]), s0, t_eval=t, method="LSODA", rtol=1e-11, atol=1e-12)
    assert sol.success
    return sol.y[:2].T


@pytest.mark.parametrize("case, k", [(1, 20.0), (2, 20.0), (3, 10.0)])
def test_simulator_tracks_the_reference_loop(case, k):
    # Γ = 1e6: the adaptive loop follows its Γ → ∞ limit, the LTI reference system.
    sim = fuzzy_l1.simulate(with_k(fuzzy_l1.paper_scenario(case), k, t_end=2.0))
    assert not sim.diverged
    x_ref = simulate_reference_loop(case, k, sim.t)
    err = np.abs(sim.x - x_ref).max(axis=1)
    # The gap is the finite-Γ adaptation error: ~1e-4 of max|x| in the first transient,
    # below 1e-4 absolute once it has passed (and it shrinks with Γ, see the slow test).
    assert err.max() <= 2e-4 * np.abs(x_ref).max(), err.max()
    assert err[sim.t >= 0.5].max() <= 1e-4, err[sim.t >= 0.5].max()


@pytest.mark.slow
@pytest.mark.parametrize("case, k, dt", [(1, 20.0, 1e-6), (3, 10.0, 4e-7)])
def test_tracking_error_shrinks_with_gamma(case, k, dt):
    errs = []
    for gamma, step in [(1e6, None), (1e8, dt)]:
        sc = with_k(fuzzy_l1.paper_scenario(case), k, t_end=1.0)
        sc = dataclasses.replace(sc, l1=dataclasses.replace(sc.l1, gamma=gamma))
        sim = fuzzy_l1.simulate(sc if step is None else dataclasses.replace(sc, dt=step))
        errs.append(np.abs(sim.x - simulate_reference_loop(case, k, sim.t)).max())
    assert errs[1] < 0.25 * errs[0], errs


def test_standard_form_certifies_every_k():
    # For D = 1/s, ‖1 − C‖_L1 = 2, so λ ≤ 2 L ‖H‖_L1 for every k; that bound is < 1 on 1–3,
    # and the grid agrees.
    for case in (1, 2, 3):
        sc = fuzzy_l1.paper_scenario(case)
        am, b = np.asarray(sc.model.am), np.asarray(sc.plant.b, float)
        _, _, h_upper = fuzzy_l1.l1_norm(am, b, np.eye(2))
        assert 2 * sc.l1.theta_bound * h_upper < 1
        res = fuzzy_l1.analyze(
            sc, k=np.geomspace(0.01, 1e3, 25), omega="ends", form="standard", check_lipschitz=False
        )
        assert res.certified.all()


def test_case3_model_form_certified_up_to_18_4():
    sc = fuzzy_l1.paper_scenario(3)
    lo, hi = 18.0, 19.0
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        ok = fuzzy_l1.analyze(sc, k=[mid], omega=[1.0], check_lipschitz=False).certified[0, 0]
        lo, hi = (mid, hi) if ok else (lo, mid)
    assert 18.35 < lo < 18.45, lo
    res = fuzzy_l1.analyze(sc, k=[18.3, 18.5], omega=[1.0], check_lipschitz=False)
    assert res.certified[:, 0].tolist() == [True, False]


@pytest.mark.slow
def test_case3_fixed_gain_diverges_at_20_not_19():
    sc = fuzzy_l1.paper_scenario(3)
    assert fuzzy_l1.simulate(with_k(sc, 20.0)).diverged
    assert not fuzzy_l1.simulate(with_k(sc, 19.0)).diverged


def test_case3_fixed_gain_diverges_at_20_early():
    res = fuzzy_l1.simulate(with_k(fuzzy_l1.paper_scenario(3), 20.0, t_end=0.2))
    assert res.diverged and 0.1 < res.t_diverged < 0.13


def test_non_hurwitz_am_is_a_design_error():
    sc = fuzzy_l1.paper_scenario(1)
    with pytest.raises(DesignError):
        dataclasses.replace(sc, plant=dataclasses.replace(sc.plant, poles=None, km=[0.0, 0.0]))


def test_unstable_reference_loop_is_reported_not_certified():
    sc = fuzzy_l1.paper_scenario(3)
    res = fuzzy_l1.analyze(sc, k=[10.0, 60.0], omega=[0.1, 1.0], check_lipschitz=False)
    assert not res.hurwitz[1].any()
    assert not res.certified[1].any()
    assert np.isinf(res.lam[1]).all() and (res.tdm[1] == 0).all()
    assert any("not Hurwitz" in n for n in res.notes)


def test_schedule_range_and_result_contents():
    sc = fuzzy_l1.paper_scenario(1)
    res = fuzzy_l1.analyze(sc, k="schedule", gain=fuzzy_l1.PAPER_REFERENCE_PARAMS)
    assert res.k[res.k != 20.0].max() == pytest.approx(10.0) and 20.0 in res.k
    assert res.lam.shape == (res.k.size, 2)
    with pytest.raises(ValueError):
        res.lam[0, 0] = 0.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.form = "standard"
    chk = res.lipschitz_check
    assert chk is not None and chk["max_slope"] > 0
    assert any("fixed k" in n for n in res.notes)
    assert any("switches with the state" in n for n in res.notes)
    with pytest.raises(fuzzy_l1.ConfigError):
        fuzzy_l1.analyze(sc, k="schedule")


def test_plot_and_report_section(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from fuzzy_l1._analysis import report_section

    res = fuzzy_l1.analyze(
        fuzzy_l1.paper_scenario(3), k=np.linspace(1, 25, 13), omega=[1.0], check_lipschitz=False
    )
    text = report_section({"case3": res}, tmp_path)
    assert "case3" in text and (tmp_path / "analysis_case3.png").exists()
    assert "[1, 17]" in text
