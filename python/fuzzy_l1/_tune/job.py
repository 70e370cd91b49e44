"""The checked arguments of one :func:`~fuzzy_l1.optimize` call (:class:`Job`), and what
a run records of them: the checkpoint fingerprint and the result's settings."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from numbers import Integral
from pathlib import Path
from typing import Any

import numpy as np

from .._checks import FloatArray, check_int, check_real
from .._jsonable import to_jsonable
from ..errors import ConfigError
from .evaluate import Objective
from .result import OptimizeResult

__all__ = ["Job", "check_consts", "check_hooks", "fingerprint", "identity", "opt_int", "settings"]


def identity(obj: Any) -> Any:
    """A JSON-friendly description of a scenario/objective for the checkpoint fingerprint."""
    if obj is None:
        return None
    if callable(obj) and not hasattr(obj, "to_dict"):
        module = getattr(obj, "__module__", None) or type(obj).__module__
        name = getattr(obj, "__qualname__", None) or type(obj).__qualname__
        return f"{module}.{name}"
    return to_jsonable(obj)


def opt_int(value: Any, field: str, minimum: int, maximum: int | None = None) -> int | None:
    return None if value is None else check_int(value, field, minimum, maximum)


@dataclass
class Job:
    """The checked arguments of one :func:`optimize` call."""

    n_particles: int
    iters: int
    workers: int | None
    chunk_size: int | None
    max_stall: int | None
    ftol: float
    max_time: float | None
    consts: dict[str, float]
    callback: Callable[[OptimizeResult], Any] | None
    executor: Any
    checkpoint: Path | None
    resume: bool
    rng: Any
    progress: bool
    scenario: Any = None
    objective: Objective | None = None
    problem: str = "paper"
    box: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    seed: int | None = None
    certify: bool = False
    k_range: tuple[float, float] | None = None
    method: str = "pso"
    options: dict[str, Any] = field(default_factory=dict)


def check_consts(
    w0: Any, inertia_decay: Any, c1: Any, c2: Any, vmax_divisor: Any
) -> dict[str, float]:
    """The PSO constants, checked, keyed as :class:`ParticleSwarm` takes them."""
    return {
        "w0": check_real(w0, "w0", low=0.0),
        "inertia_decay": check_real(
            inertia_decay, "inertia_decay", low=0.0, high=1.0, low_open=True
        ),
        "c1": check_real(c1, "c1", low=0.0),
        "c2": check_real(c2, "c2", low=0.0),
        "vmax_divisor": check_real(vmax_divisor, "vmax_divisor", low=0.0, low_open=True),
    }


def check_hooks(callback: Any, executor: Any, resume: Any, checkpoint: Any, rng: Any) -> None:
    """The non-numeric arguments: callables, the executor, checkpoint and seed types."""
    if callback is not None and not callable(callback):
        raise ConfigError("callback must be callable or None", "callback")
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ConfigError("executor must have a submit(fn, *args) method", "executor")
    if not isinstance(resume, bool):
        raise ConfigError("resume must be a bool", "resume")
    if resume and checkpoint is None:
        raise ConfigError("resume=True needs a checkpoint path", "resume")
    if checkpoint is not None and not isinstance(checkpoint, (str, os.PathLike)):
        raise ConfigError("checkpoint must be a path or None", "checkpoint")
    if isinstance(rng, bool) or not (
        rng is None or isinstance(rng, (Integral, np.random.Generator))
    ):
        raise ConfigError("rng must be an int seed, a numpy Generator or None", "rng")


def fingerprint(job: Job) -> dict[str, Any]:
    """What a checkpoint must match to be resumed by this call."""
    return {
        "problem": job.problem,
        "n_particles": job.n_particles,
        "dims": int(job.box.shape[0]),
        "bounds": job.box.tolist(),
        **job.consts,
        "scenario": identity(job.scenario),
        "objective": identity(job.objective),
        "seed": job.seed,
    } | ({"certify": list(job.k_range)} if job.k_range is not None else {})


def settings(job: Job) -> dict[str, Any]:
    """The settings recorded in the result (and in each checkpoint)."""
    out: dict[str, Any] = {
        "n_particles": job.n_particles,
        "iters": job.iters,
        **job.consts,
        "seed": job.seed,
    }
    out.update(
        max_stall=job.max_stall, ftol=job.ftol, max_time=job.max_time, bounds=job.box.tolist()
    )
    if job.k_range is not None:
        out["certify"] = list(job.k_range)
    if job.method != "pso":
        out.update(method=job.method, options=dict(job.options))
    paths = getattr(job.objective, "coords", None)
    if paths is not None:
        out["params"] = {c.path: [c.low, c.high] for c in paths}
    return out
