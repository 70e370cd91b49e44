"""Between a gain schedule's own objects and the neutral description.

Works on duck types: the schedule class and its term, variable and rule classes are
passed in, so this package depends on nothing but the errors and the core.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any, TypeAlias, TypeVar

from ..errors import ConfigError, FuzzyFileError, FuzzyL1Error
from ._describe import Description, Variable

#: The schedule class (what the conversions build).
_G = TypeVar("_G")

#: The ``(Term, FuzzyVariable, FuzzyRule)`` classes, called as their constructors.
Parts: TypeAlias = tuple[Callable[..., Any], Callable[..., Any], Callable[..., Any]]

# Aliases the core accepts, to the one name the description uses.
_CANON = {
    "and_op": {"min": "min", "product": "product", "prod": "product"},
    "or_op": {"max": "max", "probor": "probor", "algebraic_sum": "probor"},
    "implication": {"min": "min", "product": "product", "prod": "product"},
    "aggregation": {
        "max": "max",
        "bounded_sum": "bounded_sum",
        "boundedsum": "bounded_sum",
        "bsum": "bounded_sum",
        "sum": "bounded_sum",
        "unbounded_sum": "unbounded_sum",
        "unboundedsum": "unbounded_sum",
        "probor": "probor",
        "algebraic_sum": "probor",
    },
    "defuzzifier": {
        "centroid": "centroid",
        "bisector": "bisector",
        "mom": "mom",
        "mean_of_maximum": "mom",
        "meanofmaximum": "mom",
        "som": "som",
        "smallest_of_maximum": "som",
        "lom": "lom",
        "largest_of_maximum": "lom",
        "weighted_average": "weighted_average",
        "weightedaverage": "weighted_average",
        "wtaver": "weighted_average",
    },
}


def _var(v: Any) -> Variable:
    return {
        "name": v.name,
        "universe": [float(x) for x in v.universe],
        "terms": [(t.label, t.kind, [float(p) for p in t.params]) for t in v.terms],
    }


def gain_description(gain: Any) -> Description:
    """The description of a schedule (one output)."""
    ops = gain.operators
    notes: list[str] = []
    desc: Description = {
        "name": "fuzzy_l1_gain",
        "inputs": [_var(v) for v in gain.inputs],
        "outputs": [_var(gain.output)],
        "resolution": int(ops.get("resolution", 1001)),
        "notes": notes,
    }
    for key, table in _CANON.items():
        desc[key] = table[str(ops.get(key, "max" if key == "or_op" else "min")).lower()]
    in_labels = [v.labels for v in gain.inputs]
    out_labels = gain.output.labels
    rules: list[dict[str, Any]] = []
    for rule in gain.rules:
        neg = [bool(n) for n in rule.negated] or [False] * len(gain.inputs)
        rules.append(
            {
                "antecedents": [
                    None if a is None else labels.index(a)
                    for a, labels in zip(rule.antecedents, in_labels, strict=True)
                ],
                "negated": neg,
                "consequents": [out_labels.index(rule.consequent)],
                "weight": float(rule.weight),
                "connective": str(rule.connective).lower(),
            }
        )
    desc["rules"] = rules
    if gain.params is not None:
        notes.append(
            "The paper's FLC with output parameters "
            + " ".join(repr(float(p)) for p in gain.params)
        )
    return desc


def gain_from_description(
    cls: Callable[..., _G], desc: Description, output: str | None, parts: Parts
) -> _G:
    """A schedule of ``cls`` for output ``output`` (name or None) of ``desc``; ``parts``
    is ``(Term, FuzzyVariable, FuzzyRule)``."""
    term_cls, var_cls, rule_cls = parts
    names = [o["name"] for o in desc["outputs"]]
    if output is None:
        if len(names) != 1:
            raise ConfigError(
                f"output: the system has {len(names)} outputs ({', '.join(names)}); name one",
                field="output",
            )
        k = 0
    elif output in names:
        k = names.index(output)
    else:
        raise ConfigError(
            f"output: no output {output!r} (known: {', '.join(names)})", field="output"
        )

    def variable(v: Variable) -> Any:
        terms = tuple(term_cls(lab, kind, tuple(p)) for lab, kind, p in v["terms"])
        return var_cls(v["name"], tuple(v["universe"]), terms)

    inputs = [variable(v) for v in desc["inputs"]]
    out = variable(desc["outputs"][k])
    rules: list[Any] = []
    for rule in desc["rules"]:
        c = rule["consequents"][k]
        if c is None:
            continue  # acts on other outputs only
        rules.append(
            rule_cls(
                tuple(
                    None if t is None else var.labels[t]
                    for t, var in zip(rule["antecedents"], inputs, strict=True)
                ),
                out.labels[c],
                float(rule["weight"]),
                rule["connective"],
                tuple(bool(n) for n in rule["negated"]),
            )
        )
    if not rules:
        raise ConfigError(f"output {names[k]!r}: no rule acts on it", field="rules")
    return cls(
        inputs,
        out,
        rules,
        and_op=desc["and_op"],
        or_op=desc["or_op"],
        implication=desc["implication"],
        aggregation=desc["aggregation"],
        defuzzifier=desc["defuzzifier"],
        resolution=desc["resolution"],
    )


def compile_from_file(
    cls: Callable[..., _G],
    desc: Description,
    path: str | os.PathLike[str],
    output: str | None,
    parts: Parts,
) -> _G:
    """Like :func:`gain_from_description`; errors found while compiling name the file."""
    try:
        return gain_from_description(cls, desc, output, parts)
    except FuzzyFileError:
        raise
    except FuzzyL1Error as exc:
        raise FuzzyFileError(str(exc), field=exc.field, path=os.fspath(path)) from None
