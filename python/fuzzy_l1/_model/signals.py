"""The plant signals a robustness study perturbs the loop with (docs/MODEL.md §1): the
external disturbance ``Plant.disturbance`` and the sensor noise ``Scenario.sensor.noise``.

Both are pure functions of ``t`` (and, for the noise, of its seed), evaluated by the core
exactly where each integrator asks, so a run is deterministic and independent of the
integrator and its step. The initial states are plain fields: ``Plant.x0`` and
``L1Settings.xhat0``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from .._checks import number, real_array
from ..errors import ConfigError

__all__ = ["DISTURBANCE_KINDS", "Disturbance", "Sensor", "SensorNoise"]

#: Kinds of :class:`Disturbance`.
DISTURBANCE_KINDS = ("step", "sine", "chirp", "expr", "table")


def _floats(value: Any, field_name: str) -> tuple[float, ...]:
    return tuple(float(v) for v in real_array(value, field_name, 1))


def _set(obj: Any, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


@dataclass(frozen=True)
class Disturbance:
    """An external disturbance ``d(t)`` at the plant (docs/MODEL.md §1).

    It enters with the matched uncertainty, ``ẋ = A x + b (W{u} + f + d)``, or, with
    ``direction`` (length n) given, through that unmatched direction instead:
    ``ẋ = A x + b (W{u} + f) + direction · d``. ``kind``:

    - ``"step"``: ``amplitude`` for ``t ≥ start`` (s), 0 before;
    - ``"sine"``: ``amplitude · sin(frequency·t + phase)`` (``frequency`` in rad/s);
    - ``"chirp"``: ``amplitude · sin φ(t)``, the frequency swept linearly from
      ``frequency`` to ``frequency_end`` (rad/s) over ``[0, duration]`` s, then held;
    - ``"expr"``: ``expr``, an expression of ``t`` (docs/EXPRESSIONS.md);
    - ``"table"``: samples ``(times, values)`` read by linear interpolation, held
      outside them.

    A step after ``t = 0`` is a jump, handled like a jump of the reference.
    """

    kind: Literal["step", "sine", "chirp", "expr", "table"] = "sine"
    amplitude: float = 1.0
    frequency: float = 1.0
    phase: float = 0.0
    start: float = 0.0
    frequency_end: float = 10.0
    duration: float = 1.0
    expr: str | None = None
    times: tuple[float, ...] | None = None
    values: tuple[float, ...] | None = None
    direction: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if self.kind not in DISTURBANCE_KINDS:
            raise ConfigError(
                f"plant.disturbance.kind: {self.kind!r} is not one of "
                f"{', '.join(DISTURBANCE_KINDS)}",
                field="plant.disturbance.kind",
            )
        for name in ("amplitude", "frequency", "phase", "start", "frequency_end", "duration"):
            _set(self, name, number(getattr(self, name), f"plant.disturbance.{name}"))
        for name in ("times", "values", "direction"):
            if getattr(self, name) is not None:
                _set(self, name, _floats(getattr(self, name), f"plant.disturbance.{name}"))
        if self.kind == "expr" and (not isinstance(self.expr, str) or not self.expr.strip()):
            raise ConfigError(
                f"plant.disturbance.expr: kind 'expr' needs an expression of t, got {self.expr!r}",
                field="plant.disturbance.expr",
            )
        if self.kind == "table" and (self.times is None or self.values is None):
            raise ConfigError(
                "plant.disturbance.times: kind 'table' needs times and values",
                field="plant.disturbance.times",
            )

    def to_core(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "kind": self.kind,
            "amplitude": self.amplitude,
            "frequency": self.frequency,
            "phase": self.phase,
            "start": self.start,
            "frequency_end": self.frequency_end,
            "duration": self.duration,
            "direction": None if self.direction is None else list(self.direction),
        }
        if self.kind == "expr":
            d["expr"] = self.expr
        if self.kind == "table":
            d["times"] = list(self.times or ())
            d["values"] = list(self.values or ())
        return d


@dataclass(frozen=True)
class SensorNoise:
    """Additive, band-limited noise on the state the controller measures (docs/MODEL.md
    §1): the controller reads ``x + n(t)``, the plant is not touched, and ``J`` is
    scored on the true output.

    Per state, white Gaussian samples are held for ``noise_dt`` s and passed through a
    first-order filter with ``bandwidth`` (rad/s) or ``correlation_time`` τ (s) (give at
    most one; neither means τ = ``noise_dt``), scaled so that ``n`` has standard
    deviation ``std[i]`` (one per state, ≥ 0) at the hold instants and autocorrelation
    ``exp(−|Δ|/τ)`` at lags that are multiples of ``noise_dt``. ``seed`` (an integer in
    ``[0, 2⁶⁴)``) fixes the samples; ``n`` is a function of ``t`` and the seed only.
    ``noise_dt`` must be a multiple of the integration tick (``dt`` for RK4, the start-up
    step for the multirate scheme).
    """

    std: tuple[float, ...] = (0.0,)
    noise_dt: float = 1e-3
    bandwidth: float | None = None
    correlation_time: float | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        _set(self, "std", _floats(self.std, "sensor.noise.std"))
        _set(self, "noise_dt", number(self.noise_dt, "sensor.noise.noise_dt"))
        for name in ("bandwidth", "correlation_time"):
            if getattr(self, name) is not None:
                _set(self, name, number(getattr(self, name), f"sensor.noise.{name}"))
        seed: Any = self.seed
        if isinstance(seed, float) and seed.is_integer():
            seed = int(seed)  # a drawn value: distributions give floats
        if isinstance(seed, bool) or not hasattr(seed, "__index__") or not 0 <= int(seed) < 2**64:
            raise ConfigError(
                f"sensor.noise.seed: expected an integer in [0, 2^64), got {seed!r}",
                field="sensor.noise.seed",
            )
        _set(self, "seed", int(seed))

    def to_core(self) -> dict[str, Any]:
        return {
            "std": list(self.std),
            "noise_dt": self.noise_dt,
            "bandwidth": self.bandwidth,
            "correlation_time": self.correlation_time,
            "seed": self.seed,
        }


@dataclass(frozen=True)
class Sensor:
    """What the controller measures: the plant state, with ``noise`` (a
    :class:`SensorNoise`) added when given."""

    noise: SensorNoise | None = None

    def __post_init__(self) -> None:
        if self.noise is not None and not isinstance(self.noise, SensorNoise):
            raise ConfigError("sensor.noise: expected a SensorNoise", field="sensor.noise")

    def to_core(self) -> dict[str, Any]:
        return {"noise": None if self.noise is None else self.noise.to_core()}
