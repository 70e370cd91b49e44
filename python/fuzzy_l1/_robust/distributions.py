"""Distributions of one uncertain scenario parameter: small frozen classes that draw from a
numpy generator in a fixed order (so the same seed gives the same draws everywhere).

Parameters are checked by :meth:`Distribution.check`, which :class:`~fuzzy_l1.Uncertainty`
calls with the scenario path the distribution belongs to, so an error names that path.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from statistics import NormalDist
from typing import Any

import numpy as np

from ..errors import ConfigError, NonFiniteError, OutOfRangeError, ShapeError

__all__ = [
    "Choice",
    "Distribution",
    "Fixed",
    "LogUniform",
    "Normal",
    "TruncatedNormal",
    "Uniform",
    "Values",
    "distribution_from_spec",
]


def _finite(value: Any, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ConfigError(f"{field}: expected a real number, got {value!r}", field)
    x = float(value)
    if not math.isfinite(x):
        raise NonFiniteError(f"{field}: must be finite, got {x!r}", field)
    return x


def _ordered(low: Any, high: Any, path: str) -> tuple[float, float]:
    lo, hi = _finite(low, f"{path}.low"), _finite(high, f"{path}.high")
    if not lo < hi:
        raise OutOfRangeError(f"{path}: low = {lo!r} must be < high = {hi!r}", path)
    return lo, hi


class Distribution:
    """Base of the distributions: ``sample(rng, index)`` gives draw number ``index``."""

    def check(self, path: str) -> None:
        """Raises a typed error naming ``path`` if the parameters are invalid."""

    def sample(self, rng: np.random.Generator, index: int) -> Any:
        """One value (a float, or any object for :class:`Choice` / :class:`Values`)."""
        raise NotImplementedError

    def to_dict(self) -> dict[str, Any]:
        """The spec form (what :func:`distribution_from_spec` reads)."""
        raise NotImplementedError


@dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform on ``[low, high)``."""

    low: float
    high: float

    def check(self, path: str) -> None:
        _ordered(self.low, self.high, path)

    def sample(self, rng: np.random.Generator, index: int) -> float:
        return float(rng.uniform(self.low, self.high))

    def to_dict(self) -> dict[str, Any]:
        return {"uniform": [self.low, self.high]}


@dataclass(frozen=True)
class LogUniform(Distribution):
    """``exp(U(log low, log high))`` with ``0 < low < high`` (a scale known to a factor)."""

    low: float
    high: float

    def check(self, path: str) -> None:
        lo, _ = _ordered(self.low, self.high, path)
        if lo <= 0.0:
            raise OutOfRangeError(f"{path}.low: must be > 0, got {lo!r}", f"{path}.low")

    def sample(self, rng: np.random.Generator, index: int) -> float:
        return float(math.exp(rng.uniform(math.log(self.low), math.log(self.high))))

    def to_dict(self) -> dict[str, Any]:
        return {"loguniform": [self.low, self.high]}


@dataclass(frozen=True)
class Normal(Distribution):
    """Normal with mean ``mean`` and standard deviation ``std > 0``."""

    mean: float
    std: float

    def check(self, path: str) -> None:
        _finite(self.mean, f"{path}.mean")
        if not _finite(self.std, f"{path}.std") > 0.0:
            raise OutOfRangeError(f"{path}.std: must be > 0, got {self.std!r}", f"{path}.std")

    def sample(self, rng: np.random.Generator, index: int) -> float:
        return float(rng.normal(self.mean, self.std))

    def to_dict(self) -> dict[str, Any]:
        return {"normal": [self.mean, self.std]}


@dataclass(frozen=True)
class TruncatedNormal(Distribution):
    """Normal(``mean``, ``std``) conditioned on ``[low, high]``, drawn by the inverse CDF
    (one uniform per draw, no rejection loop)."""

    mean: float
    std: float
    low: float
    high: float

    def check(self, path: str) -> None:
        Normal(self.mean, self.std).check(path)
        _ordered(self.low, self.high, path)
        a, b = self._cdf_range()
        if not b - a > 1e-12:
            raise OutOfRangeError(
                f"{path}: [low, high] holds no probability mass of the normal", path
            )

    def _cdf_range(self) -> tuple[float, float]:
        d = NormalDist(self.mean, self.std)
        return d.cdf(self.low), d.cdf(self.high)

    def sample(self, rng: np.random.Generator, index: int) -> float:
        a, b = self._cdf_range()
        p = a + (b - a) * float(rng.random())
        p = min(max(p, 1e-300), 1.0 - 1e-16)
        x = NormalDist(self.mean, self.std).inv_cdf(p)
        return min(max(x, self.low), self.high)

    def to_dict(self) -> dict[str, Any]:
        return {"truncnormal": [self.mean, self.std, self.low, self.high]}


@dataclass(frozen=True)
class Choice(Distribution):
    """One of ``values`` (any objects: numbers, lists, whole ``Plant`` s), with
    probabilities ``weights`` (default equal; normalised)."""

    values: tuple[Any, ...]
    weights: tuple[float, ...] | None = None

    def check(self, path: str) -> None:
        if len(self.values) == 0:
            raise ShapeError(f"{path}.values: needs at least one value", f"{path}.values")
        if self.weights is None:
            return
        if len(self.weights) != len(self.values):
            raise ShapeError(
                f"{path}.weights: {len(self.weights)} weights for {len(self.values)} values",
                f"{path}.weights",
            )
        w = [_finite(v, f"{path}.weights") for v in self.weights]
        if min(w) < 0.0 or not sum(w) > 0.0:
            raise OutOfRangeError(
                f"{path}.weights: must be >= 0 with a positive sum", f"{path}.weights"
            )

    def sample(self, rng: np.random.Generator, index: int) -> Any:
        if self.weights is None:
            return self.values[int(rng.integers(len(self.values)))]
        w = np.asarray(self.weights, dtype=np.float64)
        cdf = np.cumsum(w / w.sum())
        j = int(np.searchsorted(cdf, float(rng.random()), side="right"))
        return self.values[min(j, len(self.values) - 1)]

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"choice": list(self.values)}
        if self.weights is not None:
            d["weights"] = list(self.weights)
        return d


@dataclass(frozen=True)
class Values(Distribution):
    """A fixed list taken in turn: draw ``i`` is ``values[i % len(values)]`` (no
    randomness; e.g. a list of test cases every one of which must be covered)."""

    values: tuple[Any, ...]

    def check(self, path: str) -> None:
        if len(self.values) == 0:
            raise ShapeError(f"{path}.values: needs at least one value", f"{path}.values")

    def sample(self, rng: np.random.Generator, index: int) -> Any:
        return self.values[index % len(self.values)]

    def to_dict(self) -> dict[str, Any]:
        return {"values": list(self.values)}


@dataclass(frozen=True)
class Fixed(Distribution):
    """Always ``value`` (a parameter pinned, e.g. at its nominal value)."""

    value: Any

    def sample(self, rng: np.random.Generator, index: int) -> Any:
        return self.value

    def to_dict(self) -> dict[str, Any]:
        return {"fixed": self.value}


_NUMERIC: dict[str, tuple[type[Distribution], int]] = {
    "uniform": (Uniform, 2),
    "loguniform": (LogUniform, 2),
    "normal": (Normal, 2),
    "truncnormal": (TruncatedNormal, 4),
}


def distribution_from_spec(spec: Any, path: str) -> Distribution:
    """A :class:`Distribution` from its spec: an instance; a number (:class:`Fixed`); a
    list (:class:`Choice` of its items); or a one-key table ``{"uniform": [low, high]}``,
    ``{"loguniform": [low, high]}``, ``{"normal": [mean, std]}``,
    ``{"truncnormal": [mean, std, low, high]}``, ``{"choice": [...], "weights": [...]}``,
    ``{"values": [...]}``, ``{"fixed": value}`` (the form of an ``[uncertainty]`` table)."""
    if isinstance(spec, Distribution):
        return spec
    if isinstance(spec, (int, float)) and not isinstance(spec, bool):
        return Fixed(float(spec))
    if isinstance(spec, Sequence) and not isinstance(spec, str):
        return Choice(tuple(spec))
    if not isinstance(spec, Mapping):
        raise ConfigError(f"{path}: expected a distribution, got {spec!r}", path)
    kinds = [k for k in spec if k != "weights"]
    if len(kinds) != 1:
        raise ConfigError(f"{path}: expected one distribution kind, got {sorted(spec)}", path)
    kind, args = kinds[0], spec[kinds[0]]
    if kind in _NUMERIC:
        cls, arity = _NUMERIC[kind]
        if not isinstance(args, Sequence) or isinstance(args, str) or len(args) != arity:
            raise ShapeError(f"{path}.{kind}: expected {arity} numbers, got {args!r}", path)
        return cls(*args)
    if kind == "choice" and isinstance(args, Sequence):
        w = spec.get("weights")
        return Choice(tuple(args), None if w is None else tuple(w))
    if kind == "values" and isinstance(args, Sequence):
        return Values(tuple(args))
    if kind == "fixed":
        return Fixed(args)
    raise ConfigError(
        f"{path}: unknown distribution {kind!r} (uniform, loguniform, normal, truncnormal, "
        "choice, values, fixed)",
        path,
    )
