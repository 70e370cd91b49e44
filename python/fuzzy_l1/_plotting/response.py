"""Time-response figures of simulated runs (duck-typed over ``SimResult``)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any, Protocol, cast

import numpy as np

from .._checks import FloatArray
from .._model.fuzzy_gain import FuzzyGain
from ..errors import ConfigError
from .base import FIXED_COLOR, FUZZY_COLORS, STYLE, figure, figure_legend, pyplot

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .._model.scenario import Scenario

__all__ = ["PANELS", "plot_response"]


#: Panel key -> (SimResult attribute, y-axis label) for :func:`plot_response`.
PANELS: dict[str, tuple[str, str]] = {
    "y": ("y", "r, y (a.u.)"),
    "u": ("u", "u (a.u.)"),
    "u_ad": ("u_ad", "u_ad (a.u.)"),
    "k": ("k", "k (1/s)"),
    "e": ("e", "e = r − y (a.u.)"),
    "omega_hat": ("omega_hat", "ω̂ (–)"),
    "theta_hat": ("theta_hat", "θ̂ (–)"),
    "sigma_hat": ("sigma_hat", "σ̂ (a.u.)"),
}
_ESTIMATES = ("omega_hat", "theta_hat", "sigma_hat")


class _Run(Protocol):
    """What :func:`plot_response` reads of a run (a :class:`~fuzzy_l1.SimResult`; this
    layer sits below the result types, so it names only the attributes)."""

    @property
    def scenario(self) -> Scenario: ...
    @property
    def gain(self) -> FuzzyGain | None: ...
    @property
    def t(self) -> FloatArray: ...
    @property
    def r(self) -> FloatArray: ...
    @property
    def diverged(self) -> bool: ...
    @property
    def t_diverged(self) -> float | None: ...
    @property
    def label(self) -> str: ...


# --------------------------------------------------------------------- time responses
def _limits(arrays: list[FloatArray]) -> tuple[float, float] | None:
    vals = [a[np.isfinite(a)] for a in arrays if a.size]
    vals = [v for v in vals if v.size]
    if not vals:
        return None
    lo = min(float(v.min()) for v in vals)
    hi = max(float(v.max()) for v in vals)
    pad = 0.06 * (hi - lo) if hi > lo else max(abs(hi) * 0.1, 1e-3)
    return lo - pad, hi + pad


def plot_response(
    results: _Run | Iterable[_Run],
    panels: Sequence[str] = ("y", "u", "k", "e"),
    *,
    estimates: bool = False,
    clip: bool = True,
    zoom: float | None = None,
    t_range: tuple[float, float] | None = None,
    labels: Sequence[str] | None = None,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """Time responses of one or several :class:`~fuzzy_l1.SimResult` overlaid.

    ``panels``: keys of :data:`PANELS` stacked top to bottom (the ``"y"`` panel also draws
    the reference ``r`` of the first result); ``estimates=True`` appends ``ω̂, θ̂, σ̂``.
    ``clip``: y-limits (except of ``k``, bounded by design) come from the runs that did
    not diverge only, so a diverging run (fixed gain in case 3) leaves the axes instead of
    flattening the others; its divergence time is marked by a vertical dotted line in
    every panel, explained in the legend.
    ``zoom`` (s): adds a right-hand column showing ``0 ≤ t ≤ zoom`` (the first transient).
    ``t_range`` (s): the time window of the main column (default: all samples).
    ``labels``: legend entries (default ``SimResult.label``). Returns the Figure.
    """
    plt = pyplot()
    # Duck-typed (this layer sits below the result types): one run has a ``scenario``.
    runs = [cast(_Run, results)] if hasattr(results, "scenario") else list(results)
    if not runs:
        raise ConfigError("results: nothing to plot", field="results")
    keys = list(panels) + ([k for k in _ESTIMATES if k not in panels] if estimates else [])
    unknown = [k for k in keys if k not in PANELS]
    if unknown:
        raise ConfigError(f"panels: unknown {unknown}; known: {sorted(PANELS)}", field="panels")
    names = list(labels) if labels is not None else [r.label for r in runs]
    colors, n_fuzzy = [], 0
    for r in runs:
        colors.append(FIXED_COLOR if r.gain is None else FUZZY_COLORS[n_fuzzy % 5])
        n_fuzzy += r.gain is not None
    t_all = (0.0, max(float(r.scenario.t_end) for r in runs))
    windows = [t_range or t_all] + ([(0.0, float(zoom))] if zoom else [])
    # Clipping only makes sense when some run stayed finite to set the scale.
    scale_runs = [r for r in runs if not r.diverged] if clip else runs
    scale_runs = scale_runs or runs

    with plt.rc_context(STYLE):
        width = 10.0 if len(windows) == 1 else 13.0
        fig = figure(plt, figsize or (width, 1.0 + 2.1 * len(keys)))
        ratios = [2.2, 1.0][: len(windows)]
        axes = fig.subplots(
            len(keys), len(windows), squeeze=False, sharex="col",
            gridspec_kw={"width_ratios": ratios},
        )  # fmt: skip
        handles: dict[str, Any] = {}
        for col, (t0, t1) in enumerate(windows):
            for row, key in enumerate(keys):
                ax = axes[row, col]
                attr, ylabel = PANELS[key]
                if key == "y":
                    # The longest run carries r over the whole window (a diverged one stops).
                    ref = max(runs, key=lambda r: r.t.size)
                    (h,) = ax.plot(ref.t, ref.r, "--", color="k", lw=1.1, label="reference r")
                    handles.setdefault("reference r", h)
                for j, (r, name, color) in enumerate(zip(runs, names, colors, strict=True)):
                    # Earlier runs wider, so a run that coincides with a later one (both
                    # gains give k = k_fixed once |e| <= ke) still shows as a coloured rim.
                    lw = 2.6 - 1.2 * min(j, 1) if len(runs) > 1 else 1.5
                    (h,) = ax.plot(r.t, getattr(r, attr), color=color, lw=lw, label=name)
                    handles.setdefault(name, h)
                    if r.diverged and r.t_diverged is not None:
                        # The line is explained in the legend rather than by a text box,
                        # which would cover data somewhere in some panel.
                        note = f"{name} diverges at t = {r.t_diverged:.3g} s (curve off-scale)"
                        h = ax.axvline(r.t_diverged, color=color, ls=":", lw=1.6, label=note)
                        handles.setdefault(note, h)
                ax.set_xlim(t0, t1)
                vis = []
                # k is bounded by design (k_fixed or the output universe): never clipped.
                for r in runs if key == "k" else scale_runs:
                    m = (r.t >= t0) & (r.t <= t1)
                    vis.append(np.asarray(getattr(r, attr))[m])
                    if key == "y":
                        vis.append(np.asarray(r.r)[m])
                lim = _limits(vis)
                if lim is not None:
                    ax.set_ylim(*lim)
                if col == 0:
                    ax.set_ylabel(ylabel)
                if row == 0 and len(windows) > 1:
                    ax.set_title(f"{'full run' if col == 0 else 'zoom'}: {t0:g}–{t1:g} s")
                if row == len(keys) - 1:
                    ax.set_xlabel("t (s)")
        figure_legend(fig, list(handles.values()), list(handles))
        if title:
            fig.suptitle(title)
    return fig
