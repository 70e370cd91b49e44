"""A fuzzy gain schedule as plain data (the ``[fuzzy]`` section of a scenario file):
inputs with their terms, a rule table, and output terms, either explicit or the paper's
tied 9-parameter family that the PSO tunes (docs/MODEL.md §4).

:meth:`FuzzySpec.gain` compiles it into a :class:`~fuzzy_l1.FuzzyGain`. A spec that is
exactly the paper's controller (same input terms, rules, operators and output universe)
compiles to ``FuzzyGain.paper(params)``, the core's own paper system, so costs agree
bit-for-bit with ``cost_batch``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .._checks import real_array
from .._native import _core
from ..errors import ConfigError, ShapeError
from .fuzzy_gain import FuzzyGain, FuzzyRule, FuzzyVariable, Term, table_rules
from .paper import (
    PAPER_INPUT_TERMS,
    PAPER_INPUT_UNIVERSE,
    PAPER_OPERATORS,
    PAPER_ORDER,
    PAPER_OUTPUT_UNIVERSE,
    PAPER_REFERENCE_PARAMS,
    PAPER_RULE_TABLE,
    PAPER_TERMS,
)

__all__ = ["PaperOutput", "FuzzySpec", "paper_family_triangles"]

_PAPER_PARAMS = tuple(float(v) for v in PAPER_REFERENCE_PARAMS)
# Everything but the resolution, which only matters for Gaussian output terms.
_OPERATORS = {k: v for k, v in PAPER_OPERATORS.items() if k != "resolution"}


def paper_family_triangles(params) -> np.ndarray:
    """The five output triangles (rows Z, VS, S, L, VL) of docs/MODEL.md §4 from the 9 parameters,
    without the bounds check of :func:`fuzzy_l1.paper_output_mfs`. Shape (5, 3)."""
    p = real_array(params, "fuzzy.output.params")
    if p.shape != (9,):
        raise ShapeError(f"fuzzy.output.params: expected 9 numbers, got shape {p.shape}",
                         field="fuzzy.output.params")  # fmt: skip
    return np.array(_core.paper_family_mfs([float(v) for v in p]))


@dataclass(frozen=True)
class PaperOutput:
    """The output variable of the paper family: five triangles Z, VS, S, L, VL tied
    together by the 9 parameters ``params`` (order of ``PAPER_PARAM_NAMES``)."""

    name: str = "k"
    universe: tuple = PAPER_OUTPUT_UNIVERSE
    params: tuple = _PAPER_PARAMS

    def __post_init__(self) -> None:
        universe = real_array(self.universe, "fuzzy.output.universe", 1)
        object.__setattr__(self, "universe", tuple(float(v) for v in universe))
        paper_family_triangles(self.params)  # checks the shape and the numbers
        params = real_array(self.params, "fuzzy.output.params")
        object.__setattr__(self, "params", tuple(float(v) for v in params))

    def variable(self, params=None) -> FuzzyVariable:
        tri = paper_family_triangles(self.params if params is None else params)
        terms = tuple(
            Term(lab, "triangle", tuple(row)) for lab, row in zip(PAPER_TERMS, tri, strict=True)
        )
        return FuzzyVariable(self.name, self.universe, terms)


def _paper_inputs() -> tuple[FuzzyVariable, FuzzyVariable]:
    terms = tuple(Term(lab, "triangle", t) for lab, t in PAPER_INPUT_TERMS)
    return FuzzyVariable("e", PAPER_INPUT_UNIVERSE, terms), FuzzyVariable(
        "de", PAPER_INPUT_UNIVERSE, terms
    )


@dataclass(frozen=True)
class FuzzySpec:
    """A Mamdani gain schedule on ``(e_n, ė_n)`` as data.

    ``inputs``: :class:`FuzzyVariable` objects (input 0 is ``e``, input 1 is ``ė``).
    ``output``: a :class:`FuzzyVariable` with explicit terms, or a :class:`PaperOutput`
    (tunable by the PSO). ``rules``: a table of output labels, rows over the terms of
    ``inputs[1]`` listed in ``rule_rows`` and columns over those of ``inputs[0]`` listed
    in ``rule_columns`` (both default to term order), or a sequence of
    :class:`FuzzyRule`. Operators as for :class:`FuzzyGain`.
    """

    inputs: tuple
    output: FuzzyVariable | PaperOutput
    rules: tuple
    rule_rows: tuple | None = None
    rule_columns: tuple | None = None
    and_op: str = "min"
    implication: str = "min"
    aggregation: str = "max"
    defuzzifier: str = "centroid"
    resolution: int = 1001
    _rules: tuple = field(default=(), init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "inputs", tuple(self.inputs))
        if not all(isinstance(v, FuzzyVariable) for v in self.inputs) or not self.inputs:
            raise ConfigError("fuzzy.inputs: expected FuzzyVariable objects", field="fuzzy.inputs")
        if not isinstance(self.output, (FuzzyVariable, PaperOutput)):
            raise ConfigError("fuzzy.output: expected a FuzzyVariable or a PaperOutput",
                              field="fuzzy.output")  # fmt: skip
        rules = tuple(tuple(r) if isinstance(r, list) else r for r in self.rules)
        object.__setattr__(self, "rules", rules)
        for name in ("rule_rows", "rule_columns"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, tuple(getattr(self, name)))
        object.__setattr__(self, "_rules", self._normalised_rules())
        self.gain()  # validates terms, labels and operators in the core

    @classmethod
    def paper(cls, params=None) -> FuzzySpec:
        """The paper's controller (docs/MODEL.md §3–4), its table in the printed order (VL … Z)."""
        p = _PAPER_PARAMS if params is None else _params(params)
        return cls(
            inputs=_paper_inputs(),
            output=PaperOutput(params=p),
            rules=PAPER_RULE_TABLE,
            rule_rows=PAPER_ORDER,
            rule_columns=PAPER_ORDER,
        )

    # ------------------------------------------------------------------------------------
    def _normalised_rules(self) -> tuple[FuzzyRule, ...]:
        if self.rules and all(isinstance(r, FuzzyRule) for r in self.rules):
            if self.rule_rows is not None or self.rule_columns is not None:
                raise ConfigError(
                    "fuzzy.rule_rows: only used with a rule table", field="fuzzy.rule_rows"
                )
            return self.rules
        if len(self.inputs) != 2:
            raise ConfigError(
                "fuzzy.rules: a rule table needs exactly two inputs", field="fuzzy.rules"
            )
        rows = self._order("rule_rows", self.inputs[1])
        cols = self._order("rule_columns", self.inputs[0])
        table = self.rules
        if len(table) != len(rows) or any(
            not isinstance(r, tuple) or len(r) != len(cols) for r in table
        ):
            raise ShapeError(
                f"fuzzy.rules: the table must be {len(rows)} rows ({self.inputs[1].name}) x "
                f"{len(cols)} columns ({self.inputs[0].name})",
                field="fuzzy.rules",
            )
        out_labels = self.output_labels
        for i, row in enumerate(table):
            for j, label in enumerate(row):
                if label not in out_labels:
                    raise ConfigError(
                        f"fuzzy.rules[{i}][{j}]: unknown output term {label!r}; known: "
                        f"{', '.join(out_labels)}",
                        field=f"fuzzy.rules[{i}][{j}]",
                    )
        return table_rules(table, rows, cols)

    def _order(self, name: str, var: FuzzyVariable) -> tuple[str, ...]:
        order = getattr(self, name)
        if order is None:
            return var.labels
        if sorted(order) != sorted(var.labels):
            raise ConfigError(
                f"fuzzy.{name}: {list(order)} must list each term of {var.name!r} once "
                f"({', '.join(var.labels)})",
                field=f"fuzzy.{name}",
            )
        return order

    @property
    def output_labels(self) -> tuple[str, ...]:
        if isinstance(self.output, PaperOutput):
            return PAPER_TERMS
        return self.output.labels

    @property
    def tunable(self) -> bool:
        """Whether the output is the 9-parameter family (what the PSO tunes)."""
        return isinstance(self.output, PaperOutput)

    @property
    def is_paper(self) -> bool:
        """Whether this is exactly the paper's controller up to the 9 output parameters."""
        if not self.tunable or self.output.universe != PAPER_OUTPUT_UNIVERSE:
            return False
        ops = {k: getattr(self, k) for k in _OPERATORS}
        if ops != _OPERATORS or len(self.inputs) != 2:
            return False
        ref = _paper_inputs()
        for mine, theirs in zip(self.inputs, ref, strict=True):
            if mine.universe != theirs.universe or mine.terms != theirs.terms:
                return False
        return sorted(map(_rule_key, self._rules)) == _PAPER_RULE_KEYS

    def with_params(self, params) -> FuzzySpec:
        """The same spec with other output parameters (tunable specs only)."""
        if not self.tunable:
            raise ConfigError(
                "fuzzy.output: explicit terms have no parameters to set", field="fuzzy.output"
            )
        return replace(self, output=replace(self.output, params=_params(params)))

    def gain(self, params=None) -> FuzzyGain:
        """The compiled :class:`FuzzyGain` (with output parameters ``params`` if given)."""
        if self.tunable:
            p = self.output.params if params is None else params
            if self.is_paper:
                try:
                    return FuzzyGain.paper(real_array(p, "fuzzy.output.params"))
                except ConfigError:
                    pass  # outside the paper box: the general engine decides
            output = self.output.variable(p)
        else:
            output = self.output
        return FuzzyGain(
            self.inputs,
            output,
            list(self._rules),
            and_op=self.and_op,
            implication=self.implication,
            aggregation=self.aggregation,
            defuzzifier=self.defuzzifier,
            resolution=self.resolution,
        )


def _params(params: Any) -> tuple[float, ...]:
    """Output parameters as floats (real numbers only, one dimension)."""
    return tuple(float(v) for v in real_array(params, "fuzzy.output.params", 1))


def _rule_key(r: FuzzyRule):
    return (tuple(r.antecedents), r.consequent, float(r.weight))


#: The paper's rules as sorted keys: (e label, de label) → output, weight 1.
_PAPER_RULE_KEYS = sorted(map(_rule_key, table_rules(PAPER_RULE_TABLE, PAPER_ORDER, PAPER_ORDER)))
