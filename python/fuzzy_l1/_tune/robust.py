"""Robust tuning: a particle's fitness is an aggregate of its costs over a fixed set of
scenarios (given, or drawn once from an uncertainty), computed particles × draws in one
parallel core call."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from numbers import Integral
from typing import Any

import numpy as np

from .._checks import FloatArray, check_int
from .._model.scenario import Scenario
from .._native import _core
from .._robust.stats import aggregate, check_aggregate
from .._robust.uncertainty import Uncertainty
from ..errors import ConfigError

__all__ = ["RobustCost", "draw_rng", "robust_cost"]


@dataclass(frozen=True)
class RobustCost:
    """``params (P, 9) -> (P,)``: the ``aggregate`` (``"mean"``, ``"max"``, ``"cvar:α"``)
    over ``scenarios`` of the paper FLC's cost ``J``, on ``workers`` threads. Picklable,
    so it runs on process-based executors too."""

    scenarios: tuple[Scenario, ...]
    aggregate: str = "mean"
    workers: int | None = None

    def __call__(self, params: FloatArray) -> FloatArray:
        models = [s.model for s in self.scenarios]
        costs = _core.cost_matrix(
            models, np.ascontiguousarray(params, dtype=np.float64), self.workers
        )
        return aggregate(np.asarray(costs, dtype=np.float64), self.aggregate)

    def to_dict(self) -> dict[str, Any]:
        """What identifies the problem in a checkpoint's fingerprint."""
        return {"scenarios": [s.to_dict() for s in self.scenarios], "aggregate": self.aggregate}


def draw_rng(rng: Any) -> np.random.Generator:
    """The generator of the draw set: a child stream of the seed, so that the swarm's own
    stream (and hence a one-draw robust run) is the same as without uncertainty."""
    if isinstance(rng, np.random.Generator):
        return rng.spawn(1)[0]
    if isinstance(rng, Integral) and not isinstance(rng, bool):
        return np.random.default_rng(np.random.SeedSequence(int(rng), spawn_key=(1,)))
    return np.random.default_rng()


def robust_cost(
    base: Scenario,
    scenarios: Sequence[Scenario] | None,
    uncertainty: Uncertainty | None,
    n_draws: int | None,
    aggregate: str,
    rng: Any,
    workers: int | None,
) -> RobustCost:
    """The fitness over ``scenarios``, or over ``n_draws`` draws of ``uncertainty`` from
    ``base``; the arguments checked, errors naming them."""
    check_aggregate(aggregate)
    if (scenarios is None) == (uncertainty is None):
        raise ConfigError("give exactly one of scenarios= and uncertainty=", "scenarios")
    if scenarios is not None:
        if isinstance(scenarios, Scenario) or not isinstance(scenarios, Sequence) or not scenarios:
            raise ConfigError("scenarios: expected a non-empty list of Scenarios", "scenarios")
        for i, s in enumerate(scenarios):
            if not isinstance(s, Scenario):
                raise ConfigError(
                    f"scenarios[{i}]: expected a Scenario, got {type(s).__name__}",
                    f"scenarios[{i}]",
                )
        return RobustCost(tuple(scenarios), aggregate, workers)
    if not isinstance(uncertainty, Uncertainty):
        raise ConfigError("uncertainty: expected an Uncertainty", "uncertainty")
    if n_draws is None:
        raise ConfigError("n_draws: required with uncertainty=", "n_draws")
    n = check_int(n_draws, "n_draws", 1)
    draws = uncertainty.sample(base, n, draw_rng(rng))
    return RobustCost(draws.scenarios, aggregate, workers)
