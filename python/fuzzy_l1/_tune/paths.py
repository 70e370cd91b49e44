"""Named tuning parameters: dotted paths into the gain schedule and the scenario.

A path has the dotted syntax of :class:`~fuzzy_l1.Uncertainty`, with ``["label"]`` or
``[i]`` to pick a term:

- ``gain.inputs[i].terms["M"].params`` (every parameter of a term) or ``...params[j]``,
  ``gain.output.terms["S"].params[1]``: membership parameters of a :class:`FuzzyGain`;
- ``gain.rules[r].weight``: a rule's weight (bounds in ``[0, 1]``);
- ``gain.kp``, ``gain.kd``, ``gain.ke``: the schedule's scalings, the same numbers as
  ``schedule.kp`` … (they live in the scenario, the system reads normalised inputs);
- ``gain.params[j]`` (or ``gain.params``): the paper family's 9 output parameters
  (docs/MODEL.md §4), when the gain is the paper family;
- any number of the scenario: ``schedule.k_fixed``, ``l1.gamma``, ``l1.filter_num[0]``,
  ``plant.input_channel.omega_a`` … (a tuple such as ``l1.filter_num`` stands for each
  of its entries).

:func:`resolve` expands a ``{path: (low, high)}`` mapping into one :class:`Coord` per
tuned number, checking each path against the gain and the scenario; every error names
the path.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from numbers import Real
from typing import Any

from .._model.fuzzy_gain import FuzzyGain, FuzzyVariable
from .._model.paper import PAPER_BOUNDS
from .._model.scenario import Scenario
from .._robust.uncertainty import Uncertainty
from ..errors import ConfigError, NonFiniteError, OutOfRangeError, ShapeError
from .repair import check_param_bounds

__all__ = ["Coord", "resolve", "SCALINGS"]

#: The gain paths that name a scaling of the schedule, and the scenario field behind each.
SCALINGS = {"kp": "schedule.kp", "kd": "schedule.kd", "ke": "schedule.ke"}

_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]|\[\"([^\"]*)\"\]|\['([^']*)'\]")

Token = str | int | tuple[str]


@dataclass(frozen=True)
class Coord:
    """One tuned number: its leaf ``path``, where it goes (``target`` ``"term"``,
    ``"weight"``, ``"paper"`` or ``"scenario"``), its place there (``var`` = input index or
    -1 for the output, ``term``, ``index`` = parameter, rule or paper index;
    ``scenario_path`` for scenario numbers), its ``low``/``high`` bounds and its current
    ``value``."""

    path: str
    target: str
    low: float
    high: float
    value: float
    var: int = -1
    term: int = 0
    index: int = 0
    scenario_path: str = ""


def _tokens(path: Any) -> list[Token]:
    """``'gain.output.terms["S"].params[1]'`` → ``["gain", "output", "terms", ("S",),
    "params", 1]`` (a quoted key is a 1-tuple)."""
    if not isinstance(path, str) or not path:
        raise ConfigError(f"params: a path must be a non-empty string, got {path!r}", "params")
    out: list[Token] = []
    pos = 0
    while pos < len(path):
        m = _TOKEN.match(path, pos)
        if m is None or (pos == 0 and path.startswith(".")):
            raise ConfigError(f"{path}: cannot read the path at {path[pos:]!r}", path)
        name, idx, k1, k2 = m.groups()
        out.append(name if name is not None else int(idx) if idx is not None else (k1 or k2,))
        pos = m.end()
    return out


def _bounds(path: str, spec: Any, n: int) -> list[tuple[float, float]]:
    """``n`` checked ``(low, high)`` pairs: one pair for every entry, or one per entry."""
    pairs: Any = spec
    if isinstance(spec, (tuple, list)) and len(spec) == 2 and all(_is_real(v) for v in spec):
        pairs = [spec] * n
    if not isinstance(pairs, (tuple, list)) or len(pairs) != n:
        raise ShapeError(
            f"{path}: bounds must be (low, high) or {n} such pairs, got {spec!r}", path
        )
    out = []
    for pair in pairs:
        if not (isinstance(pair, (tuple, list)) and len(pair) == 2 and all(map(_is_real, pair))):
            raise ShapeError(f"{path}: bounds must be (low, high) numbers, got {pair!r}", path)
        low, high = float(pair[0]), float(pair[1])
        if not (math.isfinite(low) and math.isfinite(high)):
            raise NonFiniteError(f"{path}: bounds must be finite, got ({low}, {high})", path)
        if not low < high:
            raise OutOfRangeError(f"{path}: low {low} must be below high {high}", path)
        out.append((low, high))
    return out


def _is_real(v: Any) -> bool:
    return isinstance(v, Real) and not isinstance(v, bool)


def _term_index(var: FuzzyVariable, key: Token, path: str) -> int:
    if isinstance(key, tuple):
        return var.index(key[0], path)
    if isinstance(key, int) and key < len(var.terms):
        return key
    raise OutOfRangeError(f"{path}: {var.name!r} has {len(var.terms)} terms", path)


def _leaf(path: str, rest: list[Token], n: int) -> list[int]:
    """The entries ``rest`` picks of an ``n``-vector: all (``[]``) or ``[j]``."""
    if not rest:
        return list(range(n))
    if len(rest) == 1 and isinstance(rest[0], int):
        if rest[0] >= n:
            raise OutOfRangeError(f"{path}: index {rest[0]} out of range (length {n})", path)
        return [rest[0]]
    raise ConfigError(f"{path}: nothing to tune below {rest[0]!r}", path)


def _term_coords(path: str, tok: list[Token], gain: FuzzyGain, spec: Any) -> list[Coord]:
    """``gain.inputs[i].terms[..].params[..]`` or ``gain.output.terms[..].params[..]``."""
    if tok[1] == "inputs":
        if len(tok) < 3 or not isinstance(tok[2], int) or tok[2] >= len(gain.inputs):
            raise OutOfRangeError(f"{path}: the gain has {len(gain.inputs)} inputs", path)
        var_i, var, rest = tok[2], gain.inputs[tok[2]], tok[3:]
    else:
        var_i, var, rest = -1, gain.output, tok[2:]
    if len(rest) < 3 or rest[0] != "terms" or rest[2] != "params":
        raise ConfigError(f"{path}: expected ...terms[<label>].params[<j>]", path)
    t = _term_index(var, rest[1], path)
    term = var.terms[t]
    entries = _leaf(path, rest[3:], len(term.params))
    coords = []
    for j, (low, high) in zip(entries, _bounds(path, spec, len(entries)), strict=True):
        leaf = _name(var_i, term.label, j)
        check_param_bounds(term.kind, j, low, high, var.universe, leaf)
        value = term.params[j]
        coords.append(Coord(leaf, "term", low, high, value, var_i, t, j))
    return coords


def _name(var_i: int, label: str, j: int) -> str:
    where = "gain.output" if var_i < 0 else f"gain.inputs[{var_i}]"
    return f'{where}.terms["{label}"].params[{j}]'


def _gain_coords(path: str, tok: list[Token], gain: FuzzyGain, spec: Any) -> list[Coord]:
    head = tok[1] if len(tok) > 1 else None
    if head in ("inputs", "output"):
        return _term_coords(path, tok, gain, spec)
    if head == "rules":
        if len(tok) != 4 or not isinstance(tok[2], int) or tok[3] != "weight":
            raise ConfigError(f"{path}: expected gain.rules[<r>].weight", path)
        if tok[2] >= len(gain.rules):
            raise OutOfRangeError(f"{path}: the gain has {len(gain.rules)} rules", path)
        ((low, high),) = _bounds(path, spec, 1)
        if not (0.0 <= low and high <= 1.0):
            raise OutOfRangeError(f"{path}: a rule weight needs bounds in [0, 1]", path)
        return [Coord(path, "weight", low, high, gain.rules[tok[2]].weight, index=tok[2])]
    if head == "params" and gain.params is not None:
        entries = _leaf(path, tok[2:], 9)
        coords = []
        for j, (low, high) in zip(entries, _bounds(path, spec, len(entries)), strict=True):
            lo, hi = PAPER_BOUNDS[j]
            if not (lo <= low and high <= hi):
                raise OutOfRangeError(
                    f"gain.params[{j}]: bounds [{low}, {high}] outside the paper box [{lo}, {hi}]",
                    f"gain.params[{j}]",
                )
            coords.append(
                Coord(f"gain.params[{j}]", "paper", low, high, float(gain.params[j]), index=j)
            )
        return coords
    known = "inputs[i], output, rules[r].weight, kp, kd, ke" + (
        ", params" if gain.params is not None else ""
    )
    raise ConfigError(f"{path}: the gain has no part {head!r} (known: {known})", path)


def _scenario_value(scenario: Scenario, parts: list[Token], path: str) -> Any:
    obj: Any = scenario
    for p in parts:
        if isinstance(p, int):
            if not isinstance(obj, tuple) or p >= len(obj):
                n = len(obj) if isinstance(obj, tuple) else 0
                raise OutOfRangeError(f"{path}: index {p} out of range (length {n})", path)
            obj = obj[p]
        else:
            if obj is None or not dataclasses.is_dataclass(obj):
                raise ConfigError(f"{path}: is {obj!r} in this scenario, nothing to tune", path)
            obj = getattr(obj, str(p))
    return obj


def _scenario_coords(path: str, scenario: Scenario, spec: Any) -> list[Coord]:
    tok = _tokens(path)
    if any(isinstance(t, tuple) for t in tok):
        raise ConfigError(f'{path}: scenario paths take [index], not ["key"]', path)
    if tok[0] == "scenario":
        raise ConfigError(f"{path}: name a number of the scenario, not the scenario", path)
    Uncertainty({path: 0.0})  # the field names, checked against the scenario's types
    value = _scenario_value(scenario, tok, path)
    if isinstance(value, tuple) and all(_is_real(v) for v in value):
        leaves = [(f"{path}[{j}]", float(v)) for j, v in enumerate(value)]
    elif _is_real(value):
        leaves = [(path, float(value))]
    else:
        raise ConfigError(f"{path}: is {value!r}, not a number", path)
    pairs = _bounds(path, spec, len(leaves))
    return [
        Coord(leaf, "scenario", lo, hi, v, scenario_path=leaf)
        for (leaf, v), (lo, hi) in zip(leaves, pairs, strict=True)
    ]


def resolve(params: Mapping[str, Any], gain: FuzzyGain, scenario: Scenario) -> list[Coord]:
    """One :class:`Coord` per tuned number of ``params`` (``{path: bounds}``), in order;
    a number named twice is a :class:`ConfigError`."""
    if not isinstance(params, Mapping) or not params:
        raise ConfigError("params: expected a non-empty {path: (low, high)}", "params")
    coords: list[Coord] = []
    for path, spec in params.items():
        tok = _tokens(path)
        if tok[0] == "gain" and len(tok) == 2 and tok[1] in SCALINGS:
            coords += [
                dataclasses.replace(c, path=path)
                for c in _scenario_coords(SCALINGS[str(tok[1])], scenario, spec)
            ]
        elif tok[0] == "gain":
            coords += _gain_coords(path, tok, gain, spec)
        else:
            coords += _scenario_coords(path, scenario, spec)
    seen: set[str] = set()
    for c in coords:
        key = c.scenario_path or c.path
        if key in seen:
            raise ConfigError(f"{c.path}: named twice", c.path)
        seen.add(key)
    return coords
