"""Scenario ⇄ TOML tables: the layout of the ``[plant]``, ``[l1]``, ``[schedule]``,
``[reference]`` and ``[integrator]`` sections and the top-level keys of a scenario file
(docs/SCENARIO_FILES.md).

Keys are the field names of the dataclasses in :mod:`fuzzy_l1._model.scenario`, so an error
raised while validating a field names the key to fix. Reading is strict: an unknown key,
or a key that the section's ``kind`` does not use, is an error. Writing emits exactly the
fields that matter; a field that the kind ignores but that differs from its default
cannot be written (that would silently change the experiment) and raises instead.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Literal, TypeVar

from .._model.reference import REFERENCE_FIELDS, Reference, read_csv_columns
from .._model.scenario import (
    DRIVE_KINDS,
    NONLINEARITY_KINDS,
    GainScheduleSettings,
    InputChannel,
    Integrator,
    L1Settings,
    Plant,
    Scenario,
    Unmodeled,
)
from ..errors import ConfigError, FuzzyL1Error, ScenarioFileError
from .signal_tables import (
    disturbance_from_table,
    disturbance_table,
    sensor_from_table,
    sensor_table,
)
from .toml import Table

__all__ = ["FORMAT", "scenario_to_table", "scenario_from_table", "with_file"]

#: Version of the file layout (the ``format`` key).
FORMAT = 1

TOP_KEYS = ("format", "name", "t_end", "dt", "sample_dt", "gamma1", "gamma2")
SECTIONS = ("plant", "l1", "schedule", "reference", "integrator", "sensor")
CHANNEL_FIELDS: dict[Literal["identity", "lag", "gain"], tuple[str, ...]] = {
    "identity": (),
    "lag": ("omega_a",),
    "gain": ("gain",),
}
INTEGRATOR_FIELDS: dict[Literal["rk4", "multirate"], tuple[str, ...]] = {
    "rk4": (),
    "multirate": (
        "macro_step",
        "ratio",
        "correctors",
        "startup_step",
        "startup_ratio",
        "startup_correctors",
        "startup_time",
        "fallback",
    ),
}
PLANT_KEYS = (
    "A",
    "b",
    "c",
    "poles",
    "km",
    "nonlinearity",
    "nonlinearity_weights",
    "input_delay",
    "x0",
)
L1_KEYS = tuple(f.name for f in dataclasses.fields(L1Settings))
SCHEDULE_KEYS = tuple(f.name for f in dataclasses.fields(GainScheduleSettings))


# ----------------------------------------------------------------------------- writing
def _default(f: dataclasses.Field[Any]) -> Any:
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return dataclasses.MISSING


def _plain(v: Any) -> Any:
    if isinstance(v, tuple):
        return [_plain(x) for x in v]
    if isinstance(v, complex):
        return [v.real, v.imag]
    return v


def _fields(obj: Any, keys: tuple[str, ...], where: str, why: str) -> dict[str, Any]:
    """``keys`` of ``obj`` as plain values (``None`` left out); raises if another field
    (besides ``kind``) differs from its default."""
    for f in dataclasses.fields(obj):
        if f.name in keys or f.name == "kind":
            continue
        default = _default(f)
        value = getattr(obj, f.name)
        if (
            default is not dataclasses.MISSING
            and value != default
            and not dataclasses.is_dataclass(value)
        ):
            raise ConfigError(
                f"{where}.{f.name} = {value!r} is not used {why}, so it cannot be written "
                "to a scenario file (reset it to its default)",
                field=f"{where}.{f.name}",
            )
    return {k: _plain(getattr(obj, k)) for k in keys if getattr(obj, k) is not None}


def _reference_table(ref: Reference, where: str = "reference") -> dict[str, Any]:
    keys = REFERENCE_FIELDS[ref.kind]
    d = {"kind": ref.kind, **_fields(ref, keys, where, f"by kind {ref.kind!r}")}
    if ref.kind == "sum":
        d["terms"] = [_reference_table(t, f"{where}.terms[{i}]") for i, t in enumerate(ref.terms)]
    return d


def scenario_to_table(sc: Scenario) -> dict[str, Any]:
    """The scenario as nested plain tables, in file order."""
    p = sc.plant
    nl_keys: tuple[str, ...] = ("nonlinearity_weights",) if p.nonlinearity == "linear" else ()
    # The delay is written only when set, so files without one stay as they were.
    nl_keys += ("input_delay",) if p.input_delay != 0.0 else ()
    nl_keys += ("x0",)  # None (rest) is left out
    plant = _fields(p, ("A", "b", "c", "poles", "km", "nonlinearity", *nl_keys), "plant", "")
    ch = p.input_channel
    plant["input_channel"] = {
        "kind": ch.kind,
        **_fields(ch, CHANNEL_FIELDS[ch.kind], "plant.input_channel", f"by kind {ch.kind!r}"),
    }
    if p.unmodeled is not None:
        um = p.unmodeled
        keys = ("num", "den", "drive") + (("drive_weights",) if um.drive == "linear" else ())
        plant["unmodeled"] = _fields(um, keys, "plant.unmodeled", f"by drive {um.drive!r}")
    if p.disturbance is not None:
        plant["disturbance"] = disturbance_table(p.disturbance, _fields)
    integ = sc.integrator
    sensor = sensor_table(sc.sensor, _fields)
    return {
        "format": FORMAT,
        "name": sc.name,
        "t_end": sc.t_end,
        "dt": sc.dt,
        "sample_dt": sc.sample_dt,
        "gamma1": sc.gamma1,
        "gamma2": sc.gamma2,
        "plant": plant,
        "l1": _fields(sc.l1, L1_KEYS, "l1", ""),
        "schedule": _fields(sc.schedule, SCHEDULE_KEYS, "schedule", ""),
        "reference": _reference_table(sc.reference),
        "integrator": {
            "kind": integ.kind,
            **_fields(
                integ, INTEGRATOR_FIELDS[integ.kind], "integrator", f"by kind {integ.kind!r}"
            ),
        },
        **({} if sensor is None else {"sensor": sensor}),
    }


# ----------------------------------------------------------------------------- reading
def with_file(exc: FuzzyL1Error, path: str) -> FuzzyL1Error:
    """The same error class with the file named first (``exc.path`` set)."""
    if isinstance(exc, ScenarioFileError) and exc.path is not None:
        return exc
    new = type(exc)(f"{path}: {exc}", field=exc.field)
    new.path = path  # type: ignore[attr-defined]
    return new


_Kind = TypeVar("_Kind", bound=str)


def _kind(t: Table, allowed: dict[_Kind, tuple[str, ...]], default: _Kind) -> _Kind:
    kind = t.string("kind", default)
    if kind not in allowed:
        t.error("kind", f"{kind!r} is not one of {', '.join(allowed)}")
    used = ("kind", *allowed[kind])
    others = sorted({k for ks in allowed.values() for k in ks} - set(used))
    for k in t.data:
        if k in others:
            t.error(k, f"not used by kind {kind!r} (its keys: {', '.join(used)})")
    t.check(used)
    return kind


def _poles(t: Table) -> tuple[complex, ...]:
    raw = t.get("poles")
    if not isinstance(raw, list) or not all(
        isinstance(p, list) and len(p) == 2 and all(_is_num(x) for x in p) for p in raw
    ):
        t.error(
            "poles", "expected a list of [re, im] pairs, e.g. [[-21.0, 0.743], [-21.0, -0.743]]"
        )
    return tuple(complex(float(re), float(im)) for re, im in raw)


def _is_num(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _plant(t: Table) -> Plant:
    t.check((*PLANT_KEYS, "input_channel", "unmodeled", "disturbance"))
    for k in ("A", "b", "c", "nonlinearity"):
        t.require(k)
    nl = t.string("nonlinearity")
    if t.has("nonlinearity_weights") and nl != "linear":
        t.error("nonlinearity_weights", 'used only with nonlinearity = "linear"')
    keys = ("A", "b", "c", "km", "nonlinearity_weights")
    kw: dict[str, Any] = {k: t.get(k) for k in keys}
    for k in ("input_delay", "x0"):
        if t.has(k):
            kw[k] = t.get(k)
    if t.has("disturbance"):
        kw["disturbance"] = disturbance_from_table(t.sub("disturbance"), _kind)
    kw["nonlinearity"] = nl
    kw["poles"] = _poles(t) if t.has("poles") else None
    if not t.has("input_channel"):
        t.error("input_channel", "missing (a table with kind = identity, lag or gain)")
    ch = t.sub("input_channel")
    kind = _kind(ch, CHANNEL_FIELDS, "identity")
    kw["input_channel"] = InputChannel(
        kind=kind, **{k: ch.get(k) for k in CHANNEL_FIELDS[kind] if ch.has(k)}
    )
    if t.has("unmodeled"):
        um = t.sub("unmodeled")
        um.check(("num", "den", "drive", "drive_weights"))
        for k in ("num", "den", "drive"):
            um.require(k)
        drive = um.string("drive")
        if um.has("drive_weights") and drive != "linear":
            um.error("drive_weights", 'used only with drive = "linear"')
        kw["unmodeled"] = Unmodeled(**um.data)
    return Plant(**kw)


def _reference(t: Table, base: Path) -> Reference:
    kinds = {k: v for k, v in REFERENCE_FIELDS.items()}
    kinds["sampled"] = (*kinds["sampled"], "file", "time_column", "value_column")
    kind = _kind(t, kinds, "cosine")
    kw: dict[str, Any] = {k: t.get(k) for k in REFERENCE_FIELDS[kind] if t.has(k)}
    if kind == "sum":
        kw["terms"] = tuple(_term(sub, base) for sub in t.subs("terms")) if t.has("terms") else ()
    if kind == "sampled" and t.has("file"):
        if t.has("times") or t.has("values"):
            t.error("file", "give either file or times and values, not both")
        csv_path = base / str(t.string("file"))
        try:
            kw["times"], kw["values"] = read_csv_columns(
                csv_path, t.get("time_column", 0), t.get("value_column", 1)
            )
        except OSError as exc:
            t.error("file", f"cannot read {csv_path}: {exc.strerror}")
        except ConfigError as exc:
            t.error("file", str(exc))
    return Reference(kind=kind, **kw)


def _term(t: Table, base: Path) -> Reference:
    try:
        return _reference(t, base)
    except ScenarioFileError:
        raise
    except FuzzyL1Error as exc:
        field = (exc.field or "reference").replace("reference", t.name, 1)
        msg = str(exc).replace("reference", t.name, 1)
        raise type(exc)(msg, field=field) from None


def _integrator(t: Table) -> Integrator:
    kind = _kind(t, INTEGRATOR_FIELDS, "multirate")
    return Integrator(kind=kind, **{k: t.get(k) for k in INTEGRATOR_FIELDS[kind] if t.has(k)})


def scenario_from_table(doc: Table, base: Path, extra_sections: tuple[str, ...] = ()) -> Scenario:
    """Builds (and so validates) the scenario of a parsed file. ``base`` resolves relative
    paths (CSV references); ``extra_sections`` are further allowed top-level tables."""
    doc.check((*TOP_KEYS, *SECTIONS, *extra_sections))
    fmt = doc.get("format", FORMAT)
    if fmt != FORMAT:
        doc.error("format", f"{fmt!r} is not a known format (this version reads {FORMAT})")
    for k in ("plant", "reference"):
        if not doc.has(k):
            doc.error(k, "missing section")
    kw: dict[str, Any] = {k: doc.get(k) for k in TOP_KEYS[1:] if doc.has(k)}
    kw["plant"] = _plant(doc.sub("plant"))
    if doc.has("l1"):
        l1 = doc.sub("l1")
        l1.check(L1_KEYS)
        kw["l1"] = L1Settings(**l1.data)
    if doc.has("schedule"):
        sch = doc.sub("schedule")
        sch.check(SCHEDULE_KEYS)
        kw["schedule"] = GainScheduleSettings(**sch.data)
    kw["reference"] = _reference(doc.sub("reference"), base)
    if doc.has("integrator"):
        kw["integrator"] = _integrator(doc.sub("integrator"))
    if doc.has("sensor"):
        kw["sensor"] = sensor_from_table(doc.sub("sensor"))
    return Scenario(**kw)


__all__ += ["NONLINEARITY_KINDS", "DRIVE_KINDS"]
