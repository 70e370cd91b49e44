"""Valid membership sets by construction: every point of a tuning box maps to a valid set.

For each shape of the engine (docs/INTEROP.md lists them) a parameter is a *position* on
the universe (a foot, a peak, a centre: it must lie in the universe), a positive *scale*
(a width, an exponent), a free *slope* (a sigmoid's steepness, of either sign) or a
*level* in ``[0, 1]`` (a constant's value). The bounds of a tuned parameter are checked
against its role when the problem is built, so a box point has every position in the
universe, every scale positive and every level in ``[0, 1]``.

The positions of the ordered shapes (triangle, trapezoid, ``pimf``, ``smf``, ``zmf``) must
also keep their order; :func:`repair` sorts them (identity on an ordered vector) and then
separates the ties a strict inequality forbids (``l < h`` of a triangle, ``a < b`` and
``c < d`` of a ``pimf``) by a step of ``1e-9`` of the universe's width, which happens only
on a set of measure zero. The map is therefore the identity on every valid set of the box,
hence onto them, and it sends every other point to a valid set (docs/OPTIMIZE.md).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ..errors import OutOfRangeError

__all__ = ["ROLES", "ShapeRoles", "check_param_bounds", "repair"]


@dataclass(frozen=True)
class ShapeRoles:
    """The role of each parameter of a shape (``"position"``, ``"scale"``, ``"slope"`` or
    ``"level"``), the positions kept in order, the adjacent ordered pairs that must differ
    (index ``i``: ``p[i] < p[i+1]``), and whether the first and last must differ."""

    roles: tuple[str, ...]
    ordered: bool = False
    strict_pairs: tuple[int, ...] = ()
    strict_span: bool = False


#: Parameter roles of every shape, in the parameter order of the engine (MATLAB's).
ROLES: dict[str, ShapeRoles] = {
    "triangle": ShapeRoles(("position",) * 3, ordered=True, strict_span=True),
    "trapezoid": ShapeRoles(("position",) * 4, ordered=True, strict_span=True),
    "pimf": ShapeRoles(("position",) * 4, ordered=True, strict_pairs=(0, 2)),
    "smf": ShapeRoles(("position",) * 2, ordered=True, strict_pairs=(0,)),
    "zmf": ShapeRoles(("position",) * 2, ordered=True, strict_pairs=(0,)),
    "gaussian": ShapeRoles(("position", "scale")),
    "gauss2mf": ShapeRoles(("scale", "position", "scale", "position")),
    "gbellmf": ShapeRoles(("scale", "scale", "position")),
    "sigmf": ShapeRoles(("slope", "position")),
    "dsigmf": ShapeRoles(("slope", "position", "slope", "position")),
    "psigmf": ShapeRoles(("slope", "position", "slope", "position")),
    "constant": ShapeRoles(("level",)),
}


def check_param_bounds(
    kind: str, index: int, low: float, high: float, universe: tuple[float, float], path: str
) -> None:
    """Refuses bounds that would let a box point leave the valid sets: a position outside
    ``universe``, a scale not above 0, a level outside ``[0, 1]``; the error names ``path``."""
    role = ROLES[kind].roles[index]
    lo, hi = universe
    if role == "position" and not (lo <= low and high <= hi):
        raise OutOfRangeError(
            f"{path}: bounds [{low}, {high}] are outside the universe [{lo}, {hi}]", path
        )
    if role == "scale" and not low > 0.0:
        raise OutOfRangeError(f"{path}: a {kind} scale needs bounds above 0, got {low}", path)
    if role == "level" and not (0.0 <= low and high <= 1.0):
        raise OutOfRangeError(f"{path}: a constant's level needs bounds in [0, 1]", path)


def _step(universe: tuple[float, float]) -> float:
    """The separation of a forbidden tie: 1e-9 of the width, and several ulps at least."""
    lo, hi = universe
    return max((hi - lo) * 1e-9, 8.0 * math.ulp(max(abs(lo), abs(hi), 1e-300)))


def _separate(v: list[float], shape: ShapeRoles, universe: tuple[float, float]) -> None:
    """Separates the forbidden ties of the sorted positions ``v`` in place, upwards, then
    downwards from the universe's top if that went past it (identity when there are none)."""
    d, n, hi = _step(universe), len(v), universe[1]
    for i in range(n - 1):
        if i in shape.strict_pairs and v[i + 1] <= v[i]:
            v[i + 1] = v[i] + d
        elif v[i + 1] < v[i]:
            v[i + 1] = v[i]
    if shape.strict_span and v[-1] <= v[0]:
        v[-1] = v[0] + d
    if v[-1] <= hi:
        return
    v[-1] = hi
    for i in range(n - 2, -1, -1):
        if i in shape.strict_pairs and v[i] >= v[i + 1]:
            v[i] = v[i + 1] - d
        elif v[i] > v[i + 1]:
            v[i] = v[i + 1]
    if shape.strict_span and v[0] >= v[-1]:
        v[0] = v[-1] - d


def repair(kind: str, params: Sequence[float], universe: tuple[float, float]) -> tuple[float, ...]:
    """The valid set a point of the box stands for: ``params`` with the positions of an
    ordered shape sorted and their forbidden ties separated (the identity on a valid set).
    ``params`` must satisfy the role bounds of :func:`check_param_bounds`."""
    shape = ROLES[kind]
    if not shape.ordered:
        return tuple(float(p) for p in params)
    v = sorted(float(p) for p in params)
    _separate(v, shape, universe)
    return tuple(v)
