"""Argument checks shared by every layer: each returns the normalised value or raises a
typed error (:mod:`fuzzy_l1.errors`) naming the field and the allowed range."""

from __future__ import annotations

import math
from numbers import Integral, Real
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import ConfigError, NonFiniteError, OutOfRangeError, ShapeError

__all__ = ["FloatArray", "check_bounds", "check_int", "check_real", "number"]

FloatArray = NDArray[np.float64]


def check_bounds(bounds: ArrayLike, field: str = "bounds") -> FloatArray:
    """Validate box bounds and return them as a ``(D, 2)`` float64 array of ``[lb, ub]``."""
    try:
        arr = np.array(bounds, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ShapeError(f"{field} must be a (D, 2) array of numbers: {exc}", field) from exc
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1:
        raise ShapeError(f"{field} must have shape (D, 2) with D >= 1, got {arr.shape}", field)
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{field} must be finite", field)
    bad = np.flatnonzero(arr[:, 0] >= arr[:, 1])
    if bad.size:
        j = int(bad[0])
        raise OutOfRangeError(
            f"{field}[{j}]: lower bound {arr[j, 0]!r} must be < upper bound {arr[j, 1]!r}",
            field,
        )
    return arr


def check_int(value: Any, field: str, minimum: int) -> int:
    """Return ``value`` as an ``int >= minimum`` or raise a typed error naming ``field``."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise ConfigError(f"{field} must be an integer, got {value!r}", field)
    if value < minimum:
        raise OutOfRangeError(f"{field} must be >= {minimum}, got {value!r}", field)
    return int(value)


def check_real(
    value: Any,
    field: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
) -> float:
    """Return ``value`` as a finite float in ``[low, high]`` (``(low, high]`` if ``low_open``)."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise ConfigError(f"{field} must be a real number, got {value!r}", field)
    x = float(value)
    if not math.isfinite(x):
        raise NonFiniteError(f"{field} must be finite, got {x!r}", field)
    if low is not None and (x <= low if low_open else x < low):
        op = ">" if low_open else ">="
        raise OutOfRangeError(f"{field} must be {op} {low}, got {x!r}", field)
    if high is not None and x > high:
        raise OutOfRangeError(f"{field} must be <= {high}, got {x!r}", field)
    return x


def number(value: Any, field_name: str) -> float:
    """``value`` as a float (a bool is refused), or a :class:`ConfigError` naming the field."""
    if isinstance(value, bool):
        raise ConfigError(f"{field_name}: expected a real number, got a bool", field=field_name)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ConfigError(
            f"{field_name}: expected a real number, got {value!r}", field=field_name
        ) from None
