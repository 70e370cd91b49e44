"""MATLAB / GNU Octave ``.fis`` files (Mamdani only), to and from a description.

The format: a ``[System]`` section, one ``[Input<i>]`` per input and ``[Output<i>]`` per
output (``Name``, ``Range``, ``NumMFs``, ``MF<j>='label':'type',[params]``), and a
``[Rules]`` section with one line per rule,
``a_1 … a_n, c_1 … c_m (weight) : connection`` where ``a_i`` is a 1-based term index of
input ``i`` (0: don't care, negative: NOT), ``c_j`` of output ``j`` (0: no effect on it)
and ``connection`` 1 for AND, 2 for OR. Lines starting with ``%`` or ``#`` are comments.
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
    PARAM_COUNT,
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

_AND = {"min": "min", "prod": "product"}
_OR = {"max": "max", "probor": "probor", "algebraic_sum": "probor"}
_IMP = {"min": "min", "prod": "product"}
_AGG = {"max": "max", "sum": "unbounded_sum", "probor": "probor", "algebraic_sum": "probor"}
_DEFUZZ = {k: k for k in ("centroid", "bisector", "mom", "som", "lom")}
_SYSTEM_KEYS = (
    "Name",
    "Type",
    "Version",
    "NumInputs",
    "NumOutputs",
    "NumRules",
    "AndMethod",
    "OrMethod",
    "ImpMethod",
    "AggMethod",
    "DefuzzMethod",
)
_MF_LINE = re.compile(r"^MF(\d+)\s*=\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]\s*$")
_RULE_LINE = re.compile(r"^([^,]*),([^(]*)\(([^)]*)\)\s*:\s*(\S+)\s*$")
_RESOLUTION_TAG = "% fuzzy_l1.resolution="
_SECTION = re.compile(r"^\[(System|Input(\d+)|Output(\d+)|Rules)\]\s*$")

#: ``(line number, text)`` of a line; a section's lines, its header first; a value with
#: the number of its line; the keys of a section.
_Line: TypeAlias = tuple[int, str]
_Sections: TypeAlias = dict[str, list[_Line]]
_Item: TypeAlias = tuple[str, int]
_Keys: TypeAlias = dict[str, _Item]
#: One term as a description holds it: ``(label, kind, params)``.
_Term: TypeAlias = tuple[str, str, list[float]]


def read_fis(path: str | os.PathLike[str]) -> Description:
    """Reads a Mamdani ``.fis`` file into a description; every construct it cannot
    represent exactly raises :class:`~fuzzy_l1.errors.FuzzyFileError`."""
    text, name = read_text(path)
    return loads_fis(text, name)


def loads_fis(text: str, name: str = "<string>") -> Description:
    """Like :func:`read_fis`, from text; ``name`` is used in error messages."""
    ctx = FileContext(name)
    sections = _split_sections(text, ctx)
    if "System" not in sections:
        raise ctx.err(None, "System", "missing [System] section")
    sysd, sys_line = _keys(sections["System"], ctx, "System", _SYSTEM_KEYS)
    if "Type" in sysd:  # first: a Sugeno file should say so, not "key missing"
        kind = _quoted(sysd["Type"], ctx, "System.Type").lower()
        if kind != "mamdani":
            raise ctx.err(
                sysd["Type"][1], "System.Type", f"{kind!r} is not supported (Mamdani only)"
            )
    for key in _SYSTEM_KEYS:
        if key not in sysd:
            raise ctx.err(sys_line, f"System.{key}", "missing")
    counts: dict[str, int] = {}
    for key, top in (("NumInputs", MAX_VARIABLES), ("NumOutputs", MAX_VARIABLES)):
        counts[key] = _count(sysd[key], ctx, f"System.{key}", 1, top)
    n_rules = _count(sysd["NumRules"], ctx, "System.NumRules", 0, MAX_RULES)
    desc: Description = {
        "name": _quoted(sysd["Name"], ctx, "System.Name"),
        "and_op": _method(sysd, "AndMethod", _AND, ctx),
        "or_op": _method(sysd, "OrMethod", _OR, ctx),
        "implication": _method(sysd, "ImpMethod", _IMP, ctx),
        "aggregation": _method(sysd, "AggMethod", _AGG, ctx),
        "defuzzifier": _method(sysd, "DefuzzMethod", _DEFUZZ, ctx),
        "resolution": _resolution(text, ctx),
        "notes": [],
    }
    for group, prefix, n in (
        ("inputs", "Input", counts["NumInputs"]),
        ("outputs", "Output", counts["NumOutputs"]),
    ):
        desc[group] = [_variable(sections, f"{prefix}{i + 1}", ctx) for i in range(n)]
        extra = sorted(k for k in sections if k.startswith(prefix) and k[len(prefix) :].isdigit())
        if len(extra) != n:
            raise ctx.err(None, f"System.Num{prefix}s", f"{n} declared, {len(extra)} sections")
    if "Rules" not in sections:
        raise ctx.err(None, "Rules", "missing [Rules] section")
    desc["rules"] = _rules(sections["Rules"], desc, n_rules, ctx)
    return desc


def _resolution(text: str, ctx: FileContext) -> int:
    """The sampling resolution from the comment the writer leaves, else 1001."""
    for no, line in enumerate(text.splitlines(), start=1):
        if line.startswith(_RESOLUTION_TAG):
            value = line[len(_RESOLUTION_TAG) :].strip()
            if not re.fullmatch(r"\d{1,8}", value) or int(value) < 3:
                raise ctx.err(no, "fuzzy_l1.resolution", f"{value!r} is not a whole number >= 3")
            return int(value)
    return 1001


def _split_sections(text: str, ctx: FileContext) -> _Sections:
    sections: _Sections = {}
    current: str | None = None
    for no, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line[0] in "%#":
            continue
        if line.startswith("["):
            m = _SECTION.match(line)
            if m is None:
                raise ctx.err(no, line, "unknown section")
            current = m.group(1)
            if current in sections:
                raise ctx.err(no, current, "duplicate section")
            if len(sections) > 2 * MAX_VARIABLES + 2:
                raise ctx.err(no, current, "too many sections")
            sections[current] = [(no, line)]
            continue
        if current is None:
            raise ctx.err(no, line[:40], "text before the first section")
        sections[current].append((no, line))
    return sections


def _keys(
    lines: list[_Line], ctx: FileContext, section: str, allowed: Collection[str]
) -> tuple[_Keys, int]:
    out: _Keys = {}
    for no, line in lines[1:]:
        if "=" not in line:
            raise ctx.err(no, section, f"expected key=value, got {line[:40]!r}")
        key, value = (s.strip() for s in line.split("=", 1))
        if key not in allowed and not (key.startswith("MF") and "MF" in allowed):
            raise ctx.err(no, f"{section}.{key}", "unknown key")
        if key in out:
            raise ctx.err(no, f"{section}.{key}", "duplicate key")
        out[key] = (value, no)
    return out, lines[0][0]


def _quoted(item: _Item, ctx: FileContext, key: str) -> str:
    value, no = item
    if len(value) < 2 or value[0] != "'" or value[-1] != "'" or "'" in value[1:-1]:
        raise ctx.err(no, key, f"expected a quoted string, got {value[:40]!r}")
    return value[1:-1]


def _count(item: _Item, ctx: FileContext, key: str, lo: int, hi: int) -> int:
    value, no = item
    if not re.fullmatch(r"\d+", value):
        raise ctx.err(no, key, f"expected a whole number, got {value[:40]!r}")
    n = int(value)
    if not lo <= n <= hi:
        raise ctx.err(no, key, f"{n} outside the allowed [{lo}, {hi}]")
    return n


def _method(sysd: _Keys, key: str, table: dict[str, str], ctx: FileContext) -> str:
    name = _quoted(sysd[key], ctx, f"System.{key}")
    if name not in table:
        raise ctx.err(
            sysd[key][1],
            f"System.{key}",
            f"{name!r} is not supported (allowed: {', '.join(table)})",
        )
    return table[name]


def _variable(sections: _Sections, sec: str, ctx: FileContext) -> Variable:
    if sec not in sections:
        raise ctx.err(None, sec, "missing section")
    d, head = _keys(sections[sec], ctx, sec, ("Name", "Range", "NumMFs", "MF"))
    for key in ("Name", "Range", "NumMFs"):
        if key not in d:
            raise ctx.err(head, f"{sec}.{key}", "missing")
    rng, rno = d["Range"]
    m = re.fullmatch(r"\[([^\]]*)\]", rng)
    parts = m.group(1).replace(",", " ").split() if m else []
    if len(parts) != 2:
        raise ctx.err(rno, f"{sec}.Range", f"expected [lo hi], got {rng[:40]!r}")
    where = {"path": ctx.name, "line": rno}
    lo, hi = (finite(p, where, f"{sec}.Range") for p in parts)
    if not lo < hi:
        raise ctx.err(rno, f"{sec}.Range", f"[{lo}, {hi}] must have lo < hi")
    n_mfs = _count(d["NumMFs"], ctx, f"{sec}.NumMFs", 1, MAX_TERMS)
    terms: list[_Term] = []
    labels: set[str] = set()
    for j in range(1, n_mfs + 1):
        key = f"MF{j}"
        if key not in d:
            raise ctx.err(head, f"{sec}.{key}", f"missing ({n_mfs} declared)")
        terms.append(_mf(d[key], ctx, f"{sec}.{key}"))
        if terms[-1][0] in labels:
            raise ctx.err(d[key][1], f"{sec}.{key}", f"duplicate label {terms[-1][0]!r}")
        labels.add(terms[-1][0])
    extra = [
        k for k in d if k.startswith("MF") and k not in {f"MF{j}" for j in range(1, n_mfs + 1)}
    ]
    if extra:
        raise ctx.err(d[extra[0]][1], f"{sec}.{extra[0]}", f"beyond NumMFs={n_mfs}")
    var: Variable = {
        "name": _quoted(d["Name"], ctx, f"{sec}.Name"),
        "universe": [lo, hi],
        "terms": terms,
    }
    keys = {t[0]: (d[f"MF{j + 1}"][1], f"{sec}.MF{j + 1}") for j, t in enumerate(terms)}
    validate_variable(var, ctx.name, rno, keys, sec)
    return var


def _mf(item: _Item, ctx: FileContext, key: str) -> _Term:
    value, no = item
    m = _MF_LINE.match(f"MF0={value}")
    if m is None:
        raise ctx.err(no, key, f"expected 'label':'type',[params], got {value[:40]!r}")
    label, mtype, raw = m.group(2), m.group(3), m.group(4)
    if not label:
        raise ctx.err(no, key, "empty label")
    where = {"path": ctx.name, "line": no}
    params = [finite(p, where, key) for p in raw.replace(",", " ").split()]
    kind = {"trimf": "triangle", "trapmf": "trapezoid", "gaussmf": "gaussian"}.get(mtype, mtype)
    if kind not in PARAM_COUNT:
        raise ctx.err(no, key, f"membership function {mtype!r} is not supported")
    if len(params) != PARAM_COUNT[kind]:
        raise ctx.err(no, key, f"{mtype} needs {PARAM_COUNT[kind]} parameters, got {len(params)}")
    if kind == "gaussian":
        params = [params[1], params[0]]
    return (label, kind, params)


def _rules(
    lines: list[_Line], desc: Description, n_rules: int, ctx: FileContext
) -> list[dict[str, Any]]:
    body = lines[1:]
    if len(body) != n_rules:
        no = body[-1][0] if body else lines[0][0]
        raise ctx.err(no, "Rules", f"{len(body)} rule lines, NumRules={n_rules}")
    rules: list[dict[str, Any]] = []
    for r, (no, line) in enumerate(body):
        key = f"Rules[{r + 1}]"
        m = _RULE_LINE.match(line)
        if m is None:
            raise ctx.err(no, key, f"expected 'a… , c… (w) : conn', got {line[:60]!r}")
        where = {"path": ctx.name, "line": no}
        ante = _indices(m.group(1), desc["inputs"], ctx, no, f"{key}.antecedent")
        cons = _indices(m.group(2), desc["outputs"], ctx, no, f"{key}.consequent")
        if any(n for _, n in cons):
            raise ctx.err(no, f"{key}.consequent", "negated consequents are not supported")
        weight = finite(m.group(3).strip(), where, f"{key}.weight")
        if not 0.0 <= weight <= 1.0:
            raise ctx.err(no, f"{key}.weight", f"{weight} outside [0, 1]")
        conn = m.group(4)
        if conn not in ("1", "2"):
            raise ctx.err(no, f"{key}.connection", f"{conn!r} must be 1 (AND) or 2 (OR)")
        rules.append(
            {
                "antecedents": [t for t, _ in ante],
                "negated": [n for _, n in ante],
                "consequents": [t for t, _ in cons],
                "weight": weight,
                "connective": "and" if conn == "1" else "or",
            }
        )
    return rules


def _indices(
    text: str, variables: list[Variable], ctx: FileContext, no: int, key: str
) -> list[tuple[int | None, bool]]:
    parts = text.split()
    if len(parts) != len(variables):
        raise ctx.err(no, key, f"{len(parts)} entries for {len(variables)} variables")
    out: list[tuple[int | None, bool]] = []
    for i, (p, var) in enumerate(zip(parts, variables, strict=True)):
        if not re.fullmatch(r"-?\d+", p):
            raise ctx.err(
                no, f"{key}[{i + 1}]", f"{p!r} is not a whole term index (hedges are not supported)"
            )
        k = int(p)
        if abs(k) > len(var["terms"]):
            raise ctx.err(
                no,
                f"{key}[{i + 1}]",
                f"term {abs(k)} of {var['name']!r}, which has {len(var['terms'])}",
            )
        out.append((None if k == 0 else abs(k) - 1, k < 0))
    return out


#: The two readers a ``.fis`` file is written for.
DIALECTS = ("matlab", "octave")

#: Width given to a vertical side for GNU Octave, relative to the variable's range: the
#: centroid of a paper output set moves by about 1e-10 (docs/INTEROP.md).
OCTAVE_SIDE = 1e-9


def dumps_fis(desc: Description, dialect: str = "matlab") -> str:
    """The ``.fis`` text of a description (numbers written to round-trip exactly).
    ``dialect``: ``"matlab"`` writes every shape as it is; ``"octave"`` gives a vertical
    side inside the range the width :data:`OCTAVE_SIDE` × range, the nearest shape GNU
    Octave's ``readfis`` accepts, and says so in a comment."""
    if dialect not in DIALECTS:
        raise FuzzyFileError(
            f"dialect: {dialect!r} is not one of {', '.join(DIALECTS)}",
            field="dialect",
            path="<export>",
        )
    check_description(desc)
    inv = {
        "and_op": {"min": "min", "product": "prod"},
        "or_op": {"max": "max", "probor": "probor"},
        "implication": {"min": "min", "product": "prod"},
        "aggregation": {"max": "max", "unbounded_sum": "sum", "probor": "probor"},
        "defuzzifier": _DEFUZZ,
    }
    methods = {}
    for key, table in inv.items():
        if desc[key] not in table:
            raise FuzzyFileError(
                f"{key} {desc[key]!r} has no .fis equivalent (allowed: {', '.join(table)})",
                field=key,
                path="<export>",
            )
        methods[key] = table[desc[key]]
    notes = [*scaling_notes(), *desc.get("notes", [])]
    out = [f"% {n}" for n in notes]
    # .fis has no field for it; read back by read_fis, a comment to everyone else.
    out.append(f"{_RESOLUTION_TAG}{int(desc.get('resolution', 1001))}")
    body = [
        "[System]",
        f"Name='{_name(desc['name'])}'",
        "Type='mamdani'",
        "Version=2.0",
        f"NumInputs={len(desc['inputs'])}",
        f"NumOutputs={len(desc['outputs'])}",
        f"NumRules={len(desc['rules'])}",
        f"AndMethod='{methods['and_op']}'",
        f"OrMethod='{methods['or_op']}'",
        f"ImpMethod='{methods['implication']}'",
        f"AggMethod='{methods['aggregation']}'",
        f"DefuzzMethod='{methods['defuzzifier']}'",
    ]
    for group, prefix in (("inputs", "Input"), ("outputs", "Output")):
        for i, var in enumerate(desc[group], start=1):
            body += ["", *_dump_variable(var, f"{prefix}{i}", out, dialect)]
    body += ["", "[Rules]"]
    for rule in desc["rules"]:
        ante = [
            "0" if t is None else str(-(t + 1) if n else t + 1)
            for t, n in zip(
                rule["antecedents"],
                rule["negated"] or [False] * len(rule["antecedents"]),
                strict=True,
            )
        ]
        cons = ["0" if t is None else str(t + 1) for t in rule["consequents"]]
        conn = 1 if rule["connective"] == "and" else 2
        body.append(f"{' '.join(ante)}, {' '.join(cons)} ({fmt(rule['weight'])}) : {conn}")
    return "\n".join([*out, *body]) + "\n"


def _name(name: str) -> str:
    if not name or re.search(r"['\s\x00-\x1f]", name):
        raise FuzzyFileError(
            f"name {name!r} cannot be written to a .fis file (no quotes or blanks)",
            field="name",
            path="<export>",
        )
    return name


def _dump_variable(var: Variable, sec: str, notes: list[str], dialect: str) -> list[str]:
    lo, hi = var["universe"]
    lines = [
        f"[{sec}]",
        f"Name='{_name(var['name'])}'",
        f"Range=[{fmt(lo)} {fmt(hi)}]",
        f"NumMFs={len(var['terms'])}",
    ]
    for j, (label, kind, params) in enumerate(var["terms"], start=1):
        mtype, p = _fis_mf(kind, list(params), lo, hi)
        if p != list(params) and kind in ("triangle", "trapezoid"):
            notes.append(
                f"% {sec}.MF{j} {label!r}: a vertical side at the end of the range, written "
                f"as {mtype} [{' '.join(fmt(v) for v in p)}], equal to "
                f"[{' '.join(fmt(v) for v in params)}] on the range (Octave needs strict order)"
            )
        if _vertical_inside(mtype, p) and dialect == "octave":
            widened = _widen(mtype, p, OCTAVE_SIDE * (hi - lo))
            notes.append(
                f"% {sec}.MF{j} {label!r}: a vertical side inside the range, written for GNU "
                f"Octave as {mtype} [{' '.join(fmt(v) for v in widened)}] instead of "
                f"[{' '.join(fmt(v) for v in p)}] (a side of width {fmt(OCTAVE_SIDE)} x range; "
                "memberships differ only on that side)"
            )
            p = widened
        elif _vertical_inside(mtype, p):
            notes.append(
                f"% {sec}.MF{j} {label!r}: a vertical side inside the range; valid MATLAB, "
                "but GNU Octave's fuzzy-logic-toolkit rejects it and no shape it accepts is "
                "equal to it"
            )
        lines.append(f"MF{j}='{_name(label)}':'{mtype}',[{' '.join(fmt(v) for v in p)}]")
    return lines


def _vertical_inside(mtype: str, p: list[float]) -> bool:
    """Whether a written trimf / trapmf still has a side of zero width."""
    if mtype == "trimf":
        return not p[0] < p[1] < p[2]
    if mtype == "trapmf":
        return not (p[0] < p[1] and p[2] < p[3])
    return False


def _widen(mtype: str, p: list[float], eps: float) -> list[float]:
    """``p`` with each vertical side given the width ``eps``, its outer foot moved out."""
    q = list(p)
    if mtype == "trimf":
        if q[0] == q[1]:
            q[0] = q[1] - eps
        if q[1] == q[2]:
            q[2] = q[1] + eps
    elif mtype == "trapmf":
        if q[0] == q[1]:
            q[0] = q[1] - eps
        if q[2] == q[3]:
            q[3] = q[2] + eps
    return q


def _fis_mf(kind: str, p: list[float], lo: float, hi: float) -> tuple[str, list[float]]:
    """MATLAB name and parameters; a shoulder at the end of the range gets its outer
    foot moved outside the range, which changes nothing on the range."""
    if kind == "gaussian":
        return "gaussmf", [p[1], p[0]]
    if kind == "triangle":
        left, c, h = p
        if left == c == lo and h > c:
            left = c - (h - c)
        if h == c == hi and c > left:
            h = c + (c - left)
        return "trimf", [left, c, h]
    if kind == "trapezoid":
        a, b, c, d = p
        if a == b == lo and d > b:
            a = b - (d - b)
        if d == c == hi and c > a:
            d = c + (c - a)
        return "trapmf", [a, b, c, d]
    return kind, p


def write_fis(
    desc: Description,
    path: str | os.PathLike[str],
    overwrite: bool = False,
    dialect: str = "matlab",
) -> None:
    """Writes :func:`dumps_fis` to ``path``; an existing file only with ``overwrite``."""
    text = dumps_fis(desc, dialect)
    write_text(path, text, overwrite)


__all__ = ["read_fis", "loads_fis", "dumps_fis", "write_fis"]
