"""Independent pure numpy/scipy reference of the paper's closed loop (docs/MODEL.md §1–§6).

Written from docs/MODEL.md only, sharing no code with the Rust core or with ``fuzzy_l1``: the
design quantities (km by Ackermann's formula, P from the Lyapunov equation, kg) are computed
here, the plant, predictor, projection-based adaptive laws and the D(s) = 1/s control law are
integrated with ``scipy.integrate.solve_ivp`` (a variable-step, error-controlled solver), and
the cost is summed on the sample grid. The tests compare ``fuzzy_l1.simulate`` against it.

State layout (``n_zeta`` = 0 in case 1, 2 in cases 2–3)::

    [x1, x2, ua, zeta_1 .. zeta_nzeta, xh1, xh2, omega_hat, theta_hat, sigma_hat, u_ad]
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp
from scipy.linalg import solve_continuous_lyapunov

FloatArray = NDArray[np.float64]

# ---------------------------------------------------------------------------------------------
# Paper constants (docs/MODEL.md §1, §2, §3, §5), written out here rather than read from fuzzy_l1.
# ---------------------------------------------------------------------------------------------
A_PLANT = np.array([[0.0, 1.0], [0.0, 0.0]])
B_PLANT = np.array([0.0, 1.0])
C_PLANT = np.array([1.0, 0.0])
OMEGA_A = 75.0  # input lag 75/(s+75)
GAMMA = 1e6
EPS = 0.1
OMEGA_SET = (0.1, 10.0)
THETA_BOUND = 10.0
SIGMA_BOUND = 100.0
K_FIXED = 20.0
KP, KD, KE = 0.1, 0.05, 0.1
GAIN_PERIOD = 1e-3
SAMPLE_DT = 0.01
GAMMA1, GAMMA2 = 1.0, 1e-3
REF_OMEGA = 0.5  # r = cos(0.5 t)


def paper_poles(case: int) -> tuple[complex, complex]:
    """Desired closed-loop poles of the paper's cases (docs/MODEL.md §1)."""
    re = -84.0 if case == 3 else -21.0
    return (complex(re, 0.743), complex(re, -0.743))


# ---------------------------------------------------------------------------------------------
# Design
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Design:
    km: FloatArray
    Am: FloatArray
    P: FloatArray
    kg: float
    Pb: FloatArray = field(repr=False)


def design(poles, A: FloatArray = A_PLANT, b: FloatArray = B_PLANT, c: FloatArray = C_PLANT):
    """km by Ackermann's formula (char. polynomial matching), P, kg (docs/MODEL.md §1, §2)."""
    A = np.asarray(A, dtype=float)
    b = np.asarray(b, dtype=float)
    n = A.shape[0]
    coeffs = np.real(np.poly(np.asarray(poles)))  # s^n + a_{n-1} s^{n-1} + ... + a_0
    phi = np.zeros_like(A)
    Ak = np.eye(n)
    for a in coeffs[::-1]:  # a_0 I + a_1 A + ... + 1 A^n
        phi = phi + a * Ak
        Ak = Ak @ A
    ctrb = np.column_stack([np.linalg.matrix_power(A, i) @ b for i in range(n)])
    en = np.zeros(n)
    en[-1] = 1.0
    km = en @ np.linalg.solve(ctrb, phi)
    Am = A - np.outer(b, km)
    # Check the characteristic polynomial of Am really is the desired one.
    assert np.allclose(np.poly(Am), coeffs, rtol=1e-12, atol=1e-9)
    # solve_continuous_lyapunov(a, q) solves a X + X a^T = q: with a = Am^T, Am^T P + P Am = -Q.
    P = solve_continuous_lyapunov(Am.T, -np.eye(n))
    P = 0.5 * (P + P.T)
    kg = -1.0 / float(c @ np.linalg.solve(Am, b))
    return Design(km=km, Am=Am, P=P, kg=kg, Pb=P @ b)


# ---------------------------------------------------------------------------------------------
# Model pieces
# ---------------------------------------------------------------------------------------------
def proj(p: float, y: float, centre: float, half: float, eps: float = EPS) -> float:
    """Scalar Pomet–Praly projection (docs/MODEL.md §2) for |p − centre| ≤ half."""
    r2 = half * half / (1.0 + eps)
    d = p - centre
    g = (d * d - r2) / (eps * r2)
    if g > 0.0 and y * d > 0.0:
        return y * (1.0 - g)
    return y


def f_case1(x1: float, x2: float) -> float:
    return 2 * x1 * x1 + 2 * x2 * x2 + x1 * math.sin(x1 * x1) + x2 * math.cos(x2 * x2)


def f_case2(x1: float, x2: float, z: float, t: float) -> float:
    return (
        (math.sin(0.4 * t) + 1.0) * x1 * x1
        + (2.0 * math.cos(0.35 * t) + 0.5) * x2 * x2
        + (math.sin(0.3 * t) + 0.3) * x1 * math.sin(x1 * x1)
        + math.sin(0.35 * t) * math.cos(0.4 * t)
        + 0.5 * x2 * math.cos(x2 * x2 + 0.5 * math.cos(0.3 * t))
        + math.sin(0.3 * t) * math.cos(0.4 * t) * z * z
    )


def reference(t: float) -> float:
    return math.cos(REF_OMEGA * t)


def reference_rate(t: float) -> float:
    return -REF_OMEGA * math.sin(REF_OMEGA * t)


class Loop:
    """Closed loop of paper case 1, 2 or 3 with a gain ``k`` that the caller may change."""

    def __init__(self, case: int):
        if case not in (1, 2, 3):
            raise ValueError(case)
        self.case = case
        self.d = design(paper_poles(case))
        self.n_zeta = 0 if case == 1 else 2
        self.n = 9 + self.n_zeta
        self.k = K_FIXED
        # Index of the first L1 state.
        self.i_xh = 3 + self.n_zeta
        self._km1, self._km2 = (float(v) for v in self.d.km)
        (self._a11, self._a12), (self._a21, self._a22) = self.d.Am.tolist()
        self._pb1, self._pb2 = (float(v) for v in self.d.Pb)
        self._kg = float(self.d.kg)
        self._om_c = 0.5 * (OMEGA_SET[0] + OMEGA_SET[1])
        self._om_r = 0.5 * (OMEGA_SET[1] - OMEGA_SET[0])

    def x0(self) -> FloatArray:
        s = np.zeros(self.n)
        s[self.i_xh + 2] = 1.0  # omega_hat(0) = 1
        return s

    def rhs(self, t: float, s: FloatArray) -> FloatArray:
        sl = s.tolist()
        x1, x2, ua = sl[0], sl[1], sl[2]
        j = self.i_xh
        xh1, xh2, om, th, sg, uad = sl[j : j + 6]
        u = uad - self._km1 * x1 - self._km2 * x2
        xn = max(abs(x1), abs(x2))
        out = [0.0] * self.n
        if self.case == 1:
            fx = f_case1(x1, x2)
        else:
            z1, z2 = sl[3], sl[4]
            zz = -z1 + z2
            v = x1 * math.sin(0.2 * t) + x2
            out[3] = z2
            out[4] = -2.0 * z1 - 3.0 * z2 + v
            fx = f_case2(x1, x2, zz, t)
        # Plant: xdot = A x + b (ua + f)
        out[0] = x2
        out[1] = ua + fx
        out[2] = OMEGA_A * (u - ua)
        # Predictor
        eta = om * uad + th * xn + sg
        out[j] = self._a11 * xh1 + self._a12 * xh2
        out[j + 1] = self._a21 * xh1 + self._a22 * xh2 + eta
        # Adaptive laws
        xtpb = (xh1 - x1) * self._pb1 + (xh2 - x2) * self._pb2
        out[j + 2] = GAMMA * proj(om, -xtpb * uad, self._om_c, self._om_r)
        out[j + 3] = GAMMA * proj(th, -xtpb * xn, 0.0, THETA_BOUND)
        out[j + 4] = GAMMA * proj(sg, -xtpb, 0.0, SIGMA_BOUND)
        # Control law, D(s) = 1/s
        out[j + 5] = -self.k * (eta - self._kg * reference(t))
        return np.array(out)

    # Outputs -------------------------------------------------------------------------------
    def outputs(self, t: FloatArray, S: FloatArray) -> dict[str, FloatArray]:
        """Sampled signals from states S of shape (len(t), n)."""
        j = self.i_xh
        x1, x2 = S[:, 0], S[:, 1]
        r = np.cos(REF_OMEGA * t)
        e = r - x1
        u = S[:, j + 5] - self._km1 * x1 - self._km2 * x2
        return {
            "t": t,
            "r": r,
            "e": e,
            "de": -REF_OMEGA * np.sin(REF_OMEGA * t) - x2,
            "u": u,
            "u_ad": S[:, j + 5],
            "x": S[:, 0:2],
            "x_hat": S[:, j : j + 2],
            "omega_hat": S[:, j + 2],
            "theta_hat": S[:, j + 3],
            "sigma_hat": S[:, j + 4],
            "cost": float(np.sum(GAMMA1 * e * e + GAMMA2 * u * u)),
        }


def sample_times(t_end: float, sample_dt: float = SAMPLE_DT) -> FloatArray:
    n = int(round(t_end / sample_dt))
    return np.arange(n + 1) * sample_dt


_SOLVER_DEFAULTS = {"method": "LSODA", "rtol": 1e-10, "atol": 1e-10}


def run_fixed(case: int, t_end: float, k: float = K_FIXED, **solver) -> dict:
    """Fixed-gain loop on [0, t_end], sampled every SAMPLE_DT."""
    opts = {**_SOLVER_DEFAULTS, **solver}
    loop = Loop(case)
    loop.k = k
    ts = sample_times(t_end)
    sol = solve_ivp(loop.rhs, (0.0, ts[-1]), loop.x0(), t_eval=ts, **opts)
    if not sol.success:
        raise RuntimeError(sol.message)
    out = loop.outputs(ts, sol.y.T)
    out["nfev"] = sol.nfev
    out["k"] = np.full(ts.shape, float(k))
    return out


def run_scheduled(
    case: int,
    t_end: float,
    evaluate: Callable[[float, float], float | None],
    **solver,
) -> dict:
    """Loop with the gain recomputed every GAIN_PERIOD from the exact state and held (ZOH).

    At t_j = j·GAIN_PERIOD: e = r − x1, ė = ṙ − x2 (ẋ1 = x2), k = evaluate(min(kp|e|, 1),
    min(kd|ė|, 1)) if |e| > ke else k_fixed (k_fixed also when evaluate returns None); the
    interval [t_j, t_{j+1}] is then integrated with that k (a fresh solve_ivp per interval).
    ``k`` in the result is the gain in force at each sample instant (updated there first).
    """
    opts = {**_SOLVER_DEFAULTS, **solver}
    loop = Loop(case)
    n_int = int(round(t_end / GAIN_PERIOD))
    per_sample = int(round(SAMPLE_DT / GAIN_PERIOD))
    s = loop.x0()
    states = [s.copy()]
    gains = []
    nfev = 0
    first_step = None
    for j in range(n_int):
        t0 = j * GAIN_PERIOD
        t1 = (j + 1) * GAIN_PERIOD
        e = reference(t0) - s[0]
        de = reference_rate(t0) - s[1]
        k = K_FIXED
        if abs(e) > KE:
            kf = evaluate(min(KP * abs(e), 1.0), min(KD * abs(de), 1.0))
            if kf is not None:
                k = float(kf)
        loop.k = k
        if j % per_sample == 0:
            gains.append(k)
        sol = solve_ivp(loop.rhs, (t0, t1), s, first_step=first_step, **opts)
        if not sol.success:
            raise RuntimeError(f"interval {j}: {sol.message}")
        nfev += sol.nfev
        s = sol.y[:, -1].copy()
        if len(sol.t) > 2:
            first_step = float(sol.t[-1] - sol.t[-2])
        if (j + 1) % per_sample == 0:
            states.append(s.copy())
    # No update at t_end (no interval follows): the last sample records the gain held over
    # the last interval, as a zero-order hold would show it.
    if n_int % per_sample == 0:
        gains.append(loop.k)
    ts = sample_times(t_end)
    out = loop.outputs(ts, np.array(states))
    out["k"] = np.array(gains)
    out["nfev"] = nfev
    return out


STATE_LIMIT = 1e6  # docs/MODEL.md §5 divergence thresholds
CONTROL_LIMIT = 1e12


def divergence_time(case: int, t_max: float, k: float = K_FIXED, **solver) -> float | None:
    """First time |x|∞ reaches 1e6 or |u| reaches 1e12 under a fixed gain (None if never)."""
    opts = {**_SOLVER_DEFAULTS, **solver}
    loop = Loop(case)
    loop.k = k
    j = loop.i_xh
    km = loop.d.km

    def event(t, s):
        u = s[j + 5] - km[0] * s[0] - km[1] * s[1]
        return min(STATE_LIMIT - max(abs(s[0]), abs(s[1])), CONTROL_LIMIT - abs(u))

    event.terminal = True
    sol = solve_ivp(loop.rhs, (0.0, t_max), loop.x0(), events=event, **opts)
    if sol.status < 0:
        raise RuntimeError(sol.message)
    hits = sol.t_events[0]
    return float(hits[0]) if len(hits) else None


# ---------------------------------------------------------------------------------------------
# Independent Mamdani FLC (docs/MODEL.md §3, §4): exact centroid of the piecewise-linear aggregate
# ---------------------------------------------------------------------------------------------
LABELS = ("Z", "VS", "S", "L", "VL")
INPUT_MFS = {
    "Z": (0.0, 0.0, 0.08),
    "VS": (0.0, 0.08, 0.25),
    "S": (0.08, 0.25, 0.5),
    "L": (0.25, 0.5, 1.0),
    "VL": (0.5, 1.0, 1.0),
}
# RULES[de_label][e_label] -> output label (paper Table 1).
_COLS = ("VL", "L", "S", "VS", "Z")
_TABLE = {
    "VL": ("VL", "VL", "VL", "VL", "L"),
    "L": ("VL", "VL", "VL", "L", "S"),
    "S": ("VL", "VL", "L", "S", "VS"),
    "VS": ("VL", "L", "S", "VS", "VS"),
    "Z": ("L", "S", "VS", "VS", "Z"),
}
RULES = {de: dict(zip(_COLS, row, strict=True)) for de, row in _TABLE.items()}
OUTPUT_UNIVERSE = (0.0, 12.0)


def trimf(x: float, left: float, c: float, h: float) -> float:
    """MATLAB trimf; a side with left = c (or c = h) is vertical."""
    if x < left or x > h:
        return 0.0
    if x == c:
        return 1.0
    if x < c:
        return (x - left) / (c - left)
    return (h - x) / (h - c)


def output_mfs(params) -> dict[str, tuple[float, float, float]]:
    """docs/MODEL.md §4 mapping of the 9 free parameters to the 5 output triangles."""
    vl_c, vl_l, l_l, l_c, l_h, s_l, s_c, vs_l, vs_c = (float(p) for p in params)
    return {
        "Z": (0.0, 0.0, s_l),
        "VS": (vs_l, vs_c, l_l),
        "S": (s_l, s_c, vl_l),
        "L": (l_l, l_c, l_h),
        "VL": (vl_l, vl_c, vl_c),
    }


def mamdani_gain(params, e_n: float, de_n: float) -> float | None:
    """FLC output k_f for normalised inputs; None when no rule fires."""
    mfs = output_mfs(params)
    mu_e = {lab: trimf(e_n, *INPUT_MFS[lab]) for lab in LABELS}
    mu_de = {lab: trimf(de_n, *INPUT_MFS[lab]) for lab in LABELS}
    level = dict.fromkeys(LABELS, 0.0)
    for de_lab, row in RULES.items():
        for e_lab, out in row.items():
            a = min(mu_e[e_lab], mu_de[de_lab])
            level[out] = max(level[out], a)
    active = {lab: a for lab, a in level.items() if a > 0.0}
    if not active:
        return None
    lo, hi = OUTPUT_UNIVERSE

    def mu(y: float) -> float:
        return max(min(a, trimf(y, *mfs[lab])) for lab, a in active.items())

    # Breakpoints: vertices, clip-level crossings of every side, pairwise side crossings.
    sides = []  # (y0, y1, slope, intercept) of each sloped side
    pts = {lo, hi}
    for lab in active:
        left, c, h = mfs[lab]
        pts.update((left, c, h))
        for y0, y1, rising in ((left, c, True), (c, h, False)):
            if y1 > y0:
                s = 1.0 / (y1 - y0) if rising else -1.0 / (y1 - y0)
                q = -s * y0 if s > 0 else -s * y1  # μ = s y + q, zero at the foot
                sides.append((y0, y1, s, q))
                for a in active.values():
                    y = (a - q) / s
                    if y0 <= y <= y1:
                        pts.add(y)
    for i, (a0, a1, s1, q1) in enumerate(sides):
        for b0, b1, s2, q2 in sides[i + 1 :]:
            if s1 != s2:
                y = (q2 - q1) / (s1 - s2)
                if max(a0, b0) <= y <= min(a1, b1):
                    pts.add(y)
    ys = sorted(p for p in pts if lo <= p <= hi)
    area = moment = 0.0
    for ya, yb in zip(ys[:-1], ys[1:], strict=True):
        w = yb - ya
        if w <= 0.0:
            continue
        # μ is linear on (ya, yb): sample inside (avoids vertical edges at the ends).
        m1, m2 = mu(ya + w / 3.0), mu(ya + 2.0 * w / 3.0)
        ma, mb = 2.0 * m1 - m2, 2.0 * m2 - m1
        area += 0.5 * (ma + mb) * w
        moment += w * (ma * (2.0 * ya + yb) + mb * (ya + 2.0 * yb)) / 6.0
    if area <= 0.0:
        return None
    return moment / area
