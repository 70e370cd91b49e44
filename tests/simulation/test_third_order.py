"""The third-order example (examples/third_order.toml) against an independent SciPy loop
(stiff solver, J within 1e-6), and the example's promise: a small PSO lowers J and the
tuned loop tracks."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from reference_loop import design, mamdani_gain, proj
from scipy.integrate import solve_ivp

import fuzzy_l1 as f

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "third_order.toml"

# The plant, written out from the physics (not read from the file): m x'' + c x' + k x +
# k3 x^3 = F, tau F' + F = 0.8 u, in phase variables (x, x', x'').
M, C, K, K3, TAU, LOSS = 1.0, 0.8, 4.0, 2.0, 0.05, 0.8
A = np.array(
    [[0, 1, 0], [0, 0, 1], [-K / (M * TAU), -(C + K * TAU) / (M * TAU), -(M + C * TAU) / (M * TAU)]]
)
B = np.array([0.0, 0.0, 1.0 / (M * TAU)])
CY = np.array([1.0, 0.0, 0.0])
POLES = (complex(-3, 2), complex(-3, -2), -8.0)
GAMMA, K_FIXED, KP, KD, KE, PERIOD = 1e4, 10.0, 2.0, 1.0, 0.01, 1e-3
AMP, HALF, RISE = 0.5, 4.0, 1.0
SOLVER = {"method": "LSODA", "rtol": 1e-10, "atol": 1e-10}


def reference(t: float) -> tuple[float, float]:
    """Square wave ±0.5, period 8 s, raised-cosine switches of 1 s starting at 4, 8, ..."""
    k = math.floor(t / HALF)
    if k < 1:
        return AMP, 0.0
    s = t - k * HALF
    level = AMP if k % 2 == 0 else -AMP
    if s >= RISE:
        return level, 0.0
    # From -level to level: -level cos(pi s / rise).
    return -level * math.cos(math.pi * s / RISE), level * math.pi / RISE * math.sin(
        math.pi * s / RISE
    )


class Loop:
    def __init__(self):
        self.d = design(POLES, A, B, CY)
        self.k = K_FIXED

    def rhs(self, t, s):
        x, xh = s[0:3], s[3:6]
        om, th, sg, uad = s[6:10]
        u = uad - self.d.km @ x
        fx = -K3 * x[0] ** 3 - 3 * K3 * TAU * x[0] ** 2 * x[1]
        xn = np.max(np.abs(x))
        eta = om * uad + th * xn + sg
        xtpb = (xh - x) @ self.d.Pb
        out = np.empty(10)
        out[0:3] = A @ x + B * (LOSS * u + fx)
        out[3:6] = self.d.Am @ xh + B * eta
        out[6] = GAMMA * proj(om, -xtpb * uad, 5.05, 4.95)
        out[7] = GAMMA * proj(th, -xtpb * xn, 0.0, 10.0)
        out[8] = GAMMA * proj(sg, -xtpb, 0.0, 100.0)
        out[9] = -self.k * (eta - self.d.kg * reference(t)[0])
        return out

    def cost(self, ts, S):
        r = np.array([reference(t)[0] for t in ts])
        e = r - S[:, 0]
        u = S[:, 9] - S[:, 0:3] @ self.d.km
        return float(np.sum(e * e + 1e-3 * u * u))


def x0():
    s = np.zeros(10)
    s[6] = 1.0
    return s


def run_fixed(t_end):
    loop = Loop()
    ts = np.arange(int(round(t_end / 0.01)) + 1) * 0.01
    s, states = x0(), [x0()]
    # Integrate piecewise between the kinks of the reference (ends of the ramps).
    edges = sorted({0.0, t_end, *[b for b in (4.0, 5.0, 8.0) if b < t_end]})
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        inside = ts[(ts > a + 1e-12) & (ts <= b + 1e-12)]
        sol = solve_ivp(loop.rhs, (a, b), s, t_eval=inside, **SOLVER)
        assert sol.success, sol.message
        states += list(sol.y.T)
        s = sol.y[:, -1]
    return loop.cost(ts, np.array(states))


def run_scheduled(t_end, params):
    loop = Loop()
    s, states = x0(), [x0()]
    n_int = int(round(t_end / PERIOD))
    for j in range(n_int):
        t0 = j * PERIOD
        r, dr = reference(t0)
        e, de = r - s[0], dr - s[1]
        loop.k = K_FIXED
        if abs(e) > KE:
            kf = mamdani_gain(params, min(KP * abs(e), 1.0), min(KD * abs(de), 1.0))
            if kf is not None:
                loop.k = float(kf)
        sol = solve_ivp(loop.rhs, (t0, t0 + PERIOD), s, **SOLVER)
        assert sol.success
        s = sol.y[:, -1]
        if (j + 1) % 10 == 0:
            states.append(s.copy())
    ts = np.arange(len(states)) * 0.01
    return loop.cost(ts, np.array(states))


def test_file_is_the_plant_written_here():
    sc = f.Scenario.from_toml(EXAMPLE)
    np.testing.assert_allclose(np.array(sc.plant.A), A, rtol=1e-15)
    np.testing.assert_allclose(sc.plant.b, B, rtol=1e-15)
    assert sc.plant.nonlinearity == "-2*x1^3 - 0.3*x1^2*x2"
    assert (sc.plant.input_channel.kind, sc.plant.input_channel.gain) == ("gain", LOSS)
    assert (sc.l1.gamma, sc.schedule.k_fixed, sc.schedule.kp, sc.schedule.kd) == (
        GAMMA,
        K_FIXED,
        KP,
        KD,
    )
    d = sc.describe()
    np.testing.assert_allclose(d["km"], design(POLES, A, B, CY).km, rtol=1e-12)
    np.testing.assert_allclose(sorted(d["poles"].real), [-8, -3, -3], rtol=1e-10)


def test_fixed_gain_matches_stiff_solver():
    sc = f.Scenario.from_toml(EXAMPLE)
    j_ref = run_fixed(8.0)
    res = f.simulate(sc)
    assert not res.diverged
    assert res.cost == pytest.approx(j_ref, rel=1e-6)


def test_fuzzy_gain_matches_stiff_solver():
    import dataclasses

    sc = dataclasses.replace(f.Scenario.from_toml(EXAMPLE), t_end=1.5)
    j_ref = run_scheduled(1.5, f.PAPER_REFERENCE_PARAMS)
    res = f.simulate(sc, f.PAPER_REFERENCE_PARAMS)
    assert res.metrics["k_min"] < res.metrics["k_max"]  # the schedule did act
    assert res.cost == pytest.approx(j_ref, rel=1e-6)


def test_small_pso_lowers_j_and_the_loop_tracks():
    exp = f.load_experiment(EXAMPLE)
    scenario, gain, pso = exp
    hand = f.simulate(scenario, gain)
    res = exp.optimize(n_particles=6, iters=3, progress=False)
    assert res.fun < hand.cost
    assert res.history[-1]["best"] <= res.history[0]["best"]
    tuned = f.simulate(scenario, exp.with_params(res.x).gain)
    assert tuned.cost == pytest.approx(res.fun, rel=1e-12)
    fixed = f.simulate(scenario)
    for r, tol in ((tuned, 0.03), (fixed, 1e-3)):
        assert not r.diverged
        assert abs(r.e[390]) < tol and abs(r.e[790]) < tol  # end of each half period
        assert np.sqrt(np.mean(r.e[300:400] ** 2)) < tol


def test_example_script_runs(tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    script = EXAMPLE.with_suffix(".py")
    out = subprocess.run(
        [sys.executable, str(script), "--quick", "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=120, env=env,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "tuned fuzzy" in out.stdout and (tmp_path / "o" / "tuned.toml").is_file()
    back = f.load_experiment(tmp_path / "o" / "tuned.toml")
    assert back.scenario == f.Scenario.from_toml(EXAMPLE)
