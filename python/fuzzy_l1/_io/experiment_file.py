"""One experiment file: the scenario, the optional ``[fuzzy]`` and ``[pso]`` sections,
read from TOML with strict table checks and written back with section comments
(docs/SCENARIO_FILES.md lists every key)."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any

from .._files import atomic_write, check_output_file, head_bytes
from .._model.fuzzy_spec import FuzzySpec
from .._model.pso_settings import PsoSettings
from .._model.scenario import Scenario, register_file_format
from ..errors import FuzzyL1Error, OutputError, ScenarioFileError
from .fuzzy_tables import SECTION_NOTES, fuzzy_from_table, fuzzy_to_table
from .scenario_file import scenario_from_table, scenario_to_table, with_file
from .toml import Table, dumps, loads, read

__all__ = [
    "HEADER",
    "Parts",
    "check_experiment_path",
    "is_experiment_file",
    "parts_from_text",
    "read_parts",
    "write_parts",
]

#: ``(scenario, fuzzy spec or None, PSO settings or None)``: what one file holds.
Parts = tuple[Scenario, FuzzySpec | None, PsoSettings | None]

HEADER = (
    "fuzzy_l1 experiment (format 1): plant, L1 controller, gain schedule, reference,\n"
    "horizon, integrator, objective; optional [fuzzy] and [pso]. Units: s, rad/s.\n"
    "Every key is described in docs/SCENARIO_FILES.md."
)


def read_parts(path: str | os.PathLike[str]) -> Parts:
    """Reads an experiment file (errors name the file and the key)."""
    p = str(path)
    return _from_doc(read(p), p, Path(p).resolve().parent)


def parts_from_text(text: str, base: str | os.PathLike[str] = ".", name: str = "<text>") -> Parts:
    """Reads an experiment from TOML text (``base`` resolves relative CSV paths)."""
    if not isinstance(text, str):
        raise ScenarioFileError(f"{name}: expected TOML text (a str)", path=name)
    return _from_doc(loads(text, name), name, Path(base))


def to_table(
    scenario: Scenario, fuzzy: FuzzySpec | None, pso: PsoSettings | None
) -> dict[str, Any]:
    """The document (nested dicts) of an experiment, before TOML."""
    doc = scenario_to_table(scenario)
    if fuzzy is not None:
        doc["fuzzy"] = fuzzy_to_table(fuzzy)
    if pso is not None:
        doc["pso"] = _pso_table(pso)
    return doc


def write_parts(
    scenario: Scenario,
    fuzzy: FuzzySpec | None = None,
    pso: PsoSettings | None = None,
    path: str | os.PathLike[str] | None = None,
) -> str:
    """The TOML text of an experiment; written to ``path`` (atomically) when given.
    Reading it back gives equal parts. An existing file at ``path`` is replaced only if
    it is an experiment file written by fuzzy_l1 (it starts with the format header);
    anything else is an :class:`~fuzzy_l1.errors.OutputError` and is left untouched."""
    target = None if path is None else check_experiment_path(path)
    text = dumps(to_table(scenario, fuzzy, pso), header=HEADER, comments=SECTION_NOTES)
    if target is not None:
        atomic_write(target, text.encode("utf-8"))
    return text


#: How every experiment file this library writes begins.
_MAGIC = ("# " + HEADER.splitlines()[0]).encode("utf-8")


def is_experiment_file(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is a regular file that begins with the experiment header."""
    return head_bytes(path, len(_MAGIC)) == _MAGIC


def check_experiment_path(path: str | os.PathLike[str]) -> Path:
    """Refuse, before any work, an experiment-file path that cannot be written or that
    holds something other than an experiment file written by fuzzy_l1."""

    def error(message: str) -> OutputError:
        return OutputError(f"path: {message}", "path")

    return check_output_file(path, error, is_experiment_file, "fuzzy_l1 experiment file")


def _pso_table(p: PsoSettings) -> dict[str, Any]:
    d = dataclasses.asdict(p)
    if p.seed is None:
        d["seed"] = "random"  # TOML has no null; a missing seed means 0
    if p.bounds is None:
        del d["bounds"]
    else:
        d["bounds"] = [list(r) for r in p.bounds]
    return d


def _pso(t: Table) -> PsoSettings:
    t.check(tuple(f.name for f in dataclasses.fields(PsoSettings)))
    kw = dict(t.data)
    if isinstance(kw.get("seed"), str):
        if kw["seed"] != "random":
            t.error("seed", f'expected an integer >= 0 or "random", got {kw["seed"]!r}')
        kw["seed"] = None
    return PsoSettings(**kw)


def _from_doc(doc: dict[str, Any], path: str, base: Path) -> Parts:
    try:
        top = Table(doc, "", path)
        scenario = scenario_from_table(top, base, extra_sections=("fuzzy", "pso", "uncertainty"))
        fuzzy = fuzzy_from_table(top.sub("fuzzy")) if top.has("fuzzy") else None
        pso = _pso(top.sub("pso")) if top.has("pso") else None
        return scenario, fuzzy, pso
    except FuzzyL1Error as exc:
        raise with_file(exc, path) from None
    except (TypeError, ValueError, KeyError, AttributeError) as exc:
        # Defensive: a value of a shape no check anticipated still names the file.
        raise ScenarioFileError(f"{path}: cannot read the experiment: {exc}", path=path) from None


register_file_format(
    read=lambda path: read_parts(path)[0],
    write=lambda scenario, path=None: write_parts(scenario, path=path),
)
