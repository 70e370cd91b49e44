"""Design analysis of a scenario over a grid of frozen filter gains ``k`` and input gains
``ω``: the L1-norm stability condition, the margins and the certified gain range
(docs/ANALYSIS.md).

The numerical work is in the Rust core (``analysis`` module); this file chooses the grids,
shapes the arrays and states what the numbers do and do not prove.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._model.scenario import Scenario
from .._native import _core
from ..errors import ConfigError, NonFiniteError, OutOfRangeError
from .notes import notes_for
from .result import Interval, L1Analysis

__all__ = ["analyze", "delay_margin", "schedule_range"]

_FORMS = ("model", "standard")
Form = Literal["model", "standard"]


def delay_margin(
    scenario: Scenario, k: float, omega: float = 1.0, *, form: Form = "model"
) -> float:
    """Time-delay margin (s) at the plant input of the reference loop of ``scenario`` at the
    frozen filter gain ``k`` (1/s) and input gain ``omega``; 0 if that loop is unstable."""
    res = analyze(scenario, k=[k], omega=[omega], form=form, check_lipschitz=False)
    return float(res.tdm[0, 0])


def _axis(values: ArrayLike, name: str) -> NDArray[np.float64]:
    arr: NDArray[np.float64] = np.atleast_1d(np.asarray(values, dtype=float)).reshape(-1)
    if arr.size == 0:
        raise ConfigError(f"{name}: give at least one value", field=name)
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise NonFiniteError(f"{name}[{bad[0]}]: must be finite (got {arr[bad[0]]})", field=name)
    bad = np.flatnonzero(arr <= 0)
    if bad.size:
        raise OutOfRangeError(
            f"{name}[{bad[0]}]: {arr[bad[0]]} is out of range, allowed > 0", field=name
        )
    return arr


def schedule_range(gain: Any) -> tuple[float, float]:
    """A sound range of the gains a fuzzy schedule can output (1/s): a Mamdani output lies
    between the smallest left foot and the largest right foot of its output terms
    (clipped to the output universe). ``gain``: a :class:`FuzzyGain` or the 9 paper
    parameters. The fixed gain ``k_fixed`` (used while ``|e| ≤ ke``) is not included."""
    if gain is None:
        raise ConfigError('k="schedule": pass gain= (9 paper parameters or a FuzzyGain)', "gain")
    output = getattr(gain, "output", None)
    if output is not None:
        lo, hi = (float(v) for v in output.universe)
        feet = [(t.params[0], t.params[-1]) for t in output.terms if t.kind != "gaussian"]
        if feet and len(feet) == len(output.terms):
            lo = max(lo, min(float(f[0]) for f in feet))
            hi = min(hi, max(float(f[1]) for f in feet))
        return lo, hi
    mfs = np.asarray(_core.paper_output_mfs([float(v) for v in np.ravel(gain)]))
    return float(mfs[:, 0].min()), float(mfs[:, 2].max())


def _k_grid(scenario: Scenario, k: ArrayLike | str, gain: Any) -> NDArray[np.float64]:
    if isinstance(k, str):
        if k != "schedule":
            raise ConfigError(f'k: {k!r} is not a number, an array or "schedule"', field="k")
        lo, hi = schedule_range(gain)
        # The centroid never reaches a foot where the membership is zero; a k of exactly 0
        # is no filter at all, so the grid starts just above it.
        lo = max(lo, 1e-3 * hi)
        grid = np.linspace(lo, hi, 200)
        out: NDArray[np.float64] = np.unique(np.append(grid, float(scenario.schedule.k_fixed)))
        return out
    return _axis(k, "k")


def _omega_grid(scenario: Scenario, omega: ArrayLike | str) -> NDArray[np.float64]:
    if isinstance(omega, str):
        if omega != "ends":
            raise ConfigError(f'omega: {omega!r} is not "ends" or an array', field="omega")
        return np.asarray(scenario.l1.omega_bounds, dtype=float)
    return _axis(omega, "omega")


def _runs(values: NDArray[np.float64], mask: NDArray[np.bool_]) -> tuple[Interval, ...]:
    """Maximal runs of consecutive ``True`` as ``(first, last)`` grid values."""
    out: list[Interval] = []
    start: int | None = None
    for i, ok in enumerate(mask):
        if ok and start is None:
            start = i
        if not ok and start is not None:
            out.append((float(values[start]), float(values[i - 1])))
            start = None
    if start is not None:
        out.append((float(values[start]), float(values[-1])))
    return tuple(out)


def _longest(values: NDArray[np.float64], mask: NDArray[np.bool_]) -> Interval | None:
    runs = _runs(values, mask)
    return max(runs, key=lambda r: r[1] - r[0]) if runs else None


def _lipschitz_check(scenario: Scenario, lip: float) -> dict[str, Any]:
    """Largest local slope of ``f`` in ``x`` along the fixed-gain simulation."""
    raw = _core.simulate(scenario.model, None, True)
    t, x, u = np.asarray(raw["t"]), np.asarray(raw["x"]), np.asarray(raw["u"])
    keep = np.all(np.isfinite(x), axis=1) & np.isfinite(u)
    slopes = np.asarray(
        _core.lipschitz_slopes(scenario.model, list(t[keep]), x[keep], list(u[keep]))
    )
    worst = float(slopes.max()) if slopes.size else 0.0
    at = float(t[keep][int(slopes.argmax())]) if slopes.size else 0.0
    return {
        "max_slope": worst,
        "t_max_slope": at,
        "lipschitz": lip,
        "holds_on_samples": bool(worst <= lip),
        "diverged": bool(raw["diverged"]),
        "k": float(scenario.schedule.k_fixed),
    }


def _frozen(raw: dict[str, Any], name: str, shape: tuple[int, int]) -> NDArray[np.float64]:
    arr = np.asarray(raw[name], dtype=float).reshape(shape)
    arr.setflags(write=False)
    return arr


def _flags(raw: dict[str, Any], name: str, shape: tuple[int, int]) -> NDArray[np.bool_]:
    arr = _frozen(raw, name, shape) > 0.5
    arr.setflags(write=False)
    return arr


def analyze(
    scenario: Scenario,
    k: ArrayLike | str = "schedule",
    omega: ArrayLike | str = "ends",
    *,
    gain: Any = None,
    form: Form = "model",
    lipschitz: float | None = None,
    check_lipschitz: bool = True,
    rtol: float = 5e-7,
    workers: int | None = None,
) -> L1Analysis:
    """Analyses the L1 design of ``scenario`` at frozen filter gains.

    ``k`` (1/s): a number, an array, or ``"schedule"`` (the range the fuzzy schedule
    ``gain`` can output, plus ``k_fixed``); ``omega``: ``"ends"`` (the two bounds of the ω
    set) or an array of input gains. ``form``: ``"model"`` (the plant with its own ``A``,
    ``km`` and input channel; the faithful test) or ``"standard"`` (``ẋ = Am x + b(ω u +
    f)``, the textbook theorem). ``lipschitz``: the bound ``L`` of the uncertainty (default
    the θ set's bound ``θ_b``, the paper's ``θ‖x‖∞`` regressor). ``check_lipschitz``
    samples the premise along a fixed-gain simulation of the scenario. Bad inputs raise
    typed errors; an unstable loop is reported (``hurwitz`` False, never certified).
    """
    if form not in _FORMS:
        raise ConfigError(f"form: {form!r} is not one of 'model', 'standard'", field="form")
    ks = _k_grid(scenario, k, gain)
    ws = _omega_grid(scenario, omega)
    lip = float(scenario.l1.theta_bound if lipschitz is None else lipschitz)
    raw: dict[str, Any] = dict(
        _core.analysis_grid(
            scenario.model, [float(v) for v in ks], [float(v) for v in ws], lip, form, rtol, workers
        )
    )
    shape = (ks.size, ws.size)
    ks.setflags(write=False)
    ws.setflags(write=False)
    certified = _flags(raw, "certified", shape)
    res = L1Analysis(
        k=ks,
        omega=ws,
        form=form,
        lipschitz=lip,
        hurwitz=_flags(raw, "hurwitz", shape),
        certified=certified,
        k_fixed=float(scenario.schedule.k_fixed),
        certified_k=_runs(ks, certified.all(axis=1)),
        certified_omega=tuple(_longest(ws, row) for row in certified),
        lipschitz_check=_lipschitz_check(scenario, lip) if check_lipschitz else None,
        abscissa=_frozen(raw, "abscissa", shape),
        l1=_frozen(raw, "l1", shape),
        l1_lower=_frozen(raw, "l1_lower", shape),
        l1_upper=_frozen(raw, "l1_upper", shape),
        lam=_frozen(raw, "lambda", shape),
        lam_upper=_frozen(raw, "lambda_upper", shape),
        tdm=_frozen(raw, "tdm", shape),
        tdm_crossover=_frozen(raw, "tdm_crossover", shape),
        phase_margin=_frozen(raw, "phase_margin", shape),
        crossover=_frozen(raw, "crossover", shape),
        gain_margin_upper=_frozen(raw, "gain_margin_upper", shape),
        gain_margin_lower=_frozen(raw, "gain_margin_lower", shape),
    )
    object.__setattr__(res, "notes", notes_for(res))
    object.__setattr__(res, "_scenario", scenario)  # for L1Analysis.loop
    object.__setattr__(res, "_point", _point_fn(scenario, ws, lip, form, rtol))
    return res


def _point_fn(
    scenario: Scenario, ws: NDArray[np.float64], lip: float, form: Form, rtol: float
) -> Callable[[float], tuple[bool, NDArray[np.float64]]]:
    """One frozen gain of the same analysis: (certified at every ω, tdm per ω)."""
    omegas = [float(v) for v in ws]

    def point(k: float) -> tuple[bool, NDArray[np.float64]]:
        raw = _core.analysis_grid(scenario.model, [k], omegas, lip, form, rtol, None)
        certified = bool(np.all(np.asarray(raw["certified"]) > 0.5))
        return certified, np.asarray(raw["tdm"], dtype=float)

    return point


def certified_range(
    scenario: Scenario, k: Sequence[float] | NDArray[np.float64]
) -> Interval | None:
    """The certified k interval (every ω of ``"ends"``, model form) on the grid ``k`` that
    holds ``k_fixed``, else the widest; None when no grid value is certified."""
    return analyze(scenario, k=k, check_lipschitz=False).k_range()
