"""TOML for experiment files: written with :mod:`tomlkit`, read with the standard
library's :mod:`tomllib` into :class:`Table` views whose checks are strict.

tomlkit (rather than tomli-w) writes the files because they carry a comment above each
section saying what its keys mean, and because it keeps short arrays on one line. This
module only decides the layout (which values are tables, which arrays span lines);
tomlkit encodes every key and scalar (floats as their shortest round-trip text), so
``tomllib.loads(dumps(d)) == d`` exactly.
"""

from __future__ import annotations

import tomllib
from collections.abc import Iterable
from pathlib import Path
from typing import Any, NoReturn

import tomlkit

from .._files import check_nesting, read_limited
from .._limits import MAX_NESTING, MAX_TEXT_FILE_BYTES
from ..errors import ScenarioFileError

__all__ = ["dumps", "loads", "read", "Table"]

#: Longest one-dimensional array kept on one line.
_PER_LINE = 10


def _inline(v: Any) -> str:
    if isinstance(v, dict):
        return "{ " + ", ".join(_line(k, x) for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_inline(x) for x in v) + "]"
    return str(tomlkit.item(v).as_string())


def _value(v: Any) -> str:
    """A value on the right of ``key =``; long or nested arrays span several lines, one
    element a line."""
    if not isinstance(v, (list, tuple)):
        return _inline(v)
    if all(not isinstance(x, (list, tuple, dict)) for x in v) and len(v) <= _PER_LINE:
        return _inline(v)
    return "[\n" + "".join(f"    {_inline(x)},\n" for x in v) + "]"


def _line(k: str, v: Any) -> str:
    return f"{tomlkit.key(k).as_string()} = {_value(v)}"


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


def _body(
    lines: list[str], d: dict[str, Any], prefix: tuple[str, ...], comments: dict[str, str]
) -> None:
    tables: list[tuple[str, Any]] = []
    for k, v in d.items():
        if isinstance(v, dict) or _is_table_array(v):
            tables.append((k, v))
        else:
            lines.append(_line(k, v))
    for k, v in tables:
        path = (*prefix, k)
        name = ".".join(tomlkit.key(p).as_string() for p in path)
        note = comments.get(".".join(path))
        items = [v] if isinstance(v, dict) else v
        for item in items:
            lines.append("")
            if note:
                lines.extend(tomlkit.comment(c).as_string().rstrip() for c in note.splitlines())
                note = None
            lines.append(f"[{name}]" if isinstance(v, dict) else f"[[{name}]]")
            _body(lines, item, path, comments)


def dumps(doc: dict[str, Any], *, header: str = "", comments: dict[str, str] | None = None) -> str:
    """``doc`` as TOML text. ``header`` becomes leading comment lines; ``comments`` maps a
    dotted table name to a comment written above that table."""
    lines = [f"# {c}".rstrip() for c in header.splitlines()] if header else []
    _body(lines, doc, (), comments or {})
    return "\n".join(lines).lstrip("\n") + "\n"


def read(path: str | Path) -> dict[str, Any]:
    """Parses a TOML file; syntax errors become :class:`ScenarioFileError` with the line
    and column. The file must be a regular file (not a FIFO or a device) of at most
    ``MAX_TEXT_FILE_BYTES`` bytes, checked before it is read."""
    p = str(path)
    data = read_limited(path, MAX_TEXT_FILE_BYTES, lambda m: ScenarioFileError(m, path=p))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioFileError(f"{p}: not UTF-8 text: {exc}", path=p) from None
    return loads(text, p)


def loads(text: str, name: str) -> dict[str, Any]:
    """Parses TOML text named ``name`` (in messages): at most ``MAX_TEXT_FILE_BYTES``
    characters, arrays and tables nested at most ``MAX_NESTING`` deep."""
    if len(text) > MAX_TEXT_FILE_BYTES:
        raise ScenarioFileError(
            f"{name}: {len(text)} characters, over the limit of {MAX_TEXT_FILE_BYTES}", path=name
        )
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioFileError(f"{name}: invalid TOML: {exc}", path=name) from None
    except RecursionError:
        raise ScenarioFileError(
            f"{name}: nested deeper than the limit of {MAX_NESTING} levels", path=name
        ) from None
    check_nesting(doc, lambda m: ScenarioFileError(f"{name}: {m}", path=name))
    return doc


class Table:
    """One table of a file being read, with its dotted name, for precise errors.

    Reading is strict: :meth:`check` rejects every key not in the allowed set, naming it
    and listing what is allowed.
    """

    def __init__(self, data: Any, name: str, file: str) -> None:
        self.name, self.file = name, file
        if not isinstance(data, dict):
            self.error(None, f"expected a table, got {_kind_of(data)}")
        self.data: dict[str, Any] = data

    def key(self, k: str | None) -> str:
        """The dotted name of key ``k`` of this table (the table's own name for ``None``)."""
        if k is None:
            return self.name
        return f"{self.name}.{k}" if self.name else k

    def error(self, k: str | None, message: str) -> NoReturn:
        """Raises :class:`ScenarioFileError` naming the file and the dotted key ``k``."""
        key = self.key(k)
        where = f"{key}: " if key else ""
        raise ScenarioFileError(f"{self.file}: {where}{message}", field=key or None, path=self.file)

    def check(self, allowed: Iterable[str], note: str = "") -> None:
        """Raises for the first key not in ``allowed`` (``note`` is added to the message)."""
        names = tuple(allowed)
        for k in self.data:
            if k not in names:
                hint = f" {note}" if note else ""
                self.error(k, f"unknown key{hint}; allowed here: {', '.join(names)}")

    def has(self, k: str) -> bool:
        """Whether the table has key ``k``."""
        return k in self.data

    def get(self, k: str, default: Any = None) -> Any:
        """The raw value of ``k`` (``default`` when absent)."""
        return self.data.get(k, default)

    def require(self, k: str) -> Any:
        """The raw value of ``k``; raises when it is missing."""
        if k not in self.data:
            self.error(k, "missing")
        return self.data[k]

    def string(self, k: str, default: str | None = None) -> str | None:
        """The string value of ``k`` (``default`` when absent); raises for a non-string."""
        v = self.data.get(k, default)
        if v is not None and not isinstance(v, str):
            self.error(k, f"expected a string, got {_kind_of(v)}")
        return v

    def sub(self, k: str) -> Table:
        """The sub-table ``k`` as a :class:`Table`; raises when it is not a table."""
        return Table(self.data[k], self.key(k), self.file)

    def subs(self, k: str) -> list[Table]:
        """The array of tables ``k``, one :class:`Table` each; raises when it is not one."""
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
