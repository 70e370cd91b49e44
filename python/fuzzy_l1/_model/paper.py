"""The paper's fuzzy controller (docs/MODEL.md §3, §4, §7), read from the compiled core.

Every fact here is defined once, in the core (``rust/fuzzy/paper.rs``); this module only
turns the core's lists into read-only numpy arrays and tuples.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, real_array
from .._native import _core
from ..errors import ShapeError

__all__ = [
    "PAPER_BOUNDS",
    "PAPER_INPUT_TERMS",
    "PAPER_INPUT_UNIVERSE",
    "PAPER_OPERATORS",
    "PAPER_ORDER",
    "PAPER_OUTPUT_UNIVERSE",
    "PAPER_PARAM_NAMES",
    "PAPER_REFERENCE_PARAMS",
    "PAPER_RULE_TABLE",
    "PAPER_TERMS",
    "paper_output_mfs",
]

#: Box bounds of the 9 tuned output-MF parameters, shape (9, 2): ``[lower, upper]``.
PAPER_BOUNDS: FloatArray = np.array(_core.PAPER_BOUNDS, dtype=float)
PAPER_BOUNDS.setflags(write=False)

#: Names of the 9 parameters, in order.
PAPER_PARAM_NAMES: tuple[str, ...] = tuple(_core.PAPER_PARAM_NAMES)

#: The hand-picked reference set (box mid-points, ``VS_l = 0``).
PAPER_REFERENCE_PARAMS: FloatArray = np.array(_core.PAPER_REFERENCE_PARAMS, dtype=float)
PAPER_REFERENCE_PARAMS.setflags(write=False)

#: Term labels of every paper variable, in term order (Z … VL).
PAPER_TERMS: tuple[str, ...] = tuple(_core.PAPER_TERMS)

#: Input terms of both paper inputs: ``(label, (l, c, h))`` triangles on ``[0, 1]``.
PAPER_INPUT_TERMS: tuple[tuple[str, tuple[float, ...]], ...] = tuple(
    (label, tuple(t)) for label, t in zip(PAPER_TERMS, _core.PAPER_INPUT_MFS, strict=True)
)

#: Universe of both inputs (normalised ``|e|`` and ``|ė|``).
PAPER_INPUT_UNIVERSE: tuple[float, float] = tuple(_core.PAPER_INPUT_UNIVERSE)  # type: ignore[assignment]

#: Universe of the output (the gain ``k``).
PAPER_OUTPUT_UNIVERSE: tuple[float, float] = tuple(_core.PAPER_OUTPUT_UNIVERSE)  # type: ignore[assignment]

#: Order of the rows (terms of ``Δe``) and columns (terms of ``e``) of the printed table.
PAPER_ORDER: tuple[str, ...] = tuple(_core.PAPER_TABLE_ORDER)

#: The paper's rule table (Table 1): ``PAPER_RULE_TABLE[i][j]`` is the output term for
#: ``Δe`` = ``PAPER_ORDER[i]`` and ``e`` = ``PAPER_ORDER[j]``.
PAPER_RULE_TABLE: tuple[tuple[str, ...], ...] = tuple(tuple(r) for r in _core.PAPER_RULE_TABLE)

#: Mamdani operators of the paper's controller (keyword arguments of ``FuzzyGain``).
PAPER_OPERATORS: _core.PaperOperators = _core.PAPER_OPERATORS.copy()


def paper_output_mfs(params: ArrayLike) -> FloatArray:
    """The five output triangles ``[l, c, h]`` (rows Z, VS, S, L, VL), shape (5, 3),
    built from the 9 free parameters ``params`` (shape (9,), 1/s; docs/MODEL.md §4). Raises if a parameter is outside
    :data:`PAPER_BOUNDS`; anything but 9 real numbers is a :class:`ShapeError`."""
    arr = real_array(params, "params")
    if arr.shape != (9,):
        raise ShapeError(f"params: expected 9 values, got shape {arr.shape}", "params")
    return np.asarray(_core.paper_output_mfs(arr), dtype=np.float64)
