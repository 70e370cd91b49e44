"""check(): the frozen-gain loop rebuilt here from the scenario alone with scipy (expm,
null_space, eigvals), independently of the core, confirms the largest stable Ts on the
three paper cases, with and without one sample of delay."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

import fuzzy_l1 as fl


def _radius(sc: fl.Scenario, ts: float, k: float, delay: int) -> float:
    a = np.asarray(sc.plant.A, dtype=float)
    b = np.asarray(sc.plant.b, dtype=float)
    n = len(b)
    km = np.asarray(sc.model.km, dtype=float)
    am = a - np.outer(b, km)
    e = sla.expm(am * ts)
    vl = sla.expm(np.block([[am, np.eye(n)], [np.zeros((n, n)), np.zeros((n, n))]]) * ts)
    phi = vl[:n, n:]
    bbar = np.column_stack([b, sla.null_space(b[None, :])])
    g = -np.linalg.solve(bbar, np.linalg.solve(phi, e))
    h = phi @ bbar
    alpha = np.exp(-k * ts)
    wa = sc.plant.input_channel.omega_a
    # Plant [x; ua] under a held u: ZOH by the augmented exponential.
    ap = np.zeros((n + 2, n + 2))
    ap[:n, :n] = a
    ap[:n, n] = b
    ap[n, n], ap[n, n + 1] = -wa, wa
    ep = sla.expm(ap * ts)
    pd, qd = ep[: n + 1, : n + 1], ep[: n + 1, n + 1]
    # State z = [x, ua, x̂, ξ, (u delayed)]; the law with r = 0, linear in z.
    dim = n + 1 + n + 1 + delay
    m = np.zeros((dim, dim))
    for col in range(dim):
        z = np.zeros(dim)
        z[col] = 1.0
        x, xh, xi = z[:n], z[n + 1 : 2 * n + 1], z[2 * n + 1]
        sigma = g @ (xh - x)
        xi1 = alpha * xi + (1 - alpha) * (-sigma[0])
        u = xi1 - km @ x
        v = sigma.copy()
        v[0] += xi1
        u_in = z[2 * n + 2] if delay else u
        z1 = np.zeros(dim)
        z1[: n + 1] = pd @ z[: n + 1] + qd * u_in
        z1[n + 1 : 2 * n + 1] = e @ xh + h @ v
        z1[2 * n + 1] = xi1
        if delay:
            z1[2 * n + 2] = u
        m[:, col] = z1
    return float(np.max(np.abs(np.linalg.eigvals(m))))


@pytest.mark.parametrize("case", [1, 2, 3])
def test_largest_stable_ts_matches_scipy(case: int) -> None:
    sc = fl.paper_scenario(case, integrator="rk4")
    gain = fl.PAPER_REFERENCE_PARAMS if case == 3 else None
    chk = fl.deploy(sc, gain, sample_time=2e-4).check()
    ks = chk.ks if case != 3 else chk.ks[::6]
    for delay, ts_max in ((0, chk.largest_stable_ts), (1, chk.largest_stable_ts_delayed)):
        assert ts_max is not None and 1e-5 < ts_max < 1.0
        below = max(_radius(sc, ts_max * (1 - 1e-3), k, delay) for k in ks)
        above = max(_radius(sc, ts_max * (1 + 1e-3), k, delay) for k in chk.ks)
        assert below < 1.0 < above, (delay, ts_max, below, above)
    # The radius reported at the sample time itself.
    want = max(_radius(sc, 2e-4, k, 0) for k in chk.ks)
    assert abs(chk.radius - want) < 1e-9
    assert chk.stable and chk.notes


def test_case3_figures() -> None:
    sc = fl.paper_scenario(3)
    chk = fl.deploy(sc, fl.PAPER_REFERENCE_PARAMS, sample_time=1e-3).check()
    assert 2e-3 < chk.largest_stable_ts < 5e-3
    assert chk.largest_stable_ts_delayed < 2e-3
    assert "no theorem" in chk.summary()
