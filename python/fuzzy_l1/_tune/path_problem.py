"""The cost of a population over named paths: every row becomes a gain schedule (and, with
scenario paths, a scenario), and the whole population runs as one core call.

A row is decoded into a :class:`FuzzyGain` by setting its membership parameters (through
:func:`~fuzzy_l1._tune.repair.repair`, so every row is a valid system), rule weights or
paper-family parameters, and into a scenario by setting its numbers (validated like any
scenario). The runs, one per row (or one per row and draw for robust tuning), are the
pairs of ``_core.cost_pairs``: the interpreter lock is released, the costs are
bit-identical for any thread count and each equals ``simulate`` of its row.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any, cast

import numpy as np

from .._checks import FloatArray
from .._model.fuzzy_gain import FuzzyGain, FuzzyVariable, Term
from .._model.scenario import Scenario
from .._native import _core
from .._robust.stats import aggregate
from .._robust.uncertainty import Uncertainty
from ..errors import FuzzyL1Error
from .paths import Coord
from .repair import repair

__all__ = ["INVALID_SCENARIO_COST", "PathProblem"]

#: Cost of a row whose scenario numbers give an invalid scenario (a design that fails, an
#: improper filter): finite and above every simulated cost (a diverged run costs at most
#: 2e12), so the search is pushed away without a NaN.
INVALID_SCENARIO_COST = 3e12


@dataclass(frozen=True)
class PathProblem:
    """``params (n, D) -> costs (n,)`` for the tuned numbers ``coords`` of ``gain`` (``None``:
    the fixed gain) on ``scenario``; with ``draws``, the ``aggregate`` of each row's cost over
    those scenarios (the scenario numbers are set on each draw). Picklable."""

    scenario: Scenario
    gain: FuzzyGain | None
    coords: tuple[Coord, ...]
    draws: tuple[Scenario, ...] | None = None
    aggregate: str = "mean"
    workers: int | None = None
    _applier: Uncertainty | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        paths = [c.scenario_path for c in self.coords if c.target == "scenario"]
        applier = Uncertainty(dict.fromkeys(paths, 0.0)) if paths else None
        object.__setattr__(self, "_applier", applier)

    @property
    def box(self) -> FloatArray:
        """The ``(D, 2)`` bounds, one row per tuned number."""
        return np.array([[c.low, c.high] for c in self.coords], dtype=np.float64)

    @property
    def start(self) -> FloatArray:
        """The ``(D,)`` current values (those of the given gain and scenario)."""
        return np.array([c.value for c in self.coords], dtype=np.float64)

    def _parts(
        self, x: Sequence[float] | FloatArray
    ) -> tuple[FuzzyGain | None, list[tuple[Coord, float]], bool]:
        """The row's gain before its general changes (the paper family's own parameters
        set), those changes, and whether the paper family was set."""
        gain = self.gain
        tuned = [(c, float(v)) for c, v in zip(self.coords, x, strict=True)]
        paper = [(c, v) for c, v in tuned if c.target == "paper"]
        general = [(c, v) for c, v in tuned if c.target in ("term", "weight")]
        if gain is not None and paper:
            assert gain.params is not None
            p = np.array(gain.params, dtype=np.float64)
            for c, v in paper:
                p[c.index] = v
            gain = FuzzyGain.paper(p)
        return gain, general, bool(paper)

    def decode_gain(self, x: Sequence[float] | FloatArray) -> FuzzyGain | None:
        """The gain schedule of the row ``x``: a valid system for every row of the box."""
        gain, general, paper = self._parts(x)
        if gain is None or not general:
            return gain
        terms, weights = _tuned_terms(gain, general, paper)
        variables = [
            FuzzyVariable(v.name, v.universe, tuple(Term(*t) for t in ts))
            for v, ts in zip((*gain.inputs, gain.output), terms, strict=True)
        ]
        rules = [replace(r, weight=w) for r, w in zip(gain.rules, weights, strict=True)]
        return FuzzyGain(variables[:-1], variables[-1], rules, **gain.operators)

    def _system(self, x: FloatArray, layout: list[Any]) -> Any:
        """The compiled system of the row ``x`` (the same as ``decode_gain(x).system``),
        built straight from the plain layout: the rule indices do not change from row to
        row, so they are looked up once per population (``layout``)."""
        gain, general, paper = self._parts(x)
        if gain is None or not general:
            return None if gain is None else gain.system
        terms, weights = _tuned_terms(gain, general, paper)
        specs = [
            cast(
                "_core.VariableSpec",
                {
                    "name": v.name,
                    "universe": list(v.universe),
                    "terms": [(a, b, list(p)) for a, b, p in ts],
                },
            )
            for v, ts in zip((*gain.inputs, gain.output), terms, strict=True)
        ]
        rules = [(a, c, w) for (a, c), w in zip(layout[0], weights, strict=True)]
        return _core.FuzzySystem(specs[:-1], specs[-1], rules, logic=layout[1], **gain.operators)

    def _values(self, x: Sequence[float] | FloatArray) -> dict[str, float]:
        return {
            c.scenario_path: float(v)
            for c, v in zip(self.coords, x, strict=True)
            if c.target == "scenario"
        }

    def decode_scenario(
        self, x: Sequence[float] | FloatArray, base: Scenario | None = None
    ) -> Scenario:
        """``base`` (default: the problem's scenario) with the row's scenario numbers set;
        an invalid result raises :class:`~fuzzy_l1.errors.DrawError` naming the path."""
        base = self.scenario if base is None else base
        if self._applier is None:
            return base
        return self._applier.apply(base, self._values(x))

    def _runs(self, params: FloatArray) -> tuple[list[Any], list[tuple[int, int]], list[int]]:
        """The models and the (model, row) pairs to run, and the flat indices of the
        (row, draw) entries whose scenario is invalid."""
        bases = self.draws if self.draws is not None else (self.scenario,)
        if self._applier is None:
            models = [s.model for s in bases]
            pairs = [(j, i) for i in range(len(params)) for j in range(len(bases))]
            return models, pairs, []
        models, pairs, bad = [], [], []
        for i, row in enumerate(params):
            for j, b in enumerate(bases):
                try:
                    models.append(self.decode_scenario(row, b).model)
                except FuzzyL1Error:
                    bad.append(i * len(bases) + j)
                    continue
                pairs.append((len(models) - 1, i))
        return models, pairs, bad

    def __call__(self, params: FloatArray) -> FloatArray:
        rows = np.asarray(params, dtype=np.float64)
        if self.gain is not None and any(c.target != "scenario" for c in self.coords):
            layout = _layout(self.gain)
            systems = [self._system(r, layout) for r in rows]
        else:
            systems = [None if self.gain is None else self.gain.system] * len(rows)
        models, pairs, bad = self._runs(rows)
        n_draws = 1 if self.draws is None else len(self.draws)
        flat = np.full(len(rows) * n_draws, INVALID_SCENARIO_COST)
        good = np.setdiff1d(np.arange(flat.size), bad)
        if pairs:
            flat[good] = _core.cost_pairs(models, systems, pairs, self.workers)
        costs = flat.reshape(len(rows), n_draws)
        if self.draws is None:
            return costs[:, 0]
        return aggregate(costs, self.aggregate)

    def to_dict(self) -> dict[str, Any]:
        """What identifies the problem in a checkpoint's fingerprint: the paths and their
        bounds, the gain, the scenario and the draws."""
        gain = None if self.gain is None else self.gain.description()
        return {
            "paths": [[c.path, c.low, c.high] for c in self.coords],
            "gain": gain,
            "scenario": self.scenario.to_dict(),
            "draws": None if self.draws is None else [s.to_dict() for s in self.draws],
            "aggregate": self.aggregate,
        }


def _layout(gain: FuzzyGain) -> list[Any]:
    """The core's rule layout of ``gain``: ``(antecedent indices, consequent index)`` per
    rule, and the connectives and negations."""
    labels = [[t.label for t in v.terms] for v in gain.inputs]
    out = [t.label for t in gain.output.terms]
    rules = [
        (
            [None if a is None else labels[i].index(a) for i, a in enumerate(r.antecedents)],
            out.index(r.consequent),
        )
        for r in gain.rules
    ]
    logic = [(r.connective, [bool(n) for n in r.negated]) for r in gain.rules]
    return [rules, logic]


def _tuned_terms(
    gain: FuzzyGain, tuned: list[tuple[Coord, float]], repair_output: bool
) -> tuple[list[list[tuple[str, str, tuple[float, ...]]]], list[float]]:
    """The terms of every variable (inputs, then the output) as ``(label, kind, params)``
    and the rule weights, with the tuned numbers set and every changed term repaired into
    a valid set (with ``repair_output`` every output term too: the paper family's own
    sets, which its box lets touch, e.g. a zero-width VL)."""
    variables = [*gain.inputs, gain.output]
    terms = [[(t.label, t.kind, t.params) for t in v.terms] for v in variables]
    values: dict[tuple[int, int], list[float]] = {}
    if repair_output:
        for t, term in enumerate(gain.output.terms):
            values[(len(variables) - 1, t)] = list(term.params)
    weights = [float(r.weight) for r in gain.rules]
    for c, v in tuned:
        if c.target == "weight":
            weights[c.index] = v
            continue
        vi = c.var if c.var >= 0 else len(variables) - 1
        values.setdefault((vi, c.term), list(variables[vi].terms[c.term].params))[c.index] = v
    for (vi, ti), params in values.items():
        label, kind, _ = terms[vi][ti]
        terms[vi][ti] = (label, kind, repair(kind, params, variables[vi].universe))
    return terms, weights
