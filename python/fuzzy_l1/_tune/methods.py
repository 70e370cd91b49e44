"""The searches beside the paper's PSO, through the same batched evaluation: CMA-ES (the
``cmaes`` package's ask/tell, bounded) and differential evolution (scipy's
``differential_evolution``, ``vectorized=True``: one evaluation call per generation).

Both packages are optional extras, imported only when their method is asked for. Both
see the whole population of a generation at once, as the swarm does, so a
generation is one core call; both draw their randomness from a seed taken from ``rng``
(the same seed gives the same run for any number of workers, since each row's cost does
not depend on the others). CMA-ES searches the unit cube mapped affinely onto the box (one
step size suits every parameter whatever its units) and starts from the given system
(``x0``) or the box's centre.
"""

from __future__ import annotations

import importlib.util
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from numbers import Integral, Real
from typing import Any

import numpy as np

from .._checks import FloatArray
from ..errors import ConfigError
from .job import Job

__all__ = ["METHODS", "Outcome", "check_options", "run_cmaes", "run_de"]

METHODS = ("pso", "cmaes", "de")

#: Each method's options: name → (types accepted, check of the value, what it means).
_OPTIONS: dict[str, dict[str, tuple[type | tuple[type, ...], Callable[[Any], bool], str]]] = {
    "pso": {},
    "cmaes": {"sigma0": (Real, lambda v: 0.0 < v <= 1.0, "initial step in (0, 1] of the box")},
    "de": {
        "mutation": (Real, lambda v: 0.0 <= v <= 2.0, "differential weight in [0, 2]"),
        "recombination": (Real, lambda v: 0.0 <= v <= 1.0, "crossover probability in [0, 1]"),
        "strategy": (str, lambda v: True, "a scipy strategy name such as 'best1bin'"),
    },
}


def check_options(method: Any, options: Any, dims: int, n_particles: int) -> dict[str, Any]:
    """The method's options, checked; errors name the option (``options.<name>``)."""
    if method not in METHODS:
        raise ConfigError(f"method: {method!r} is not one of {', '.join(METHODS)}", "method")
    opts = {} if options is None else options
    if not isinstance(opts, dict):
        raise ConfigError("options: expected a dict of method options", "options")
    for name, value in opts.items():
        spec = _OPTIONS[method].get(name)
        if spec is None:
            known = ", ".join(_OPTIONS[method]) or "none"
            raise ConfigError(
                f"options.{name}: not an option of {method} (known: {known})", f"options.{name}"
            )
        types, ok, what = spec
        if isinstance(value, bool) or not isinstance(value, types) or not ok(value):
            raise ConfigError(f"options.{name}: expected {what}, got {value!r}", f"options.{name}")
    package = {"cmaes": "cmaes", "de": "scipy"}.get(method)
    if package is not None and importlib.util.find_spec(package) is None:
        raise ConfigError(
            f"method={method!r} needs the {package} package (pip install fuzzy_l1[{package}])",
            "method",
        )
    if method == "cmaes" and dims < 2:
        raise ConfigError("method='cmaes' needs at least 2 parameters", "method")
    if method == "de" and n_particles < 5:
        raise ConfigError("method='de' needs n_particles >= 5", "n_particles")
    return dict(opts)


@dataclass
class Outcome:
    """What a search returns to the driver."""

    best_x: FloatArray | None = None
    best_cost: float = math.inf
    nit: int = 0
    nfev: int = 0
    status: int = 0
    history: list[dict[str, Any]] = field(default_factory=list)
    population: FloatArray | None = None
    population_costs: FloatArray | None = None


def _seed(rng: Any) -> int | None:
    """A 32-bit seed for the method's own generator, from an int seed or a Generator."""
    if isinstance(rng, np.random.Generator):
        return int(rng.integers(2**32 - 1))
    if isinstance(rng, Integral):
        return int(rng) % (2**32 - 1)
    return None


class _Tracker:
    """Best so far, history, stall count and the stop conditions shared by the methods."""

    def __init__(self, job: Job, notify: Callable[[Outcome, float], bool]) -> None:
        self.job, self.notify, self.out = job, notify, Outcome()
        self.start, self.stall = time.perf_counter(), 0

    def record(self, x: FloatArray, costs: FloatArray, extra: dict[str, float]) -> int | None:
        """Records one generation; returns the status that ends the run, or ``None``."""
        out, job = self.out, self.job
        prev = out.best_cost
        i = int(np.argmin(costs))
        if costs[i] < out.best_cost:
            out.best_cost, out.best_x = float(costs[i]), x[i].copy()
        out.nit += 1
        out.nfev += len(costs)
        out.population, out.population_costs = x.copy(), costs.copy()
        progressed = not math.isfinite(prev) or prev - out.best_cost > job.ftol * abs(prev)
        self.stall = 0 if progressed else self.stall + 1
        now = time.perf_counter() - self.start
        out.history.append(
            {
                "generation": out.nit,
                "best": out.best_cost,
                "mean": float(np.mean(costs)),
                "worst": float(np.max(costs)),
                "elapsed": now,
                **extra,
            }
        )
        if self.notify(out, now):
            return 2
        if out.nit >= job.iters:
            return 0
        if job.max_stall is not None and self.stall >= job.max_stall:
            return 1
        if job.max_time is not None and now >= job.max_time:
            return 3
        return None


def run_cmaes(
    job: Job,
    evaluate: Callable[[FloatArray], FloatArray],
    options: dict[str, Any],
    x0: FloatArray | None,
    notify: Callable[[Outcome, float], bool],
) -> Outcome:
    """CMA-ES over ``job.box`` with population ``job.n_particles`` for ``job.iters``
    generations (or until a stop condition)."""
    import cmaes  # optional and slow to import: only when asked for

    lo, width = job.box[:, 0], job.box[:, 1] - job.box[:, 0]
    dims = len(lo)
    mean = np.full(dims, 0.5) if x0 is None else np.clip((x0 - lo) / width, 0.0, 1.0)
    opt = cmaes.CMA(
        mean=mean,
        sigma=float(options.get("sigma0", 0.3)),
        bounds=np.tile([0.0, 1.0], (dims, 1)),
        seed=_seed(job.rng),
        population_size=job.n_particles,
    )
    track = _Tracker(job, notify)
    while True:
        z = np.array([opt.ask() for _ in range(opt.population_size)])
        x = np.clip(lo + z * width, job.box[:, 0], job.box[:, 1])
        costs = evaluate(x)
        opt.tell(list(zip(z, costs.tolist(), strict=True)))
        status = track.record(x, costs, {"sigma": float(opt._sigma)})
        if status is not None:
            track.out.status = status
            return track.out


def run_de(
    job: Job,
    evaluate: Callable[[FloatArray], FloatArray],
    options: dict[str, Any],
    notify: Callable[[Outcome, float], bool],
) -> Outcome:
    """scipy's differential evolution over ``job.box``: a population of
    ``job.n_particles`` rows drawn uniformly from the box, ``job.iters`` generations
    counting the first (``maxiter = iters - 1``), no polishing, no tolerance stop."""
    from scipy import optimize as scipy_optimize  # optional: only when asked for

    seed = _seed(job.rng)
    gen = np.random.default_rng(seed)
    lo, width = job.box[:, 0], job.box[:, 1] - job.box[:, 0]
    init = lo + gen.random((job.n_particles, len(lo))) * width
    track = _Tracker(job, notify)
    stop: list[int] = []

    def cost(xt: FloatArray) -> FloatArray:
        x = np.ascontiguousarray(np.atleast_2d(xt.T))
        costs = evaluate(x)
        if not stop:
            status = track.record(x, costs, {})
            if status is not None:
                stop.append(status)
        return costs

    def callback(intermediate_result: Any) -> bool:
        return bool(stop)

    kwargs = {k: options[k] for k in ("mutation", "recombination", "strategy") if k in options}
    scipy_optimize.differential_evolution(
        cost,
        bounds=[tuple(b) for b in job.box.tolist()],
        vectorized=True,
        updating="deferred",
        init=init,
        maxiter=max(job.iters - 1, 0),
        tol=0.0,
        atol=0.0,
        polish=False,
        rng=np.random.default_rng(None if seed is None else seed + 1),
        callback=callback,
        **kwargs,
    )
    track.out.status = stop[0] if stop else 0
    return track.out
