"""Closed-loop simulation from Python: :func:`simulate`, :class:`SimResult`,
:func:`cost_batch`.

The heavy work runs in the Rust core with the interpreter lock released; Ctrl-C stops
it within milliseconds and raises ``KeyboardInterrupt``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, check_int, check_real, real_array
from ._html import inline_figure, section, table
from ._limits import MAX_WORKERS
from ._model.fuzzy_gain import FuzzyGain
from ._model.scenario import Scenario
from ._native import _core
from ._plotting import plot_response
from .errors import ConfigError, OutOfRangeError, ShapeError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "DTYPES",
    "SCHEDULE_INPUTS",
    "SimResult",
    "check_dtype",
    "simulate",
    "cost_batch",
    "resolve_gain",
]

#: Inputs of a gain schedule's fuzzy system: the normalised ``e_n`` and ``ė_n``
#: (docs/MODEL.md §3), in this order.
SCHEDULE_INPUTS = 2


@dataclass(frozen=True, eq=False)
class SimResult:
    """One closed-loop run, sampled every ``scenario.sample_dt``.

    Arrays have one entry per sample (``t = 0`` included; fewer if the run diverged):
    ``t`` (s), ``r``, ``y``, ``e = r − y``, ``u`` (total plant input ``u_ad − kmᵀx``),
    ``u_ad``, ``k`` (the gain in force), ``x`` and ``x_hat`` (shape ``(n_samples, n)``),
    ``omega_hat``, ``theta_hat``, ``sigma_hat``, and ``noise`` (shape ``(n_samples, n)``,
    the sensor noise the controller measured, zeros without noise). ``y`` and ``e`` are
    the true output and error; ``u`` is what the controller sent (from the measured state).
    ``cost`` is the objective J on the true output (or the finite divergence penalty),
    ``metrics`` a dict of ISE, IAE, RMS e, max|e|, max|u| (samples), peak|u| (every step),
    TV(u), k range, ``noise_rms`` (RMS of the noise on the measured output, ``cᵀn``) and
    event counts.
    ``integrator`` is the scheme the result came from, ``"multirate"`` or ``"rk4"``;
    ``integrator_note`` (the default path, docs/MODEL.md §6.4) says why it is RK4 when the
    multirate scheme was asked for (a shape it is not checked on, or a failed step check,
    with the time and the deviation), at which step RK4 ran where the stiffness needed a
    finer one, and how a divergence was confirmed on a finer RK4 grid; ``None`` when the
    run used what was asked for, unchecked or with every check passed.
    """

    scenario: Scenario
    gain: FuzzyGain | None
    t: FloatArray
    r: FloatArray
    y: FloatArray
    e: FloatArray
    u: FloatArray
    u_ad: FloatArray
    k: FloatArray
    x: FloatArray
    x_hat: FloatArray
    omega_hat: FloatArray
    theta_hat: FloatArray
    sigma_hat: FloatArray
    noise: FloatArray
    cost: float
    metrics: dict[str, Any] = field(default_factory=dict)
    diverged: bool = False
    t_diverged: float | None = None
    #: Bounded, but ``J`` reaches the divergence penalties (≥ 1e12, docs/MODEL.md §5.3), so
    #: it would rank behind diverged runs: flagged, ``J`` kept as computed.
    above_penalty: bool = False
    integrator: str = "rk4"
    integrator_note: str | None = None
    #: ``"continuous"`` or ``"discrete"`` (the deployed controller, sampled every
    #: ``sample_time`` s, see docs/DEPLOY.md).
    controller: str = "continuous"
    sample_time: float | None = None

    @property
    def label(self) -> str:
        """``"fixed k = …"`` or ``"fuzzy"``, for legends and tables."""
        if self.gain is None:
            return f"fixed k = {self.scenario.schedule.k_fixed:g}"
        return "fuzzy"

    def __repr__(self) -> str:
        state = f"diverged at t = {self.t_diverged:.4g} s" if self.diverged else "ok"
        if self.above_penalty:
            state = "bounded, J above the divergence penalty"
        return (
            f"SimResult({self.scenario.name!r}, {self.label}, J = {self.cost:.6g}, "
            f"max|u| = {self.metrics.get('max_abs_u', float('nan')):.4g}, {state}, "
            f"{len(self.t)} samples)"
        )

    def plot(self, **kwargs: Any) -> Figure:
        """Response figure (r and y, u, k, e); see :func:`fuzzy_l1.plotting.plot_response`."""
        return plot_response([self], **kwargs)

    def _repr_html_(self) -> str:
        """The headline figures as a notebook table (J, outcome, max|e|, max|u|, ISE,
        k range, integrator) beside the response figure where matplotlib is installed."""
        m = self.metrics
        state = f"diverged at t = {self.t_diverged:.4g} s" if self.diverged else "ok"
        rows = [
            ("gain", self.label),
            ("J", self.cost),
            ("outcome", state),
            ("max|e|", m.get("max_abs_e", float("nan"))),
            ("max|u| (samples)", m.get("max_abs_u", float("nan"))),
            ("peak|u| (every step)", m.get("peak_abs_u", float("nan"))),
            ("ISE", m.get("ise", float("nan"))),
            ("k range (1/s)", [m.get("k_min", float("nan")), m.get("k_max", float("nan"))]),
            ("samples", len(self.t)),
            ("integrator", self.integrator),
        ]
        return section(
            f"SimResult of {self.scenario.name!r}",
            table("run", rows),
            inline_figure(self.plot),
            notes=[self.integrator_note] if self.integrator_note else [],
        )


def check_schedule_gain(gain: FuzzyGain, field: str = "gain") -> FuzzyGain:
    """``gain`` if it can schedule ``k``: the schedule feeds it exactly the two signals
    ``(e_n, ė_n)``, so a system with another number of inputs is a :class:`ShapeError`
    (it would otherwise run as the fixed gain, no rule ever firing)."""
    if gain.n_inputs != SCHEDULE_INPUTS:
        raise ShapeError(
            f"{field}: the gain schedule feeds {SCHEDULE_INPUTS} inputs (e_n, de_n) to the "
            f"fuzzy system, which has {gain.n_inputs}",
            field=field,
        )
    return gain


def resolve_gain(gain: FuzzyGain | ArrayLike | None) -> FuzzyGain | None:
    """``None`` (fixed gain), a two-input :class:`FuzzyGain`, or 9 paper output-MF
    parameters."""
    if gain is None:
        return None
    if isinstance(gain, FuzzyGain):
        return check_schedule_gain(gain)
    if isinstance(gain, (str, bytes, dict)):
        raise ConfigError(
            "gain: expected None, a FuzzyGain or 9 output-MF parameters", field="gain"
        )
    return FuzzyGain.paper(gain)


def _check_scenario(scenario: Any) -> Scenario:
    if not isinstance(scenario, Scenario):
        raise ConfigError(
            f"scenario: expected a Scenario, got {type(scenario).__name__}", field="scenario"
        )
    return scenario


#: Float types of the deployed controller.
DTYPES = ("f32", "f64")

#: Most samples of computation delay of a discrete run (the core's limit).
MAX_DELAY_SAMPLES = 1000


def check_dtype(dtype: Any) -> str:
    """``dtype`` if it is ``"f32"`` or ``"f64"``, else a :class:`ConfigError` on ``dtype``."""
    if not isinstance(dtype, str) or dtype not in DTYPES:
        raise ConfigError(f"dtype: {dtype!r} is not one of 'f32', 'f64'", field="dtype")
    return dtype


def simulate(
    scenario: Scenario,
    gain: FuzzyGain | ArrayLike | None = None,
    *,
    controller: str = "continuous",
    sample_time: float | None = None,
    delay_samples: int = 0,
    dtype: str = "f64",
) -> SimResult:
    """Runs ``scenario`` with the fixed gain (``gain=None``), a :class:`FuzzyGain`, or the
    paper FLC with the 9 output-MF parameters ``gain`` (array-like of length 9).

    ``controller="discrete"`` runs the deployed controller instead (docs/DEPLOY.md): the
    plant integrated by RK4 at ``scenario.dt`` with the input held, the controller
    stepped every ``sample_time`` s (a multiple of ``dt``; with a fuzzy gain it must
    divide ``schedule.gain_period``) in ``dtype`` (``"f32"`` or ``"f64"``), its output
    applied ``delay_samples`` samples late. ``omega_hat`` is then 1 and ``theta_hat`` 0
    (the discrete law estimates ``σ̂`` only) and ``sigma_hat`` is ``σ̂_m``."""
    scenario = _check_scenario(scenario)
    g = resolve_gain(gain)
    system = None if g is None else g.system
    if controller == "continuous":
        raw = _core.simulate(scenario.model, system, True)
        ts = None
    elif controller == "discrete":
        if sample_time is None:
            raise ConfigError("sample_time: the discrete controller needs one (s)", "sample_time")
        ts = check_real(sample_time, "sample_time", low=0.0, low_open=True)
        d = check_int(delay_samples, "delay_samples", 0, MAX_DELAY_SAMPLES)
        raw = _core.simulate_discrete(scenario.model, system, ts, check_dtype(dtype), d, True)
    else:
        raise ConfigError(
            f"controller: {controller!r} is not one of 'continuous', 'discrete'", "controller"
        )
    return SimResult(
        scenario=scenario,
        gain=g,
        cost=float(raw["cost"]),
        metrics=dict(raw["metrics"]),
        diverged=bool(raw["diverged"]),
        t_diverged=raw["t_diverged"],
        above_penalty=bool(raw["above_penalty"]),
        integrator=str(raw["integrator"]) if ts is None else "rk4",
        integrator_note=raw["integrator_note"] if ts is None else None,
        t=raw["t"],
        r=raw["r"],
        y=raw["y"],
        e=raw["e"],
        u=raw["u"],
        u_ad=raw["u_ad"],
        k=raw["k"],
        x=raw["x"],
        x_hat=raw["x_hat"],
        omega_hat=raw["omega_hat"],
        theta_hat=raw["theta_hat"],
        sigma_hat=raw["sigma_hat"],
        noise=raw["noise"],
        controller=controller,
        sample_time=ts,
    )


def _check_workers(workers: Any) -> int | None:
    if workers is None:
        return None
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise OutOfRangeError(f"workers: {workers!r} must be an integer >= 1", field="workers")
    if workers > MAX_WORKERS:  # before the core's conversion, which overflows past 2**64
        raise OutOfRangeError(
            f"workers: {workers} is out of range, allowed 1 to {MAX_WORKERS}", field="workers"
        )
    return int(workers)


def cost_batch(scenario: Scenario, params: ArrayLike, *, workers: int | None = None) -> FloatArray:
    """Objective ``J`` of the paper FLC for every row of ``params`` (shape ``(n, 9)``),
    evaluated in parallel on ``workers`` threads (default: all cores, or
    ``RAYON_NUM_THREADS``). Returns shape ``(n,)``; diverging rows get the finite penalty
    ``1e12 · (2 − t_div/T)``. Bit-identical for any ``workers``. The integrator used is
    ``scenario.model.integrator`` (with ``scenario.model.integrator_note``)."""
    scenario = _check_scenario(scenario)
    workers = _check_workers(workers)
    arr = real_array(params, "params")
    if arr.ndim != 2 or arr.shape[1] != 9:
        raise ShapeError(f"params: expected shape (n, 9), got {arr.shape}", field="params")
    return np.asarray(_core.cost_batch(scenario.model, np.ascontiguousarray(arr), workers))
