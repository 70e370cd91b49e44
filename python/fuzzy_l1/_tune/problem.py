"""The problem of a run: the paper problem (the default scenario and box), named paths of
any gain schedule and of the scenario, or a user objective over its box."""

from __future__ import annotations

from numbers import Integral
from typing import Any

from .._checks import check_bounds
from .._model.paper import PAPER_BOUNDS
from .._presets import paper_scenario
from ..errors import ConfigError, ShapeError
from .job import Job
from .path_problem import PathProblem
from .paths import Coord, resolve
from .tunable import load_gain, tunable

__all__ = ["set_problem"]


def _paper_box(coords: list[Coord]) -> bool:
    """Whether the paths are the paper family's 9 parameters in order: then the problem is
    today's paper problem over their box (the same swarm, the same costs, bit for bit)."""
    return [c.target for c in coords] == ["paper"] * 9 and [c.index for c in coords] == list(
        range(9)
    )


def _set_paths(job: Job, gain: Any, params: Any, bounds: Any) -> Any:
    """The problem of ``params`` (default: every membership parameter of ``gain``); returns
    its box. The paper family's 9 parameters are today's paper problem."""
    if bounds is not None:
        raise ConfigError("bounds: not with gain=/params= (the bounds are in params)", "bounds")
    g = load_gain(gain)
    coords = resolve(tunable(g) if params is None else params, g, job.scenario)
    box = [[c.low, c.high] for c in coords]
    if _paper_box(coords):
        return box
    job.objective = PathProblem(job.scenario, g, tuple(coords), workers=job.workers)
    job.problem = "paths"
    return box


def set_problem(
    job: Job, scenario: Any, objective: Any, bounds: Any, gain: Any = None, params: Any = None
) -> None:
    """A user ``objective`` over ``bounds``, the paper problem (default scenario and box)
    for ``scenario``, or the named ``params`` of ``gain`` and ``scenario``."""
    if objective is not None:
        if not callable(objective):
            raise ConfigError("objective must be callable", "objective")
        if gain is not None or params is not None:
            raise ConfigError("gain=/params= cannot be combined with objective=", "objective")
        if bounds is None:
            raise ShapeError("bounds are required with objective=", "bounds")
        job.scenario, job.objective, job.problem = None, objective, "objective"
    else:
        job.scenario = paper_scenario(1) if scenario is None else scenario
        if gain is not None or params is not None:
            bounds = _set_paths(job, gain, params, bounds)
        bounds = PAPER_BOUNDS if bounds is None else bounds
    job.box = check_bounds(bounds)
    job.seed = int(job.rng) if isinstance(job.rng, Integral) else None
