"""The signal tables of a scenario file: ``[plant.disturbance]`` ⇄ :class:`Disturbance`
and ``[sensor.noise]`` ⇄ :class:`SensorNoise` (docs/SCENARIO_FILES.md). Keys are the
field names; a key the disturbance's ``kind`` does not use is an error, as elsewhere."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Literal

from .._model.signals import Disturbance, Sensor, SensorNoise
from .toml import Table

__all__ = [
    "DISTURBANCE_FIELDS",
    "NOISE_KEYS",
    "disturbance_from_table",
    "disturbance_table",
    "sensor_from_table",
    "sensor_table",
]

#: The keys each disturbance kind reads (``direction`` is read by all).
DISTURBANCE_FIELDS: dict[Literal["step", "sine", "chirp", "expr", "table"], tuple[str, ...]] = {
    "step": ("amplitude", "start", "direction"),
    "sine": ("amplitude", "frequency", "phase", "direction"),
    "chirp": ("amplitude", "frequency", "frequency_end", "duration", "direction"),
    "expr": ("expr", "direction"),
    "table": ("times", "values", "direction"),
}
NOISE_KEYS = ("std", "noise_dt", "bandwidth", "correlation_time", "seed")

#: ``(obj, keys, where, why) -> dict``: the scenario writer's strict field selection.
FieldsOf = Callable[[Any, tuple[str, ...], str, str], dict[str, Any]]
#: ``(table, allowed kinds, default) -> kind``: the reader's strict kind check.
KindOf = Callable[..., Any]


def disturbance_table(d: Disturbance, fields: FieldsOf) -> dict[str, Any]:
    """``[plant.disturbance]``: the kind and the keys it reads."""
    keys = DISTURBANCE_FIELDS[d.kind]
    return {"kind": d.kind, **fields(d, keys, "plant.disturbance", f"by kind {d.kind!r}")}


def disturbance_from_table(t: Table, kind_of: KindOf) -> Disturbance:
    kind = kind_of(t, DISTURBANCE_FIELDS, "sine")
    return Disturbance(kind=kind, **{k: t.get(k) for k in DISTURBANCE_FIELDS[kind] if t.has(k)})


def sensor_table(s: Sensor, fields: FieldsOf) -> dict[str, Any] | None:
    """``[sensor]`` with its ``noise`` table, or ``None`` for a noise-free sensor."""
    if s.noise is None:
        return None
    return {"noise": fields(s.noise, NOISE_KEYS, "sensor.noise", "")}


def sensor_from_table(t: Table) -> Sensor:
    t.check(("noise",))
    if not t.has("noise"):
        return Sensor()
    nz = t.sub("noise")
    nz.check(NOISE_KEYS)
    nz.require("std")
    return Sensor(noise=SensorNoise(**nz.data))
