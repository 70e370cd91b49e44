"""The problem of a run: the paper problem (the default scenario and box) or a user
objective over its box."""

from __future__ import annotations

from numbers import Integral
from typing import Any

from .._checks import check_bounds
from .._model.paper import PAPER_BOUNDS
from .._presets import paper_scenario
from ..errors import ConfigError, ShapeError
from .job import Job

__all__ = ["set_problem"]


def set_problem(job: Job, scenario: Any, objective: Any, bounds: Any) -> None:
    """A user ``objective`` over ``bounds``, or the paper problem (default scenario and
    box) for ``scenario``."""
    if objective is not None:
        if not callable(objective):
            raise ConfigError("objective must be callable", "objective")
        if bounds is None:
            raise ShapeError("bounds are required with objective=", "bounds")
        job.scenario, job.objective, job.problem = None, objective, "objective"
    else:
        job.scenario = paper_scenario(1) if scenario is None else scenario
        bounds = PAPER_BOUNDS if bounds is None else bounds
    job.box = check_bounds(bounds)
    job.seed = int(job.rng) if isinstance(job.rng, Integral) else None
