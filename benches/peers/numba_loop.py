"""Peer: the whole closed loop, RK4 and an exact-centroid FLC, jitted with numba.

The strongest Python-side competitor we know: the same fixed-step RK4 at ``dt = 1e-5`` as
``fuzzy_l1``'s reference integrator, compiled to machine code, so it is fast enough to run
the full 8 s horizon (no extrapolation). Compilation is excluded from the timing (it is
cached on disk after the first call) and happens in :func:`warm_up`.

Without numba installed (``AVAILABLE`` is False) the same functions run as plain Python —
correct but far too slow to time; :mod:`benches.compare` then leaves the peer out.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .common import (
    DT,
    GAMMA,
    GAMMA1,
    GAMMA2,
    INPUT_TERMS,
    K_FIXED,
    KD,
    KE,
    KP,
    OMEGA_A,
    OMEGA_SET,
    REF_OMEGA,
    RULES,
    SIGMA_BOUND,
    THETA_BOUND,
    PeerResult,
    output_mfs,
    paper_case,
    ticks,
)

try:
    import numba

    AVAILABLE = True
    VERSION = numba.__version__
    njit = numba.njit(cache=True, fastmath=False)
except ImportError:  # pragma: no cover - depends on the environment
    AVAILABLE = False
    VERSION = None

    def njit(f):
        return f


Y_HI = 12.0  # output universe [0, 12]


@njit
def _tri(x, a, b, c):
    """MATLAB ``trimf`` (vertical side when ``a == b`` or ``b == c``)."""
    if x == b:
        return 1.0
    if a < x < b:
        return (x - a) / (b - a)
    if b < x < c:
        return (c - x) / (c - b)
    return 0.0


@njit
def _piece(x, lev, a, b, c):
    """Slope and intercept of ``min(lev, trimf)`` on the open interval around ``x``."""
    if a < x < b:
        s = 1.0 / (b - a)
        q = -a * s
    elif b < x < c:
        s = -1.0 / (c - b)
        q = c / (c - b)
    else:
        return 0.0, 0.0
    if s * x + q >= lev:
        return 0.0, lev
    return s, q


@njit
def flc_exact(e_n, de_n, mfs, in_terms, rules):
    """Paper FLC (Mamdani min/min/max) with the exact centroid of the aggregated set,
    which is piecewise linear: integrated exactly between all its breakpoints. Returns
    NaN when no rule fires."""
    mu_e = np.empty(5)
    mu_de = np.empty(5)
    for j in range(5):
        mu_e[j] = _tri(e_n, in_terms[j, 0], in_terms[j, 1], in_terms[j, 2])
        mu_de[j] = _tri(de_n, in_terms[j, 0], in_terms[j, 1], in_terms[j, 2])
    lev = np.zeros(5)
    for i in range(5):
        for j in range(5):
            w = min(mu_e[i], mu_de[j])
            o = rules[i, j]
            if w > lev[o]:
                lev[o] = w
    if lev.max() <= 0.0:
        return np.nan
    # Sloped sides of the active terms: (x0, x1, slope, intercept).
    sides = np.empty((10, 4))
    ns = 0
    pts = np.empty(128)
    npts = 2
    pts[0] = 0.0
    pts[1] = Y_HI
    for k in range(5):
        if lev[k] <= 0.0:
            continue
        a, b, c = mfs[k, 0], mfs[k, 1], mfs[k, 2]
        pts[npts] = a
        pts[npts + 1] = b
        pts[npts + 2] = c
        npts += 3
        if b > a:
            s = 1.0 / (b - a)
            sides[ns, 0], sides[ns, 1], sides[ns, 2], sides[ns, 3] = a, b, s, -a * s
            ns += 1
        if c > b:
            s = -1.0 / (c - b)
            sides[ns, 0], sides[ns, 1], sides[ns, 2], sides[ns, 3] = b, c, s, c / (c - b)
            ns += 1
    for m in range(ns):
        x0, x1, s, q = sides[m, 0], sides[m, 1], sides[m, 2], sides[m, 3]
        for k in range(5):  # crossings with every active clip level
            if lev[k] > 0.0:
                x = (lev[k] - q) / s
                if x0 < x < x1:
                    pts[npts] = x
                    npts += 1
        for m2 in range(m + 1, ns):  # crossings of two sides
            s2, q2 = sides[m2, 2], sides[m2, 3]
            if s != s2:
                x = (q2 - q) / (s - s2)
                if max(x0, sides[m2, 0]) < x < min(x1, sides[m2, 1]):
                    pts[npts] = x
                    npts += 1
    p = np.sort(pts[:npts])
    area = 0.0
    moment = 0.0
    for i in range(npts - 1):
        lo, hi = max(p[i], 0.0), min(p[i + 1], Y_HI)
        if not hi > lo:
            continue
        mid = 0.5 * (lo + hi)
        best_v, best_s, best_q = 0.0, 0.0, 0.0
        for k in range(5):
            if lev[k] > 0.0:
                s, q = _piece(mid, lev[k], mfs[k, 0], mfs[k, 1], mfs[k, 2])
                v = s * mid + q
                if v > best_v:
                    best_v, best_s, best_q = v, s, q
        f_lo = best_s * lo + best_q
        f_hi = best_s * hi + best_q
        w = hi - lo
        area += 0.5 * (f_lo + f_hi) * w
        moment += w * (f_lo * (2.0 * lo + hi) + f_hi * (lo + 2.0 * hi)) / 6.0
    if area <= 0.0:  # only degenerate (zero-width) terms fired: mean of their peaks
        tot = 0.0
        cnt = 0.0
        for k in range(5):
            if lev[k] > 0.0:
                tot += mfs[k, 1]
                cnt += 1.0
        return tot / cnt
    return moment / area


@njit
def _proj(p, y, centre, half):
    r2 = half * half / (1.0 + 0.1)
    d = p - centre
    g = (d * d - r2) / (0.1 * r2)
    if g > 0.0 and y * d > 0.0:
        return y * (1.0 - g)
    return y


@njit
def _rhs(t, s, k, case, c, out):
    """Derivative of the loop into ``out``; ``c`` = [km1, km2, am11, am12, am21, am22,
    pb1, pb2, kg]."""
    x1, x2 = s[0], s[1]
    if case == 1:
        f = 2 * x1 * x1 + 2 * x2 * x2 + x1 * math.sin(x1 * x1) + x2 * math.cos(x2 * x2)
        j = 2
    else:
        z1, z2 = s[2], s[3]
        z = -z1 + z2
        out[2] = z2
        out[3] = -2.0 * z1 - 3.0 * z2 + (x1 * math.sin(0.2 * t) + x2)
        s03, c03 = math.sin(0.3 * t), math.cos(0.3 * t)
        c04 = math.cos(0.4 * t)
        f = (
            (math.sin(0.4 * t) + 1.0) * x1 * x1
            + (2.0 * math.cos(0.35 * t) + 0.5) * x2 * x2
            + (s03 + 0.3) * x1 * math.sin(x1 * x1)
            + math.sin(0.35 * t) * c04
            + 0.5 * x2 * math.cos(x2 * x2 + 0.5 * c03)
            + s03 * c04 * z * z
        )
        j = 4
    ua, xh1, xh2, om, th, sg, uad = s[j], s[j + 1], s[j + 2], s[j + 3], s[j + 4], s[j + 5], s[j + 6]
    out[0] = x2
    out[1] = ua + f
    u = uad - c[0] * x1 - c[1] * x2
    xn = max(abs(x1), abs(x2))
    eta = om * uad + th * xn + sg
    xtpb = (xh1 - x1) * c[6] + (xh2 - x2) * c[7]
    out[j] = OMEGA_A * (u - ua)
    out[j + 1] = c[2] * xh1 + c[3] * xh2
    out[j + 2] = c[4] * xh1 + c[5] * xh2 + eta
    om_c = 0.5 * (OMEGA_SET[0] + OMEGA_SET[1])
    om_r = 0.5 * (OMEGA_SET[1] - OMEGA_SET[0])
    out[j + 3] = GAMMA * _proj(om, -xtpb * uad, om_c, om_r)
    out[j + 4] = GAMMA * _proj(th, -xtpb * xn, 0.0, THETA_BOUND)
    out[j + 5] = GAMMA * _proj(sg, -xtpb, 0.0, SIGMA_BOUND)
    out[j + 6] = -k * (eta - c[8] * math.cos(REF_OMEGA * t))


@njit
def _loop(case, c, dim, n_ticks, per_gain, per_sample, fuzzy, mfs, in_terms, rules):
    s = np.zeros(dim)
    i_om = dim - 4
    s[i_om] = 1.0
    k1 = np.empty(dim)
    k2 = np.empty(dim)
    k3 = np.empty(dim)
    k4 = np.empty(dim)
    tmp = np.empty(dim)
    h, half, sixth = DT, 0.5 * DT, DT / 6.0
    k = K_FIXED
    cost = 0.0
    updates = 0
    for i in range(n_ticks + 1):
        t = i * h
        if fuzzy and i % per_gain == 0 and i < n_ticks:
            w = REF_OMEGA * t
            e = math.cos(w) - s[0]
            de = -REF_OMEGA * math.sin(w) - s[1]
            k = K_FIXED
            if abs(e) > KE:
                kf = flc_exact(min(KP * abs(e), 1.0), min(KD * abs(de), 1.0), mfs, in_terms, rules)
                if not math.isnan(kf):
                    k = kf
            updates += 1
        if i % per_sample == 0:
            e = math.cos(REF_OMEGA * t) - s[0]
            u = s[dim - 1] - c[0] * s[0] - c[1] * s[1]
            cost += GAMMA1 * e * e + GAMMA2 * u * u
        if i == n_ticks:
            break
        _rhs(t, s, k, case, c, k1)
        for m in range(dim):
            tmp[m] = s[m] + half * k1[m]
        _rhs(t + half, tmp, k, case, c, k2)
        for m in range(dim):
            tmp[m] = s[m] + half * k2[m]
        _rhs(t + half, tmp, k, case, c, k3)
        for m in range(dim):
            tmp[m] = s[m] + h * k3[m]
        _rhs(t + h, tmp, k, case, c, k4)
        for m in range(dim):
            s[m] += sixth * (k1[m] + 2.0 * (k2[m] + k3[m]) + k4[m])
        s[i_om] = min(max(s[i_om], OMEGA_SET[0]), OMEGA_SET[1])
        s[i_om + 1] = min(max(s[i_om + 1], -THETA_BOUND), THETA_BOUND)
        s[i_om + 2] = min(max(s[i_om + 2], -SIGMA_BOUND), SIGMA_BOUND)
    return cost, updates


def _constants(case: int):
    pc = paper_case(case)
    c = np.array([pc.km1, pc.km2, pc.am11, pc.am12, pc.am21, pc.am22, pc.pb1, pc.pb2, pc.kg])
    return pc, c


def run(case: int = 1, t_end: float = 8.0, params=None) -> PeerResult:
    """Paper case ``case`` on ``[0, t_end]``: fixed gain (``params=None``) or the paper FLC
    with the 9 output-MF parameters ``params``."""
    pc, c = _constants(case)
    n_ticks, per_gain, per_sample = ticks(t_end)
    fuzzy = params is not None
    mfs = output_mfs(params) if fuzzy else np.zeros((5, 3))
    t0 = time.perf_counter()
    cost, updates = _loop(
        case, c, pc.dim, n_ticks, per_gain, per_sample, fuzzy, mfs, INPUT_TERMS, RULES
    )
    name = "numba RK4" + (", exact FLC" if fuzzy else ", fixed k")
    return PeerResult(name, case, t_end, float(cost), time.perf_counter() - t0, int(updates))


def evaluate_many(points: np.ndarray, params) -> np.ndarray:
    """The FLC on an (m, 2) array of normalised inputs (NaN where no rule fires)."""
    return _evaluate_many(np.ascontiguousarray(points, dtype=float), output_mfs(params))


@njit
def _evaluate_many_impl(points, mfs, in_terms, rules):
    out = np.empty(points.shape[0])
    for n in range(points.shape[0]):
        out[n] = flc_exact(points[n, 0], points[n, 1], mfs, in_terms, rules)
    return out


def _evaluate_many(points, mfs):
    return _evaluate_many_impl(points, mfs, INPUT_TERMS, RULES)


def warm_up() -> None:
    """Compiles (or loads from the on-disk cache) everything :func:`run` needs."""
    if not AVAILABLE:
        return
    p = np.array([10.0, 6.0, 2.25, 4.5, 8.0, 0.9, 2.75, 0.0, 1.0])
    for case in (1, 2):
        run(case, 0.01, None)
        run(case, 0.01, p)
    evaluate_many(np.zeros((2, 2)), p)
