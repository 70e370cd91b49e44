"""The state a run carries from one generation to the next (what a checkpoint holds),
and its restoration from a checkpoint file."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .._checks import FloatArray, check_int, check_real, real_array
from ..errors import CheckpointError
from .checkpoint import check_fingerprint, load_checkpoint
from .job import Job
from .pso import ParticleSwarm

__all__ = ["Run", "restore", "start_run"]


@dataclass
class Run:
    """Everything a run carries from one generation to the next (what a checkpoint holds)."""

    swarm: ParticleSwarm
    history: list[dict[str, Any]] = field(default_factory=list)
    nfev: int = 0
    stall: int = 0
    elapsed: float = 0.0
    population: FloatArray | None = None
    population_costs: FloatArray | None = None


def restore(path: Path, fingerprint: dict[str, Any], n_particles: int, dims: int) -> Run:
    """Load a checkpoint written by :func:`optimize` for the run ``fingerprint`` describes;
    anything inconsistent is a :class:`CheckpointError` (the file is left as it is)."""
    stored, payload = load_checkpoint(path)
    check_fingerprint(stored, fingerprint, str(path))
    try:
        swarm = ParticleSwarm.from_state(payload["swarm"])
        run = Run(
            swarm=swarm,
            history=_history(payload["history"], swarm.iteration),
            nfev=check_int(payload["nfev"], "nfev", 0),
            stall=check_int(payload["stall"], "stall", 0),
            elapsed=check_real(payload["elapsed"], "elapsed", low=0.0),
            population=_inside(payload["population"], "population", swarm, (n_particles, dims)),
            population_costs=_finite(payload["population_costs"], (n_particles,)),
        )
        if (
            swarm.iteration < 1
            or swarm.n_particles != n_particles
            or swarm.dims != dims
            or swarm.bounds.tolist() != fingerprint["bounds"]
            or run.nfev != swarm.iteration * n_particles
        ):
            raise ValueError("the swarm state does not match the run's settings")
    except (KeyError, TypeError, ValueError, AttributeError) as exc:  # ConfigError too
        raise CheckpointError(f"checkpoint {str(path)!r} is corrupt: {exc}", "checkpoint") from exc
    return run


_HISTORY_KEYS = {"generation", "best", "mean", "worst", "inertia", "elapsed"}


def _history(raw: Any, iteration: int) -> list[dict[str, Any]]:
    """The stored per-generation records: one per generation, numbered from 1."""
    if not isinstance(raw, list) or len(raw) != iteration:
        raise ValueError("history does not match the swarm state")
    for i, h in enumerate(raw):
        if not isinstance(h, dict) or set(h) != _HISTORY_KEYS or h["generation"] != i + 1:
            raise ValueError(f"history[{i}] is malformed")
        for key in _HISTORY_KEYS - {"generation"}:
            check_real(h[key], f"history[{i}].{key}")
    return list(raw)


def _inside(raw: Any, field: str, swarm: ParticleSwarm, shape: tuple[int, ...]) -> FloatArray:
    a = np.array(real_array(raw, field), dtype=np.float64)
    if a.shape != shape:
        raise ValueError(f"{field} has shape {a.shape}, expected {shape}")
    if not (np.all(np.isfinite(a)) and np.all(a >= swarm.lb) and np.all(a <= swarm.ub)):
        raise ValueError(f"{field} is not finite and inside the bounds")
    return a


def _finite(raw: Any, shape: tuple[int, ...]) -> FloatArray:
    a = np.array(real_array(raw, "population_costs"), dtype=np.float64)
    if a.shape != shape or not np.all(np.isfinite(a)):
        raise ValueError(f"population_costs must be {shape} finite numbers")
    return a


def start_run(job: Job, fingerprint: dict[str, Any]) -> Run:
    """A fresh swarm, or the checkpointed run when resuming from an existing file."""
    ckpt = job.checkpoint
    if job.resume and ckpt is not None and ckpt.exists():
        return restore(ckpt, fingerprint, job.n_particles, int(job.box.shape[0]))
    return Run(ParticleSwarm(job.box, n_particles=job.n_particles, rng=job.rng, **job.consts))
