"""Design analysis of the L1 controller: the L1-norm stability condition, the time-delay,
phase and gain margins, and the certified gain range (docs/ANALYSIS.md).

The numerical work is in the Rust core (``analysis`` module); this file chooses the grids,
shapes the arrays and states what the numbers do and do not prove.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _core
from .errors import ConfigError, OutOfRangeError

__all__ = ["L1Analysis", "analyze", "delay_margin", "l1_norm", "loop_margins"]

_FORMS = ("model", "standard")


def l1_norm(A, B, C, D=None, *, rtol: float = 5e-7) -> tuple[float, float, float]:
    """L1 norm of the stable system ``(A, B, C, D)`` with one input: ``(value, lower, upper)``.

    ``A`` (n, n), ``B`` (n,) or (n, 1), ``C`` (p, n) or (n,), ``D`` (p,) or scalar
    (default 0). The norm is ``max_i (|D_i| + ∫₀^∞ |C_i e^{At} B| dt)``; ``lower ≤ norm ≤
    upper`` is guaranteed (up to floating-point rounding, ~1e-13 relative) and the bracket
    is at most ``rtol`` wide relative. Raises :class:`DesignError` if ``A`` is not Hurwitz.
    """
    a = np.atleast_2d(np.asarray(A, dtype=float))
    b = np.asarray(B, dtype=float).reshape(-1)
    c = np.atleast_2d(np.asarray(C, dtype=float))
    d = np.zeros(c.shape[0]) if D is None else np.broadcast_to(np.asarray(D, float), (c.shape[0],))
    value, lower, upper, _ = _core.l1_norm(a, list(b), c, [float(v) for v in d], rtol)
    return float(value), float(lower), float(upper)


def loop_margins(A, B, C) -> dict:
    """Margins of the open loop ``L(s) = −C(sI − A)⁻¹B`` closed by ``u = y`` (negative
    feedback through the sign of ``L``): ``tdm`` (s), ``tdm_crossover`` (rad/s),
    ``phase_margin`` (rad), ``crossover``, ``gain_margin_upper``/``_lower`` (factors on
    the loop gain), ``phase_crossover``, ``stable`` (the closed loop at zero delay)."""
    a = np.atleast_2d(np.asarray(A, dtype=float))
    return dict(
        _core.loop_margins(a, [float(v) for v in np.ravel(B)], [float(v) for v in np.ravel(C)])
    )


def delay_margin(scenario, k: float, omega: float = 1.0, *, form: str = "model") -> float:
    """Time-delay margin (s) at the plant input of the reference loop of ``scenario`` at the
    frozen filter gain ``k`` and input gain ``omega``; 0 if that loop is unstable."""
    res = analyze(scenario, k=[k], omega=[omega], form=form, check_lipschitz=False)
    return float(res.tdm[0, 0])


@dataclass(frozen=True)
class L1Analysis:
    """The analysis over the grid ``k × omega``; every 2-D array has shape
    ``(len(k), len(omega))``.

    ``l1`` and its bracket ``[l1_lower, l1_upper]`` are ``‖T_f‖_L1`` of the reference loop
    (∞ where it is not Hurwitz); ``lam = lipschitz · l1``; ``certified`` uses the upper
    bound, ``lipschitz · l1_upper < 1``. Margins are of the loop opened at the plant input:
    ``tdm`` (s), ``phase_margin`` (rad), ``crossover`` (rad/s), gain margins as factors.
    ``certified_k``: the k intervals certified for every ω of the grid (each written as a
    closed interval of grid values); ``certified_omega[i]``: the ω interval certified at
    ``k[i]`` (or ``None``). ``k_fixed``: the scenario's fixed gain. ``lipschitz_check``: the premise sampled along a simulated
    trajectory (or ``None``). ``notes``: one sentence per guarantee or non-guarantee.
    """

    k: np.ndarray
    omega: np.ndarray
    form: str
    lipschitz: float
    hurwitz: np.ndarray
    abscissa: np.ndarray
    l1: np.ndarray
    l1_lower: np.ndarray
    l1_upper: np.ndarray
    lam: np.ndarray
    lam_upper: np.ndarray
    certified: np.ndarray
    tdm: np.ndarray
    tdm_crossover: np.ndarray
    phase_margin: np.ndarray
    crossover: np.ndarray
    gain_margin_upper: np.ndarray
    gain_margin_lower: np.ndarray
    k_fixed: float = float("nan")
    certified_k: tuple = ()
    certified_omega: tuple = ()
    lipschitz_check: dict | None = None
    notes: tuple = field(default_factory=tuple)

    def plot(self, ax=None):
        """λ and the time-delay margin against k (one line per ω), the certified k range
        shaded. Needs matplotlib; returns the figure."""
        from ._analysis_plot import plot_analysis

        return plot_analysis(self, ax)

    def summary(self) -> str:
        """A few lines of plain text: the certified ranges and the smallest margins."""
        from ._analysis_report import summary

        return summary(self)


def _axis(values, name: str) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(values, dtype=float)).reshape(-1)
    if arr.size == 0:
        raise ConfigError(f"{name}: give at least one value", field=name)
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        from .errors import NonFiniteError

        raise NonFiniteError(f"{name}[{bad[0]}]: must be finite (got {arr[bad[0]]})", field=name)
    bad = np.flatnonzero(arr <= 0)
    if bad.size:
        raise OutOfRangeError(
            f"{name}[{bad[0]}]: {arr[bad[0]]} is out of range, allowed > 0", field=name
        )
    return arr


def schedule_range(scenario, gain) -> tuple[float, float]:
    """A sound range of the gains a fuzzy schedule can hold: its output lies between the
    smallest left foot and the largest right foot of its output terms (clipped to the
    output universe), and the fixed gain ``k_fixed`` is used while ``|e| ≤ ke``."""
    if gain is None:
        raise ConfigError('k="schedule": pass gain= (9 paper parameters or a FuzzyGain)', "gain")
    output = getattr(gain, "output", None)
    if output is not None:
        lo, hi = output.universe
        feet = [(t.params[0], t.params[-1]) for t in output.terms if t.kind != "gaussian"]
        if feet and len(feet) == len(output.terms):
            lo = max(lo, min(f[0] for f in feet))
            hi = min(hi, max(f[1] for f in feet))
    else:
        mfs = np.asarray(_core.paper_output_mfs([float(v) for v in np.ravel(gain)]))
        lo, hi = float(mfs[:, 0].min()), float(mfs[:, 2].max())
    return float(lo), float(hi)


def _k_grid(scenario, k, gain) -> np.ndarray:
    if isinstance(k, str):
        if k != "schedule":
            raise ConfigError(f'k: {k!r} is not a number, an array or "schedule"', field="k")
        lo, hi = schedule_range(scenario, gain)
        # The centroid never reaches a foot where the membership is zero; a k of exactly 0
        # is no filter at all, so the grid starts just above it.
        lo = max(lo, 1e-3 * hi)
        grid = np.linspace(lo, hi, 200)
        return np.unique(np.append(grid, float(scenario.schedule.k_fixed)))
    return _axis(k, "k")


def _omega_grid(scenario, omega) -> np.ndarray:
    if isinstance(omega, str):
        if omega != "ends":
            raise ConfigError(f'omega: {omega!r} is not "ends" or an array', field="omega")
        return np.asarray(scenario.l1.omega_bounds, dtype=float)
    return _axis(omega, "omega")


def analyze(
    scenario,
    k="schedule",
    omega="ends",
    *,
    gain=None,
    form: str = "model",
    lipschitz: float | None = None,
    check_lipschitz: bool = True,
    rtol: float = 5e-7,
    workers: int | None = None,
) -> L1Analysis:
    """Analyses the L1 design of ``scenario`` at frozen filter gains.

    ``k``: a number, an array, or ``"schedule"`` (the range the fuzzy schedule ``gain`` can
    output, plus ``k_fixed``); ``omega``: ``"ends"`` (the two bounds of the ω set) or an
    array of input gains. ``form``: ``"model"`` (the plant with its own ``A``, ``km`` and
    input channel; the faithful test) or ``"standard"`` (``ẋ = Am x + b(ω u + f)``, the
    textbook theorem). ``lipschitz``: the bound ``L`` of the uncertainty (default the θ
    set's bound ``θ_b``, the paper's ``θ‖x‖∞`` regressor). ``check_lipschitz`` samples the
    premise along a fixed-gain simulation of the scenario. Bad inputs raise typed errors;
    an unstable loop is reported (``hurwitz`` False, never certified).
    """
    if form not in _FORMS:
        raise ConfigError(f"form: {form!r} is not one of 'model', 'standard'", field="form")
    ks = _k_grid(scenario, k, gain)
    ws = _omega_grid(scenario, omega)
    lip = float(scenario.l1.theta_bound if lipschitz is None else lipschitz)
    raw = _core.analysis_grid(scenario.model, list(ks), list(ws), lip, form, rtol, workers)
    shape = (ks.size, ws.size)

    def grid(name: str) -> np.ndarray:
        arr = np.asarray(raw[name], dtype=float).reshape(shape)
        arr.setflags(write=False)
        return arr

    def flags(name: str) -> np.ndarray:
        arr = grid(name) > 0.5
        arr.setflags(write=False)
        return arr

    ks.setflags(write=False)
    ws.setflags(write=False)
    certified = flags("certified")
    check = _lipschitz_check(scenario, lip) if check_lipschitz else None
    from ._analysis_report import notes_for

    res = L1Analysis(
        k=ks,
        omega=ws,
        form=form,
        lipschitz=lip,
        hurwitz=flags("hurwitz"),
        abscissa=grid("abscissa"),
        l1=grid("l1"),
        l1_lower=grid("l1_lower"),
        l1_upper=grid("l1_upper"),
        lam=grid("lambda"),
        lam_upper=grid("lambda_upper"),
        certified=certified,
        tdm=grid("tdm"),
        tdm_crossover=grid("tdm_crossover"),
        phase_margin=grid("phase_margin"),
        crossover=grid("crossover"),
        gain_margin_upper=grid("gain_margin_upper"),
        gain_margin_lower=grid("gain_margin_lower"),
        k_fixed=float(scenario.schedule.k_fixed),
        certified_k=_runs(ks, certified.all(axis=1)),
        certified_omega=tuple(_longest(ws, row) for row in certified),
        lipschitz_check=check,
    )
    object.__setattr__(res, "notes", notes_for(res))
    return res


def _runs(values: np.ndarray, mask: np.ndarray) -> tuple:
    """Maximal runs of consecutive ``True`` as ``(first, last)`` grid values."""
    out, start = [], None
    for i, ok in enumerate(mask):
        if ok and start is None:
            start = i
        if not ok and start is not None:
            out.append((float(values[start]), float(values[i - 1])))
            start = None
    if start is not None:
        out.append((float(values[start]), float(values[-1])))
    return tuple(out)


def _longest(values: np.ndarray, mask: np.ndarray):
    runs = _runs(values, mask)
    if not runs:
        return None
    return max(runs, key=lambda r: r[1] - r[0])


def _lipschitz_check(scenario, lip: float) -> dict:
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
