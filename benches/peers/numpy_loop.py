"""Peer: the closed loop as a plain Python/numpy program.

The right-hand side is scalar Python (``math``) filling a numpy vector, and RK4 combines
the stages with numpy vector arithmetic — what one writes without a compiler. The gain is
fixed (``gain=None``) or any Python callable ``gain(e_n, ė_n) -> k | None`` evaluated
every 1 ms from the exact state and held in between (``k_fixed`` while ``|e| ≤ ke`` or when
it returns ``None``); :mod:`peers.skfuzzy_loop` plugs scikit-fuzzy in here, and
:func:`exact_gain` is a pure-Python exact-centroid FLC.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from .common import (
    DT,
    GAMMA,
    GAMMA1,
    GAMMA2,
    INPUT_TERMS,
    K_FIXED,
    KE,
    OMEGA_A,
    OMEGA_SET,
    REF_OMEGA,
    RULES,
    SIGMA_BOUND,
    THETA_BOUND,
    PaperCase,
    PeerResult,
    normalised_inputs,
    output_mfs,
    paper_case,
    proj,
    reference,
    ticks,
)

_OM_C = 0.5 * (OMEGA_SET[0] + OMEGA_SET[1])
_OM_R = 0.5 * (OMEGA_SET[1] - OMEGA_SET[0])


def make_rhs(pc: PaperCase) -> Callable[[float, np.ndarray, float], np.ndarray]:
    """``rhs(t, s, k) -> ṡ`` of the whole loop for paper case ``pc``."""
    km1, km2 = pc.km1, pc.km2
    a11, a12, a21, a22 = pc.am11, pc.am12, pc.am21, pc.am22
    pb1, pb2, kg = pc.pb1, pc.pb2, pc.kg
    sin, cos = math.sin, math.cos

    def controller(t, x1, x2, ua, xh1, xh2, om, th, sg, uad, k):
        u = uad - km1 * x1 - km2 * x2
        xn = max(abs(x1), abs(x2))
        eta = om * uad + th * xn + sg
        xtpb = (xh1 - x1) * pb1 + (xh2 - x2) * pb2
        return (
            OMEGA_A * (u - ua),
            a11 * xh1 + a12 * xh2,
            a21 * xh1 + a22 * xh2 + eta,
            GAMMA * proj(om, -xtpb * uad, _OM_C, _OM_R),
            GAMMA * proj(th, -xtpb * xn, 0.0, THETA_BOUND),
            GAMMA * proj(sg, -xtpb, 0.0, SIGMA_BOUND),
            -k * (eta - kg * cos(REF_OMEGA * t)),
        )

    if pc.case == 1:

        def rhs(t, s, k):
            x1, x2, ua, xh1, xh2, om, th, sg, uad = s.tolist()
            f = 2 * x1 * x1 + 2 * x2 * x2 + x1 * sin(x1 * x1) + x2 * cos(x2 * x2)
            return np.array((x2, ua + f, *controller(t, x1, x2, ua, xh1, xh2, om, th, sg, uad, k)))

    else:

        def rhs(t, s, k):
            x1, x2, z1, z2, ua, xh1, xh2, om, th, sg, uad = s.tolist()
            z = -z1 + z2  # (s − 1)/(s² + 3s + 2), controllable canonical form
            v = x1 * sin(0.2 * t) + x2
            s03, c03 = sin(0.3 * t), cos(0.3 * t)
            c04 = cos(0.4 * t)
            s035 = sin(0.35 * t)
            f = (
                (sin(0.4 * t) + 1.0) * x1 * x1
                + (2.0 * cos(0.35 * t) + 0.5) * x2 * x2
                + (s03 + 0.3) * x1 * sin(x1 * x1)
                + s035 * c04
                + 0.5 * x2 * cos(x2 * x2 + 0.5 * c03)
                + s03 * c04 * z * z
            )
            return np.array(
                (
                    x2,
                    ua + f,
                    z2,
                    -2.0 * z1 - 3.0 * z2 + v,
                    *controller(t, x1, x2, ua, xh1, xh2, om, th, sg, uad, k),
                )
            )

    return rhs


def exact_gain(params) -> Callable[[float, float], float | None]:
    """The paper FLC in pure Python with the exact centroid (for cross-checks; slow)."""
    from .numba_loop import flc_exact

    mfs = output_mfs(params)

    def gain(e_n: float, de_n: float) -> float | None:
        k = flc_exact(e_n, de_n, mfs, INPUT_TERMS, RULES)
        return None if math.isnan(k) else k

    return gain


def run(
    case: int = 1,
    t_end: float = 0.1,
    gain: Callable[[float, float], float | None] | None = None,
    name: str = "numpy loop",
) -> PeerResult:
    """Integrates paper case ``case`` on ``[0, t_end]``; ``gain`` as in the module doc."""
    pc = paper_case(case)
    rhs = make_rhs(pc)
    n_ticks, per_gain, per_sample = ticks(t_end)
    lo_om, hi_om = OMEGA_SET
    i_om = pc.dim - 4
    h, half, sixth = DT, 0.5 * DT, DT / 6.0
    s = pc.x0()
    k = K_FIXED
    cost = 0.0
    updates = 0
    t0 = time.perf_counter()
    for i in range(n_ticks + 1):
        t = i * h
        if gain is not None and i % per_gain == 0 and i < n_ticks:
            r, dr = reference(t)
            e, de = r - s[0], dr - s[1]  # ė = ṙ − c ẋ = ṙ − x2
            k = K_FIXED
            if abs(e) > KE:
                kf = gain(*normalised_inputs(e, de))
                if kf is not None:
                    k = kf
            updates += 1
        if i % per_sample == 0:
            e = math.cos(REF_OMEGA * t) - s[0]
            u = s[-1] - pc.km1 * s[0] - pc.km2 * s[1]
            cost += GAMMA1 * e * e + GAMMA2 * u * u
        if i == n_ticks:
            break
        k1 = rhs(t, s, k)
        k2 = rhs(t + half, s + half * k1, k)
        k3 = rhs(t + half, s + half * k2, k)
        k4 = rhs(t + h, s + h * k3, k)
        s = s + sixth * (k1 + 2.0 * (k2 + k3) + k4)
        s[i_om] = min(max(s[i_om], lo_om), hi_om)
        s[i_om + 1] = min(max(s[i_om + 1], -THETA_BOUND), THETA_BOUND)
        s[i_om + 2] = min(max(s[i_om + 2], -SIGMA_BOUND), SIGMA_BOUND)
    return PeerResult(name, case, t_end, float(cost), time.perf_counter() - t0, updates)
