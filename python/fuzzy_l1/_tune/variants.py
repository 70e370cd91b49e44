"""The variants of the paper problem: robust (a particle's fitness aggregated over a fixed
set of scenarios) and certified (rows kept inside the certified gain range)."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from ..errors import ConfigError
from .certify import certified_gain_range
from .job import Job
from .path_problem import PathProblem
from .robust import robust_cost

__all__ = ["set_certified", "set_robust"]


def set_certified(job: Job) -> None:
    """With ``certify=True``, the certified gain range of the paper problem's scenario
    (``job.k_range``); other problems are refused."""
    if not job.certify:
        return
    if job.problem != "paper" or job.box.shape[0] != 9:
        raise ConfigError(
            "certify=True needs the paper problem (9 output-MF parameters)", "certify"
        )
    job.k_range = certified_gain_range(job.scenario)


def set_robust(job: Job, robust: dict[str, Any]) -> None:
    """With ``scenarios=`` or ``uncertainty=``, the problem becomes the aggregate of the
    paper cost over that fixed draw set (drawn once, from a child stream of the seed)."""
    if robust["scenarios"] is None and robust["uncertainty"] is None:
        if robust["n_draws"] is not None:
            raise ConfigError("n_draws: only with uncertainty=", "n_draws")
        return
    if job.problem == "objective":
        raise ConfigError("scenarios=/uncertainty= cannot be combined with objective=", "objective")
    cost = robust_cost(job.scenario, rng=job.rng, workers=job.workers, **robust)
    if isinstance(job.objective, PathProblem):
        # The named paths over the draw set: each row's numbers set on every draw.
        job.objective = replace(job.objective, draws=cost.scenarios, aggregate=cost.aggregate)
        return
    job.objective = cost
    job.problem = "robust"
