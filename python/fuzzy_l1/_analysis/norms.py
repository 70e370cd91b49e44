"""The L1 norm of an LTI system and the margins of an open loop, on plain matrices
(docs/ANALYSIS.md); the numerical work is in the Rust core's ``analysis`` module."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import real_array
from .._native import _core
from ..errors import ShapeError

__all__ = ["l1_norm", "loop_margins"]


def l1_norm(
    A: ArrayLike, B: ArrayLike, C: ArrayLike, D: ArrayLike | None = None, *, rtol: float = 5e-7
) -> tuple[float, float, float]:
    """L1 norm of the stable system ``(A, B, C, D)`` with one input: ``(value, lower, upper)``.

    ``A`` (n, n), ``B`` (n,) or (n, 1), ``C`` (p, n) or (n,), ``D`` a scalar, (p,) or
    (p, 1) (python-control's shape; default 0); another shape of ``D`` is a
    :class:`ShapeError`. The norm is ``max_i (|D_i| + ∫₀^∞ |C_i e^{At} B| dt)``; ``lower ≤ norm ≤
    upper`` is guaranteed (up to floating-point rounding, ~1e-13 relative) and the bracket
    is at most ``rtol`` wide relative. Raises :class:`DesignError` if ``A`` is not Hurwitz.
    """
    a = np.atleast_2d(np.asarray(A, dtype=float))
    b = np.asarray(B, dtype=float).reshape(-1)
    c = np.atleast_2d(np.asarray(C, dtype=float))
    d = _feedthrough(D, c.shape[0])
    value, lower, upper, _ = _core.l1_norm(a, [float(v) for v in b], c, d, rtol)
    return float(value), float(lower), float(upper)


def _feedthrough(D: ArrayLike | None, p: int) -> list[float]:
    """``D`` as ``p`` floats: a scalar (every output), ``(p,)`` or ``(p, 1)``."""
    if D is None:
        return [0.0] * p
    d = real_array(D, "D")
    if d.ndim == 0:
        return [float(d)] * p
    if d.shape in ((p,), (p, 1)):
        return [float(v) for v in d.reshape(-1)]
    raise ShapeError(
        f"D: expected a scalar, ({p},) or ({p}, 1) for {p} outputs, got {d.shape}", "D"
    )


def loop_margins(A: ArrayLike, B: ArrayLike, C: ArrayLike) -> dict[str, Any]:
    """Margins of the open loop ``L(s) = −C(sI − A)⁻¹B`` closed by ``u = y`` (negative
    feedback through the sign of ``L``): ``tdm`` (s), ``tdm_crossover`` (rad/s),
    ``phase_margin`` (rad), ``crossover``, ``gain_margin_upper``/``_lower`` (factors on
    the loop gain), ``phase_crossover``, ``stable`` (the closed loop at zero delay)."""
    a = np.atleast_2d(np.asarray(A, dtype=float))
    b = [float(v) for v in np.ravel(np.asarray(B, dtype=float))]
    c = [float(v) for v in np.ravel(np.asarray(C, dtype=float))]
    return dict(_core.loop_margins(a, b, c))
