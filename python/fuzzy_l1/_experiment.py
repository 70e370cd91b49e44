"""One file = one experiment: a :class:`~fuzzy_l1.Scenario`, optionally the fuzzy gain
schedule (``[fuzzy]``) and the PSO settings (``[pso]``), read from and written to TOML.

>>> exp = fuzzy_l1.load_experiment("my_plant.toml")
>>> scenario, gain, pso = exp                       # gain: FuzzyGain or None
>>> res = fuzzy_l1.simulate(scenario, gain)
>>> tuned = exp.optimize(iters=20)                  # PSO over [pso].bounds
>>> exp.with_params(tuned.x).to_toml("tuned.toml")

Every error names the file and the key (docs/SCENARIO_FILES.md lists them all).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Iterable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, check_bounds
from ._io.experiment_file import parts_from_text, read_parts, to_table, write_parts
from ._model.fuzzy_gain import FuzzyGain
from ._model.fuzzy_spec import FuzzySpec
from ._model.paper import PAPER_BOUNDS
from ._model.pso_settings import PsoSettings
from ._model.scenario import Scenario
from ._native import _core
from ._simulation import SCHEDULE_INPUTS
from ._tune.optimize import optimize
from ._tune.result import OptimizeResult
from .errors import ConfigError, ShapeError

__all__ = ["PsoSettings", "Experiment", "load_experiment"]

#: A row whose fuzzy system cannot be built costs as much as the earliest divergence.
BUILD_FAILURE_COST = 2e12


class SpecCost:
    """Costs of the rows of output-MF parameters for a general (non-paper) fuzzy spec:
    each row builds its :class:`FuzzyGain` and runs the core on a thread (the core
    releases the interpreter lock, so threads run in parallel). Picklable."""

    def __init__(self, scenario: Scenario, spec: FuzzySpec, workers: int | None = None) -> None:
        if len(spec.inputs) != SCHEDULE_INPUTS:
            raise ShapeError(
                f"fuzzy.inputs: the gain schedule feeds {SCHEDULE_INPUTS} inputs (e_n, de_n), "
                f"the [fuzzy] system has {len(spec.inputs)}",
                field="fuzzy.inputs",
            )
        self.scenario, self.spec, self.workers = scenario, spec, workers

    def _one(self, row: FloatArray) -> float:
        try:
            gain = self.spec.gain(row)
        except ConfigError:
            return BUILD_FAILURE_COST
        return float(_core.cost(self.scenario.model, gain.system))

    def __call__(self, rows: ArrayLike) -> FloatArray:
        """Costs ``(N,)`` of the parameter rows ``rows`` ``(N, 9)``; a row whose fuzzy
        system cannot be built costs :data:`BUILD_FAILURE_COST`."""
        workers = self.workers or os.cpu_count() or 1
        with ThreadPoolExecutor(max_workers=workers) as pool:
            return np.fromiter(pool.map(self._one, np.asarray(rows)), dtype=float)


@dataclass(frozen=True)
class Experiment:
    """A scenario with its optional fuzzy schedule and PSO settings. Iterates as
    ``(scenario, gain, pso)`` with ``gain`` the compiled :class:`FuzzyGain` or ``None``."""

    scenario: Scenario
    fuzzy: FuzzySpec | None = None
    pso: PsoSettings | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.scenario, Scenario):
            raise ConfigError("scenario: expected a Scenario", field="scenario")
        if self.fuzzy is not None and not isinstance(self.fuzzy, FuzzySpec):
            raise ConfigError("fuzzy: expected a FuzzySpec", field="fuzzy")
        if self.pso is not None and not isinstance(self.pso, PsoSettings):
            raise ConfigError("pso: expected PsoSettings", field="pso")

    @property
    def gain(self) -> FuzzyGain | None:
        """The compiled fuzzy gain of ``[fuzzy]``, or ``None`` (fixed gain)."""
        return None if self.fuzzy is None else self.fuzzy.gain()

    def __iter__(self) -> Iterator[Scenario | FuzzyGain | PsoSettings | None]:
        """``scenario, gain, pso = experiment``."""
        return iter((self.scenario, self.gain, self.pso))

    # ------------------------------------------------------------------------------ I/O
    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Experiment:
        """Reads an experiment file (errors name the file and the key)."""
        return cls(*read_parts(path))

    @classmethod
    def from_toml_text(
        cls, text: str, *, base: str | os.PathLike[str] = ".", name: str = "<text>"
    ) -> Experiment:
        """Reads an experiment from TOML text (``base`` resolves relative CSV paths;
        ``name`` stands for the file in error messages)."""
        return cls(*parts_from_text(text, base, name))

    def to_table(self) -> dict[str, Any]:
        """The document (nested dicts) written by :meth:`to_toml`."""
        return to_table(self.scenario, self.fuzzy, self.pso)

    def to_toml(self, path: str | os.PathLike[str] | None = None) -> str:
        """The TOML text; written to ``path`` when given. Reading it back gives an equal
        experiment."""
        return write_parts(self.scenario, self.fuzzy, self.pso, path)

    # ------------------------------------------------------------------------ actions
    def with_params(self, params: Iterable[float]) -> Experiment:
        """The experiment with the 9 tuned output-MF parameters ``params`` (1/s) in
        ``[fuzzy]`` (the paper's controller if there was none)."""
        spec = self.fuzzy if self.fuzzy is not None else FuzzySpec.paper()
        return dataclasses.replace(self, fuzzy=spec.with_params(params))

    def optimize(self, **overrides: Any) -> OptimizeResult:
        """Tunes the 9 output-MF parameters with :func:`fuzzy_l1.optimize`, using
        ``[pso]`` (defaults where absent) with ``overrides`` on top. The paper's
        controller within ``PAPER_BOUNDS`` runs on the parallel core batch; any other
        ``[fuzzy]`` system is evaluated row by row on threads (:class:`SpecCost`)."""
        spec = self.fuzzy if self.fuzzy is not None else FuzzySpec.paper()
        if not spec.tunable:
            raise ConfigError(
                "fuzzy.output: the PSO tunes the 9-parameter family; this [fuzzy] section "
                'gives explicit output terms (use family = "paper")',
                field="fuzzy.output",
            )
        kw = (self.pso or PsoSettings()).kwargs()
        kw.update(overrides)
        box = check_bounds(kw["bounds"])
        if box.shape != PAPER_BOUNDS.shape:
            raise ShapeError(
                f"bounds: the tuned output family has 9 parameters, got {box.shape[0]} rows",
                field="bounds",
            )
        inside = bool(np.all(box[:, 0] >= PAPER_BOUNDS[:, 0])) and bool(
            np.all(box[:, 1] <= PAPER_BOUNDS[:, 1])
        )
        if spec.is_paper and inside:
            return optimize(self.scenario, **kw)
        workers = kw.pop("workers", None)
        return optimize(self.scenario, objective=SpecCost(self.scenario, spec, workers), **kw)


def load_experiment(path: str | os.PathLike[str]) -> Experiment:
    """Reads an experiment file; ``scenario, gain, pso = load_experiment(path)``."""
    return Experiment.from_toml(path)
