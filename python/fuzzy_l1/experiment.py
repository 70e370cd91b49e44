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
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ConfigError, FuzzyL1Error, ScenarioFileError
from .fuzzy_spec import FuzzySpec
from .pso import check_bounds, check_int, check_real
from .scenario import Scenario
from .scenario_file import scenario_from_table, scenario_to_table, with_file
from .spec_tables import SECTION_NOTES, fuzzy_from_table, fuzzy_to_table
from .toml_io import Table, dumps, read

__all__ = ["PsoSettings", "Experiment", "load_experiment"]

HEADER = (
    "fuzzy_l1 experiment (format 1): plant, L1 controller, gain schedule, reference,\n"
    "horizon, integrator, objective; optional [fuzzy] and [pso]. Units: s, rad/s.\n"
    "Every key is described in docs/SCENARIO_FILES.md."
)

#: A row whose fuzzy system cannot be built costs as much as the earliest divergence.
BUILD_FAILURE_COST = 2e12


@dataclass(frozen=True)
class PsoSettings:
    """PSO settings of an experiment (``[pso]``), the keyword arguments of
    :func:`fuzzy_l1.optimize`. ``bounds``: ``(9, 2)`` box of the output-MF parameters
    (``None``: ``PAPER_BOUNDS``); ``seed``: int or ``None`` (fresh entropy; ``"random"``
    in a file)."""

    n_particles: int = 150
    iters: int = 100
    seed: int | None = 0
    bounds: tuple | None = None
    w0: float = 1.0
    inertia_decay: float = 0.99
    c1: float = 2.0
    c2: float = 2.0
    vmax_divisor: float = 10.0

    def __post_init__(self) -> None:
        check_int(self.n_particles, "pso.n_particles", 2)
        check_int(self.iters, "pso.iters", 1)
        if self.seed is not None:
            check_int(self.seed, "pso.seed", 0)
        if self.bounds is not None:
            arr = check_bounds(self.bounds, "pso.bounds")
            if arr.shape != (9, 2):
                raise ConfigError(
                    f"pso.bounds: the tuned output family has 9 parameters, got {arr.shape[0]} rows",
                    field="pso.bounds",
                )
            object.__setattr__(self, "bounds", tuple(tuple(float(v) for v in r) for r in arr))
        for name, low, high, open_ in (
            ("w0", 0.0, None, False),
            ("inertia_decay", 0.0, 1.0, True),
            ("c1", 0.0, None, False),
            ("c2", 0.0, None, False),
            ("vmax_divisor", 0.0, None, True),
        ):
            v = check_real(getattr(self, name), f"pso.{name}", low=low, high=high, low_open=open_)
            object.__setattr__(self, name, v)

    def box(self) -> np.ndarray:
        from .presets import PAPER_BOUNDS

        return np.array(self.bounds if self.bounds is not None else PAPER_BOUNDS, dtype=float)

    def kwargs(self) -> dict[str, Any]:
        """Keyword arguments for :func:`fuzzy_l1.optimize`."""
        return {
            "n_particles": self.n_particles,
            "iters": self.iters,
            "rng": self.seed,
            "bounds": self.box(),
            "w0": self.w0,
            "inertia_decay": self.inertia_decay,
            "c1": self.c1,
            "c2": self.c2,
            "vmax_divisor": self.vmax_divisor,
        }


class SpecCost:
    """Costs of the rows of output-MF parameters for a general (non-paper) fuzzy spec:
    each row builds its :class:`FuzzyGain` and runs the core on a thread (the core
    releases the interpreter lock, so threads run in parallel). Picklable."""

    def __init__(self, scenario: Scenario, spec: FuzzySpec, workers: int | None = None):
        self.scenario, self.spec, self.workers = scenario, spec, workers

    def _one(self, row: np.ndarray) -> float:
        from . import _core

        try:
            gain = self.spec.gain(row)
        except ConfigError:
            return BUILD_FAILURE_COST
        return float(_core.cost(self.scenario.model, gain.system))

    def __call__(self, rows: np.ndarray) -> np.ndarray:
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
    def gain(self):
        """The compiled fuzzy gain of ``[fuzzy]``, or ``None`` (fixed gain)."""
        return None if self.fuzzy is None else self.fuzzy.gain()

    def __iter__(self):
        return iter((self.scenario, self.gain, self.pso))

    # ------------------------------------------------------------------------------ I/O
    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Experiment:
        """Reads an experiment file (errors name the file and the key)."""
        p = str(path)
        return _from_doc(read(p), p, Path(p).resolve().parent)

    @classmethod
    def from_toml_text(cls, text: str, *, base: str | os.PathLike[str] = ".", name="<text>"):
        """Reads an experiment from TOML text (``base`` resolves relative CSV paths)."""
        import tomllib

        try:
            doc = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ScenarioFileError(f"{name}: invalid TOML: {exc}", path=name) from None
        return _from_doc(doc, name, Path(base))

    def to_table(self) -> dict:
        doc = scenario_to_table(self.scenario)
        if self.fuzzy is not None:
            doc["fuzzy"] = fuzzy_to_table(self.fuzzy)
        if self.pso is not None:
            doc["pso"] = _pso_table(self.pso)
        return doc

    def to_toml(self, path: str | os.PathLike[str] | None = None) -> str:
        """The TOML text; written to ``path`` when given. Reading it back gives an equal
        experiment."""
        text = dumps(self.to_table(), header=HEADER, comments=SECTION_NOTES)
        if path is not None:
            Path(path).write_text(text, encoding="utf-8")
        return text

    # ------------------------------------------------------------------------ actions
    def with_params(self, params) -> Experiment:
        """The experiment with the tuned output-MF parameters ``params`` in ``[fuzzy]``
        (the paper's controller if there was none)."""
        spec = self.fuzzy if self.fuzzy is not None else FuzzySpec.paper()
        return dataclasses.replace(self, fuzzy=spec.with_params(params))

    def optimize(self, **overrides):
        """Tunes the 9 output-MF parameters with :func:`fuzzy_l1.optimize`, using
        ``[pso]`` (defaults where absent) with ``overrides`` on top. The paper's
        controller within ``PAPER_BOUNDS`` runs on the parallel core batch; any other
        ``[fuzzy]`` system is evaluated row by row on threads (:class:`SpecCost`)."""
        from .optimize import optimize
        from .presets import PAPER_BOUNDS

        spec = self.fuzzy if self.fuzzy is not None else FuzzySpec.paper()
        if not spec.tunable:
            raise ConfigError(
                "fuzzy.output: the PSO tunes the 9-parameter family; this [fuzzy] section "
                'gives explicit output terms (use family = "paper")',
                field="fuzzy.output",
            )
        kw = (self.pso or PsoSettings()).kwargs()
        kw.update(overrides)
        box = np.asarray(kw["bounds"], dtype=float)
        inside = np.all(box[:, 0] >= PAPER_BOUNDS[:, 0]) and np.all(box[:, 1] <= PAPER_BOUNDS[:, 1])
        if spec.is_paper and inside:
            return optimize(self.scenario, **kw)
        workers = kw.pop("workers", None)
        return optimize(self.scenario, objective=SpecCost(self.scenario, spec, workers), **kw)


def _pso_table(p: PsoSettings) -> dict:
    d = dataclasses.asdict(p)
    if p.seed is None:
        d["seed"] = "random"  # TOML has no null; a missing seed means 0
    if p.bounds is None:
        del d["bounds"]
    else:
        d["bounds"] = [list(r) for r in p.bounds]
    return d


def _pso(t: Table) -> PsoSettings:
    t.check(tuple(f.name for f in dataclasses.fields(PsoSettings)))
    kw = dict(t.data)
    if isinstance(kw.get("seed"), str):
        if kw["seed"] != "random":
            t.error("seed", f'expected an integer >= 0 or "random", got {kw["seed"]!r}')
        kw["seed"] = None
    return PsoSettings(**kw)


def _from_doc(doc: dict, path: str, base: Path) -> Experiment:
    try:
        top = Table(doc, "", path)
        scenario = scenario_from_table(top, base, extra_sections=("fuzzy", "pso"))
        fuzzy = fuzzy_from_table(top.sub("fuzzy")) if top.has("fuzzy") else None
        pso = _pso(top.sub("pso")) if top.has("pso") else None
        return Experiment(scenario, fuzzy, pso)
    except FuzzyL1Error as exc:
        raise with_file(exc, path) from None
    except (TypeError, ValueError, KeyError, AttributeError) as exc:
        # Defensive: a value of a shape no check anticipated still names the file.
        raise ScenarioFileError(f"{path}: cannot read the experiment: {exc}", path=path) from None


def load_experiment(path: str | os.PathLike[str]) -> Experiment:
    """Reads an experiment file; ``scenario, gain, pso = load_experiment(path)``."""
    return Experiment.from_toml(path)
