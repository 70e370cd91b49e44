"""Expressions from Python: evaluate one the way the simulator does, or get the exact
rate of a reference expression (docs/EXPRESSIONS.md has the language)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, real_array
from .._limits import MAX_EVAL_POINTS
from .._native import _core
from ..errors import OutOfRangeError, ShapeError

__all__ = ["evaluate", "rate"]


def evaluate(
    source: str,
    *,
    x: ArrayLike | None = None,
    z: ArrayLike = 0.0,
    t: ArrayLike = 0.0,
    u: ArrayLike = 0.0,
    context: Literal["plant", "drive", "reference"] = "plant",
    field: str = "expr",
) -> FloatArray:
    """Compiles ``source`` (context ``"plant"``: ``f(x, z, t, u)``, ``"drive"``:
    ``v(x, t)``, ``"reference"``: ``r(t)``) and evaluates it on the broadcast inputs.
    ``x`` has shape ``(..., n)`` (``n`` = plant order; ``xi`` beyond it is an error);
    ``z``, ``t``, ``u`` broadcast against ``x[..., 0]``. Returns the broadcast shape.
    Division by zero and the like give inf/NaN, as in the simulator."""
    xa = np.zeros((1, 0)) if x is None else real_array(x, "x")
    if xa.ndim == 0:
        xa = xa.reshape(1)
    n = xa.shape[-1]
    za, ta, ua = real_array(z, "z"), real_array(t, "t"), real_array(u, "u")
    try:
        shape = np.broadcast_shapes(xa.shape[:-1], za.shape, ta.shape, ua.shape)
    except ValueError:
        raise ShapeError(
            f"x, z, t, u: shapes {xa.shape[:-1]}, {za.shape}, {ta.shape}, {ua.shape} "
            "do not broadcast",
            field="x",
        ) from None
    rows = int(np.prod(shape, dtype=np.int64))
    if rows * max(n, 1) > MAX_EVAL_POINTS:
        raise OutOfRangeError(
            f"x, z, t, u: {rows} points is over the limit of {MAX_EVAL_POINTS}", field="x"
        )
    xb = np.ascontiguousarray(np.broadcast_to(xa, (*shape, n)).reshape(rows, n))

    def col(v: FloatArray) -> FloatArray:
        return np.ascontiguousarray(np.broadcast_to(v, shape).ravel())

    out = _core.expr_eval(source, context, xb, col(za), col(ta), col(ua), field)
    return np.asarray(out).reshape(shape)


def rate(source: str) -> str:
    """The exact derivative ``d/dt`` of a reference expression, as text."""
    return _core.expr_rate(source)
