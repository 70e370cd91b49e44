"""``monte_carlo``: one scenario and gain over many draws of an uncertainty, evaluated by the
core's many-model batch (one model per draw, all threads, the interpreter lock released).

The draws come from one generator in a fixed order and every run is independent, so the
result is bit-identical for any ``workers``, chunking or executor.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from numbers import Integral
from typing import Any, Literal

import numpy as np

from .._checks import check_int
from .._limits import MAX_WORKERS
from .._model.fuzzy_gain import FuzzyGain
from .._model.scenario import Scenario
from .._native import _core
from .._simulation import resolve_gain
from ..errors import ConfigError, ShapeError
from .result import MonteCarloResult, _param_array
from .uncertainty import Draws, Uncertainty

__all__ = ["evaluate_draws", "monte_carlo", "rng_of"]

#: Points of the coarse grid of kept trajectories (about; every ``stride``-th sample).
GRID_POINTS = 200
#: Draws per core call when no executor is given (only the progress bar sees it).
LOCAL_CHUNK = 128


def rng_of(rng: Any) -> tuple[np.random.Generator, int | None]:
    """A generator from an int seed, a Generator (used as is) or None; and the int seed."""
    if isinstance(rng, bool) or not (
        rng is None or isinstance(rng, (Integral, np.random.Generator))
    ):
        raise ConfigError("rng must be an int seed, a numpy Generator or None", "rng")
    if isinstance(rng, np.random.Generator):
        return rng, None
    seed = None if rng is None else int(rng)
    return np.random.default_rng(seed), seed


def _gain_system(gain: Any, scenario: Scenario) -> FuzzyGain | None:
    """The gain as :func:`~fuzzy_l1.simulate` takes it, checked against the plant."""
    g = resolve_gain(gain)
    if g is not None and len(g.inputs) != 2:
        raise ConfigError(
            f"gain: the fuzzy gain has {len(g.inputs)} inputs, the loop gives 2", "gain"
        )
    return g


def evaluate_draws(
    scenarios: Sequence[Scenario], gain: FuzzyGain | None, stride: int | None, workers: int | None
) -> dict[str, Any]:
    """The core's runs of ``scenarios`` (module level, so executors can pickle it)."""
    system = None if gain is None else gain.system
    return dict(_core.simulate_models([s.model for s in scenarios], system, stride, workers))


def _join(parts: list[dict[str, Any]]) -> dict[str, Any]:
    """Chunk outputs in order → one output (trajectories padded to the widest chunk)."""
    out: dict[str, Any] = {
        k: np.concatenate([p[k] for p in parts]) for k in ("cost", "diverged", "t_diverged")
    }
    out["metrics"] = {
        k: np.concatenate([p["metrics"][k] for p in parts]) for k in parts[0]["metrics"]
    }
    if "y" in parts[0]:
        width = max(p["y"].shape[1] for p in parts)
        for k in ("t", "y", "u"):
            padded = [
                np.pad(p[k], ((0, 0), (0, width - p[k].shape[1])), constant_values=np.nan)
                for p in parts
            ]
            out[k] = np.concatenate(padded)
    return out


def _run(
    draws: Draws,
    gain: FuzzyGain | None,
    stride: int | None,
    workers: int | None,
    executor: Any,
    chunk_size: int | None,
    progress: bool,
) -> dict[str, Any]:
    """All draws, in chunks: locally one after the other, or as tasks of ``executor``."""
    from tqdm import tqdm  # type: ignore[import-untyped]

    sc = draws.scenarios
    step = chunk_size or (len(sc) if executor is not None else LOCAL_CHUNK)
    chunks = [sc[i : i + step] for i in range(0, len(sc), step)]
    bar = tqdm(
        total=len(sc), desc="Monte Carlo", unit="draw", file=sys.stderr, disable=not progress
    )
    parts: list[dict[str, Any]] = []
    try:
        if executor is None:
            for c in chunks:
                parts.append(evaluate_draws(c, gain, stride, workers))
                bar.update(len(c))
        else:
            futures = [executor.submit(evaluate_draws, c, gain, stride, workers) for c in chunks]
            try:
                for f, c in zip(futures, chunks, strict=True):
                    parts.append(f.result())
                    bar.update(len(c))
            except BaseException:
                for f in futures:
                    f.cancel()
                raise
    finally:
        bar.close()
    return _join(parts)


def _check_args(scenario: Any, uncertainty: Any, keep: str, executor: Any, workers: Any) -> None:
    if not isinstance(scenario, Scenario):
        raise ConfigError(
            f"scenario: expected a Scenario, got {type(scenario).__name__}", "scenario"
        )
    if not isinstance(uncertainty, Uncertainty):
        raise ConfigError("uncertainty: expected an Uncertainty", "uncertainty")
    if keep not in ("metrics", "trajectories"):
        raise ConfigError(f"keep: {keep!r} is not 'metrics' or 'trajectories'", "keep")
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ConfigError("executor must have a submit(fn, *args) method", "executor")
    if workers is not None:
        check_int(workers, "workers", 1, MAX_WORKERS)


def monte_carlo(
    scenario: Scenario,
    gain: Any = None,
    uncertainty: Uncertainty | None = None,
    *,
    n: int = 1000,
    rng: int | np.random.Generator | None = None,
    workers: int | None = None,
    executor: Any = None,
    chunk_size: int | None = None,
    progress: bool = False,
    keep: Literal["metrics", "trajectories"] = "metrics",
    on_invalid: Literal["raise", "resample"] = "raise",
    draws: Draws | None = None,
) -> MonteCarloResult:
    """Runs ``scenario`` under ``gain`` on ``n`` scenarios drawn from ``uncertainty``.

    ``gain``: ``None`` (fixed ``k``), a :class:`~fuzzy_l1.FuzzyGain` or 9 paper output-MF
    parameters, as for :func:`~fuzzy_l1.simulate`. ``rng``: int seed (the same seed gives
    the same draws, so two gains compared with the same seed meet the same plants),
    Generator or ``None``. ``workers``: threads per core call (``None``: all cores).
    ``executor``: anything with ``submit(fn, *args)`` (``concurrent.futures``,
    ``dask.distributed.Client``): the draws are sent in chunks of ``chunk_size`` (default
    all at once) and reassembled in order. ``keep="trajectories"`` also keeps ``t``, ``y``,
    ``u`` on a grid of about 200 points. ``on_invalid``: an invalid draw raises
    :class:`~fuzzy_l1.errors.DrawError` naming the path (``"raise"``) or is drawn again
    and counted (``"resample"``). ``draws``: evaluate these scenarios instead of drawing.

    Returns a :class:`~fuzzy_l1.MonteCarloResult`; bit-identical for any ``workers``,
    ``chunk_size`` or executor. Ctrl-C stops within a second (``KeyboardInterrupt``).
    """
    if uncertainty is None:
        raise ConfigError("uncertainty: required (an Uncertainty)", "uncertainty")
    _check_args(scenario, uncertainty, keep, executor, workers)
    count = check_int(n, "n", 1)
    if chunk_size is not None:
        check_int(chunk_size, "chunk_size", 1)
    g = _gain_system(gain, scenario)
    gen, seed = rng_of(rng)
    if draws is None:
        draws = uncertainty.sample(scenario, count, gen, on_invalid)
    elif len(draws.scenarios) != count:
        raise ShapeError(f"draws: {len(draws.scenarios)} scenarios for n = {count}", "draws")
    stride = max(1, scenario.n_samples // GRID_POINTS) if keep == "trajectories" else None
    raw = _run(draws, g, stride, workers, executor, chunk_size, progress)
    label = "fuzzy" if g is not None else f"fixed k = {scenario.schedule.k_fixed:g}"
    return MonteCarloResult(
        params={p: _param_array(v) for p, v in draws.values.items()},
        cost=raw["cost"],
        metrics=raw["metrics"],
        diverged=raw["diverged"],
        t_diverged=raw["t_diverged"],
        label=label,
        scenario_name=scenario.name,
        seed=seed,
        resampled=draws.resampled,
        t=raw.get("t"),
        y=raw.get("y"),
        u=raw.get("u"),
        info={"uncertainty": uncertainty.to_dict(), "keep": keep},
    )
