"""A fuzzy gain schedule as plain data (the ``[fuzzy]`` section of a scenario file):
inputs with their terms, a rule table, and output terms, either explicit or the paper's
tied 9-parameter family that the PSO tunes (docs/MODEL.md §4).

:meth:`FuzzySpec.gain` compiles it into a :class:`~fuzzy_l1.FuzzyGain`. A spec that is
exactly the paper's controller (same input terms, rules, operators and output universe)
compiles to ``FuzzyGain.paper(params)``, the core's own paper system, so costs agree
bit-for-bit with ``cost_batch``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, check_int, real_array
from .._native import _core
from ..errors import ConfigError, OutOfRangeError, ShapeError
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


def paper_family_triangles(params: ArrayLike) -> FloatArray:
    """The five output triangles ``[l, c, h]`` (rows Z, VS, S, L, VL; 1/s) of docs/MODEL.md §4
    from the 9 parameters ``params`` (shape (9,)), without the bounds check of
    :func:`fuzzy_l1.paper_output_mfs`. Shape (5, 3)."""
    p = real_array(params, "fuzzy.output.params")
    if p.shape != (9,):
        raise ShapeError(f"fuzzy.output.params: expected 9 numbers, got shape {p.shape}",
                         field="fuzzy.output.params")  # fmt: skip
    return np.array(_core.paper_family_mfs([float(v) for v in p]), dtype=np.float64)


@dataclass(frozen=True)
class PaperOutput:
    """The output variable of the paper family: five triangles Z, VS, S, L, VL tied
    together by the 9 parameters ``params`` (order of ``PAPER_PARAM_NAMES``)."""

    name: str = "k"
    universe: tuple[float, float] = PAPER_OUTPUT_UNIVERSE
    params: tuple[float, ...] = _PAPER_PARAMS

    def __post_init__(self) -> None:
        universe = real_array(self.universe, "fuzzy.output.universe", 1)
        object.__setattr__(self, "universe", tuple(float(v) for v in universe))
        paper_family_triangles(self.params)  # checks the shape and the numbers
        params = real_array(self.params, "fuzzy.output.params")
        object.__setattr__(self, "params", tuple(float(v) for v in params))

    def variable(self, params: ArrayLike | None = None) -> FuzzyVariable:
        """The output :class:`FuzzyVariable` of the five triangles (1/s) for the 9
        parameters ``params`` (shape (9,); default: ``self.params``)."""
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

    inputs: tuple[FuzzyVariable, ...]
    output: FuzzyVariable | PaperOutput
    rules: tuple[tuple[str, ...], ...] | tuple[FuzzyRule, ...]
    rule_rows: tuple[str, ...] | None = None
    rule_columns: tuple[str, ...] | None = None
    and_op: str = "min"
    implication: str = "min"
    aggregation: str = "max"
    defuzzifier: str = "centroid"
    resolution: int = 1001
    _rules: tuple[FuzzyRule, ...] = field(default=(), init=False, repr=False, compare=False)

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
        self._check_resolution()
        self.gain()  # validates terms, labels and operators in the core

    def _check_resolution(self) -> None:
        """Every key is used or refused: the paper family's triangles are integrated
        exactly, so its resolution is the paper's own and no other value is taken."""
        check_int(self.resolution, "fuzzy.resolution", 2)
        fixed = PAPER_OPERATORS["resolution"]
        if isinstance(self.output, PaperOutput) and self.resolution != fixed:
            raise OutOfRangeError(
                f"fuzzy.resolution: {self.resolution} is not used by the paper family (its "
                f"triangles are integrated exactly); leave it out or give {fixed}",
                field="fuzzy.resolution",
            )

    @classmethod
    def paper(cls, params: Iterable[float] | None = None) -> FuzzySpec:
        """The paper's controller (docs/MODEL.md §3–4), its table in the printed order (VL … Z),
        with the 9 output parameters ``params`` (shape (9,), 1/s; default: the
        hand-picked set)."""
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
        listed = tuple(r for r in self.rules if isinstance(r, FuzzyRule))
        if self.rules and len(listed) == len(self.rules):
            if self.rule_rows is not None or self.rule_columns is not None:
                raise ConfigError(
                    "fuzzy.rule_rows: only used with a rule table", field="fuzzy.rule_rows"
                )
            return listed
        if len(self.inputs) != 2:
            raise ConfigError(
                "fuzzy.rules: a rule table needs exactly two inputs", field="fuzzy.rules"
            )
        rows = self._order("rule_rows", self.inputs[1])
        cols = self._order("rule_columns", self.inputs[0])
        table = tuple(r for r in self.rules if isinstance(r, tuple))
        if (
            len(table) != len(self.rules)
            or len(table) != len(rows)
            or any(len(r) != len(cols) for r in table)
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
        order: tuple[str, ...] | None = getattr(self, name)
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
        """The labels of the output terms."""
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

    def with_params(self, params: Iterable[float]) -> FuzzySpec:
        """The same spec with the 9 output parameters ``params`` (1/s; tunable specs only)."""
        out = self.output
        if not isinstance(out, PaperOutput):
            raise ConfigError(
                "fuzzy.output: explicit terms have no parameters to set", field="fuzzy.output"
            )
        return replace(self, output=replace(out, params=_params(params)))

    def gain(self, params: ArrayLike | None = None) -> FuzzyGain:
        """The compiled :class:`FuzzyGain`; for a tunable spec with the 9 output parameters
        ``params`` (shape (9,), 1/s) when given (explicit output terms ignore them)."""
        out = self.output
        output: FuzzyVariable
        if isinstance(out, PaperOutput):
            p = out.params if params is None else params
            if self.is_paper:
                try:
                    return FuzzyGain.paper(real_array(p, "fuzzy.output.params"))
                except ConfigError:
                    pass  # outside the paper box: the general engine decides
            output = out.variable(p)
        else:
            output = out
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


def _rule_key(r: FuzzyRule) -> tuple[tuple[str | None, ...], str, float]:
    return (tuple(r.antecedents), r.consequent, float(r.weight))


#: The paper's rules as sorted keys: (e label, de label) → output, weight 1.
_PAPER_RULE_KEYS = sorted(map(_rule_key, table_rules(PAPER_RULE_TABLE, PAPER_ORDER, PAPER_ORDER)))
