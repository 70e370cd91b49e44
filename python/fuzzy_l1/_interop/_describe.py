"""The neutral description of a Mamdani system, shared by the file codecs.

A description is a dict::

    {
      "name": str,
      "inputs":  [{"name": str, "universe": [lo, hi], "terms": [(label, kind, [p, ...])]}],
      "outputs": [same layout, at least one],
      "rules": [{"antecedents": [term index | None per input],
                 "negated": [bool per input],
                 "consequents": [term index | None per output],
                 "weight": float in [0, 1],
                 "connective": "and" | "or"}],
      "and_op": "min" | "product", "or_op": "max" | "probor",
      "implication": "min" | "product",
      "aggregation": "max" | "unbounded_sum" | "probor" | "bounded_sum",
      "defuzzifier": "centroid" | "bisector" | "mom" | "som" | "lom" | "weighted_average",
      "resolution": int,
      "notes": [str],     # free text written as comments
    }

``kind`` is the core's name: ``triangle (l, c, h)``, ``trapezoid (a, b, c, d)``,
``gaussian (mean, sigma)``, or a MATLAB name with MATLAB's parameter order
(``gauss2mf``, ``gbellmf``, ``sigmf``, ``dsigmf``, ``psigmf``, ``smf``, ``zmf``, ``pimf``,
``constant``). Term indices are 0-based.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeAlias, cast

from .._native import _core
from ..errors import FuzzyFileError, FuzzyL1Error

#: A system description (the layout above) and one of its variables.
Description: TypeAlias = dict[str, Any]
Variable: TypeAlias = dict[str, Any]

#: Parameter count of each membership kind.
PARAM_COUNT = {
    "triangle": 3,
    "trapezoid": 4,
    "gaussian": 2,
    "gauss2mf": 4,
    "gbellmf": 3,
    "sigmf": 2,
    "dsigmf": 4,
    "psigmf": 4,
    "smf": 2,
    "zmf": 2,
    "pimf": 4,
    "constant": 1,
}

#: Limits checked before and while parsing, so a hostile file cannot exhaust memory.
MAX_BYTES = 4 * 1024 * 1024
MAX_VARIABLES = 256
MAX_TERMS = 1024
MAX_RULES = 100_000

_AGGREGATIONS = {"max", "unbounded_sum", "probor", "bounded_sum"}
_DEFUZZIFIERS = {"centroid", "bisector", "mom", "som", "lom", "weighted_average"}


class FileContext:
    """The file a reader is in, for error messages that name it (``path:line: key: …``)."""

    def __init__(self, name: str) -> None:
        self.name = name

    def err(self, line: int | None, key: str, msg: str) -> FuzzyFileError:
        """A :class:`~fuzzy_l1.errors.FuzzyFileError` at ``line`` of this file, for ``key``."""
        return FuzzyFileError(f"{key}: {msg}", field=key, path=self.name, line=line)


def read_text(path: str | os.PathLike[str]) -> tuple[str, str]:
    """``(text, name)`` of a UTF-8 file no larger than :data:`MAX_BYTES`."""
    name = os.fspath(path)
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as exc:
        raise FuzzyFileError(f"cannot read: {exc.strerror}", path=name) from None
    if size > MAX_BYTES:
        raise FuzzyFileError(f"file is {size} bytes, more than the {MAX_BYTES} allowed", path=name)
    with p.open("rb") as fh:
        data = fh.read(MAX_BYTES + 1)
    if len(data) > MAX_BYTES:
        raise FuzzyFileError(f"file is more than the {MAX_BYTES} bytes allowed", path=name)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise FuzzyFileError(
            f"byte {exc.start} is not UTF-8", path=name, line=line, field="encoding"
        ) from None
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise FuzzyFileError("NUL character in a text file", path=name, line=line)
    return text, name


def write_text(path: str | os.PathLike[str], text: str, overwrite: bool) -> None:
    """Writes ``text``; an existing file is replaced only with ``overwrite``."""
    p = Path(path)
    if p.exists() and not overwrite:
        raise FuzzyFileError(
            "exists; pass overwrite=True (CLI: --force) to replace it", path=os.fspath(path)
        )
    p.write_text(text, encoding="utf-8")


def fmt(x: float) -> str:
    """Shortest text that reads back to the same double."""
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def finite(text: str, where: dict[str, Any], key: str) -> float:
    """Parses one finite number; errors name ``key`` at ``where``."""
    try:
        v = float(text)
    except ValueError:
        raise FuzzyFileError(f"{key}: {text!r} is not a number", field=key, **where) from None
    if not math.isfinite(v):
        raise FuzzyFileError(f"{key}: {text!r} is not finite", field=key, **where)
    return v


def check_description(desc: Description) -> None:
    """Checks the layout a writer relies on (the core validates values on compile)."""
    for group in ("inputs", "outputs"):
        if not desc.get(group):
            raise FuzzyFileError(f"description has no {group}", field=group, path="<memory>")
    for rule_i, rule in enumerate(desc["rules"]):
        if len(rule["antecedents"]) != len(desc["inputs"]) or len(rule["consequents"]) != len(
            desc["outputs"]
        ):
            raise FuzzyFileError(
                "rule arity does not match the variables", field=f"rules[{rule_i}]", path="<memory>"
            )
    if desc["aggregation"] not in _AGGREGATIONS:
        raise FuzzyFileError(
            f"aggregation {desc['aggregation']!r} unknown", field="aggregation", path="<memory>"
        )
    if desc["defuzzifier"] not in _DEFUZZIFIERS:
        raise FuzzyFileError(
            f"defuzzifier {desc['defuzzifier']!r} unknown", field="defuzzifier", path="<memory>"
        )


def scaling_notes() -> list[str]:
    """What the file cannot hold, written at the top of every exported file."""
    return [
        "Mamdani fuzzy system of a fuzzy_l1 gain schedule, on normalised inputs.",
        "Not part of this file: the schedule feeds it e_n = min(kp |e|, 1) and",
        "de_n = min(kd |de/dt|, 1), consults it only while |e| > ke, and uses the",
        "fixed gain otherwise or when no rule fires; see docs/INTEROP.md.",
    ]


def validate_variable(
    var: Variable,
    path: str,
    head: int | None,
    keys: Mapping[str, tuple[int | None, str]],
    key: str,
) -> None:
    """Compiles ``var`` alone in the core so that a bad shape (unordered triangle,
    ``sigma <= 0``, …) is reported here with the file, the line of its term and its key;
    ``keys`` maps term labels to ``(line, key)``."""
    try:
        spec = cast("_core.VariableSpec", var)  # its values are what the core checks here
        _core.FuzzySystem([spec], spec, [([0], 0, 1.0)])
    except FuzzyL1Error as exc:
        field = exc.field or ""
        label = field.rsplit(".", 1)[-1].split("[", 1)[0]
        line, sub = keys.get(label, (head, key))
        msg = str(exc)
        if field and msg.startswith(field):
            msg = msg[len(field) :].lstrip(": ")
        raise FuzzyFileError(f"{sub} ({label}): {msg}", field=sub, path=path, line=line) from None
