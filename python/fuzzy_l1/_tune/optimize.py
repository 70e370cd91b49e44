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
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, check_int, check_real
from .._limits import MAX_ITERS, MAX_PARTICLES, MAX_WORKERS
from .._model.fuzzy_gain import FuzzyGain
from .._model.paper import paper_output_mfs
from ..errors import ConfigError
from .certify import certified_objective
from .checkpoint import check_checkpoint_path, save_checkpoint
from .evaluate import Objective, evaluator
from .job import Job, check_consts, check_hooks, opt_int
from .job import fingerprint as run_fingerprint
from .job import settings as run_settings
from .methods import Outcome, check_options, run_cmaes, run_de
from .path_problem import PathProblem
from .problem import set_problem
from .pso import check_swarm_size
from .result import OptimizeResult
from .run_state import Run, start_run
from .variants import set_certified, set_robust

__all__ = ["optimize"]

_MESSAGES = {
    0: "maximum number of iterations reached",
    1: "stalled: no improvement of the best cost beyond ftol for max_stall generations",
    2: "stopped by callback",
    3: "maximum time reached",
}

#: The population cost function: rows ``(N, D)`` to costs ``(N,)``.
_Costs = Callable[[FloatArray], FloatArray]


def _stop_status(job: Job, run: Run, start: float) -> int | None:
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


def _generation(job: Job, run: Run, evaluate: _Costs, elapsed0: float, start: float) -> float:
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
    job: Job,
    run: Run,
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


def _notify(job: Job, run: Run, elapsed: float) -> bool:
    """Calls the callback with the state so far; ``True`` when it asked to stop."""
    swarm = run.swarm
    assert swarm.best_x is not None
    state = Outcome(
        swarm.best_x,
        swarm.best_cost,
        swarm.iteration,
        run.nfev,
        0,
        run.history,
        run.population,
        run.population_costs,
    )
    return _notify_state(job, state, elapsed)


def _notify_state(job: Job, state: Outcome, elapsed: float) -> bool:
    """The callback of any search: ``True`` when it raised ``StopIteration``."""
    if job.callback is None:
        return False
    assert state.best_x is not None and state.population is not None
    assert state.population_costs is not None
    info = OptimizeResult(
        x=state.best_x.copy(),
        fun=state.best_cost,
        nit=state.nit,
        nfev=state.nfev,
        population=state.population.copy(),  # copies: the callback may scribble on them
        population_costs=state.population_costs.copy(),
        history=list(state.history),
        elapsed=elapsed,
    )
    try:
        job.callback(info)
    except StopIteration:
        return True
    return False


def _search(
    job: Job, evaluate: Callable[[FloatArray], FloatArray], settings: dict[str, Any]
) -> OptimizeResult:
    """A CMA-ES or differential-evolution run (no checkpoints: their state is the
    method's own)."""
    start = time.perf_counter()

    def notify(state: Outcome, elapsed: float) -> bool:
        return _notify_state(job, state, elapsed)

    if job.method == "cmaes":
        x0 = job.objective.start if isinstance(job.objective, PathProblem) else None
        out = run_cmaes(job, evaluate, job.options, x0, notify)
    else:
        out = run_de(job, evaluate, job.options, notify)
    return _final(job, out, settings, time.perf_counter() - start)


def _loop(
    job: Job,
    run: Run,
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


def _result(job: Job, run: Run, status: int, settings: dict[str, Any]) -> OptimizeResult:
    """The :class:`OptimizeResult` of a finished run (paper mode adds the tuned gain)."""
    swarm = run.swarm
    # At least one generation ran (fresh runs always do one; resumed ones did before).
    assert swarm.best_x is not None and run.population is not None
    outcome = Outcome(
        swarm.best_x.copy(),
        swarm.best_cost,
        swarm.iteration,
        run.nfev,
        status,
        run.history,
        run.population,
        run.population_costs,
    )
    return _final(job, outcome, settings, run.elapsed)


def _final(job: Job, out: Outcome, settings: dict[str, Any], elapsed: float) -> OptimizeResult:
    """The :class:`OptimizeResult` of a finished search: the paper problem adds the tuned
    gain and its output sets, the named paths the tuned gain and scenario."""
    assert out.best_x is not None
    best_x, status, scenario = out.best_x, out.status, job.scenario
    gain = output_mfs = None
    if job.problem in ("paper", "robust"):
        gain = FuzzyGain.paper(best_x)
        output_mfs = np.asarray(paper_output_mfs(best_x), dtype=np.float64)
    elif isinstance(job.objective, PathProblem):
        gain = job.objective.decode_gain(best_x)
        scenario = job.objective.decode_scenario(best_x)
    return OptimizeResult(
        x=best_x,
        fun=out.best_cost,
        nit=out.nit,
        nfev=out.nfev,
        success=True,
        status=status,
        message=_MESSAGES[status],
        history=out.history,
        population=out.population,
        population_costs=out.population_costs,
        problem=job.problem,
        gain=gain,
        output_mfs=output_mfs,
        scenario=scenario,
        # The scheme the costs came from (RK4 where the multirate scheme falls back).
        integrator=getattr(getattr(job.scenario, "model", None), "integrator", None),
        integrator_note=getattr(getattr(job.scenario, "model", None), "integrator_note", None),
        settings=settings,
        elapsed=elapsed,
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
    gain: Any = None,
    params: Mapping[str, Any] | None = None,
    method: str = "pso",
    options: dict[str, Any] | None = None,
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
    gain, params
        Tune named numbers instead of the paper's 9 (docs/OPTIMIZE.md): ``gain`` a
        :class:`~fuzzy_l1.FuzzyGain`, a ``.fis``/``.fll`` path or ``None`` (the paper
        family), ``params`` ``{path: (low, high)}`` (default: :func:`~fuzzy_l1.tunable`
        of ``gain``) with paths such as ``gain.output.terms["S"].params[1]``,
        ``gain.rules[3].weight``, ``gain.ke``, ``schedule.k_fixed``, ``l1.filter_num[0]``;
        a vector path stands for each entry. Checked before any work, errors naming the
        path. Membership sets are valid for every point of the box. ``problem`` is then
        ``"paths"`` and ``gain``/``scenario`` of the result are the tuned ones (the paper
        family's 9 paths in order are the paper problem itself, bit for bit).
    method, options
        ``"pso"`` (the paper's), ``"cmaes"`` (the ``cmaes`` package; ``options``
        ``sigma0``) or ``"de"`` (scipy's differential evolution; ``mutation``,
        ``recombination``, ``strategy``): the population is ``n_particles`` for ``iters``
        generations in each. Checkpoints are PSO only.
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
    job = Job(
        n_particles=check_int(n_particles, "n_particles", 2, MAX_PARTICLES),
        iters=check_int(iters, "iters", 1, MAX_ITERS),
        workers=opt_int(workers, "workers", 1, MAX_WORKERS),
        chunk_size=opt_int(chunk_size, "chunk_size", 1),
        max_stall=opt_int(max_stall, "max_stall", 1),
        ftol=check_real(ftol, "ftol", low=0.0),
        max_time=None
        if max_time is None
        else check_real(max_time, "max_time", low=0.0, low_open=True),
        consts=check_consts(w0, inertia_decay, c1, c2, vmax_divisor),
        callback=callback,
        executor=executor,
        checkpoint=None,
        resume=resume,
        rng=rng,
        progress=progress,
        certify=bool(certify),
    )
    check_hooks(callback, executor, resume, checkpoint, rng)
    # The checkpoint path is checked before any work: a typo, a folder, a device or a
    # file that is not a checkpoint fails now, not after the first generation.
    job.checkpoint = None if checkpoint is None else check_checkpoint_path(checkpoint)
    set_problem(job, scenario, objective, bounds, gain, params)
    set_certified(job)
    check_swarm_size(job.n_particles, int(job.box.shape[0]))
    job.options = check_options(method, options, int(job.box.shape[0]), job.n_particles)
    job.method = method
    if method != "pso" and checkpoint is not None:
        raise ConfigError(f"checkpoint: only with method='pso', not {method!r}", "checkpoint")
    robust = {"scenarios": scenarios, "uncertainty": uncertainty, "n_draws": n_draws}
    set_robust(job, {**robust, "aggregate": aggregate})
    fingerprint, settings = run_fingerprint(job), run_settings(job)
    run = start_run(job, fingerprint) if job.method == "pso" else None
    evaluate: Callable[[FloatArray], FloatArray] = evaluator(
        job.scenario, job.objective, job.workers, job.executor, job.chunk_size, job.n_particles
    )
    if job.k_range is not None:
        evaluate = certified_objective(evaluate, job.k_range)
    if job.method != "pso":
        return _search(job, evaluate, settings)
    assert run is not None
    status = _loop(job, run, evaluate, fingerprint, settings)
    return _result(job, run, status, settings)
