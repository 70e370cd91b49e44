"""``[fuzzy]`` ⇄ :class:`~fuzzy_l1.FuzzySpec`, and the comments written above
each section of a scenario file."""

from __future__ import annotations

from typing import Any, Literal, cast

from .._model.fuzzy_gain import FuzzyRule, FuzzyVariable, Term
from .._model.fuzzy_spec import FuzzySpec, PaperOutput
from ..errors import ConfigError, FuzzyL1Error
from .toml import Table

__all__ = ["fuzzy_to_table", "fuzzy_from_table", "SECTION_NOTES", "DONT_CARE"]

#: Antecedent label meaning "any value" in a rule list.
DONT_CARE = "*"
_OPS = ("and_op", "implication", "aggregation", "defuzzifier", "resolution")

#: Comments above each section of a written file.
SECTION_NOTES = {
    "plant": "dx/dt = A x + b (W{u} + f(x, z, t, u)),  y = c x,  u = u_ad - km.x\n"
    "poles: desired eigenvalues of Am = A - b km as [re, im] (rad/s); or km directly.\n"
    "nonlinearity: paper1 | paper2 | zero | linear | an expression (docs/EXPRESSIONS.md)",
    "plant.input_channel": "W{u}: identity | lag (omega_a/(s + omega_a), rad/s) | gain",
    "plant.unmodeled": "z(s) = num(s)/den(s) v(s), highest power first; v = drive(x, t)",
    "l1": "Adaptation gain, Lyapunov weight Q (default I), projection sets and tolerance,\n"
    "control-law filter D(s) = filter_num/filter_den (default 1/s)",
    "schedule": "k_fixed; fuzzy inputs e_n = min(kp|e|, 1), de_n = min(kd|de|, 1);\n"
    "the fuzzy gain acts while |e| > ke, updated every gain_period s (held between)",
    "reference": "r(t): cosine | sine | step | square | sum | expr | sampled",
    "integrator": "multirate (default; RK4 at dt where it is not checked accurate) | rk4",
    "fuzzy": "Mamdani gain schedule; rules: rows = terms of inputs[1] (de) in rule_rows,\n"
    "columns = terms of inputs[0] (e) in rule_columns",
    "pso": "PSO over the 9 output parameters (docs/MODEL.md §7); bounds default to PAPER_BOUNDS",
}


def _variable_table(v: FuzzyVariable) -> dict[str, Any]:
    return {
        "name": v.name,
        "universe": list(v.universe),
        "terms": [{"label": t.label, "kind": t.kind, "params": list(t.params)} for t in v.terms],
    }


def fuzzy_to_table(spec: FuzzySpec) -> dict[str, Any]:
    """The ``[fuzzy]`` table (nested plain dicts) of ``spec``; :func:`fuzzy_from_table`
    reads it back to an equal spec."""
    d: dict[str, Any] = {k: getattr(spec, k) for k in _OPS}
    # A checked spec holds either only FuzzyRule objects or only table rows.
    listed = [r for r in spec.rules if isinstance(r, FuzzyRule)]
    if listed:
        d["rules"] = [
            {
                "when": [DONT_CARE if a is None else a for a in r.antecedents],
                "then": r.consequent,
                "weight": float(r.weight),
            }
            for r in listed
        ]
    else:
        d["rules"] = [list(row) for row in spec.rules if isinstance(row, tuple)]
    for k in ("rule_rows", "rule_columns"):
        if getattr(spec, k) is not None:
            d[k] = list(getattr(spec, k))
    d["inputs"] = [_variable_table(v) for v in spec.inputs]
    out = spec.output
    if isinstance(out, PaperOutput):
        d["output"] = {
            "name": out.name,
            "universe": list(out.universe),
            "family": "paper",
            "params": list(out.params),
        }
    else:
        d["output"] = _variable_table(out)
    return d


def _terms(t: Table) -> tuple[Term, ...]:
    terms = []
    for sub in t.subs("terms"):
        sub.check(("label", "kind", "params"))
        label = sub.string("label") or sub.require("label")
        kind = sub.string("kind") or sub.require("kind")
        try:
            # Term checks the kind against the core's list.
            kind_ = cast(Literal["triangle", "trapezoid", "gaussian"], kind)
            terms.append(Term(label, kind_, tuple(sub.require("params"))))
        except FuzzyL1Error as exc:
            raise type(exc)(f"{sub.key(None)}: {exc}", field=sub.key(None)) from None
        except TypeError:
            sub.error("params", "expected an array of numbers")
    return tuple(terms)


def _variable(t: Table) -> FuzzyVariable:
    t.check(("name", "universe", "terms"))
    for k in ("name", "universe", "terms"):
        t.require(k)
    universe = t.get("universe")
    if not isinstance(universe, list) or len(universe) != 2:
        t.error("universe", "expected [lo, hi]")
    return FuzzyVariable(t.string("name") or t.require("name"), tuple(universe), _terms(t))


def _output(t: Table) -> FuzzyVariable | PaperOutput:
    if t.get("family") is None:
        if t.has("params"):
            t.error("params", 'used only with family = "paper"')
        return _variable(t)
    t.check(("name", "universe", "family", "params"))
    if t.get("family") != "paper":
        t.error("family", f"{t.get('family')!r} is not a known family (allowed: paper)")
    kw = {k: t.get(k) for k in ("name", "universe", "params") if t.has(k)}
    if "params" in kw:
        kw["params"] = tuple(kw["params"])
    if "universe" in kw:
        kw["universe"] = tuple(kw["universe"])
    return PaperOutput(**kw)


def _rules(t: Table) -> tuple[tuple[str, ...], ...] | tuple[FuzzyRule, ...]:
    raw = t.require("rules")
    if not isinstance(raw, list) or not raw:
        t.error("rules", "expected a table of output labels or a list of rules")
    if all(isinstance(r, dict) for r in raw):
        rules = []
        for sub in t.subs("rules"):
            sub.check(("when", "then", "weight"))
            when = sub.require("when")
            if not isinstance(when, list) or not all(isinstance(a, str) for a in when):
                sub.error("when", f'expected a list of input labels ("{DONT_CARE}" = any)')
            rules.append(
                FuzzyRule(
                    tuple(None if a == DONT_CARE else a for a in when),
                    sub.string("then") or sub.require("then"),
                    float(sub.get("weight", 1.0)),
                )
            )
        return tuple(rules)
    if not all(isinstance(r, list) and all(isinstance(x, str) for x in r) for r in raw):
        t.error("rules", 'expected rows of output labels, e.g. [["Z", "VS"], ["VS", "S"]]')
    return tuple(tuple(r) for r in raw)


def fuzzy_from_table(t: Table) -> FuzzySpec:
    """The :class:`FuzzySpec` of a ``[fuzzy]`` table; errors name the file and the key."""
    t.check(("rules", "rule_rows", "rule_columns", "inputs", "output", *_OPS))
    for k in ("inputs", "output"):
        if not t.has(k):
            t.error(k, "missing")
    inputs = tuple(_variable(sub) for sub in t.subs("inputs"))
    output = _output(t.sub("output"))
    kw = {k: t.get(k) for k in ("rule_rows", "rule_columns", *_OPS) if t.has(k)}
    for k in ("rule_rows", "rule_columns"):
        if k in kw and not isinstance(kw[k], list):
            t.error(k, "expected a list of term labels")
    try:
        return FuzzySpec(inputs=inputs, output=output, rules=_rules(t), **kw)
    except ConfigError:
        raise
    except FuzzyL1Error as exc:
        raise ConfigError(str(exc), field=exc.field) from None
