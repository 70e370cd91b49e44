"""The optimisation driver: tune the fuzzy gain (or any box-bounded cost) with PSO.

:func:`optimize` runs a :class:`~fuzzy_l1.pso.ParticleSwarm` for ``iters`` generations.
Each generation evaluates the whole population once (the first generation evaluates the
initial positions), so ``nfev = nit * n_particles``. Costs come from
:func:`fuzzy_l1.simulation.cost_batch` for a scenario (the paper problem by default) or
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
from numpy.typing import ArrayLike, NDArray

from fuzzy_l1.checkpoint import check_fingerprint, load_checkpoint, save_checkpoint
from fuzzy_l1.errors import CheckpointError, ConfigError, NonFiniteError, ShapeError
from fuzzy_l1.pso import ParticleSwarm, check_bounds, check_int, check_real
from fuzzy_l1.results import OptimizeResult, to_jsonable

__all__ = ["optimize"]

FloatArray = NDArray[np.float64]
Objective = Callable[[FloatArray], ArrayLike]

#: Rows per task when the executor's worker count cannot be found out.
DEFAULT_CHUNK_SIZE = 25

_MESSAGES = {
    0: "maximum number of iterations reached",
    1: "stalled: no improvement of the best cost beyond ftol for max_stall generations",
    2: "stopped by callback",
    3: "maximum time reached",
}


def _evaluate_chunk(
    scenario: Any,
    objective: Objective | None,
    params: FloatArray,
    workers: int | None = None,
) -> FloatArray:
    """Costs ``(n,)`` of the parameter rows ``params`` ``(n, D)``.

    Module level so process-based executors can pickle it by reference. With an
    ``objective`` the scenario is ignored; otherwise the compiled core evaluates the
    scenario (``workers`` threads, ``None`` = core default).
    """
    if objective is not None:
        return np.asarray(objective(params), dtype=np.float64)
    from fuzzy_l1.simulation import cost_batch

    return np.asarray(cost_batch(scenario, params, workers=workers), dtype=np.float64)


def _executor_workers(executor: Any) -> int | None:
    """How many tasks ``executor`` runs at once, if it can be told; else ``None``."""
    nthreads = getattr(executor, "nthreads", None)  # dask.distributed.Client
    if callable(nthreads):
        try:
            total = sum(int(v) for v in nthreads().values())
        except Exception:  # noqa: BLE001 - any failure just means "unknown"
            total = 0
        if total > 0:
            return total
    max_workers = getattr(executor, "_max_workers", None)  # concurrent.futures
    if isinstance(max_workers, int) and max_workers > 0:
        return max_workers
    return None


class _Evaluator:
    """Costs of a whole population ``(N, D) -> (N,)``, locally or on an executor.

    Rows are split into chunks of ``chunk_size`` (``None``: one chunk) and reassembled
    in submission order, so the result does not depend on which task finishes first.
    """

    def __init__(
        self,
        scenario: Any,
        objective: Objective | None,
        workers: int | None,
        executor: Any,
        chunk_size: int | None,
    ) -> None:
        self.scenario, self.objective, self.workers = scenario, objective, workers
        self.executor, self.chunk_size = executor, chunk_size
        self.field = "objective" if objective is not None else "scenario"

    def __call__(self, x: FloatArray) -> FloatArray:
        n = x.shape[0]
        step = self.chunk_size or n
        chunks = [x[i : i + step] for i in range(0, n, step)]
        args = (self.scenario, self.objective)
        if self.executor is None:
            parts = [_evaluate_chunk(*args, c, self.workers) for c in chunks]
        else:
            futures = [
                self.executor.submit(_evaluate_chunk, *args, c, self.workers) for c in chunks
            ]
            try:
                parts = [np.asarray(f.result(), dtype=np.float64) for f in futures]
            except BaseException:
                # Ctrl-C or a failed task: do not leave the rest of the batch queued.
                for f in futures:
                    f.cancel()
                raise
        for c, p in zip(chunks, parts, strict=True):
            if p.shape != (len(c),):
                raise ShapeError(
                    f"costs for {len(c)} rows must have shape ({len(c)},), got {p.shape}",
                    self.field,
                )
        costs = np.concatenate(parts)
        if not np.all(np.isfinite(costs)):
            bad = int(np.flatnonzero(~np.isfinite(costs))[0])
            raise NonFiniteError(f"cost of particle {bad} is {costs[bad]!r}", self.field)
        return costs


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
    """Load a checkpoint written by :func:`optimize` for the run ``fingerprint`` describes."""
    stored, payload = load_checkpoint(path)
    check_fingerprint(stored, fingerprint, str(path))
    try:
        run = _Run(
            swarm=ParticleSwarm.from_state(payload["swarm"]),
            history=list(payload["history"]),
            nfev=int(payload["nfev"]),
            stall=int(payload["stall"]),
            elapsed=float(payload["elapsed"]),
            population=np.array(payload["population"], dtype=np.float64),
            population_costs=np.array(payload["population_costs"], dtype=np.float64),
        )
        assert run.population is not None and run.population_costs is not None
        if (
            len(run.history) != run.swarm.iteration
            or run.swarm.iteration < 1
            or run.population.shape != (n_particles, dims)
            or run.population_costs.shape != (n_particles,)
        ):
            raise ValueError("history/population do not match the swarm state")
    except (KeyError, TypeError, ValueError) as exc:  # ConfigError is a ValueError
        raise CheckpointError(f"checkpoint {str(path)!r} is corrupt: {exc}", "checkpoint") from exc
    return run


def _identity(obj: Any) -> Any:
    """A JSON-friendly description of a scenario/objective for the checkpoint fingerprint."""
    if obj is None:
        return None
    if callable(obj) and not hasattr(obj, "to_dict"):
        module = getattr(obj, "__module__", None) or type(obj).__module__
        name = getattr(obj, "__qualname__", None) or type(obj).__qualname__
        return f"{module}.{name}"
    return to_jsonable(obj)


def _opt_int(value: Any, field: str, minimum: int) -> int | None:
    return None if value is None else check_int(value, field, minimum)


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
) -> OptimizeResult:
    """Minimise a cost over a box with particle swarm optimisation.

    Parameters
    ----------
    scenario
        The scenario whose :func:`~fuzzy_l1.simulation.cost_batch` cost is minimised.
        ``None`` means ``presets.paper_scenario(1)`` (paper case 1, 8 s, the fast
        multirate integrator, which matches RK4 at 1e-5 s to ~1e-8 in J; pass
        ``paper_scenario(1, integrator="rk4")`` for the RK4 reference). Ignored when
        ``objective`` is given.
    n_particles, iters
        Population ``N >= 2`` and number of generations ``>= 1`` (total, counting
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
        a checkpoint from different settings raises
        :class:`~fuzzy_l1.errors.CheckpointError`. Without ``resume`` the file is
        overwritten.
    max_stall, ftol
        Stop after ``max_stall`` consecutive generations whose improvement of the best
        cost is not more than ``ftol * |best|`` (``ftol >= 0``; 0: any improvement counts).
    max_time
        Stop after the generation during which this call's wall time passed
        ``max_time`` seconds. At least one generation runs in a fresh run.
    bounds
        ``(D, 2)`` box; default ``presets.PAPER_BOUNDS``. Required with ``objective``.
    w0, inertia_decay, c1, c2, vmax_divisor
        PSO constants, see :class:`~fuzzy_l1.pso.ParticleSwarm`.
    objective
        ``f(params (n, D)) -> costs (n,)``; replaces the simulation (and takes precedence
        over ``scenario``). Must be picklable for process-based executors.
    chunk_size
        Rows per evaluation call. Default: the whole population locally; with an
        executor ``ceil(N / (2 * workers_of_executor))``, or 25 if that is unknown.

    Returns
    -------
    OptimizeResult
        See :mod:`fuzzy_l1.results`. ``success`` is ``True`` for every termination that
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
    # --- validation (before any work, so a typo fails fast) -----------------------
    n_particles = check_int(n_particles, "n_particles", 2)
    iters = check_int(iters, "iters", 1)
    workers = _opt_int(workers, "workers", 1)
    chunk_size = _opt_int(chunk_size, "chunk_size", 1)
    max_stall = _opt_int(max_stall, "max_stall", 1)
    ftol = check_real(ftol, "ftol", low=0.0)
    if max_time is not None:
        max_time = check_real(max_time, "max_time", low=0.0, low_open=True)
    consts = {
        "w0": check_real(w0, "w0", low=0.0),
        "inertia_decay": check_real(
            inertia_decay, "inertia_decay", low=0.0, high=1.0, low_open=True
        ),
        "c1": check_real(c1, "c1", low=0.0),
        "c2": check_real(c2, "c2", low=0.0),
        "vmax_divisor": check_real(vmax_divisor, "vmax_divisor", low=0.0, low_open=True),
    }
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

    if objective is not None:
        if not callable(objective):
            raise ConfigError("objective must be callable", "objective")
        if bounds is None:
            raise ShapeError("bounds are required with objective=", "bounds")
        scenario, problem = None, "objective"
    else:
        from fuzzy_l1 import presets

        if scenario is None:
            scenario = presets.paper_scenario(1, integrator="multirate")
        if bounds is None:
            bounds = presets.PAPER_BOUNDS
        problem = "paper"
    box = check_bounds(bounds)
    seed = int(rng) if isinstance(rng, Integral) else None

    fingerprint = {
        "problem": problem,
        "n_particles": n_particles,
        "dims": int(box.shape[0]),
        "bounds": box.tolist(),
        **consts,
        "scenario": _identity(scenario),
        "objective": _identity(objective),
        "seed": seed,
    }
    settings = {"n_particles": n_particles, "iters": iters, **consts, "seed": seed}
    settings.update(max_stall=max_stall, ftol=ftol, max_time=max_time, bounds=box.tolist())

    # --- start or resume ------------------------------------------------------------
    ckpt = Path(checkpoint) if checkpoint is not None else None
    if resume and ckpt is not None and ckpt.exists():
        run = _restore(ckpt, fingerprint, n_particles, int(box.shape[0]))
    else:
        run = _Run(ParticleSwarm(box, n_particles=n_particles, rng=rng, **consts))
    swarm, history = run.swarm, run.history
    nfev, stall, elapsed0 = run.nfev, run.stall, run.elapsed
    last_x, last_costs = run.population, run.population_costs

    if executor is not None and chunk_size is None:
        n_exec = _executor_workers(executor)
        chunk_size = math.ceil(n_particles / (2 * n_exec)) if n_exec else DEFAULT_CHUNK_SIZE
    evaluate = _Evaluator(scenario, objective, workers, executor, chunk_size)

    # --- main loop ---------------------------------------------------------------
    from tqdm import tqdm

    start = time.perf_counter()
    nfev_start = nfev
    status = 0
    bar = tqdm(
        total=iters,
        initial=min(swarm.iteration, iters),
        desc="PSO",
        unit="gen",
        file=sys.stderr,
        disable=not progress,
        dynamic_ncols=True,
    )
    try:
        while True:
            if swarm.iteration >= iters:
                status = 0
                break
            if max_stall is not None and stall >= max_stall:
                status = 1
                break
            if (
                max_time is not None
                and swarm.iteration > 0
                and time.perf_counter() - start >= max_time
            ):
                status = 3
                break

            inertia = swarm.inertia
            x = swarm.ask()
            costs = evaluate(x)
            prev_best = swarm.best_cost
            swarm.tell(costs)
            nfev += n_particles
            # inf - finite is inf: the first generation always counts as progress.
            improvement = prev_best - swarm.best_cost
            stall = (
                0
                if not math.isfinite(prev_best) or improvement > ftol * abs(prev_best)
                else stall + 1
            )
            last_x, last_costs = x, costs
            now = time.perf_counter() - start
            history.append(
                {
                    "generation": swarm.iteration,
                    "best": swarm.best_cost,
                    "mean": float(np.mean(costs)),
                    "worst": float(np.max(costs)),
                    "inertia": inertia,
                    "elapsed": elapsed0 + now,
                }
            )
            if ckpt is not None:
                save_checkpoint(
                    ckpt,
                    fingerprint,
                    {
                        "swarm": swarm.state,
                        "history": history,
                        "nfev": nfev,
                        "stall": stall,
                        "elapsed": elapsed0 + now,
                        "population": x.tolist(),
                        "population_costs": costs.tolist(),
                        "settings": settings,
                    },
                )
            bar.set_postfix(
                best=f"{swarm.best_cost:.6g}",
                evals_s=f"{(nfev - nfev_start) / max(now, 1e-9):.0f}",
                refresh=False,
            )
            bar.update(1)
            if callback is not None:
                assert swarm.best_x is not None
                info = OptimizeResult(
                    x=swarm.best_x.copy(),
                    fun=swarm.best_cost,
                    nit=swarm.iteration,
                    nfev=nfev,
                    population=x.copy(),  # copies: the callback may scribble on them
                    population_costs=costs.copy(),
                    history=list(history),
                    elapsed=elapsed0 + now,
                )
                try:
                    callback(info)
                except StopIteration:
                    status = 2
                    break
    finally:
        bar.close()

    elapsed = elapsed0 + (time.perf_counter() - start)
    # At least one generation ran (fresh runs always do one; resumed ones did before).
    assert swarm.best_x is not None and last_x is not None
    best_x = swarm.best_x.copy()
    gain = output_mfs = None
    if problem == "paper":
        from fuzzy_l1 import presets
        from fuzzy_l1.fuzzy_gain import FuzzyGain

        gain = FuzzyGain.paper(best_x)
        output_mfs = np.asarray(presets.paper_output_mfs(best_x), dtype=np.float64)
    return OptimizeResult(
        x=best_x,
        fun=swarm.best_cost,
        nit=swarm.iteration,
        nfev=nfev,
        success=True,
        status=status,
        message=_MESSAGES[status],
        history=history,
        population=last_x,
        population_costs=last_costs,
        problem=problem,
        gain=gain,
        output_mfs=output_mfs,
        scenario=scenario,
        # The scheme the costs came from (RK4 where the multirate scheme falls back).
        integrator=getattr(getattr(scenario, "model", None), "integrator", None),
        integrator_note=getattr(getattr(scenario, "model", None), "integrator_note", None),
        settings=settings,
        elapsed=elapsed,
    )
