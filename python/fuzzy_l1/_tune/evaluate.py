"""Costs of a whole PSO population, locally or on any executor with
``submit(fn, *args) -> future``, reassembled in submission order."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, real_array
from .._simulation import cost_batch
from ..errors import NonFiniteError, ShapeError

__all__ = ["DEFAULT_CHUNK_SIZE", "Objective", "evaluator"]

Objective = Callable[[FloatArray], ArrayLike]

#: Rows per task when the executor's worker count cannot be found out.
DEFAULT_CHUNK_SIZE = 25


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
        return real_array(objective(params), "objective")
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
                parts = [real_array(f.result(), self.field) for f in futures]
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


def evaluator(
    scenario: Any,
    objective: Objective | None,
    workers: int | None,
    executor: Any,
    chunk_size: int | None,
    n_particles: int,
) -> _Evaluator:
    """The population cost function; with an executor and no ``chunk_size``, chunks of
    ``ceil(N / (2 * workers of the executor))`` rows (``DEFAULT_CHUNK_SIZE`` if unknown)."""
    if executor is not None and chunk_size is None:
        n_exec = _executor_workers(executor)
        chunk_size = math.ceil(n_particles / (2 * n_exec)) if n_exec else DEFAULT_CHUNK_SIZE
    return _Evaluator(scenario, objective, workers, executor, chunk_size)
