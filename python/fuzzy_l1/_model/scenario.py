"""Scenarios: one frozen, validated description of a complete experiment.

A :class:`Scenario` is checked when it is built: the Python side normalises shapes and
types, then the Rust core designs the controller (``km``, ``P``, ``kg``) and rejects
anything it cannot run, so an invalid scenario never exists. ``dataclasses.replace``
works on every class here and re-validates.

Signals can be written as expressions (docs/EXPRESSIONS.md): a ``Plant.nonlinearity`` or
``Unmodeled.drive`` string that is not a built-in name, and ``Reference(kind="expr")``.
They are compiled once by the core when the scenario is built. Scenarios are read from and
written to TOML files with :meth:`Scenario.from_toml` / :meth:`Scenario.to_toml`
(docs/SCENARIO_FILES.md).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, cast

import numpy as np

from .._checks import is_real_number, number, real_array
from .._interop.lti import loop_system, plant_matrices, siso_polynomials
from .._native import _core
from ..errors import ConfigError, ShapeError
from .display import scenario_html
from .reference import Reference
from .signals import Disturbance, Sensor, SensorNoise

__all__ = [
    "InputChannel",
    "Unmodeled",
    "Plant",
    "L1Settings",
    "GainScheduleSettings",
    "Reference",
    "Integrator",
    "Scenario",
    "Disturbance",
    "Sensor",
    "SensorNoise",
]


def _floats(value: Any, field_name: str, ndim: int) -> tuple[Any, ...]:
    """``value`` as nested tuples of floats with exactly ``ndim`` dimensions (real
    numbers only: strings, bools and complex numbers are refused, not converted)."""
    arr = real_array(value, field_name, ndim)
    if ndim == 1:
        return tuple(float(v) for v in arr)
    return tuple(tuple(float(v) for v in row) for row in arr)


def _poles(value: Any) -> tuple[complex, ...]:
    """``plant.poles`` as complex numbers; each must be a number (a string is refused)."""
    items = list(np.atleast_1d(np.asarray(value, dtype=object)).ravel())
    if np.ndim(value) > 1 or not all(
        isinstance(p, (complex, np.complexfloating)) or is_real_number(p) for p in items
    ):
        raise ShapeError(
            "plant.poles: expected a 1-D array of complex numbers", field="plant.poles"
        )
    return tuple(complex(p) for p in items)


def _set(obj: Any, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


def _normalise_numbers(obj: Any, prefix: str, names: tuple[str, ...]) -> None:
    for name in names:
        _set(obj, name, number(getattr(obj, name), f"{prefix}{name}"))


#: The experiment file format, ``{"read": path -> Scenario, "write": (Scenario, path) -> str}``.
#: It lives in the I/O layer above this one (:mod:`fuzzy_l1._io`), which fills it in when
#: it is imported (``import fuzzy_l1`` always does), so the model needs no upward import.
_FILE_FORMAT: dict[str, Callable[..., Any]] = {}


def register_file_format(read: Callable[..., Any], write: Callable[..., Any]) -> None:
    """Installs the reader and writer behind :meth:`Scenario.from_toml` / ``to_toml``."""
    _FILE_FORMAT.update(read=read, write=write)


#: Built-in names of ``Plant.nonlinearity`` (the core's, but ``expr``); any other string is
#: an expression.
NONLINEARITY_KINDS = tuple(k for k in _core.KINDS["nonlinearity"] if k != "expr")
#: Built-in names of ``Unmodeled.drive``; any other string is an expression.
DRIVE_KINDS = tuple(k for k in _core.KINDS["drive"] if k != "expr")
#: Kinds of ``InputChannel`` and of ``Integrator``.
CHANNEL_KINDS: tuple[str, ...] = tuple(_core.KINDS["input_channel"])
INTEGRATOR_KINDS: tuple[str, ...] = tuple(_core.KINDS["integrator"])


def _check_other_fields(cls: Any, fields: dict[str, Any], taken: set[str], prefix: str) -> None:
    """The keyword arguments of a ``from_control`` are fields of ``cls`` not taken by the
    system itself; anything else is a :class:`ConfigError` (not Python's TypeError)."""
    allowed = {f.name for f in dataclasses.fields(cls)} - taken
    unknown = sorted(set(fields) - allowed)
    if unknown:
        raise ConfigError(
            f"{prefix}{unknown[0]}: not a field from_control takes here (allowed: "
            f"{', '.join(sorted(allowed))})",
            field=f"{prefix}{unknown[0]}",
        )


def _check_signal(value: Any, field_name: str, builtins: tuple[str, ...]) -> None:
    """A built-in name or a non-empty expression string (compiled later, by the core)."""
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(
            f"{field_name}: expected one of {', '.join(builtins)} or an expression string, "
            f"got {value!r}",
            field=field_name,
        )


def _signal_core(value: str, builtins: tuple[str, ...]) -> dict[str, Any]:
    if value in builtins:
        return {"kind": value}
    return {"kind": "expr", "expr": value}


def is_expression(value: str, builtins: tuple[str, ...]) -> bool:
    """Whether a nonlinearity / drive string is an expression rather than a built-in."""
    return value not in builtins


@dataclass(frozen=True)
class InputChannel:
    """The unknown input channel ``W{u}``.

    ``kind``: ``"identity"``; ``"lag"`` = ``omega_a/(s + omega_a)`` (rad/s, unit DC gain);
    ``"gain"`` = static gain ``gain``.
    """

    kind: Literal["identity", "lag", "gain"] = "lag"
    omega_a: float = 75.0
    gain: float = 1.0

    def __post_init__(self) -> None:
        if self.kind not in CHANNEL_KINDS:
            raise ConfigError(
                f"plant.input_channel.kind: {self.kind!r} is not one of {', '.join(CHANNEL_KINDS)}",
                field="plant.input_channel.kind",
            )
        _normalise_numbers(self, "plant.input_channel.", ("omega_a", "gain"))

    def to_core(self) -> dict[str, Any]:
        return {"kind": self.kind, "omega_a": self.omega_a, "gain": self.gain}


@dataclass(frozen=True)
class Unmodeled:
    """Unmodeled dynamics ``z(s) = N(s)/D(s) v(s)`` (coefficients highest power first).

    ``drive`` picks ``v(x, t)``: ``"paper2"`` = ``x1 sin(0.2 t) + x2``; ``"linear"`` =
    ``drive_weights · x``; any other string is an expression of ``x1..xn`` and ``t``
    (``"x1*sin(0.2*t) + x2"``).
    """

    num: tuple[float, ...] = (1.0, -1.0)
    den: tuple[float, ...] = (1.0, 3.0, 2.0)
    drive: str = "paper2"
    drive_weights: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        _set(self, "num", _floats(self.num, "plant.unmodeled.num", 1))
        _set(self, "den", _floats(self.den, "plant.unmodeled.den", 1))
        if self.drive_weights is not None:
            _set(
                self,
                "drive_weights",
                _floats(self.drive_weights, "plant.unmodeled.drive_weights", 1),
            )
        _check_signal(self.drive, "plant.unmodeled.drive", DRIVE_KINDS)
        if self.drive == "linear" and self.drive_weights is None:
            raise ConfigError(
                "plant.unmodeled.drive_weights: required when drive = 'linear'",
                field="plant.unmodeled.drive_weights",
            )

    @classmethod
    def from_control(cls, sys: Any, drive: str = "paper2", drive_weights: Any = None) -> Unmodeled:
        """The block ``N(s)/D(s)`` of a SISO continuous-time ``control.TransferFunction``
        (its ``num`` and ``den``, leading zeros dropped), driven by ``drive``."""
        num, den = siso_polynomials(sys, "plant.unmodeled")
        return cls(num=num or (0.0,), den=den, drive=drive, drive_weights=drive_weights)

    def to_core(self) -> dict[str, Any]:
        drive = _signal_core(self.drive, DRIVE_KINDS)
        if self.drive == "linear":
            drive["weights"] = list(self.drive_weights or ())
        return {"num": list(self.num), "den": list(self.den), "drive": drive}


@dataclass(frozen=True)
class Plant:
    """``ẋ = A x + b (W{u} + f(x, z, t))``, ``y = c x``, ``u = u_ad − kmᵀ x`` (docs/MODEL.md §1).

    Give exactly one of ``poles`` (desired eigenvalues of ``Am = A − b kmᵀ``, complex
    numbers in conjugate pairs, rad/s) or ``km``. ``nonlinearity`` is ``"paper1"``,
    ``"paper2"``, ``"zero"``, ``"linear"`` (then ``nonlinearity_weights`` · x), or any
    other string, read as an expression of ``x1..xn``, ``z``, ``t`` and ``u``
    (``"2*x1^2 + x2*cos(x2^2)"``); there ``u`` is the input the plant actually receives,
    ``W{u}`` (the lag state for a lag channel). ``input_delay`` τ ≥ 0 (s): a transport
    delay of ``u`` at the plant input, ``W{u(t − τ)}`` with ``u = 0`` before ``t = 0``;
    τ > 0 needs at least one integration tick and less than ``t_end``; the multirate
    integrator runs it on RK4 with ``fallback`` on and needs the lag channel with it off
    (docs/MODEL.md §1). ``x0``: the initial state (length n,
    default zeros). ``disturbance``: an external :class:`Disturbance` ``d(t)``.
    """

    A: tuple[tuple[float, ...], ...] = ((0.0, 1.0), (0.0, 0.0))
    b: tuple[float, ...] = (0.0, 1.0)
    c: tuple[float, ...] = (1.0, 0.0)
    poles: tuple[complex, ...] | None = (complex(-21.0, 0.743), complex(-21.0, -0.743))
    km: tuple[float, ...] | None = None
    input_channel: InputChannel = field(default_factory=InputChannel)
    unmodeled: Unmodeled | None = None
    nonlinearity: str = "paper1"
    nonlinearity_weights: tuple[float, ...] | None = None
    input_delay: float = 0.0
    x0: tuple[float, ...] | None = None
    disturbance: Disturbance | None = None

    def __post_init__(self) -> None:
        _normalise_numbers(self, "plant.", ("input_delay",))
        if self.x0 is not None:
            _set(self, "x0", _floats(self.x0, "plant.x0", 1))
        if self.disturbance is not None and not isinstance(self.disturbance, Disturbance):
            raise ConfigError(
                "plant.disturbance: expected a Disturbance", field="plant.disturbance"
            )
        _set(self, "A", _floats(self.A, "plant.A", 2))
        _set(self, "b", _floats(self.b, "plant.b", 1))
        _set(self, "c", _floats(self.c, "plant.c", 1))
        if (self.poles is None) == (self.km is None):
            raise ConfigError("plant.poles: give exactly one of poles or km", field="plant.poles")
        if self.poles is not None:
            poles = _poles(self.poles)
            _set(self, "poles", poles)
        if self.km is not None:
            _set(self, "km", _floats(self.km, "plant.km", 1))
        if self.nonlinearity_weights is not None:
            _set(
                self,
                "nonlinearity_weights",
                _floats(self.nonlinearity_weights, "plant.nonlinearity_weights", 1),
            )
        _check_signal(self.nonlinearity, "plant.nonlinearity", NONLINEARITY_KINDS)
        if self.nonlinearity == "linear" and self.nonlinearity_weights is None:
            raise ConfigError(
                "plant.nonlinearity_weights: required when nonlinearity = 'linear'",
                field="plant.nonlinearity_weights",
            )
        if not isinstance(self.input_channel, InputChannel):
            raise ConfigError(
                "plant.input_channel: expected an InputChannel", field="plant.input_channel"
            )
        if self.unmodeled is not None and not isinstance(self.unmodeled, Unmodeled):
            raise ConfigError("plant.unmodeled: expected an Unmodeled", field="plant.unmodeled")

    @property
    def n(self) -> int:
        """Plant order."""
        return len(self.b)

    @classmethod
    def from_control(cls, sys: Any, *, poles: Any = None, km: Any = None, **fields: Any) -> Plant:
        """The plant of a SISO continuous-time ``control.StateSpace`` (``A``, ``B``, ``C``
        as they are; ``D`` must be zero) or strictly proper ``control.TransferFunction``
        (realised in controllable canonical form: ``D(s) w = u``, ``x1 = w``, ``x2 = ẇ``,
        …, ``c`` the numerator, lowest power first; ``1/s²`` gives the paper's double
        integrator). Give exactly one of ``poles`` or ``km``; ``fields`` are the other
        :class:`Plant` fields (``input_channel``, ``unmodeled``, ``nonlinearity``, …) with
        their defaults. Validated as every plant is (docs/CONTROL.md)."""
        _check_other_fields(cls, fields, {"A", "b", "c", "poles", "km"}, "plant.")
        A, b, c = plant_matrices(sys, "plant.sys")
        return cls(A=A, b=b, c=c, poles=poles, km=km, **fields)

    def filled(self, name: str) -> Any:
        """The value of field ``name`` with a default of ``None`` spelled out (``x0``:
        zeros), so that one entry of it can be varied (``plant.x0[1]``)."""
        value = getattr(self, name)
        if name == "x0" and value is None:
            return (0.0,) * self.n
        return value

    def to_core(self) -> dict[str, Any]:
        nl = _signal_core(self.nonlinearity, NONLINEARITY_KINDS)
        if self.nonlinearity == "linear":
            nl["weights"] = list(self.nonlinearity_weights or ())
        return {
            "A": [list(r) for r in self.A],
            "b": list(self.b),
            "c": list(self.c),
            "poles": None if self.poles is None else [[p.real, p.imag] for p in self.poles],
            "km": None if self.km is None else list(self.km),
            "input_channel": self.input_channel.to_core(),
            "unmodeled": None if self.unmodeled is None else self.unmodeled.to_core(),
            "nonlinearity": nl,
            "input_delay": self.input_delay,
            "x0": None if self.x0 is None else list(self.x0),
            "disturbance": None if self.disturbance is None else self.disturbance.to_core(),
        }


@dataclass(frozen=True)
class L1Settings:
    """L1 adaptive controller settings (docs/MODEL.md §2).

    ``gamma``: adaptation gain Γ. ``Q``: Lyapunov weight (n × n, SPD). Parameter sets:
    ``omega_bounds = (ω_l, ω_u)`` with ``0 < ω_l < ω_u``, ``|θ̂| ≤ theta_bound``,
    ``|σ̂| ≤ sigma_bound``; ``eps``: projection tolerance. ``filter_num/den``: the
    strictly proper ``D(s)`` (highest power first; default ``1/s``). ``xhat0``: the
    predictor's initial state (length n; default: equal to ``Plant.x0``).
    """

    gamma: float = 1e6
    Q: tuple[tuple[float, ...], ...] | None = None
    omega_bounds: tuple[float, float] = (0.1, 10.0)
    theta_bound: float = 10.0
    sigma_bound: float = 100.0
    eps: float = 0.1
    filter_num: tuple[float, ...] = (1.0,)
    filter_den: tuple[float, ...] = (1.0, 0.0)
    xhat0: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        _normalise_numbers(self, "l1.", ("gamma", "theta_bound", "sigma_bound", "eps"))
        if self.xhat0 is not None:
            _set(self, "xhat0", _floats(self.xhat0, "l1.xhat0", 1))
        if self.Q is not None:
            _set(self, "Q", _floats(self.Q, "l1.Q", 2))
        bounds = _floats(self.omega_bounds, "l1.omega_bounds", 1)
        if len(bounds) != 2:
            raise ShapeError(
                f"l1.omega_bounds: expected (lower, upper), got {len(bounds)} numbers",
                field="l1.omega_bounds",
            )
        _set(self, "omega_bounds", bounds)
        _set(self, "filter_num", _floats(self.filter_num, "l1.filter_num", 1))
        _set(self, "filter_den", _floats(self.filter_den, "l1.filter_den", 1))

    @classmethod
    def from_control(cls, D: Any, **fields: Any) -> L1Settings:
        """Settings whose filter ``D(s)`` is the SISO continuous-time
        ``control.TransferFunction`` ``D`` (strictly proper and stable; the core checks);
        ``fields`` are the other settings."""
        _check_other_fields(cls, fields, {"filter_num", "filter_den"}, "l1.")
        num, den = siso_polynomials(D, "l1.filter")
        return cls(filter_num=num or (0.0,), filter_den=den, **fields)

    def to_core(self, n: int) -> dict[str, Any]:
        q = self.Q if self.Q is not None else tuple(np.eye(n).tolist())
        return {
            "gamma": self.gamma,
            "Q": [list(r) for r in q],
            "omega_bounds": list(self.omega_bounds),
            "theta_bound": self.theta_bound,
            "sigma_bound": self.sigma_bound,
            "eps": self.eps,
            "filter_num": list(self.filter_num),
            "filter_den": list(self.filter_den),
            "xhat0": None if self.xhat0 is None else list(self.xhat0),
        }


@dataclass(frozen=True)
class GainScheduleSettings:
    """Feedback-gain schedule constants (docs/MODEL.md §3).

    ``k_fixed``: the fixed gain (also used while ``|e| ≤ ke`` or when no rule fires);
    ``kp, kd``: input normalisation ``e_n = min(kp|e|, 1)``, ``ė_n = min(kd|ė|, 1)``;
    ``gain_period``: update period of the fuzzy gain in s (zero-order hold).
    """

    k_fixed: float = 20.0
    kp: float = 0.1
    kd: float = 0.05
    ke: float = 0.1
    gain_period: float = 1e-3

    def __post_init__(self) -> None:
        _normalise_numbers(self, "schedule.", ("k_fixed", "kp", "kd", "ke", "gain_period"))

    def to_core(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Integrator:
    """How the loop is integrated.

    ``kind="multirate"`` (the default): the plant on RK4 macro steps of ``macro_step`` s,
    the fast adaptation loop sub-stepped by RK4 at ``h·ω_f ≈ ratio`` with ``correctors``
    passes; during the first ``startup_time`` s (default ``6/|Re p|``) and after a
    reference step, macro steps of ``startup_step`` s with ``startup_ratio`` and
    ``startup_correctors``. The plant's macro step must stay small against its fastest
    pole: ``|p|·macro_step`` at most 0.025 (1e-3 s for poles −21, 2e-4 s for −84). Agrees
    with RK4 at a quarter of its step to 1e-6 in J on the shapes it is checked on, at a
    fraction of the cost (docs/PERFORMANCE.md).
    ``kind="rk4"``: classical RK4 with the scenario's fixed step ``dt`` (the reference).

    ``fallback`` (multirate only): on a shape outside what the scheme is checked on (plant
    order above 2, a filter other than ``c/s``, an input channel other than ``"lag"`` or a
    lag with ``omega_a`` below 45 rad/s or ``omega_a·macro_step`` above 0.09, a
    reference that jumps after ``t = 0`` or starts with ``|r(0)|`` above 1.5,
    ``|p|·macro_step`` above 0.025 for the poles of ``Am`` and of the unmodeled block) the
    runs use RK4 at ``dt`` instead;
    ``Scenario.model.integrator`` / ``integrator_note`` and ``SimResult.integrator`` /
    ``integrator_note`` say so. ``fallback=False`` runs the multirate scheme regardless.
    ``kind="rk4"`` never switches.
    """

    kind: Literal["rk4", "multirate"] = "multirate"
    macro_step: float = 1e-3
    ratio: float = 2.7
    correctors: int = 1
    startup_step: float = 2e-4
    startup_ratio: float = 0.25
    startup_correctors: int = 1
    startup_time: float | None = None
    fallback: bool = True

    def __post_init__(self) -> None:
        if self.kind not in INTEGRATOR_KINDS:
            raise ConfigError(
                f"integrator.kind: {self.kind!r} is not one of {', '.join(INTEGRATOR_KINDS)}",
                field="integrator.kind",
            )
        _normalise_numbers(
            self, "integrator.", ("macro_step", "ratio", "startup_step", "startup_ratio")
        )
        for name in ("correctors", "startup_correctors"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise ConfigError(
                    f"integrator.{name}: expected an integer, got {value!r}",
                    field=f"integrator.{name}",
                )
            _set(self, name, int(value))
        if self.startup_time is not None:
            _set(self, "startup_time", number(self.startup_time, "integrator.startup_time"))
        if not isinstance(self.fallback, (bool, np.bool_)):
            raise ConfigError(
                f"integrator.fallback: expected true or false, got {self.fallback!r}",
                field="integrator.fallback",
            )
        _set(self, "fallback", bool(self.fallback))

    def to_core(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Scenario:
    """A complete experiment: plant, controller, schedule, reference, horizon, objective.

    Times in s: ``t_end`` horizon, ``dt`` integration step, ``sample_dt`` sampling period
    of the objective ``J = Σ gamma1·e² + gamma2·u²`` and of recorded trajectories. Both
    ``sample_dt`` and ``schedule.gain_period`` must be integer multiples of ``dt`` (RK4)
    or of ``integrator.startup_step`` (multirate; and of ``dt`` too where the multirate
    scheme may fall back to RK4). ``integrator`` defaults to the multirate scheme.
    ``sensor``: what the controller measures (:class:`Sensor`; noise-free by default).
    """

    name: str = "custom"
    plant: Plant = field(default_factory=Plant)
    l1: L1Settings = field(default_factory=L1Settings)
    schedule: GainScheduleSettings = field(default_factory=GainScheduleSettings)
    reference: Reference = field(default_factory=Reference)
    t_end: float = 8.0
    dt: float = 1e-5
    sample_dt: float = 0.01
    gamma1: float = 1.0
    gamma2: float = 1e-3
    integrator: Integrator = field(default_factory=Integrator)
    sensor: Sensor = field(default_factory=Sensor)
    #: The compiled core model, set per instance in ``__post_init__``; declared as a
    #: ``ClassVar`` so that it stays out of the fields (``asdict``, ``==``, pickling).
    _model: ClassVar[_core.Model]

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise ConfigError(
                f"name: expected a string, got {type(self.name).__name__} {self.name!r}",
                field="name",
            )
        for name, cls in (
            ("plant", Plant),
            ("l1", L1Settings),
            ("schedule", GainScheduleSettings),
            ("reference", Reference),
            ("integrator", Integrator),
            ("sensor", Sensor),
        ):
            if not isinstance(getattr(self, name), cls):
                raise ConfigError(f"{name}: expected a {cls.__name__}", field=name)
        _normalise_numbers(self, "", ("t_end", "dt", "sample_dt", "gamma1", "gamma2"))
        # to_core() has the layout of the core's ModelSpec; the core checks its values.
        _set(self, "_model", _core.Model(cast("_core.ModelSpec", self.to_core())))

    def __reduce__(self) -> tuple[type[Scenario], tuple[Any, ...]]:
        # The compiled model is rebuilt (and re-validated) on unpickling.
        return (self.__class__, tuple(getattr(self, f.name) for f in dataclasses.fields(self)))

    @property
    def model(self) -> _core.Model:
        """The validated core model (designed ``km``, ``Am``, ``P``, ``kg``)."""
        return self._model

    @property
    def n_samples(self) -> int:
        """Number of samples over the horizon, ``t = 0`` included."""
        return int(self.model.n_samples)

    def to_core(self) -> dict[str, Any]:
        """The plain-data layout the Rust core reads."""
        return {
            "plant": self.plant.to_core(),
            "l1": self.l1.to_core(self.plant.n),
            "schedule": self.schedule.to_core(),
            "reference": self.reference.to_core(),
            "t_end": self.t_end,
            "dt": self.dt,
            "integrator": self.integrator.to_core(),
            "sample_dt": self.sample_dt,
            "gamma1": self.gamma1,
            "gamma2": self.gamma2,
            "sensor": self.sensor.to_core(),
        }

    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly description (complex poles as ``[re, im]``)."""
        d = self.to_core()
        d["name"] = self.name
        return d

    @classmethod
    def from_toml(cls, path: str | os.PathLike[str]) -> Scenario:
        """Reads the scenario of an experiment file (its ``[fuzzy]`` and ``[pso]``
        sections, if any, are checked too: see :func:`fuzzy_l1.load_experiment`). Errors
        name the file and the key."""
        scenario: Scenario = _FILE_FORMAT["read"](path)
        return scenario

    def to_toml(self, path: str | os.PathLike[str] | None = None) -> str:
        """The scenario as TOML text, written to ``path`` when given;
        ``Scenario.from_toml`` of it gives an equal scenario."""
        text: str = _FILE_FORMAT["write"](self, path)
        return text

    def linearised(
        self, k: float, omega: float = 1.0, *, which: str = "reference", form: str = "model"
    ) -> Any:
        """The reference system of docs/ANALYSIS.md §1 at the frozen filter gain ``k``
        (1/s) and input gain ``omega``, as a ``control.StateSpace`` (needs python-control):
        ``which="reference"`` (inputs ``r``, ``f``; outputs ``y``, ``u``, ``x1 … xn``),
        ``"open"`` (the loop opened at the plant input, negative-feedback convention, so
        ``control.stability_margins`` gives :func:`fuzzy_l1.analyze`'s margins) or
        ``"closed"`` (that loop closed). ``form``: ``"model"`` or ``"standard"``, as in
        :func:`fuzzy_l1.analyze`. States ``x1 … xn``, ``ua`` (lag channel, model form),
        ``xi1 …`` (the filter). See docs/CONTROL.md."""
        raw = _core.reference_loop(self.model, number(k, "k"), number(omega, "omega"), form)
        lag = form == "model" and self.plant.input_channel.kind == "lag"
        return loop_system(dict(raw), which, c=self.plant.c, lag=lag, name=self.name)

    def _repr_html_(self) -> str:
        """The designed controller as a notebook table (poles, km, kg, schedule)."""
        return scenario_html(self)

    def describe(self) -> dict[str, Any]:
        """The resolved design: ``km``, ``Am``, ``P``, ``kg`` and the poles of ``Am``; and
        the resolved signals: ``x0`` and ``xhat0`` (length-n arrays), ``disturbance`` and
        ``sensor_noise`` (their core layout, or ``None``)."""
        m = self.model
        x0 = np.asarray(self.plant.filled("x0"), dtype=float)
        xhat0 = x0 if self.l1.xhat0 is None else np.asarray(self.l1.xhat0, dtype=float)
        return {
            "km": np.asarray(m.km),
            "Am": np.asarray(m.am),
            "P": np.asarray(m.p),
            "kg": float(m.kg),
            "poles": np.asarray([complex(re, im) for re, im in m.poles]),
            "x0": x0,
            "xhat0": xhat0,
            "disturbance": None
            if self.plant.disturbance is None
            else self.plant.disturbance.to_core(),
            "sensor_noise": None if self.sensor.noise is None else self.sensor.noise.to_core(),
        }
