"""A small, exact TOML writer and a strict table reader, for scenario files.

Reading uses the standard library's :mod:`tomllib`. Writing needs no dependency: scenario
data are only tables, strings, booleans, integers, floats and arrays of them, and floats
are written with :func:`repr`, the shortest text that reads back as the same double, so
``read(dumps(d)) == d`` exactly.
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from .errors import ScenarioFileError

__all__ = ["dumps", "read", "Table"]

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")
#: Numbers per line in a long one-dimensional array.
_PER_LINE = 6


def _key(k: str) -> str:
    return k if _BARE.match(k) else json.dumps(k)


def _scalar(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        # JSON string escapes are a subset of TOML basic-string escapes; JSON leaves DEL
        # raw, which TOML forbids.
        return json.dumps(v, ensure_ascii=False).replace("\x7f", "\\u007f")
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def _inline(v: Any) -> str:
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_inline(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_inline(x) for x in v) + "]"
    return _scalar(v)


def _value(v: Any) -> str:
    """A value on the right of ``key =``; long or nested arrays span several lines."""
    if not isinstance(v, (list, tuple)):
        return _inline(v)
    flat = all(not isinstance(x, (list, tuple, dict)) for x in v)
    if flat and len(v) <= _PER_LINE:
        return _inline(v)
    if flat:
        rows = [v[i : i + _PER_LINE] for i in range(0, len(v), _PER_LINE)]
        body = "".join("    " + ", ".join(_scalar(x) for x in r) + ",\n" for r in rows)
    else:
        body = "".join(f"    {_inline(x)},\n" for x in v)
    return "[\n" + body + "]"


def _is_table_array(v: Any) -> bool:
    """A list of tables that holds tables itself is written as ``[[name]]`` sections; a
    list of flat tables stays an inline array."""
    return (
        isinstance(v, list)
        and bool(v)
        and all(isinstance(x, dict) for x in v)
        and any(isinstance(y, (dict, list)) and _nested(y) for x in v for y in x.values())
    )


def _nested(y: Any) -> bool:
    return isinstance(y, dict) or (isinstance(y, list) and any(isinstance(z, dict) for z in y))


def _body(lines: list[str], d: dict, prefix: tuple[str, ...], comments: dict[str, str]) -> None:
    tables = []
    for k, v in d.items():
        if isinstance(v, dict) or _is_table_array(v):
            tables.append((k, v))
        else:
            lines.append(f"{_key(k)} = {_value(v)}")
    for k, v in tables:
        path = (*prefix, k)
        name = ".".join(_key(p) for p in path)
        note = comments.get(".".join(path))
        items = [v] if isinstance(v, dict) else v
        for item in items:
            lines.append("")
            if note:
                lines.extend(f"# {c}".rstrip() for c in note.splitlines())
                note = None
            lines.append(f"[{name}]" if isinstance(v, dict) else f"[[{name}]]")
            _body(lines, item, path, comments)


def dumps(doc: dict, *, header: str = "", comments: dict[str, str] | None = None) -> str:
    """``doc`` as TOML text. ``header`` becomes leading comment lines; ``comments`` maps a
    dotted table name to a comment written above that table."""
    lines = [f"# {c}".rstrip() for c in header.splitlines()] if header else []
    _body(lines, doc, (), comments or {})
    return "\n".join(lines).lstrip("\n") + "\n"


def read(path: str | Path) -> dict:
    """Parses a TOML file; syntax errors become :class:`ScenarioFileError` with the line
    and column."""
    p = str(path)
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioFileError(f"{p}: invalid TOML: {exc}", path=p) from None
    except UnicodeDecodeError as exc:
        raise ScenarioFileError(f"{p}: not UTF-8 text: {exc}", path=p) from None
    except OSError as exc:
        raise ScenarioFileError(f"{p}: cannot read: {exc.strerror}", path=p) from None


class Table:
    """One table of a file being read, with its dotted name, for precise errors.

    Reading is strict: :meth:`check` rejects every key not in the allowed set, naming it
    and listing what is allowed.
    """

    def __init__(self, data: Any, name: str, file: str) -> None:
        self.name, self.file = name, file
        if not isinstance(data, dict):
            self.error(None, f"expected a table, got {_kind_of(data)}")
        self.data: dict = data

    def key(self, k: str | None) -> str:
        if k is None:
            return self.name
        return f"{self.name}.{k}" if self.name else k

    def error(self, k: str | None, message: str) -> None:
        key = self.key(k)
        where = f"{key}: " if key else ""
        raise ScenarioFileError(f"{self.file}: {where}{message}", field=key or None, path=self.file)

    def check(self, allowed: Iterable[str], note: str = "") -> None:
        allowed = tuple(allowed)
        for k in self.data:
            if k not in allowed:
                hint = f" {note}" if note else ""
                self.error(k, f"unknown key{hint}; allowed here: {', '.join(allowed)}")

    def has(self, k: str) -> bool:
        return k in self.data

    def get(self, k: str, default: Any = None) -> Any:
        return self.data.get(k, default)

    def require(self, k: str) -> Any:
        if k not in self.data:
            self.error(k, "missing")
        return self.data[k]

    def string(self, k: str, default: str | None = None) -> str | None:
        v = self.data.get(k, default)
        if v is not None and not isinstance(v, str):
            self.error(k, f"expected a string, got {_kind_of(v)}")
        return v

    def sub(self, k: str) -> Table:
        return Table(self.data[k], self.key(k), self.file)

    def subs(self, k: str) -> list[Table]:
        v = self.data[k]
        if not isinstance(v, list):
            self.error(k, f"expected an array of tables, got {_kind_of(v)}")
        return [Table(x, f"{self.key(k)}[{i}]", self.file) for i, x in enumerate(v)]


def _kind_of(v: Any) -> str:
    if isinstance(v, dict):
        return "a table"
    if isinstance(v, list):
        return "an array"
    return f"{type(v).__name__} {v!r}"
