"""What every peer shares: the paper's constants, the controller design, the output MFs.

Written from docs/MODEL.md §1–§5 (not read from ``fuzzy_l1``): ``km`` by matching the desired
characteristic polynomial, ``P`` from the Lyapunov equation (scipy), ``kg = −1/(c Am⁻¹ b)``.

State layout of every peer (``nz`` = 0 in case 1, 2 in case 2)::

    [x1, x2, ζ1 .. ζnz, ua, x̂1, x̂2, ω̂, θ̂, σ̂, u_ad]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_continuous_lyapunov

# docs/MODEL.md §1–§3, §5, §6.
OMEGA_A = 75.0  # input lag 75/(s + 75)
GAMMA = 1e6
EPS = 0.1
OMEGA_SET = (0.1, 10.0)
THETA_BOUND = 10.0
SIGMA_BOUND = 100.0
K_FIXED = 20.0
KP, KD, KE = 0.1, 0.05, 0.1
REF_OMEGA = 0.5  # r = cos(0.5 t)
DT = 1e-5
GAIN_PERIOD = 1e-3
SAMPLE_DT = 0.01
GAMMA1, GAMMA2 = 1.0, 1e-3

#: Input terms of both FLC inputs, triangles [l, c, h], in the order Z VS S L VL.
INPUT_TERMS = np.array(
    [
        [0.0, 0.0, 0.08],
        [0.0, 0.08, 0.25],
        [0.08, 0.25, 0.5],
        [0.25, 0.5, 1.0],
        [0.5, 1.0, 1.0],
    ]
)
#: ``RULES[i_e, i_de]`` = output term index (Z=0 … VL=4), docs/MODEL.md §3 Table 1.
_ORDER = (4, 3, 2, 1, 0)  # the printed order VL L S VS Z as indices
_TABLE = (  # rows Δe, columns e, both printed order
    (4, 4, 4, 4, 3),
    (4, 4, 4, 3, 2),
    (4, 4, 3, 2, 1),
    (4, 3, 2, 1, 1),
    (3, 2, 1, 1, 0),
)
RULES = np.zeros((5, 5), dtype=np.int64)
for _i in range(5):
    for _j in range(5):
        RULES[_ORDER[_j], _ORDER[_i]] = _TABLE[_i][_j]


def output_mfs(params) -> np.ndarray:
    """docs/MODEL.md §4: output triangles (rows Z, VS, S, L, VL) from the 9 free parameters."""
    vl_c, vl_l, l_l, l_c, l_h, s_l, s_c, vs_l, vs_c = (float(v) for v in params)
    return np.array(
        [
            [0.0, 0.0, s_l],
            [vs_l, vs_c, l_l],
            [s_l, s_c, vl_l],
            [l_l, l_c, l_h],
            [vl_l, vl_c, vl_c],
        ]
    )


@dataclass(frozen=True)
class PaperCase:
    """The designed constants of paper case 1 or 2, as plain floats."""

    case: int
    km1: float
    km2: float
    am11: float
    am12: float
    am21: float
    am22: float
    pb1: float
    pb2: float
    kg: float

    @property
    def n_zeta(self) -> int:
        return 0 if self.case == 1 else 2

    @property
    def dim(self) -> int:
        return 9 + self.n_zeta

    def x0(self) -> np.ndarray:
        s = np.zeros(self.dim)
        s[self.dim - 4] = 1.0  # ω̂(0) = 1
        return s


def design(poles) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """``km, Am, P b, kg`` for ``A = [[0, 1], [0, 0]]``, ``b = [0, 1]``, ``c = [1, 0]``."""
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    b = np.array([0.0, 1.0])
    c = np.array([1.0, 0.0])
    a0, a1 = np.real(np.poly(np.asarray(poles)))[::-1][:2]  # s² + a1 s + a0
    km = np.array([a0, a1])  # companion form: A − b kmᵀ has that polynomial
    Am = A - np.outer(b, km)
    P = solve_continuous_lyapunov(Am.T, -np.eye(2))
    P = 0.5 * (P + P.T)
    kg = -1.0 / float(c @ np.linalg.solve(Am, b))
    return km, Am, P @ b, kg


def paper_case(case: int) -> PaperCase:
    """Paper case 1 or 2 (poles −21 ± 0.743j)."""
    if case not in (1, 2):
        raise ValueError(f"peers implement paper cases 1 and 2, not {case!r}")
    km, Am, pb, kg = design((complex(-21.0, 0.743), complex(-21.0, -0.743)))
    return PaperCase(
        case,
        float(km[0]),
        float(km[1]),
        float(Am[0, 0]),
        float(Am[0, 1]),
        float(Am[1, 0]),
        float(Am[1, 1]),
        float(pb[0]),
        float(pb[1]),
        float(kg),
    )


def proj(p: float, y: float, centre: float, half: float) -> float:
    """Scalar Pomet–Praly projection for ``|p − centre| ≤ half`` (docs/MODEL.md §2)."""
    r2 = half * half / (1.0 + EPS)
    d = p - centre
    g = (d * d - r2) / (EPS * r2)
    if g > 0.0 and y * d > 0.0:
        return y * (1.0 - g)
    return y


def ticks(t_end: float) -> tuple[int, int, int]:
    """``(n_ticks, ticks per gain update, ticks per sample)`` on the ``DT`` grid."""
    return (
        int(round(t_end / DT)),
        int(round(GAIN_PERIOD / DT)),
        int(round(SAMPLE_DT / DT)),
    )


def normalised_inputs(e: float, de: float) -> tuple[float, float]:
    """``(min(kp|e|, 1), min(kd|ė|, 1))``."""
    return min(KP * abs(e), 1.0), min(KD * abs(de), 1.0)


@dataclass(frozen=True)
class PeerResult:
    """``cost`` J, the horizon ``t_end`` (s), the wall time ``seconds`` of the run (set-up
    and compilation excluded) and ``gain_updates`` (FLC evaluations)."""

    name: str
    case: int
    t_end: float
    cost: float
    seconds: float
    gain_updates: int = 0

    @property
    def seconds_per_8s(self) -> float:
        """Wall time extrapolated linearly to the 8 s tuning horizon."""
        return self.seconds * 8.0 / self.t_end


def reference(t: float) -> tuple[float, float]:
    """``r(t) = cos 0.5t`` and its rate."""
    w = REF_OMEGA * t
    return math.cos(w), -REF_OMEGA * math.sin(w)
