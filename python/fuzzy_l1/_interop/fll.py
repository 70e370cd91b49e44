"""fuzzylite ``.fll`` files (Mamdani engines), to and from a description.

The format: ``Engine:``, then ``InputVariable:`` / ``OutputVariable:`` blocks with
indented ``key: value`` lines (``range``, ``term: <label> <Class> <params…>``, …) and one
``RuleBlock:`` with ``conjunction``, ``disjunction``, ``implication``, ``activation`` and
``rule: if <in> is [not] <term> (and|or …) then <out> is <term> [and …] [with <w>]``.
``#`` starts a comment.
"""

from __future__ import annotations

import os
import re
from collections.abc import Collection
from typing import Any, TypeAlias

from ..errors import FuzzyFileError
from ._describe import (
    MAX_RULES,
    MAX_TERMS,
    MAX_VARIABLES,
    Description,
    Variable,
    check_description,
    finite,
    fmt,
    read_text,
    scaling_notes,
    validate_variable,
    write_text,
)
from ._describe import FileContext as FileContext

#: ``(key, value, line)`` of an indented line; ``(kind, name, line, body)`` of a block;
#: the values of a block's keys with their lines; one term ``(label, kind, params)``;
#: an output's ``(aggregation, defuzzifier, resolution)``.
_Entry: TypeAlias = tuple[str, str, int]
_Block: TypeAlias = tuple[str, str, int, list[_Entry]]
_Keys: TypeAlias = dict[str, tuple[str, int]]
_Term: TypeAlias = tuple[str, str, list[float]]
_Settings: TypeAlias = tuple[str, str, int]

# (fuzzylite class, description kind, number of parameters, fll order -> description order)
_TERMS = {
    "Triangle": ("triangle", 3, (0, 1, 2)),
    "Trapezoid": ("trapezoid", 4, (0, 1, 2, 3)),
    "Gaussian": ("gaussian", 2, (0, 1)),
    # GaussianProduct meanA sdA meanB sdB  ->  gauss2mf [sdA meanA sdB meanB]
    "GaussianProduct": ("gauss2mf", 4, (1, 0, 3, 2)),
    # Bell center width slope  ->  gbellmf [width slope center]
    "Bell": ("gbellmf", 3, (1, 2, 0)),
    # Sigmoid inflection slope  ->  sigmf [slope inflection]
    "Sigmoid": ("sigmf", 2, (1, 0)),
    # SigmoidDifference left rising falling right  ->  dsigmf [rising left falling right]
    "SigmoidDifference": ("dsigmf", 4, (1, 0, 2, 3)),
    "SigmoidProduct": ("psigmf", 4, (1, 0, 2, 3)),
    "SShape": ("smf", 2, (0, 1)),
    "ZShape": ("zmf", 2, (0, 1)),
    "PiShape": ("pimf", 4, (0, 1, 2, 3)),
    "Constant": ("constant", 1, (0,)),
}
_KIND_TO_CLASS = {kind: (cls, order) for cls, (kind, _, order) in _TERMS.items()}
_CONJ = {"Minimum": "min", "AlgebraicProduct": "product"}
_DISJ = {"Maximum": "max", "AlgebraicSum": "probor"}
_IMP = {"Minimum": "min", "AlgebraicProduct": "product"}
_AGG = {"Maximum": "max", "UnboundedSum": "unbounded_sum", "AlgebraicSum": "probor"}
_DEFUZZ = {
    "Centroid": "centroid",
    "Bisector": "bisector",
    "MeanOfMaximum": "mom",
    "SmallestOfMaximum": "som",
    "LargestOfMaximum": "lom",
}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*")
_RESERVED = {
    "if",
    "is",
    "not",
    "and",
    "or",
    "then",
    "with",
    "very",
    "somewhat",
    "extremely",
    "seldom",
    "any",
    "none",
}
_VAR_KEYS = {
    "description",
    "enabled",
    "range",
    "lock-range",
    "term",
    "aggregation",
    "defuzzifier",
    "default",
    "lock-previous",
}
_BLOCK_KEYS = {
    "description",
    "enabled",
    "conjunction",
    "disjunction",
    "implication",
    "activation",
    "rule",
}


def read_fll(path: str | os.PathLike[str]) -> Description:
    """Reads a Mamdani ``.fll`` file into a description; every construct it cannot
    represent exactly raises :class:`~fuzzy_l1.errors.FuzzyFileError`."""
    text, name = read_text(path)
    return loads_fll(text, name)


def _blocks(text: str, ctx: FileContext) -> list[_Block]:
    """``[(kind, name, line, [(key, value, line)])]`` in file order."""
    blocks: list[_Block] = []
    for no, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        if ":" not in line:
            raise ctx.err(no, line.strip()[:40], "expected 'key: value'")
        key, value = line.split(":", 1)
        key, value = key.strip() or "<empty key>", value.strip()
        if not raw[0].isspace():
            if key not in ("Engine", "InputVariable", "OutputVariable", "RuleBlock"):
                raise ctx.err(no, key, "unknown block")
            if len(blocks) > 2 * MAX_VARIABLES + 2:
                raise ctx.err(no, key, "too many blocks")
            blocks.append((key, value, no, []))
        elif not blocks:
            raise ctx.err(no, key, "indented line before the first block")
        else:
            body = blocks[-1][3]
            if len(body) > MAX_RULES + MAX_TERMS:
                raise ctx.err(no, key, "too many lines in one block")
            body.append((key, value, no))
    return blocks


def loads_fll(text: str, name: str = "<string>") -> Description:
    """Like :func:`read_fll`, from text; ``name`` is used in error messages."""
    ctx = FileContext(name)
    blocks = _blocks(text, ctx)
    engines = [b for b in blocks if b[0] == "Engine"]
    if len(engines) != 1:
        no = engines[1][2] if len(engines) > 1 else None
        raise ctx.err(no, "Engine", f"expected exactly one Engine block, got {len(engines)}")
    if engines[0][3]:
        key, _, no = engines[0][3][0]
        if key != "description":
            raise ctx.err(no, f"Engine.{key}", "unknown key")
    desc: Description = {"name": engines[0][1], "inputs": [], "outputs": [], "notes": []}
    out_settings: list[tuple[str, int, _Settings]] = []
    seen: set[str] = set()
    for kind, vname, no, body in blocks:
        if kind in ("InputVariable", "OutputVariable"):
            if vname in seen:
                raise ctx.err(no, vname, "duplicate variable")
            seen.add(vname)
            var, settings = _variable(kind, vname, no, body, ctx)
            desc["inputs" if kind == "InputVariable" else "outputs"].append(var)
            if settings is not None:
                out_settings.append((vname, no, settings))
    if not desc["inputs"] or not desc["outputs"]:
        raise ctx.err(None, "InputVariable" if not desc["inputs"] else "OutputVariable", "missing")
    first = out_settings[0][2]
    for vname, no, settings in out_settings[1:]:
        if settings != first:
            raise ctx.err(
                no,
                f"{vname}.aggregation",
                "outputs with different aggregation or defuzzifier are not supported",
            )
    desc["aggregation"], desc["defuzzifier"], desc["resolution"] = first
    rule_blocks = [b for b in blocks if b[0] == "RuleBlock"]
    if len(rule_blocks) != 1:
        no = rule_blocks[1][2] if len(rule_blocks) > 1 else None
        raise ctx.err(no, "RuleBlock", f"expected exactly one RuleBlock, got {len(rule_blocks)}")
    _rule_block(rule_blocks[0], desc, ctx)
    return desc


def _single(body: list[_Entry], keys: Collection[str], ctx: FileContext, owner: str) -> _Keys:
    out: _Keys = {}
    for key, value, no in body:
        if key not in keys:
            raise ctx.err(no, f"{owner}.{key}", "unknown key")
        if key in ("term", "rule"):
            continue
        if key in out:
            raise ctx.err(no, f"{owner}.{key}", "duplicate key")
        out[key] = (value, no)
    return out


def _variable(
    kind: str, vname: str, head: int, body: list[_Entry], ctx: FileContext
) -> tuple[Variable, _Settings | None]:
    if not _NAME.fullmatch(vname) or vname in _RESERVED:
        raise ctx.err(head, kind, f"{vname!r} is not a valid variable name")
    d = _single(body, _VAR_KEYS, ctx, vname)
    if "enabled" in d and d["enabled"][0] != "true":
        raise ctx.err(d["enabled"][1], f"{vname}.enabled", "disabled variables are not supported")
    if "range" not in d:
        raise ctx.err(head, f"{vname}.range", "missing")
    parts = d["range"][0].split()
    where = {"path": ctx.name, "line": d["range"][1]}
    if len(parts) != 2:
        raise ctx.err(d["range"][1], f"{vname}.range", "expected two numbers")
    lo, hi = (finite(p, where, f"{vname}.range") for p in parts)
    if not lo < hi:
        raise ctx.err(d["range"][1], f"{vname}.range", f"[{lo}, {hi}] must have lo < hi")
    terms: list[_Term] = []
    term_lines: dict[str, tuple[int | None, str]] = {}
    for key, value, no in body:
        if key == "term":
            if len(terms) >= MAX_TERMS:
                raise ctx.err(no, f"{vname}.term", f"more than {MAX_TERMS} terms")
            terms.append(_term(value, no, vname, ctx))
            term_lines.setdefault(terms[-1][0], (no, f"{vname}.{terms[-1][0]}"))
            if terms[-1][0] in {t[0] for t in terms[:-1]}:
                raise ctx.err(no, f"{vname}.term", f"duplicate term {terms[-1][0]!r}")
    if not terms:
        raise ctx.err(head, f"{vname}.term", "no terms")
    var: Variable = {"name": vname, "universe": [lo, hi], "terms": terms}
    validate_variable(var, ctx.name, head, term_lines, vname)
    if kind == "InputVariable":
        for key in ("aggregation", "defuzzifier", "default", "lock-previous"):
            if key in d:
                raise ctx.err(d[key][1], f"{vname}.{key}", "not allowed on an input")
        return var, None
    return var, _output_settings(vname, head, d, ctx)


def _output_settings(vname: str, head: int, d: _Keys, ctx: FileContext) -> _Settings:
    for key, ok in (("default", ("nan",)), ("lock-previous", ("false",))):
        if key in d and d[key][0] not in ok:
            raise ctx.err(d[key][1], f"{vname}.{key}", f"only {ok[0]} is supported")
    for key in ("aggregation", "defuzzifier"):
        if key not in d:
            raise ctx.err(head, f"{vname}.{key}", "missing")
    agg, ano = d["aggregation"]
    if agg not in _AGG:
        raise ctx.err(
            ano, f"{vname}.aggregation", f"{agg!r} is not supported (allowed: {', '.join(_AGG)})"
        )
    parts = d["defuzzifier"][0].split()
    dno = d["defuzzifier"][1]
    if not parts or parts[0] not in _DEFUZZ or len(parts) > 2:
        raise ctx.err(
            dno,
            f"{vname}.defuzzifier",
            f"{d['defuzzifier'][0]!r} is not supported "
            f"(allowed: {', '.join(_DEFUZZ)} [resolution])",
        )
    resolution = 1001
    if len(parts) == 2:
        if not re.fullmatch(r"\d+", parts[1]) or not 3 <= int(parts[1]) <= 10_000_000:
            raise ctx.err(
                dno,
                f"{vname}.defuzzifier",
                f"resolution {parts[1]!r} must be a whole number in [3, 10000000]",
            )
        resolution = int(parts[1])
    return _AGG[agg], _DEFUZZ[parts[0]], resolution


def _term(value: str, no: int, vname: str, ctx: FileContext) -> _Term:
    parts = value.split()
    key = f"{vname}.term"
    if len(parts) < 2:
        raise ctx.err(no, key, "expected '<label> <Class> <parameters>'")
    label, cls, raw = parts[0], parts[1], parts[2:]
    key = f"{vname}.{label}"
    if not _NAME.fullmatch(label) or label in _RESERVED:
        raise ctx.err(no, key, f"{label!r} is not a valid term name")
    if cls not in _TERMS:
        raise ctx.err(no, key, f"term class {cls!r} is not supported")
    kind, n, order = _TERMS[cls]
    where = {"path": ctx.name, "line": no}
    params = [finite(p, where, key) for p in raw]
    if len(params) == n + 1 and params[-1] == 1.0:
        params = params[:-1]  # an explicit height of 1
    if len(params) != n:
        raise ctx.err(no, key, f"{cls} needs {n} parameters (height 1), got {len(raw)}")
    return (label, kind, [params[i] for i in order])


def _rule_block(block: _Block, desc: Description, ctx: FileContext) -> None:
    _, _, head, body = block
    d = _single(body, _BLOCK_KEYS, ctx, "RuleBlock")
    if "enabled" in d and d["enabled"][0] != "true":
        raise ctx.err(
            d["enabled"][1], "RuleBlock.enabled", "a disabled rule block is not supported"
        )
    if "activation" in d and d["activation"][0] != "General":
        raise ctx.err(d["activation"][1], "RuleBlock.activation", "only General is supported")
    for key, table, field, default in (
        ("conjunction", _CONJ, "and_op", "min"),
        ("disjunction", _DISJ, "or_op", "max"),
        ("implication", _IMP, "implication", None),
    ):
        if key not in d or d[key][0] == "none":
            if default is None:
                raise ctx.err(head, f"RuleBlock.{key}", "missing")
            desc[field] = default
            continue
        if d[key][0] not in table:
            raise ctx.err(
                d[key][1],
                f"RuleBlock.{key}",
                f"{d[key][0]!r} is not supported (allowed: {', '.join(table)})",
            )
        desc[field] = table[d[key][0]]
    rules = [(v, no) for k, v, no in body if k == "rule"]
    if len(rules) > MAX_RULES:
        raise ctx.err(rules[MAX_RULES][1], "RuleBlock.rule", f"more than {MAX_RULES} rules")
    desc["rules"] = [_rule(text, no, r, desc, ctx) for r, (text, no) in enumerate(rules)]


def _rule(text: str, no: int, r: int, desc: Description, ctx: FileContext) -> dict[str, Any]:
    key = f"RuleBlock.rule[{r + 1}]"
    tokens = text.split()
    if len(tokens) < 2 or tokens[0] != "if" or "then" not in tokens:
        raise ctx.err(no, key, f"expected 'if … then …', got {text[:60]!r}")
    then = tokens.index("then")
    weight = 1.0
    cons_tokens = tokens[then + 1 :]
    if "with" in cons_tokens:
        w = cons_tokens.index("with")
        if w != len(cons_tokens) - 2:
            raise ctx.err(no, f"{key}.with", "expected 'with <weight>' at the end")
        weight = finite(cons_tokens[-1], {"path": ctx.name, "line": no}, f"{key}.with")
        if not 0.0 <= weight <= 1.0:
            raise ctx.err(no, f"{key}.with", f"{weight} outside [0, 1]")
        cons_tokens = cons_tokens[:w]
    names = [v["name"] for v in desc["inputs"]]
    props, conns = _propositions(tokens[1:then], ctx, no, f"{key}.if", allow_not=True)
    if len(set(conns)) > 1:
        raise ctx.err(no, f"{key}.if", "mixing 'and' and 'or' in one rule is not supported")
    ante: list[int | None] = [None] * len(names)
    neg = [False] * len(names)
    for var, term, negated in props:
        i = _lookup(var, names, ctx, no, f"{key}.if")
        if ante[i] is not None:
            raise ctx.err(no, f"{key}.if", f"input {var!r} appears twice")
        ante[i] = _term_index(desc["inputs"][i], term, ctx, no, f"{key}.if")
        neg[i] = negated
    outs = [v["name"] for v in desc["outputs"]]
    if not cons_tokens:
        raise ctx.err(no, f"{key}.then", "no consequent")
    cprops, cconns = _propositions(cons_tokens, ctx, no, f"{key}.then", allow_not=False)
    if any(c != "and" for c in cconns):
        raise ctx.err(no, f"{key}.then", "consequents must be joined by 'and'")
    cons: list[int | None] = [None] * len(outs)
    for var, term, _ in cprops:
        i = _lookup(var, outs, ctx, no, f"{key}.then")
        if cons[i] is not None:
            raise ctx.err(no, f"{key}.then", f"output {var!r} appears twice")
        cons[i] = _term_index(desc["outputs"][i], term, ctx, no, f"{key}.then")
    return {
        "antecedents": ante,
        "negated": neg,
        "consequents": cons,
        "weight": weight,
        "connective": conns[0] if conns else "and",
    }


def _propositions(
    tokens: list[str], ctx: FileContext, no: int, key: str, allow_not: bool
) -> tuple[list[tuple[str, str, bool]], list[str]]:
    props: list[tuple[str, str, bool]] = []
    conns: list[str] = []
    i = 0
    while True:
        if i + 2 >= len(tokens) or tokens[i + 1] != "is":
            raise ctx.err(no, key, f"expected '<variable> is [not] <term>' in {' '.join(tokens)!r}")
        var, j = tokens[i], i + 2
        negated = False
        if tokens[j] == "not":
            if not allow_not:
                raise ctx.err(no, key, "'not' in a consequent is not supported")
            negated, j = True, j + 1
        if j >= len(tokens):
            raise ctx.err(no, key, "truncated proposition")
        if tokens[j] in _RESERVED or tokens[j] in "()":
            raise ctx.err(no, key, f"hedge or operator {tokens[j]!r} is not supported here")
        props.append((var, tokens[j], negated))
        if j + 1 == len(tokens):
            return props, conns
        if tokens[j + 1] not in ("and", "or"):
            raise ctx.err(no, key, f"expected 'and' or 'or', got {tokens[j + 1]!r}")
        conns.append(tokens[j + 1])
        i = j + 2


def _lookup(var: str, names: list[str], ctx: FileContext, no: int, key: str) -> int:
    if var not in names:
        raise ctx.err(no, key, f"unknown variable {var!r} (known: {', '.join(names)})")
    return names.index(var)


def _term_index(var: Variable, term: str, ctx: FileContext, no: int, key: str) -> int:
    labels = [t[0] for t in var["terms"]]
    if term not in labels:
        raise ctx.err(no, key, f"{var['name']!r} has no term {term!r} (known: {', '.join(labels)})")
    return labels.index(term)


def dumps_fll(desc: Description) -> str:
    """The ``.fll`` text of a description (numbers written to round-trip exactly)."""
    check_description(desc)
    inv = {
        "and_op": {v: k for k, v in _CONJ.items()},
        "or_op": {v: k for k, v in _DISJ.items()},
        "implication": {v: k for k, v in _IMP.items()},
        "aggregation": {v: k for k, v in _AGG.items()},
        "defuzzifier": {v: k for k, v in _DEFUZZ.items()},
    }
    m = {}
    for key, table in inv.items():
        if desc[key] not in table:
            raise FuzzyFileError(
                f"{key} {desc[key]!r} has no .fll equivalent (allowed: {', '.join(table)})",
                field=key,
                path="<export>",
            )
        m[key] = table[desc[key]]
    lines = [f"# {n}" for n in (*scaling_notes(), *desc.get("notes", []))]
    lines.append(f"Engine: {_check_name(desc['name'] or 'fuzzy_l1')}")
    for group, block in (("inputs", "InputVariable"), ("outputs", "OutputVariable")):
        for var in desc[group]:
            lo, hi = var["universe"]
            lines += [
                f"{block}: {_check_name(var['name'])}",
                "  enabled: true",
                f"  range: {fmt(lo)} {fmt(hi)}",
                # Inputs are clamped to their range here; lock-range does the same there.
                f"  lock-range: {'true' if group == 'inputs' else 'false'}",
            ]
            if group == "outputs":
                lines += [
                    f"  aggregation: {m['aggregation']}",
                    f"  defuzzifier: {m['defuzzifier']} {int(desc.get('resolution', 1001))}",
                    "  default: nan",
                    "  lock-previous: false",
                ]
            for label, kind, params in var["terms"]:
                cls, order = _KIND_TO_CLASS[kind]
                fll_params = [0.0] * len(order)
                # Reading takes desc[i] = fll[order[i]]; writing inverts that.
                for desc_i, fll_i in enumerate(order):
                    fll_params[fll_i] = params[desc_i]
                lines.append(
                    f"  term: {_check_name(label)} {cls} {' '.join(fmt(v) for v in fll_params)}"
                )
    lines += [
        "RuleBlock: rules",
        "  enabled: true",
        f"  conjunction: {m['and_op']}",
        f"  disjunction: {m['or_op']}",
        f"  implication: {m['implication']}",
        "  activation: General",
    ]
    for rule in desc["rules"]:
        lines.append(f"  rule: {_dump_rule(rule, desc)}")
    return "\n".join(lines) + "\n"


def _dump_rule(rule: dict[str, Any], desc: Description) -> str:
    neg = rule["negated"] or [False] * len(desc["inputs"])
    props = [
        f"{var['name']} is {'not ' if n else ''}{var['terms'][t][0]}"
        for var, t, n in zip(desc["inputs"], rule["antecedents"], neg, strict=True)
        if t is not None
    ]
    if not props:
        raise FuzzyFileError(
            "a rule with every input 'don't care' has no .fll form", field="rules", path="<export>"
        )
    cons = [
        f"{var['name']} is {var['terms'][t][0]}"
        for var, t in zip(desc["outputs"], rule["consequents"], strict=True)
        if t is not None
    ]
    if not cons:
        raise FuzzyFileError("a rule without a consequent", field="rules", path="<export>")
    joiner = f" {rule['connective']} "
    text = f"if {joiner.join(props)} then {' and '.join(cons)}"
    return text if rule["weight"] == 1.0 else f"{text} with {fmt(rule['weight'])}"


def _check_name(name: str) -> str:
    if not _NAME.fullmatch(name) or name in _RESERVED:
        raise FuzzyFileError(
            f"name {name!r} cannot be written to a .fll file (letters, digits, _ and .)",
            field="name",
            path="<export>",
        )
    return name


def write_fll(desc: Description, path: str | os.PathLike[str], overwrite: bool = False) -> None:
    """Writes :func:`dumps_fll` to ``path``; an existing file only with ``overwrite``."""
    write_text(path, dumps_fll(desc), overwrite)


__all__ = ["read_fll", "loads_fll", "dumps_fll", "write_fll"]
