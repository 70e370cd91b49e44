"""Argument checks shared by every layer: each returns the normalised value or raises a
typed error (:mod:`fuzzy_l1.errors`) naming the field and the allowed range.

Numbers are taken strictly: a ``bool``, a string (even ``"1.0"``), a complex number (even
with a zero imaginary part) or an array of them is refused, never converted, so nothing
the caller did not mean reaches the core.
"""

from __future__ import annotations

import math
from numbers import Integral, Real
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import ConfigError, NonFiniteError, OutOfRangeError, ShapeError

__all__ = [
    "FloatArray",
    "check_bounds",
    "check_int",
    "check_real",
    "is_real_number",
    "num_text",
    "number",
    "real_array",
]

FloatArray = NDArray[np.float64]

#: numpy dtype kinds taken as real numbers: signed/unsigned integers and floats.
_REAL_KINDS = "iuf"


def is_real_number(value: Any) -> bool:
    """Whether ``value`` is a real number: an int or float (numpy's too), not a bool, a
    string or a complex; a 0-d array of a real dtype counts."""
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in _REAL_KINDS
    return isinstance(value, Real) and not isinstance(value, (bool, np.bool_))


def num_text(value: Any) -> str:
    """A number as messages show it: the shortest digits that read back to the same float,
    in exponent form outside ``[1e-4, 1e16)`` (the ``%g`` convention; the core's messages
    use the same, ``rust/error.rs``), never numpy's ``np.float64(...)`` wrapper."""
    return repr(float(value))


def _kind(value: Any) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "a bool"
    if isinstance(value, (str, bytes)):
        return f"a string {value!r}"
    if isinstance(value, complex | np.complexfloating):
        return f"a complex number {value!r}"
    return f"{type(value).__name__} {value!r}"


def real_array(value: Any, field: str, ndim: int | None = None) -> FloatArray:
    """``value`` as a float64 array (a copy only when needed), of ``ndim`` dimensions when
    given. Elements must be real numbers: bools, strings, complex numbers, other objects
    and ragged nesting are a :class:`ShapeError` (not an array of numbers) naming
    ``field``."""
    if isinstance(value, np.ndarray):
        arr: NDArray[Any] = value
    else:
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError, OverflowError) as exc:
            raise ShapeError(f"{field}: expected an array of numbers ({exc})", field) from None
    kind = arr.dtype.kind
    if kind in _REAL_KINDS and arr.size and not isinstance(value, np.ndarray):
        # numpy turns a bool among numbers into 0.0 or 1.0: look at the elements given.
        items = np.asarray(value, dtype=object)
        if any(isinstance(v, (bool, np.bool_)) for v in items.flat):
            raise ShapeError(f"{field}: expected real numbers, got a bool", field)
    if kind == "O":
        if not all(is_real_number(v) for v in arr.flat):
            bad = next(v for v in arr.flat if not is_real_number(v))
            raise ConfigError(f"{field}: expected real numbers, got {_kind(bad)}", field)
        try:
            arr = arr.astype(np.float64)
        except (TypeError, ValueError, OverflowError) as exc:
            raise ConfigError(f"{field}: expected real numbers ({exc})", field) from None
    elif kind not in _REAL_KINDS:
        what = {"b": "bools", "c": "complex numbers", "U": "strings", "S": "strings"}
        got = what.get(kind, f"dtype {arr.dtype}")
        raise ShapeError(f"{field}: expected real numbers, got {got}", field)
    if ndim is not None and arr.ndim != ndim:
        raise ShapeError(f"{field}: expected a {ndim}-D array, got shape {arr.shape}", field)
    return np.asarray(arr, dtype=np.float64)


def check_bounds(bounds: ArrayLike, field: str = "bounds") -> FloatArray:
    """Validate box bounds and return them as a ``(D, 2)`` float64 array of ``[lb, ub]``."""
    arr = real_array(bounds, field)
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1:
        raise ShapeError(f"{field} must have shape (D, 2) with D >= 1, got {arr.shape}", field)
    arr = np.array(arr, dtype=np.float64)  # own copy: the caller's array may change
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{field} must be finite", field)
    bad = np.flatnonzero(arr[:, 0] >= arr[:, 1])
    if bad.size:
        j = int(bad[0])
        raise OutOfRangeError(
            f"{field}[{j}]: lower bound {num_text(arr[j, 0])} must be < upper bound "
            f"{num_text(arr[j, 1])}",
            field,
        )
    return arr


def check_int(value: Any, field: str, minimum: int, maximum: int | None = None) -> int:
    """Return ``value`` as an ``int`` in ``[minimum, maximum]`` or raise a typed error
    naming ``field`` (a bool is not an integer here)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, Integral):
        raise ConfigError(f"{field} must be an integer, got {_kind(value)}", field)
    n = int(value)
    if n < minimum:
        raise OutOfRangeError(f"{field} must be >= {minimum}, got {value!r}", field)
    if maximum is not None and n > maximum:
        raise OutOfRangeError(f"{field} must be <= {maximum} (the limit), got {value!r}", field)
    return n


def check_real(
    value: Any,
    field: str,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
) -> float:
    """Return ``value`` as a finite float in ``[low, high]`` (``(low, high]`` if ``low_open``)."""
    if not is_real_number(value):
        raise ConfigError(f"{field} must be a real number, got {_kind(value)}", field)
    x = _to_float(value, field)
    if not math.isfinite(x):
        raise NonFiniteError(f"{field} must be finite, got {num_text(x)}", field)
    if low is not None and (x <= low if low_open else x < low):
        op = ">" if low_open else ">="
        raise OutOfRangeError(f"{field} must be {op} {num_text(low)}, got {num_text(x)}", field)
    if high is not None and x > high:
        raise OutOfRangeError(f"{field} must be <= {num_text(high)}, got {num_text(x)}", field)
    return x


def _to_float(value: Any, field: str) -> float:
    try:
        return float(value)
    except OverflowError:  # an int beyond the float range
        raise OutOfRangeError(f"{field}: {value!r} is beyond the float range", field) from None


def number(value: Any, field_name: str) -> float:
    """``value`` as a float, or a :class:`ConfigError` naming the field. Only real
    numbers are taken (see :func:`is_real_number`); the range is the caller's to check."""
    if not is_real_number(value):
        raise ConfigError(
            f"{field_name}: expected a real number, got {_kind(value)}", field=field_name
        )
    return _to_float(value, field_name)
