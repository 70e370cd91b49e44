"""Fuzzy gain schedules: a friendly description of a Mamdani system, compiled once into
the Rust engine (exact centroid for piecewise-linear sets)."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, check_int, number, real_array
from .._interop import read_fis, read_fll, write_fis, write_fll
from .._interop._describe import PARAM_COUNT, Description
from .._interop.convert import compile_from_file, gain_description, gain_from_description
from .._limits import MAX_EVAL_POINTS, MAX_SURFACE_N
from .._native import _core
from ..errors import ConfigError, OutOfRangeError, ShapeError
from .paper import (
    PAPER_INPUT_TERMS,
    PAPER_INPUT_UNIVERSE,
    PAPER_OPERATORS,
    PAPER_ORDER,
    PAPER_OUTPUT_UNIVERSE,
    PAPER_REFERENCE_PARAMS,
    PAPER_RULE_TABLE,
    PAPER_TERMS,
    paper_output_mfs,
)

__all__ = ["Term", "FuzzyVariable", "FuzzyRule", "FuzzyGain", "table_rules"]

#: Parameters per term kind: the one table, kept with the file codecs below this layer; the
#: kinds are the core's (a test checks the two agree).
_PARAMS = PARAM_COUNT
TERM_KINDS: tuple[str, ...] = tuple(_core.KINDS["term"])


@dataclass(frozen=True)
class Term:
    """A linguistic term: ``kind`` in triangle ``(l, c, h)``, trapezoid ``(a, b, c, d)``,
    gaussian ``(mean, sigma)``, or one of MATLAB's ``gauss2mf``, ``gbellmf``, ``sigmf``,
    ``dsigmf``, ``psigmf``, ``smf``, ``zmf``, ``pimf``, ``constant`` with MATLAB's
    parameters (see docs/INTEROP.md)."""

    label: str
    kind: str
    params: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.kind not in TERM_KINDS:
            raise ConfigError(
                f"term {self.label!r}: kind {self.kind!r} is not one of {', '.join(TERM_KINDS)}",
                field=f"fuzzy.{self.label}",
            )
        field = f"fuzzy.{self.label}"
        params = tuple(float(v) for v in np.ravel(real_array(self.params, field)))
        if len(params) != _PARAMS[self.kind]:
            raise ShapeError(
                f"term {self.label!r}: a {self.kind} needs {_PARAMS[self.kind]} parameters, "
                f"got {len(params)}",
                field=f"fuzzy.{self.label}",
            )
        object.__setattr__(self, "params", params)


@dataclass(frozen=True)
class FuzzyVariable:
    """A linguistic variable on ``universe = (lo, hi)`` with its terms."""

    name: str
    universe: tuple[float, float]
    terms: tuple[Term, ...]

    def __post_init__(self) -> None:
        # Numbers only; the core checks there are two, ordered (naming the input).
        universe = real_array(self.universe, f"{self.name}.universe", 1)
        object.__setattr__(self, "universe", tuple(float(v) for v in universe))
        object.__setattr__(self, "terms", tuple(self.terms))
        if not all(isinstance(t, Term) for t in self.terms):
            raise ConfigError(f"{self.name}.terms: expected Term objects", field=self.name)

    @property
    def labels(self) -> tuple[str, ...]:
        return tuple(t.label for t in self.terms)

    def index(self, label: str, field: str) -> int:
        try:
            return self.labels.index(label)
        except ValueError:
            raise ConfigError(
                f"{field}: unknown term {label!r} of {self.name!r}; known: "
                f"{', '.join(self.labels)}",
                field=field,
            ) from None

    def to_core(self) -> _core.VariableSpec:
        """The plain layout the core reads (term kinds are checked by :class:`Term`)."""
        spec = {
            "name": self.name,
            "universe": list(self.universe),
            "terms": [(t.label, t.kind, list(t.params)) for t in self.terms],
        }
        return cast("_core.VariableSpec", spec)


@dataclass(frozen=True)
class FuzzyRule:
    """``IF inputs[i] IS antecedents[i] AND … THEN output IS consequent`` (weight in
    [0, 1]); an antecedent ``None`` means "don't care". ``connective`` "or" joins the
    antecedents with the OR operator instead; ``negated[i]`` true reads input ``i``'s
    term as ``NOT term`` (empty: none negated)."""

    antecedents: tuple[str | None, ...]
    consequent: str
    weight: float = 1.0
    connective: str = "and"
    negated: tuple[bool, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "weight", number(self.weight, "fuzzy.rules.weight"))


def table_rules(
    table: Iterable[Iterable[str]], rows: Sequence[str], cols: Sequence[str]
) -> tuple[FuzzyRule, ...]:
    """The rules of a two-input table of output labels: ``table[i][j]`` is the output for
    ``inputs[1]`` = ``rows[i]`` and ``inputs[0]`` = ``cols[j]`` (no checks: callers check
    the shape and the labels with errors in their own terms)."""
    return tuple(
        FuzzyRule((cols[j], rows[i]), str(label))
        for i, row in enumerate(table)
        for j, label in enumerate(row)
    )


class FuzzyGain:
    """A Mamdani fuzzy system whose crisp output is the L1 filter gain ``k``.

    ``rules`` is a list of :class:`FuzzyRule`, or for two inputs a table of output labels
    whose rows range over the terms of ``inputs[1]`` and columns over ``inputs[0]``, in
    the order of their ``terms`` (the paper prints its table this way: rows Δe, columns e).
    Operators: ``and_op`` min | product, ``or_op`` max | probor, ``implication``
    min | product, ``aggregation`` max | bounded_sum (alias sum) | unbounded_sum | probor,
    ``defuzzifier`` centroid | bisector | mom | som | lom | weighted_average.
    ``resolution``: sample points used only for output sets that are not piecewise linear.

    ``to_fis`` / ``from_fis`` and ``to_fll`` / ``from_fll`` write and read the system as a
    MATLAB/Octave or fuzzylite file (docs/INTEROP.md).
    """

    def __init__(
        self,
        inputs: Sequence[FuzzyVariable],
        output: FuzzyVariable,
        rules: Iterable[FuzzyRule] | Iterable[Sequence[str]],
        *,
        and_op: str = "min",
        implication: str = "min",
        aggregation: str = "max",
        defuzzifier: str = "centroid",
        resolution: int = 1001,
        or_op: str = "max",
    ) -> None:
        self.inputs = tuple(inputs)
        self.output = output
        if not all(isinstance(v, FuzzyVariable) for v in (*self.inputs, output)):
            raise ConfigError(
                "fuzzy: inputs and output must be FuzzyVariable objects", field="fuzzy.inputs"
            )
        self.rules = self._normalise_rules(rules)
        for name, value in (
            ("and_op", and_op),
            ("implication", implication),
            ("aggregation", aggregation),
            ("defuzzifier", defuzzifier),
            ("or_op", or_op),
        ):
            # The core names the allowed choices of a string; anything else stops here.
            if not isinstance(value, str):
                raise ConfigError(
                    f"fuzzy.{name}: expected a string, got {type(value).__name__} {value!r}",
                    field=f"fuzzy.{name}",
                )
        self.operators: dict[str, Any] = {
            "and_op": and_op,
            "implication": implication,
            "aggregation": aggregation,
            "defuzzifier": defuzzifier,
            "resolution": check_int(resolution, "fuzzy.resolution", 2),
            "or_op": or_op,
        }
        self.params: FloatArray | None = None
        core_rules = [
            (
                [
                    None if a is None else v.index(a, f"fuzzy.rules[{r}]")
                    for a, v in zip(rule.antecedents, self.inputs, strict=True)
                ],
                self.output.index(rule.consequent, f"fuzzy.rules[{r}]"),
                float(rule.weight),
            )
            for r, rule in enumerate(self.rules)
        ]
        # The core checks each connective is "and" or "or", naming the rule.
        logic = [
            (cast(Literal["and", "or"], r.connective), [bool(n) for n in r.negated])
            for r in self.rules
        ]
        self.system = _core.FuzzySystem(
            [v.to_core() for v in self.inputs],
            self.output.to_core(),
            core_rules,
            logic=logic,
            **self.operators,
        )

    def _normalise_rules(
        self, given: Iterable[FuzzyRule] | Iterable[Sequence[str]]
    ) -> tuple[FuzzyRule, ...]:
        rules: list[Any] = list(given)
        if rules and all(isinstance(r, FuzzyRule) for r in rules):
            for i, r in enumerate(rules):
                if len(r.antecedents) != len(self.inputs):
                    raise ShapeError(
                        f"fuzzy.rules[{i}]: {len(r.antecedents)} antecedents for "
                        f"{len(self.inputs)} inputs",
                        field=f"fuzzy.rules[{i}]",
                    )
            return tuple(rules)
        if len(self.inputs) != 2:
            raise ConfigError(
                "fuzzy.rules: a rule table needs exactly two inputs; give FuzzyRule objects",
                field="fuzzy.rules",
            )
        rows, cols = self.inputs[1].labels, self.inputs[0].labels
        if len(rules) != len(rows) or any(len(row) != len(cols) for row in rules):
            shape = (len(rules), *{len(row) for row in rules})
            raise ShapeError(
                f"fuzzy.rules: table must be {len(rows)} x {len(cols)} "
                f"(rows {self.inputs[1].name}, columns {self.inputs[0].name}), got {shape}",
                field="fuzzy.rules",
            )
        return table_rules(rules, rows, cols)

    @classmethod
    def paper(cls, params: ArrayLike | None = None) -> FuzzyGain:
        """The paper's controller (docs/MODEL.md §3–4) with the 9 output-MF parameters ``params``
        (default: the hand-picked reference set). Raises if outside ``PAPER_BOUNDS``."""
        p = PAPER_REFERENCE_PARAMS if params is None else params
        arr = real_array(p, "params")
        if arr.shape != (9,):
            raise ShapeError(
                f"params: expected 9 output-MF parameters, got shape {arr.shape}",
                field="params",
            )
        mfs = paper_output_mfs(arr)
        terms = tuple(Term(label, "triangle", tuple(t)) for label, t in PAPER_INPUT_TERMS)
        out_terms = tuple(
            Term(label, "triangle", tuple(row)) for label, row in zip(PAPER_TERMS, mfs, strict=True)
        )
        e = FuzzyVariable("e", PAPER_INPUT_UNIVERSE, terms)
        de = FuzzyVariable("de", PAPER_INPUT_UNIVERSE, terms)
        out = FuzzyVariable("k", PAPER_OUTPUT_UNIVERSE, out_terms)
        # Rules listed in term order (Z … VL) of de, then of e, as a table in term order.
        order: dict[str | None, int] = {lab: i for i, lab in enumerate(PAPER_TERMS)}
        rules = table_rules(PAPER_RULE_TABLE, PAPER_ORDER, PAPER_ORDER)
        gain = cls.__new__(cls)
        gain.inputs = (e, de)
        gain.output = out
        gain.rules = tuple(
            sorted(rules, key=lambda r: (order[r.antecedents[1]], order[r.antecedents[0]]))
        )
        gain.operators = {**PAPER_OPERATORS, "or_op": "max"}
        # The core's own paper system: it also accepts the box corner VL_l = VL_c = 8,
        # where VL is a zero-width triangle that the general constructor rejects.
        gain.system = _core.FuzzySystem.paper([float(v) for v in arr])
        gain.params = arr.copy()
        gain.params.setflags(write=False)
        return gain

    def description(self) -> Description:
        """The neutral description the file codecs read and write (layout in
        ``fuzzy_l1._interop._describe``)."""
        return gain_description(self)

    @classmethod
    def from_description(cls, desc: Description, output: str | None = None) -> FuzzyGain:
        """The schedule of output ``output`` (a name; optional when there is one) of a
        description. Rules that do not act on that output are left out: Mamdani outputs
        do not interact, so the gain is the same as the full system's."""
        return gain_from_description(cls, desc, output, (Term, FuzzyVariable, FuzzyRule))

    def to_fis(
        self, path: str | os.PathLike[str], overwrite: bool = False, dialect: str = "matlab"
    ) -> None:
        """Writes a MATLAB/Octave ``.fis`` file (refuses to replace a file unless
        ``overwrite``). ``dialect="octave"`` writes a vertical side inside the range (the
        paper's VL = [6 10 10]) as the nearest shape GNU Octave reads ([6 10 10 + 1.2e-8]
        on the paper's output range [0, 12]), stated in the file's comments (docs/INTEROP.md)."""
        write_fis(self.description(), path, overwrite, dialect)

    @classmethod
    def from_fis(cls, path: str | os.PathLike[str], output: str | None = None) -> FuzzyGain:
        """Reads a Mamdani ``.fis`` file; ``output`` names the output to schedule with."""
        return cls._from_file(read_fis(path), path, output)

    def to_fll(self, path: str | os.PathLike[str], overwrite: bool = False) -> None:
        """Writes a fuzzylite ``.fll`` file (refuses to replace a file unless
        ``overwrite``)."""
        write_fll(self.description(), path, overwrite)

    @classmethod
    def from_fll(cls, path: str | os.PathLike[str], output: str | None = None) -> FuzzyGain:
        """Reads a Mamdani ``.fll`` file; ``output`` names the output to schedule with."""
        return cls._from_file(read_fll(path), path, output)

    @classmethod
    def _from_file(
        cls, desc: Description, path: str | os.PathLike[str], output: str | None
    ) -> FuzzyGain:
        return compile_from_file(cls, desc, path, output, (Term, FuzzyVariable, FuzzyRule))

    @property
    def n_inputs(self) -> int:
        """Number of inputs of the system."""
        return len(self.inputs)

    def evaluate(self, *inputs: float) -> float | None:
        """Crisp gain for one point of normalised inputs, or None when no rule fires."""
        if len(inputs) != self.n_inputs:
            raise ShapeError(
                f"inputs: expected {self.n_inputs} values, got {len(inputs)}", field="inputs"
            )
        return self.system.evaluate([number(v, f"inputs[{i}]") for i, v in enumerate(inputs)])

    def evaluate_many(self, points: ArrayLike) -> FloatArray:
        """Gains for each row of ``points`` (shape ``(m, n_inputs)``, ``m`` at most
        ``MAX_EVAL_POINTS``); NaN where no rule fires."""
        size = int(np.size(points)) if isinstance(points, np.ndarray) else None
        if size is not None and size > MAX_EVAL_POINTS * max(self.n_inputs, 1):
            raise OutOfRangeError(
                f"points: {size} numbers is over the limit of {MAX_EVAL_POINTS} points",
                field="points",
            )
        arr = np.ascontiguousarray(np.atleast_2d(real_array(points, "points")))
        if arr.ndim != 2 or arr.shape[1] != self.n_inputs:
            raise ShapeError(
                f"points: expected shape (m, {self.n_inputs}), got {arr.shape}", field="points"
            )
        if arr.shape[0] > MAX_EVAL_POINTS:
            raise OutOfRangeError(
                f"points: {arr.shape[0]} rows is over the limit of {MAX_EVAL_POINTS}",
                field="points",
            )
        return np.asarray(self.system.evaluate_many(arr))

    def surface(self, n: int = 101) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Control surface of a two-input system on an ``n × n`` grid over the input
        universes: ``(X0, X1, K)``, each of shape ``(n, n)`` (``indexing="xy"``);
        ``2 <= n <= MAX_SURFACE_N``."""
        if len(self.inputs) != 2:
            raise ConfigError("surface: needs a two-input system", field="inputs")
        n = check_int(n, "n", 2, MAX_SURFACE_N)
        (lo0, hi0), (lo1, hi1) = self.inputs[0].universe, self.inputs[1].universe
        a = np.linspace(lo0, hi0, n)
        b = np.linspace(lo1, hi1, n)
        x0, x1 = np.meshgrid(a, b)
        k = self.evaluate_many(np.column_stack([x0.ravel(), x1.ravel()]))
        return x0, x1, k.reshape(x0.shape)

    @property
    def output_mfs(self) -> FloatArray:
        """Output term parameters, one row per term (triangles: shape ``(n_terms, 3)``)."""
        return np.array([t.params for t in self.output.terms])

    def __reduce__(self) -> tuple[Callable[..., FuzzyGain], tuple[Any, ...]]:
        if self.params is not None:
            return (FuzzyGain.paper, (self.params.tolist(),))
        return (_rebuild, (self.inputs, self.output, self.rules, self.operators))

    def __repr__(self) -> str:
        if self.params is not None:
            return f"FuzzyGain.paper({np.array2string(self.params, precision=6, separator=', ')})"
        return (
            f"FuzzyGain({len(self.inputs)} inputs, {len(self.output.terms)} output terms, "
            f"{len(self.rules)} rules)"
        )


def _rebuild(
    inputs: Sequence[FuzzyVariable],
    output: FuzzyVariable,
    rules: Sequence[FuzzyRule],
    operators: dict[str, Any],
) -> FuzzyGain:
    return FuzzyGain(inputs, output, rules, **operators)
