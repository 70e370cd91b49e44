"""Boundaries of the analysis in ``k`` refined between grid values by bisection
(docs/ANALYSIS.md §5): where the certificate starts or stops holding, and where the delay
margin reaches zero (the reference loop loses stability).

A boundary is bracketed by two neighbouring grid values on which the predicate differs and
is halved until the bracket is at most ``tol`` wide; it is reported as the mid-point of the
final bracket, so it is within ``tol / 2`` of a change of the predicate. Between two grid
values the predicate may change more than once (an even number of times is invisible on
the grid); bisection then finds one of the changes, not all of them.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

__all__ = ["bisect_change", "refine_changes"]

#: Predicate of one frozen gain k (1/s).
Predicate = Callable[[float], bool]


def bisect_change(pred: Predicate, lo: float, hi: float, tol: float) -> float:
    """A ``k`` within ``tol / 2`` of a change of ``pred`` in ``[lo, hi]``, given that
    ``pred(lo) != pred(hi)`` (``lo < hi``, both in 1/s)."""
    at_lo = pred(lo)
    # A bracket of width w needs ceil(log2(w / tol)) halvings; the cap guards rounding.
    for _ in range(200):
        if hi - lo <= tol:
            break
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:  # adjacent floats: the bracket cannot shrink further
            break
        if pred(mid) == at_lo:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def refine_changes(
    k: NDArray[np.float64], mask: NDArray[np.bool_], pred: Predicate, tol: float
) -> tuple[float, ...]:
    """Every change of ``mask`` along the grid ``k`` (increasing), refined by bisection on
    ``pred`` (which must equal ``mask`` on the grid) to ``tol`` in k, in increasing order."""
    flips = np.flatnonzero(mask[1:] != mask[:-1])
    return tuple(bisect_change(pred, float(k[i]), float(k[i + 1]), tol) for i in flips)
