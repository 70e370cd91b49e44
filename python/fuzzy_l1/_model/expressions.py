"""Expressions from Python: evaluate one the way the simulator does, or get the exact
rate of a reference expression (docs/EXPRESSIONS.md has the language)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._native import _core

__all__ = ["evaluate", "rate"]


def evaluate(
    source: str,
    *,
    x: Any = None,
    z: Any = 0.0,
    t: Any = 0.0,
    u: Any = 0.0,
    context: str = "plant",
    field: str = "expr",
) -> np.ndarray:
    """Compiles ``source`` (context ``"plant"``: ``f(x, z, t, u)``, ``"drive"``:
    ``v(x, t)``, ``"reference"``: ``r(t)``) and evaluates it on the broadcast inputs.
    ``x`` has shape ``(..., n)`` (``n`` = plant order; ``xi`` beyond it is an error);
    ``z``, ``t``, ``u`` broadcast against ``x[..., 0]``. Returns the broadcast shape.
    Division by zero and the like give inf/NaN, as in the simulator."""
    xa = np.zeros((1, 0)) if x is None else np.asarray(x, dtype=float)
    if xa.ndim == 0:
        xa = xa.reshape(1)
    n = xa.shape[-1]
    shape = np.broadcast_shapes(xa.shape[:-1], np.shape(z), np.shape(t), np.shape(u))
    rows = int(np.prod(shape, dtype=int))
    xb = np.ascontiguousarray(np.broadcast_to(xa, (*shape, n)).reshape(rows, n))

    def col(v):
        return np.ascontiguousarray(np.broadcast_to(np.asarray(v, float), shape).ravel())

    out = _core.expr_eval(source, context, xb, col(z), col(t), col(u), field)
    return np.asarray(out).reshape(shape)


def rate(source: str) -> str:
    """The exact derivative ``d/dt`` of a reference expression, as text."""
    return _core.expr_rate(source)
