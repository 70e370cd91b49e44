"""The statistics of a Monte Carlo sample: Wilson intervals, quantiles, aggregates."""

from __future__ import annotations

import math
from statistics import NormalDist

import numpy as np

from .._checks import FloatArray
from ..errors import ConfigError, OutOfRangeError

__all__ = ["aggregate", "check_aggregate", "wilson_interval"]


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval ``(low, high)`` of a binomial proportion ``successes / n``
    at ``confidence`` (two-sided); better than the normal interval near 0 and 1."""
    if n < 1:
        raise OutOfRangeError(f"n: must be >= 1, got {n}", "n")
    if not 0.0 < confidence < 1.0:
        raise OutOfRangeError(f"confidence: must be in (0, 1), got {confidence!r}", "confidence")
    z = NormalDist().inv_cdf(0.5 + confidence / 2.0)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1.0 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def check_aggregate(spec: str) -> tuple[str, float]:
    """``"mean"``, ``"max"`` or ``"cvar:α"`` (``0 <= α < 1``) → ``(kind, α)``."""
    if spec in ("mean", "max"):
        return spec, 0.0
    if isinstance(spec, str) and spec.startswith("cvar:"):
        try:
            alpha = float(spec[5:])
        except ValueError:
            alpha = math.nan
        if 0.0 <= alpha < 1.0:
            return "cvar", alpha
        raise OutOfRangeError(f"aggregate: in {spec!r}, α must be in [0, 1)", "aggregate")
    raise ConfigError(
        f"aggregate: {spec!r} is not 'mean', 'max' or 'cvar:α' (e.g. 'cvar:0.9')", "aggregate"
    )


def aggregate(costs: FloatArray, spec: str) -> FloatArray:
    """Row-wise aggregate of ``costs`` (shape ``(P, M)``: particles × draws) → ``(P,)``.

    ``cvar:α``: mean of the worst ``ceil((1 − α) M)`` costs of each row (the conditional
    value at risk; ``cvar:0`` is the mean)."""
    kind, alpha = check_aggregate(spec)
    if kind == "mean":
        return np.asarray(np.mean(costs, axis=1), dtype=np.float64)
    if kind == "max":
        return np.asarray(np.max(costs, axis=1), dtype=np.float64)
    m = costs.shape[1]
    k = max(1, math.ceil((1.0 - alpha) * m - 1e-9))
    worst = np.sort(costs, axis=1)[:, m - k :]
    return np.asarray(np.mean(worst, axis=1), dtype=np.float64)
