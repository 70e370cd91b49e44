"""The optimisation driver: tune the fuzzy gain (or any box-bounded cost) with PSO.

:func:`optimize` runs a :class:`~fuzzy_l1.ParticleSwarm` for ``iters`` generations.
Each generation evaluates the whole population once (the first generation evaluates the
initial positions), so ``nfev = nit * n_particles``. Costs come from
:func:`fuzzy_l1.cost_batch` for a scenario (the paper problem by default) or
from a user ``objective``; they can be computed locally or on any executor with
``submit(fn, *args) -> future`` (``concurrent.futures`` executors,
``dask.distributed.Client``). Since the swarm draws all its randomness from one
generator in a fixed order, the same seed gives the same result wherever the costs are
computed, provided the cost of each row does not depend on the other rows.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from numbers import Integral
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, check_bounds, check_int, check_real, real_array
from .._jsonable import to_jsonable
from .._limits import MAX_ITERS, MAX_PARTICLES, MAX_WORKERS
from .._model.fuzzy_gain import FuzzyGain
from .._model.paper import PAPER_BOUNDS, paper_output_mfs
from .._presets import paper_scenario
from ..errors import CheckpointError, ConfigError, ShapeError
from .certify import certified_gain_range, certified_objective
from .checkpoint import (
    check_checkpoint_path,
    check_fingerprint,
    load_checkpoint,
    save_checkpoint,
)
from .evaluate import Objective, evaluator
from .pso import ParticleSwarm, check_swarm_size
from .result import OptimizeResult
from .robust import robust_cost

__all__ = ["optimize"]

_MESSAGES = {
    0: "maximum number of iterations reached",
    1: "stalled: no improvement of the best cost beyond ftol for max_stall generations",
    2: "stopped by callback",
    3: "maximum time reached",
}

#: The population cost function: rows ``(N, D)`` to costs ``(N,)``.
_Costs = Callable[[FloatArray], FloatArray]


@dataclass
class _Run:
    """Everything a run carries from one generation to the next (what a checkpoint holds)."""

    swarm: ParticleSwarm
    history: list[dict[str, Any]] = field(default_factory=list)
    nfev: int = 0
    stall: int = 0
    elapsed: float = 0.0
    population: FloatArray | None = None
    population_costs: FloatArray | None = None


def _restore(path: Path, fingerprint: dict[str, Any], n_particles: int, dims: int) -> _Run:
    """Load a checkpoint written by :func:`optimize` for the run ``fingerprint`` describes;
    anything inconsistent is a :class:`CheckpointError` (the file is left as it is)."""
    stored, payload = load_checkpoint(path)
    check_fingerprint(stored, fingerprint, str(path))
    try:
        swarm = ParticleSwarm.from_state(payload["swarm"])
        run = _Run(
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


def _identity(obj: Any) -> Any:
    """A JSON-friendly description of a scenario/objective for the checkpoint fingerprint."""
    if obj is None:
        return None
    if callable(obj) and not hasattr(obj, "to_dict"):
        module = getattr(obj, "__module__", None) or type(obj).__module__
        name = getattr(obj, "__qualname__", None) or type(obj).__qualname__
        return f"{module}.{name}"
    return to_jsonable(obj)


def _opt_int(value: Any, field: str, minimum: int, maximum: int | None = None) -> int | None:
    return None if value is None else check_int(value, field, minimum, maximum)


@dataclass
class _Job:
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


def _check_consts(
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


def _check_hooks(callback: Any, executor: Any, resume: Any, checkpoint: Any, rng: Any) -> None:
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


def _set_problem(job: _Job, scenario: Any, objective: Any, bounds: Any) -> None:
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
    if job.certify:
        if job.problem != "paper" or job.box.shape[0] != 9:
            raise ConfigError(
                "certify=True needs the paper problem (9 output-MF parameters)", "certify"
            )
        job.k_range = certified_gain_range(job.scenario)


def _set_robust(job: _Job, robust: dict[str, Any]) -> None:
    """With ``scenarios=`` or ``uncertainty=``, the problem becomes the aggregate of the
    paper cost over that fixed draw set (drawn once, from a child stream of the seed)."""
    if robust["scenarios"] is None and robust["uncertainty"] is None:
        if robust["n_draws"] is not None:
            raise ConfigError("n_draws: only with uncertainty=", "n_draws")
        return
    if job.objective is not None:
        raise ConfigError("scenarios=/uncertainty= cannot be combined with objective=", "objective")
    job.objective = robust_cost(job.scenario, rng=job.rng, workers=job.workers, **robust)
    job.problem = "robust"


def _fingerprint(job: _Job) -> dict[str, Any]:
    """What a checkpoint must match to be resumed by this call."""
    return {
        "problem": job.problem,
        "n_particles": job.n_particles,
        "dims": int(job.box.shape[0]),
        "bounds": job.box.tolist(),
        **job.consts,
        "scenario": _identity(job.scenario),
        "objective": _identity(job.objective),
        "seed": job.seed,
    } | ({"certify": list(job.k_range)} if job.k_range is not None else {})


def _settings(job: _Job) -> dict[str, Any]:
    """The settings recorded in the result (and in each checkpoint)."""
    settings: dict[str, Any] = {
        "n_particles": job.n_particles,
        "iters": job.iters,
        **job.consts,
        "seed": job.seed,
    }
    settings.update(
        max_stall=job.max_stall, ftol=job.ftol, max_time=job.max_time, bounds=job.box.tolist()
    )
    if job.k_range is not None:
        settings["certify"] = list(job.k_range)
    return settings


def _start(job: _Job, fingerprint: dict[str, Any]) -> _Run:
    """A fresh swarm, or the checkpointed run when resuming from an existing file."""
    ckpt = job.checkpoint
    if job.resume and ckpt is not None and ckpt.exists():
        return _restore(ckpt, fingerprint, job.n_particles, int(job.box.shape[0]))
    return _Run(ParticleSwarm(job.box, n_particles=job.n_particles, rng=job.rng, **job.consts))


def _stop_status(job: _Job, run: _Run, start: float) -> int | None:
    """The status that ends the loop before the next generation, or ``None`` to go on."""
    swarm = run.swarm
    if swarm.iteration >= job.iters:
        return 0
    if job.max_stall is not None and run.stall >= job.max_stall:
        return 1
    if (
        job.max_time is not None
        and swarm.iteration > 0
        and time.perf_counter() - start >= job.max_time
    ):
        return 3
    return None


def _generation(job: _Job, run: _Run, evaluate: _Costs, elapsed0: float, start: float) -> float:
    """One generation: ask, evaluate, tell, record. Returns the wall time of this call so far."""
    swarm = run.swarm
    inertia = swarm.inertia
    x = swarm.ask()
    costs = evaluate(x)
    prev_best = swarm.best_cost
    swarm.tell(costs)
    run.nfev += job.n_particles
    # inf - finite is inf: the first generation always counts as progress.
    improvement = prev_best - swarm.best_cost
    progressed = not math.isfinite(prev_best) or improvement > job.ftol * abs(prev_best)
    run.stall = 0 if progressed else run.stall + 1
    run.population, run.population_costs = x, costs
    now = time.perf_counter() - start
    run.history.append(
        {
            "generation": swarm.iteration,
            "best": swarm.best_cost,
            "mean": float(np.mean(costs)),
            "worst": float(np.max(costs)),
            "inertia": inertia,
            "elapsed": elapsed0 + now,
        }
    )
    return now


def _save(
    job: _Job,
    run: _Run,
    fingerprint: dict[str, Any],
    settings: dict[str, Any],
    elapsed: float,
) -> None:
    """Writes the state after a generation to the checkpoint file, if there is one."""
    if job.checkpoint is None:
        return
    assert run.population is not None and run.population_costs is not None
    save_checkpoint(
        job.checkpoint,
        fingerprint,
        {
            "swarm": run.swarm.state,
            "history": run.history,
            "nfev": run.nfev,
            "stall": run.stall,
            "elapsed": elapsed,
            "population": run.population.tolist(),
            "population_costs": run.population_costs.tolist(),
            "settings": settings,
        },
    )


def _notify(job: _Job, run: _Run, elapsed: float) -> bool:
    """Calls the callback with the state so far; ``True`` when it asked to stop."""
    if job.callback is None:
        return False
    swarm = run.swarm
    assert swarm.best_x is not None and run.population is not None
    assert run.population_costs is not None
    info = OptimizeResult(
        x=swarm.best_x.copy(),
        fun=swarm.best_cost,
        nit=swarm.iteration,
        nfev=run.nfev,
        population=run.population.copy(),  # copies: the callback may scribble on them
        population_costs=run.population_costs.copy(),
        history=list(run.history),
        elapsed=elapsed,
    )
    try:
        job.callback(info)
    except StopIteration:
        return True
    return False


def _loop(
    job: _Job,
    run: _Run,
    evaluate: _Costs,
    fingerprint: dict[str, Any],
    settings: dict[str, Any],
) -> int:
    """Generations until a stop condition; returns the status (see ``_MESSAGES``)."""
    from tqdm import tqdm

    start = time.perf_counter()
    elapsed0, nfev_start = run.elapsed, run.nfev
    bar = tqdm(
        total=job.iters,
        initial=min(run.swarm.iteration, job.iters),
        desc="PSO",
        unit="gen",
        file=sys.stderr,
        disable=not job.progress,
        dynamic_ncols=True,
    )
    try:
        while (status := _stop_status(job, run, start)) is None:
            now = _generation(job, run, evaluate, elapsed0, start)
            _save(job, run, fingerprint, settings, elapsed0 + now)
            bar.set_postfix(
                best=f"{run.swarm.best_cost:.6g}",
                evals_s=f"{(run.nfev - nfev_start) / max(now, 1e-9):.0f}",
                refresh=False,
            )
            bar.update(1)
            if _notify(job, run, elapsed0 + now):
                status = 2
                break
    finally:
        bar.close()
    run.elapsed = elapsed0 + (time.perf_counter() - start)
    return status


def _result(job: _Job, run: _Run, status: int, settings: dict[str, Any]) -> OptimizeResult:
    """The :class:`OptimizeResult` of a finished run (paper mode adds the tuned gain)."""
    swarm = run.swarm
    # At least one generation ran (fresh runs always do one; resumed ones did before).
    assert swarm.best_x is not None and run.population is not None
    best_x = swarm.best_x.copy()
    gain = output_mfs = None
    if job.problem in ("paper", "robust"):
        gain = FuzzyGain.paper(best_x)
        output_mfs = np.asarray(paper_output_mfs(best_x), dtype=np.float64)
    return OptimizeResult(
        x=best_x,
        fun=swarm.best_cost,
        nit=swarm.iteration,
        nfev=run.nfev,
        success=True,
        status=status,
        message=_MESSAGES[status],
        history=run.history,
        population=run.population,
        population_costs=run.population_costs,
        problem=job.problem,
        gain=gain,
        output_mfs=output_mfs,
        scenario=job.scenario,
        # The scheme the costs came from (RK4 where the multirate scheme falls back).
        integrator=getattr(getattr(job.scenario, "model", None), "integrator", None),
        integrator_note=getattr(getattr(job.scenario, "model", None), "integrator_note", None),
        settings=settings,
        elapsed=run.elapsed,
    )


def optimize(
    scenario: Any = None,
    *,
    n_particles: int = 150,
    iters: int = 100,
    rng: int | np.random.Generator | None = None,
    workers: int | None = None,
    executor: Any = None,
    callback: Callable[[OptimizeResult], Any] | None = None,
    progress: bool = True,
    checkpoint: str | os.PathLike[str] | None = None,
    resume: bool = False,
    max_stall: int | None = None,
    ftol: float = 0.0,
    max_time: float | None = None,
    bounds: ArrayLike | None = None,
    w0: float = 1.0,
    inertia_decay: float = 0.99,
    c1: float = 2.0,
    c2: float = 2.0,
    vmax_divisor: float = 10.0,
    objective: Objective | None = None,
    chunk_size: int | None = None,
    scenarios: list[Any] | None = None,
    uncertainty: Any = None,
    n_draws: int | None = None,
    aggregate: str = "mean",
    certify: bool = False,
) -> OptimizeResult:
    """Minimise a cost over a box with particle swarm optimisation.

    Parameters
    ----------
    scenario
        The scenario whose :func:`~fuzzy_l1.cost_batch` cost is minimised.
        ``None`` means ``paper_scenario(1)`` (paper case 1, 8 s, the fast multirate
        integrator, which matches RK4 at 1e-5 s to ~1e-8 in J; pass
        ``paper_scenario(1, integrator="rk4")`` for the RK4 reference). Ignored when
        ``objective`` is given.
    n_particles, iters
        Population ``2 <= N <= MAX_PARTICLES`` (100 000; also ``N * D <= 10**7``) and
        number of generations ``1 <= iters <= MAX_ITERS`` (100 000; total, counting
        generations restored from a checkpoint).
    rng
        Int seed, :class:`numpy.random.Generator` (advanced in place) or ``None``.
    workers
        Threads per :func:`cost_batch` call (``None``: core default). Ignored with
        ``objective``. With an ``executor`` each task uses this many threads.
    executor
        Anything with ``submit(fn, *args)`` returning a future with ``.result()``. The
        population is split into chunks of ``chunk_size`` rows, each submitted as one
        task, and reassembled in order. Scenario and objective must be picklable for
        process-based executors.
    callback
        Called after every generation with an :class:`OptimizeResult` holding ``x``,
        ``fun``, ``nit``, ``nfev``, ``population``, ``population_costs``, ``history``,
        ``elapsed``. Raising :class:`StopIteration` ends the run cleanly.
    progress
        Show a tqdm bar on stderr (best cost, evaluations per second).
    checkpoint, resume
        After every generation the full state is written atomically to ``checkpoint``.
        With ``resume=True`` an existing checkpoint is continued (bit-identically to an
        uninterrupted run) up to ``iters`` generations; a missing file starts afresh;
        a checkpoint from different settings, or one whose checksum or content is
        wrong, raises :class:`~fuzzy_l1.errors.CheckpointError`. Without ``resume`` a
        checkpoint at ``checkpoint`` is overwritten. Before any work the path is checked:
        its folder must exist and be writable, and a file there must be a regular file
        written as a fuzzy_l1 checkpoint (a folder, a symbolic link, a device, a FIFO or
        any other file is refused with ``CheckpointError`` and left untouched).
    max_stall, ftol
        Stop after ``max_stall`` consecutive generations whose improvement of the best
        cost is not more than ``ftol * |best|`` (``ftol >= 0``; 0: any improvement counts).
    max_time
        Stop after the generation during which this call's wall time passed
        ``max_time`` seconds. At least one generation runs in a fresh run.
    bounds
        ``(D, 2)`` box; default ``PAPER_BOUNDS``. Required with ``objective``.
    w0, inertia_decay, c1, c2, vmax_divisor
        PSO constants, see :class:`~fuzzy_l1.ParticleSwarm`.
    objective
        ``f(params (n, D)) -> costs (n,)``; replaces the simulation (and takes precedence
        over ``scenario``). Must be picklable for process-based executors.
    certify
        Keep the fuzzy output inside the certified filter-gain range ``[a, b]`` of the
        scenario (frozen-gain L1 analysis at ω = 1, docs/ANALYSIS.md): a row whose
        largest output right foot exceeds ``b`` (or smallest left foot is below ``a``) is
        not simulated and costs ``3e12·(1 + excess)``. Warns when ``k_fixed`` is outside
        ``[a, b]``; the range is recorded as ``settings["certify"]``. Paper problem only.
    chunk_size
        Rows per evaluation call. Default: the whole population locally; with an
        executor ``ceil(N / (2 * workers_of_executor))``, or 25 if that is unknown.
    scenarios, uncertainty, n_draws, aggregate
        Robust tuning: the fitness of a particle is ``aggregate`` (``"mean"``, ``"max"``,
        ``"cvar:α"`` = mean of the worst ``1 − α`` fraction) of its cost over the list
        ``scenarios``, or over ``n_draws`` scenarios drawn once from ``uncertainty`` (an
        :class:`~fuzzy_l1.Uncertainty`) around ``scenario``, from a child stream of
        ``rng`` (so the swarm's own stream is unchanged). Evaluated particles × draws in
        one parallel call; ``problem`` is then ``"robust"``.

    Returns
    -------
    OptimizeResult
        See :class:`~fuzzy_l1.OptimizeResult`. ``success`` is ``True`` for every termination that
        returns (iterations reached, stalled, stopped by callback, time limit);
        ``message``/``status`` say which.

    Raises
    ------
    ConfigError and subclasses
        For invalid arguments, naming the field.
    CheckpointError
        For a corrupt or mismatched checkpoint when resuming.
    KeyboardInterrupt
        Re-raised after Ctrl-C; the checkpoint on disk then holds the last completed
        generation (pending executor tasks are cancelled where the executor allows).
    """
    # Validation first (before any work, so a typo fails fast), then the run.
    job = _Job(
        n_particles=check_int(n_particles, "n_particles", 2, MAX_PARTICLES),
        iters=check_int(iters, "iters", 1, MAX_ITERS),
        workers=_opt_int(workers, "workers", 1, MAX_WORKERS),
        chunk_size=_opt_int(chunk_size, "chunk_size", 1),
        max_stall=_opt_int(max_stall, "max_stall", 1),
        ftol=check_real(ftol, "ftol", low=0.0),
        max_time=None
        if max_time is None
        else check_real(max_time, "max_time", low=0.0, low_open=True),
        consts=_check_consts(w0, inertia_decay, c1, c2, vmax_divisor),
        callback=callback,
        executor=executor,
        checkpoint=None,
        resume=resume,
        rng=rng,
        progress=progress,
        certify=bool(certify),
    )
    _check_hooks(callback, executor, resume, checkpoint, rng)
    # The checkpoint path is checked before any work: a typo, a folder, a device or a
    # file that is not a checkpoint fails now, not after the first generation.
    job.checkpoint = None if checkpoint is None else check_checkpoint_path(checkpoint)
    _set_problem(job, scenario, objective, bounds)
    check_swarm_size(job.n_particles, int(job.box.shape[0]))
    robust = {"scenarios": scenarios, "uncertainty": uncertainty, "n_draws": n_draws}
    _set_robust(job, {**robust, "aggregate": aggregate})
    fingerprint, settings = _fingerprint(job), _settings(job)
    run = _start(job, fingerprint)
    evaluate: Callable[[FloatArray], FloatArray] = evaluator(
        job.scenario, job.objective, job.workers, job.executor, job.chunk_size, job.n_particles
    )
    if job.k_range is not None:
        evaluate = certified_objective(evaluate, job.k_range)
    status = _loop(job, run, evaluate, fingerprint, settings)
    return _result(job, run, status, settings)
