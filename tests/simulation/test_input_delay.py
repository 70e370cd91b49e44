"""The transport delay at the plant input (``Plant.input_delay``, docs/MODEL.md §1):
zero delay changes nothing, a delay matches an independent delay-differential solution
of the reference loop, and the delay margin of the design analysis is where the
simulated loop loses stability."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import fuzzy_l1


def delayed(sc, tau):
    return dataclasses.replace(sc, plant=dataclasses.replace(sc.plant, input_delay=tau))


def test_zero_delay_is_bit_identical():
    sc = fuzzy_l1.paper_scenario(1, t_end=1.0)
    a, b = fuzzy_l1.simulate(sc), fuzzy_l1.simulate(delayed(sc, 0.0))
    assert a.cost == b.cost
    assert np.array_equal(a.x, b.x) and np.array_equal(a.u, b.u)
    assert "input_delay" not in sc.to_toml()


def test_scenario_file_roundtrip(tmp_path):
    sc = delayed(fuzzy_l1.paper_scenario(1, t_end=1.0), 2.5e-3)
    path = tmp_path / "d.toml"
    sc.to_toml(path)
    assert "input_delay = 0.0025" in path.read_text()
    assert fuzzy_l1.Scenario.from_toml(path).plant.input_delay == 2.5e-3


@pytest.mark.parametrize(
    "tau, match",
    [(-1e-3, "plant.input_delay"), (float("nan"), "plant.input_delay"), (1e-6, "at least")],
)
def test_bad_delay_is_a_typed_error(tau, match):
    sc = fuzzy_l1.paper_scenario(1, integrator="rk4")
    with pytest.raises(fuzzy_l1.FuzzyL1Error, match=match) as info:
        delayed(sc, tau)
    assert isinstance(info.value, ValueError)


def test_multirate_hands_a_delayed_model_to_rk4():
    sc = delayed(fuzzy_l1.paper_scenario(1, t_end=0.2, integrator="multirate"), 1e-3)
    res = fuzzy_l1.simulate(sc)
    assert res.integrator == "rk4" and "delayed" in res.integrator_note
    # Without the fallback the scheme carries the delay through the lag, and refuses a
    # delay without one.
    strict = dataclasses.replace(sc.integrator, fallback=False)
    own = fuzzy_l1.simulate(dataclasses.replace(sc, integrator=strict))
    assert own.integrator == "multirate"
    ident = dataclasses.replace(sc.plant, input_channel=fuzzy_l1.InputChannel(kind="identity"))
    with pytest.raises(fuzzy_l1.FuzzyL1Error, match="lag input channel"):
        dataclasses.replace(sc, plant=ident, integrator=strict)


def reference_loop_dde(sc, k, tau, t):
    """Case 1 with a linear plant (f = 0) in the limit Γ → ∞, written out by hand from
    docs/MODEL.md §1–§2: states [x1, x2, ua, u_ad],
    ẋ = A x + b ua, u̇a = 75(u(t − τ) − ua), u̇_ad = −k(kmᵀx + ua − kg r),
    u = u_ad − kmᵀx, u = 0 before 0. Solved by the method of steps: on each interval of
    length τ the delayed input is the previous interval's dense solution (DOP853)."""
    d = sc.describe()
    km, kg = np.asarray(d["km"], float), float(d["kg"])
    A, b = np.asarray(sc.plant.A, float), np.asarray(sc.plant.b, float)

    def u_of(s):
        return s[3] - km @ s[:2]

    def rhs(tt, s, past):
        u_del = 0.0 if past is None else u_of(past(tt - tau))
        r = np.cos(0.5 * tt)
        dx = A @ s[:2] + b * s[2]
        return [*dx, 75.0 * (u_del - s[2]), -k * (km @ s[:2] + s[2] - kg * r)]

    s0, past, pieces = np.zeros(4), None, []
    edges = np.arange(0.0, t[-1] + tau, tau)
    for a, c in zip(edges[:-1], edges[1:], strict=True):
        sol = solve_ivp(rhs, (a, c), s0, args=(past,), method="DOP853", rtol=1e-12,
                        atol=1e-13, dense_output=True)  # fmt: skip
        assert sol.success
        pieces.append((a, c, sol.sol))
        past, s0 = sol.sol, sol.y[:, -1]
    out = np.empty((t.size, 2))
    for i, tt in enumerate(t):
        a, c, f = next(p for p in pieces if p[0] <= tt <= p[1])
        out[i] = f(tt)[:2]
    return out


def linear_case1(t_end=1.0):
    sc = fuzzy_l1.paper_scenario(1, t_end=t_end)
    return dataclasses.replace(sc, plant=dataclasses.replace(sc.plant, nonlinearity="zero"))


def test_delay_matches_the_method_of_steps_on_a_linear_plant():
    # τ = 200 dt. At Γ = 1e6 the simulator follows its Γ → ∞ limit to about 2.5e-4 of
    # max|x| in the first transient and 1e-4 after it (as without a delay,
    # tests/analysis/test_reference.py); the slow test shows the gap closing with Γ.
    k, tau = 20.0, 2e-3
    sc = linear_case1()
    sim = fuzzy_l1.simulate(delayed(sc, tau))
    x_ref = reference_loop_dde(sc, k, tau, sim.t)
    err = np.abs(sim.x - x_ref).max(axis=1)
    assert err.max() <= 3e-4 * np.abs(x_ref).max(), err.max()
    assert err[sim.t >= 0.5].max() <= 1e-4
    # The check can see the delay: without it the trajectory is far from the oracle.
    undelayed = fuzzy_l1.simulate(sc)
    assert np.abs(undelayed.x - x_ref).max() > 100 * err.max()


@pytest.mark.slow
def test_delayed_gap_closes_with_gamma():
    sc, tau = linear_case1(), 2e-3
    x_ref, errs = None, []
    for gamma, dt in ((1e6, 1e-5), (1e8, 1e-6)):
        s2 = dataclasses.replace(sc, dt=dt, l1=dataclasses.replace(sc.l1, gamma=gamma))
        sim = fuzzy_l1.simulate(delayed(s2, tau))
        x_ref = reference_loop_dde(sc, 20.0, tau, sim.t) if x_ref is None else x_ref
        errs.append(np.abs(sim.x - x_ref).max())
    # Measured: 1.7e-3 at Γ = 1e6, 5.5e-5 at Γ = 1e8.
    assert errs[1] < 0.1 * errs[0], errs


def test_delay_margin_predicts_the_simulated_loss_of_stability():
    """Case 1 at k = 20 with the reference scaled to 0.1·cos 0.5t: small signals keep the
    paper's quadratic f near its linearisation, so the reference loop's delay margin
    (10.85 ms) is a fair guide. At 0.9·TDM the deviation from the undelayed run decays;
    at 1.1·TDM it grows into a sustained oscillation (bounded here only by the
    nonlinearity and the projection), and with the paper's full amplitude the run
    diverges."""
    sc = fuzzy_l1.paper_scenario(1, t_end=6.0)
    small = dataclasses.replace(sc, reference=fuzzy_l1.Reference(amplitude=0.1))
    tdm = fuzzy_l1.delay_margin(small, k=20.0)
    assert tdm == pytest.approx(0.01085, rel=1e-3)
    base = fuzzy_l1.simulate(small)

    def envelope(tau):
        run = fuzzy_l1.simulate(delayed(small, tau * tdm))
        assert not run.diverged
        dev = np.abs(run.x[:, 0] - base.x[:, 0])
        return dev[run.t < 1.0].max(), dev[run.t >= 5.0].max()

    first, last = envelope(0.9)
    assert last < 0.05 * first
    first, last = envelope(1.1)
    assert last > 1.5 * first
    assert fuzzy_l1.simulate(delayed(sc, 1.1 * tdm)).diverged
    assert not fuzzy_l1.simulate(delayed(sc, 0.9 * tdm)).diverged
