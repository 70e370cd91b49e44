"""Reference signals ``r(t)``, each with its exact rate ``ṙ(t)`` (computed by the core).

One frozen dataclass with a ``kind`` and the fields each kind reads (the others keep
their defaults and are not part of the experiment):

================  ==========================================================================
kind              fields and meaning
================  ==========================================================================
``"cosine"``      ``offset + amplitude·cos(omega·t + phase)``; ``omega`` rad/s, ``phase`` rad
``"sine"``        ``offset + amplitude·sin(omega·t + phase)``
``"step"``        ``value`` for ``t ≥ start`` (s), 0 before
``"square"``      ``offset ± amplitude``, period ``period`` s, ``+`` on the first half; each
                  switch is a raised-cosine ramp of ``rise`` s (0→100 %; 10–90 % ≈ 0.59·rise)
``"sum"``         the sum of ``terms`` (References)
``"expr"``        ``expr``, an expression of ``t``; ``ṙ`` from ``rate_expr`` or, if that is
                  ``None``, by exact symbolic differentiation
``"sampled"``     samples ``times`` (s, strictly increasing, covering ``[0, t_end]``) and
                  ``values``, interpolated ``"linear"`` or ``"pchip"`` (monotone cubic, C¹)
================  ==========================================================================
"""

from __future__ import annotations

import csv
import dataclasses
import io
import os
from dataclasses import dataclass
from typing import ClassVar, NoReturn, cast

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, number, real_array
from .._files import read_limited
from .._limits import MAX_DATA_FILE_BYTES, MAX_NESTING
from .._native import _core
from ..errors import ConfigError, InputFileError, OutOfRangeError

__all__ = ["Reference", "REFERENCE_FIELDS"]

#: The fields each kind reads, besides ``kind`` (also the keys of a scenario file).
#: Kinds of reference and interpolations of a sampled one (the core's lists).
REFERENCE_KINDS: tuple[str, ...] = tuple(_core.KINDS["reference"])
INTERPOLATIONS: tuple[str, ...] = tuple(_core.KINDS["interpolation"])

REFERENCE_FIELDS: dict[str, tuple[str, ...]] = {
    "cosine": ("amplitude", "omega", "phase", "offset"),
    "sine": ("amplitude", "omega", "phase", "offset"),
    "step": ("value", "start"),
    "square": ("amplitude", "period", "rise", "offset"),
    "sum": ("terms",),
    "expr": ("expr", "rate_expr"),
    "sampled": ("times", "values", "interpolation"),
}

_NUMBERS = ("amplitude", "omega", "phase", "offset", "value", "start", "period", "rise")


def _fail(name: str, message: str, cls: type[ConfigError] = ConfigError) -> NoReturn:
    raise cls(f"reference.{name}: {message}", field=f"reference.{name}")


@dataclass(frozen=True)
class Reference:
    """Reference ``r(t)`` of ``kind`` (see the module docs for each kind's fields).

    >>> Reference()                                   # the paper's cos(0.5 t)
    >>> Reference(kind="square", amplitude=0.5, period=8.0, rise=0.5)
    >>> Reference(kind="expr", expr="0.5*sin(0.8*t) + 0.2*cos(2*t)")
    >>> Reference.from_csv("ref.csv", interpolation="linear")
    """

    kind: str = "cosine"
    amplitude: float = 1.0
    omega: float = 0.5
    phase: float = 0.0
    offset: float = 0.0
    value: float = 1.0
    start: float = 0.0
    period: float = 10.0
    rise: float = 0.5
    terms: tuple[Reference, ...] = ()
    expr: str | None = None
    rate_expr: str | None = None
    times: tuple[float, ...] | None = None
    values: tuple[float, ...] | None = None
    interpolation: str = "pchip"
    #: Nesting depth of the sum tree, set per instance in ``__post_init__``; declared as a
    #: ``ClassVar`` so that it stays out of the fields (``asdict``, ``==``, the core layout).
    _depth: ClassVar[int] = 1

    def __post_init__(self) -> None:
        if self.kind not in REFERENCE_KINDS:
            _fail("kind", f"{self.kind!r} is not one of {', '.join(REFERENCE_KINDS)}")
        for name in _NUMBERS:
            object.__setattr__(self, name, number(getattr(self, name), f"reference.{name}"))
        terms = self.terms
        if not isinstance(terms, (tuple, list)) or not all(isinstance(t, Reference) for t in terms):
            _fail("terms", "expected a sequence of Reference objects")
        object.__setattr__(self, "terms", tuple(terms))
        # Sums nest; the depth is bounded so every pass over the tree stays shallow.
        depth = 1 + max((t._depth for t in self.terms), default=0)
        if depth > MAX_NESTING:
            _fail("terms", f"sums nested deeper than the limit of {MAX_NESTING}", OutOfRangeError)
        object.__setattr__(self, "_depth", depth)
        if self.kind == "sum" and not self.terms:
            _fail("terms", "a sum needs at least one term")
        for name in ("expr", "rate_expr"):
            v = getattr(self, name)
            if v is not None and (not isinstance(v, str) or not v.strip()):
                _fail(name, f"expected an expression string, got {v!r}")
        if self.kind == "expr" and self.expr is None:
            _fail("expr", "required when kind = 'expr'")
        for name in ("times", "values"):
            v = getattr(self, name)
            if v is not None:
                arr = real_array(v, f"reference.{name}", 1)
                object.__setattr__(self, name, tuple(float(x) for x in arr))
        if self.kind == "sampled" and (self.times is None or self.values is None):
            _fail("times", "times and values are required when kind = 'sampled'")
        if self.interpolation not in INTERPOLATIONS:
            _fail(
                "interpolation", f"{self.interpolation!r} is not one of {', '.join(INTERPOLATIONS)}"
            )

    @classmethod
    def from_csv(
        cls,
        path: str | os.PathLike[str],
        *,
        interpolation: str = "pchip",
        time_column: str | int = 0,
        value_column: str | int = 1,
    ) -> Reference:
        """A sampled reference from a CSV file: one row per sample, an optional header
        row; columns chosen by index or by header name (default: first = t in s,
        second = r)."""
        times, values = read_csv_columns(path, time_column, value_column)
        return cls(kind="sampled", times=times, values=values, interpolation=interpolation)

    def to_core(self) -> _core.ReferenceSpec:
        """The plain layout the core reads (every field; the core reads those of ``kind``)."""
        d = dataclasses.asdict(self)
        d["terms"] = [t.to_core() for t in self.terms]
        # The fields are checked above, so the dict has the layout the core expects.
        return cast("_core.ReferenceSpec", d)

    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(r(t), ṙ(t))`` for times ``t`` (s, any shape), exactly as the simulator sees
        them; both arrays have the shape of ``t``."""
        arr = np.ascontiguousarray(real_array(t, "t"))
        r, dr = _core.reference_eval(self.to_core(), arr.ravel())
        return np.asarray(r).reshape(arr.shape), np.asarray(dr).reshape(arr.shape)

    def __call__(self, t: ArrayLike) -> FloatArray:
        """``r(t)`` for times ``t`` (s, any shape), of the shape of ``t``."""
        return self.evaluate(t)[0]

    def rate(self, t: ArrayLike) -> FloatArray:
        """``ṙ(t)`` for times ``t`` (s, any shape), of the shape of ``t``."""
        return self.evaluate(t)[1]


def read_csv_columns(
    path: str | os.PathLike[str], time_column: str | int = 0, value_column: str | int = 1
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Two numeric columns of a CSV file; errors name the file, the row and the column.
    The file must be a regular file of at most ``MAX_DATA_FILE_BYTES`` bytes."""

    def error(message: str) -> InputFileError:
        return InputFileError(f"reference.file: {message}", field="reference.file")

    data = read_limited(path, MAX_DATA_FILE_BYTES, error)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{str(path)!r} is not UTF-8 text: {exc}") from None
    try:
        rows = [
            r for r in csv.reader(io.StringIO(text, newline="")) if r and any(c.strip() for c in r)
        ]
    except csv.Error as exc:
        raise error(f"{str(path)!r} is not valid CSV: {exc}") from None
    if not rows:
        raise ConfigError(f"{path}: no rows", field="reference.file")
    header = None
    try:
        [float(c) for c in rows[0]]
    except ValueError:
        header, rows = [c.strip() for c in rows[0]], rows[1:]

    def index(col: str | int, what: str) -> int:
        if isinstance(col, str):
            if header is None or col not in header:
                raise ConfigError(
                    f"{path}: no column named {col!r} for {what} (header: {header})",
                    field="reference.file",
                )
            return header.index(col)
        if isinstance(col, bool) or not isinstance(col, int) or col < 0:
            raise ConfigError(
                f"{path}: column for {what} must be a name or an index >= 0, got {col!r}",
                field="reference.file",
            )
        return col

    it, iv = index(time_column, "the times"), index(value_column, "the values")
    times, values = [], []
    for n, row in enumerate(rows, start=2 if header else 1):
        try:
            times.append(float(row[it]))
            values.append(float(row[iv]))
        except (ValueError, IndexError):
            raise ConfigError(
                f"{path}: row {n}: expected numbers in columns {it} and {iv}, got {row}",
                field="reference.file",
            ) from None
    return tuple(times), tuple(values)
