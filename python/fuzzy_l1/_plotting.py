"""Figures for fuzzy-gain L1 results (the optional ``plot`` extra, i.e. matplotlib).

Every function builds one figure from results and returns the
:class:`matplotlib.figure.Figure`, so each works alone in a notebook or a script::

    import fuzzy_l1
    from fuzzy_l1 import plotting

    sc = fuzzy_l1.paper_scenario(1)
    fixed = fuzzy_l1.simulate(sc)
    fuzzy = fuzzy_l1.simulate(sc, fuzzy_l1.PAPER_REFERENCE_PARAMS)
    fig = plotting.plot_response([fixed, fuzzy], zoom=1.0)
    fig.savefig("case1.png", dpi=150)

matplotlib is imported inside the functions (not at module import) so that the core
package works without the extra. Figures are created through ``pyplot`` so that notebooks
display them; scripts that make many figures should ``plt.close(fig)`` after saving.

Units: time in s, the filter gain ``k`` in 1/s (``u̇_ad = −k(η̂ − kg r)``); the paper's
plant is abstract, so ``r, y, e, u`` are in arbitrary units (a.u.) and the normalised
fuzzy inputs are dimensionless.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any, Protocol, TypeAlias, cast

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, real_array
from ._model.fuzzy_gain import FuzzyGain
from ._model.paper import PAPER_OUTPUT_UNIVERSE, PAPER_TERMS, paper_output_mfs
from .errors import ConfigError, ShapeError

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.ticker import MaxNLocator

    from ._model.scenario import Scenario

__all__ = [
    "plot_input_mfs",
    "plot_output_mfs",
    "plot_control_surface",
    "plot_convergence",
    "plot_response",
    "PANELS",
]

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

# Sizes chosen for a 150 dpi PNG that stays readable when scaled to a page width.
_STYLE = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.4,
}
_FIXED_COLOR = "tab:red"
_FUZZY_COLORS = ("tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown")

#: A fuzzy gain as the figures accept it: a :class:`FuzzyGain`, an ``OptimizeResult``
#: (a mapping with ``"x"``), the 9 paper output-MF parameters, or ``None`` (the paper's).
GainLike: TypeAlias = "FuzzyGain | Mapping[str, Any] | ArrayLike | None"
#: Output MFs as :func:`plot_output_mfs` accepts them: a :class:`FuzzyGain`, an
#: ``OptimizeResult``, 9 paper parameters or an ``(n, 3)`` array of triangles (1/s).
OutputMfsLike: TypeAlias = "FuzzyGain | Mapping[str, Any] | ArrayLike"
#: One membership function to draw: ``(label, kind, params)``.
_TermSpec: TypeAlias = tuple[str, str, Sequence[float]]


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


# numpy.ma carries no annotations in numpy 1.x: its one function used here, typed.
_masked_invalid: Callable[[FloatArray], FloatArray] = np.ma.masked_invalid


def _pyplot() -> ModuleType:
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "fuzzy_l1.plotting needs matplotlib: pip install 'fuzzy_l1[plot]'"
        ) from exc
    return plt


def _figure(plt: ModuleType, figsize: tuple[float, float]) -> Figure:
    # Constrained layout keeps labels, colour bars and the outside legend from overlapping.
    fig: Figure = plt.figure(figsize=figsize, layout="constrained")
    return fig


def _figure_legend(fig: Figure, handles: Sequence[Artist], labels: Sequence[str]) -> None:
    """One legend for the whole figure, below the axes, so it never covers data (below, not
    above: matplotlib's constrained layout would stack an "outside upper" legend on top of
    the suptitle)."""
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 5))


# --------------------------------------------------------------------- membership functions
def _term_curve(
    kind: str, params: Sequence[float], universe: tuple[float, float]
) -> tuple[FloatArray, FloatArray]:
    """``(x, mu)`` polyline of one membership function (exact for the piecewise-linear kinds,
    vertical edges included, as MATLAB's ``trimf``/``trapmf`` with coincident points)."""
    lo, hi = universe
    if kind == "triangle":
        a, b, c = params
        return np.array([lo, a, b, c, hi]), np.array([0.0, 0.0, 1.0, 0.0, 0.0])
    if kind == "trapezoid":
        a, b, c, d = params
        return np.array([lo, a, b, c, d, hi]), np.array([0.0, 0.0, 1.0, 1.0, 0.0, 0.0])
    mean, sigma = params
    x = np.linspace(lo, hi, 401)
    return x, np.exp(-0.5 * ((x - mean) / sigma) ** 2)


def _term_peak(kind: str, params: Sequence[float]) -> float:
    if kind == "trapezoid":
        return 0.5 * (params[1] + params[2])
    return float(params[1] if kind == "triangle" else params[0])


def _draw_terms(
    ax: Axes,
    terms: Sequence[_TermSpec],
    universe: tuple[float, float],
    *,
    colors: Sequence[str] | None = None,
    style: str = "-",
    alpha: float = 1.0,
    annotate: bool = True,
) -> list[Line2D]:
    """Draws ``terms`` (``(label, kind, params)`` triples) on ``ax``; returns the lines."""
    lines = []
    for i, (label, kind, params) in enumerate(terms):
        x, mu = _term_curve(kind, params, universe)
        color = colors[i % len(colors)] if colors else f"C{i}"
        (line,) = ax.plot(x, mu, style, color=color, alpha=alpha, label=label)
        lines.append(line)
        if annotate:
            peak = _term_peak(kind, params)
            # Labels of terms peaking on the universe's edge go inwards, not off the axes.
            ha = "left" if peak <= universe[0] else "right" if peak >= universe[1] else "center"
            ax.annotate(
                label,
                (peak, 1.0),
                xytext=(0, 4),
                textcoords="offset points",
                ha=ha,
                va="bottom",
                color=color,
                fontweight="bold",
            )
    ax.set_xlim(*universe)
    ax.set_ylim(0.0, 1.18)  # head-room for the term labels above the peaks
    ax.set_ylabel("membership μ (–)")
    return lines


def _default_gain(gain: GainLike) -> FuzzyGain:
    if gain is None:
        return FuzzyGain.paper()
    if isinstance(gain, FuzzyGain):
        return gain
    if isinstance(gain, dict) and "x" in gain:  # an OptimizeResult
        return FuzzyGain.paper(real_array(gain["x"], "gain"))
    return FuzzyGain.paper(real_array(gain, "gain"))


def plot_input_mfs(gain: GainLike = None) -> Figure:
    """Input membership functions of a fuzzy gain (default: the paper's, on the normalised
    inputs ``e_n = min(kp|e|, 1)`` and ``ė_n = min(kd|ė|, 1)``), one panel per input.

    ``gain``: a :class:`~fuzzy_l1.FuzzyGain`, 9 paper output-MF parameters, an
    ``OptimizeResult`` or ``None``. Returns the Figure.
    """
    plt = _pyplot()
    g = _default_gain(gain)
    names = {"e": "normalised error e_n = min(kp·|e|, 1) (–)",
             "de": "normalised error rate ė_n = min(kd·|ė|, 1) (–)"}  # fmt: skip
    titles = {"e": "input 1: error |e|", "de": "input 2: error rate |ė|"}
    with plt.rc_context(_STYLE):
        fig = _figure(plt, (10.0, 3.6))
        axes = fig.subplots(1, len(g.inputs), squeeze=False)[0]
        for ax, var in zip(axes, g.inputs, strict=True):
            terms = [(t.label, t.kind, t.params) for t in var.terms]
            _draw_terms(ax, terms, var.universe)
            ax.set_xlabel(names.get(var.name, f"{var.name} (–)"))
            ax.set_title(titles.get(var.name, f"input {var.name!r}"))
        fig.suptitle("Input membership functions (both inputs, triangles)")
    return fig


def _as_output_terms(obj: OutputMfsLike) -> tuple[list[_TermSpec], tuple[float, float]]:
    """``(label, kind, params)`` terms and the universe of an output-MF description: a
    FuzzyGain, an OptimizeResult, 9 paper parameters or a ``(5, 3)`` triangle array."""
    if isinstance(obj, FuzzyGain):
        terms: list[_TermSpec] = [(t.label, t.kind, t.params) for t in obj.output.terms]
        return terms, obj.output.universe
    if isinstance(obj, dict):  # an OptimizeResult: prefer its stored MFs
        obj = obj["output_mfs"] if obj.get("output_mfs") is not None else obj["x"]
    arr = real_array(obj, "params")
    if arr.shape == (9,):
        arr = paper_output_mfs(arr)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ShapeError(
            f"output MFs: expected 9 parameters or triangles of shape (n, 3), got {arr.shape}",
            field="params",
        )
    labels = PAPER_TERMS if len(arr) == 5 else [f"T{i}" for i in range(len(arr))]
    rows: list[_TermSpec] = [
        (lab, "triangle", tuple(row)) for lab, row in zip(labels, arr, strict=True)
    ]
    return rows, (0.0, max(PAPER_OUTPUT_UNIVERSE[1], float(arr.max())))


def plot_output_mfs(
    params_before: OutputMfsLike,
    params_after: OutputMfsLike | None = None,
    *,
    labels: Sequence[str] = ("hand-picked", "PSO-tuned"),
) -> Figure:
    """Output membership functions of the gain ``k`` before and after tuning.

    Each of ``params_before`` / ``params_after`` is 9 paper parameters, a ``(5, 3)`` array of
    triangles ``[l, c, h]`` (1/s), a :class:`~fuzzy_l1.FuzzyGain` or an ``OptimizeResult``.
    One panel per set; the "after" panel repeats the "before" set dashed in grey so the
    change is visible. ``params_after=None`` draws one panel. Returns the Figure.
    """
    plt = _pyplot()
    sets = [params_before] if params_after is None else [params_before, params_after]
    with plt.rc_context(_STYLE):
        fig = _figure(plt, (10.0, 2.9 * len(sets) + 0.6))
        axes = fig.subplots(len(sets), 1, sharex=True, squeeze=False)[:, 0]
        before_terms, universe = _as_output_terms(params_before)
        for i, (ax, obj) in enumerate(zip(axes, sets, strict=True)):
            terms, uni = _as_output_terms(obj)
            universe = (universe[0], max(universe[1], uni[1]))
            if i > 0:
                _draw_terms(ax, before_terms, uni, colors=["0.6"], style="--", annotate=False)
            _draw_terms(ax, terms, uni)
            ax.set_title(f"{labels[i]}: " + _describe_terms(terms))
        axes[-1].set_xlim(*universe)
        axes[-1].set_xlabel("filter gain k (1/s)")
        if len(sets) > 1:
            from matplotlib.lines import Line2D

            handles = [
                Line2D([], [], color="k", label=labels[1]),
                Line2D([], [], color="0.6", ls="--", label=labels[0]),
            ]
            _figure_legend(fig, handles, [str(h.get_label()) for h in handles])
        fig.suptitle("Output membership functions of the gain k")
    return fig


def _describe_terms(terms: Sequence[_TermSpec]) -> str:
    return ", ".join(
        f"{lab} [" + ", ".join(f"{v:.3g}" for v in params) + "]" for lab, _, params in terms
    )


# --------------------------------------------------------------------- control surface
def plot_control_surface(gain: GainLike = None, kind: str = "3d", n: int = 61) -> Figure:
    """The fuzzy system's crisp output ``k_f(e_n, ė_n)`` (1/s) on an ``n × n`` grid.

    ``kind``: ``"3d"`` (surface), ``"heatmap"`` (colour map with contour lines) or
    ``"both"`` (side by side). Grid points where no rule fires are left blank. Note that
    the controller uses ``k_fixed`` instead of ``k_f`` while ``|e| ≤ ke``. ``gain`` as in
    :func:`plot_input_mfs`. Returns the Figure.
    """
    if kind not in ("3d", "heatmap", "both"):
        raise ConfigError(f"kind: {kind!r} is not one of '3d', 'heatmap', 'both'", field="kind")
    plt = _pyplot()
    g = _default_gain(gain)
    x0, x1, k = g.surface(n)
    km = _masked_invalid(k)
    xl = f"{g.inputs[0].name}_n (–)"
    yl = f"{g.inputs[1].name}_n (–)".replace("de_n", "ė_n")
    kinds = ("3d", "heatmap") if kind == "both" else (kind,)
    with plt.rc_context(_STYLE):
        fig = _figure(plt, (6.0 * len(kinds), 5.4))
        for i, what in enumerate(kinds):
            if what == "3d":
                ax = fig.add_subplot(1, len(kinds), i + 1, projection="3d")
                ax.plot_surface(x0, x1, km, cmap="viridis", linewidth=0, antialiased=True)
                ax.set_zlabel("k_f (1/s)")
                # Looking from the (0, 0) corner shows the low-gain valley the tuning shapes.
                ax.view_init(elev=28, azim=-130)
                ax.set_box_aspect(None, zoom=0.95)  # keep the z label inside the figure
                ax.set_title("surface")
            else:
                ax = fig.add_subplot(1, len(kinds), i + 1)
                mesh = ax.pcolormesh(x0, x1, km, cmap="viridis", shading="auto")
                cs = ax.contour(x0, x1, km, levels=8, colors="white", linewidths=0.7)
                ax.clabel(cs, fmt="%.3g", fontsize=8)
                fig.colorbar(mesh, ax=ax, label="k_f (1/s)")
                ax.set_aspect("equal")
                ax.grid(False)
                ax.set_title("map with contour lines")
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
        fig.suptitle("Fuzzy control surface k_f(e_n, ė_n)  (k = k_fixed while |e| ≤ ke)")
    return fig


# --------------------------------------------------------------------- PSO convergence
def plot_convergence(
    opt_result: Mapping[str, Any] | Sequence[Mapping[str, Any]] | None, *, worst: bool = False
) -> Figure:
    """Best and mean cost per generation of a PSO run, log scale.

    ``opt_result``: an ``OptimizeResult`` (its ``history``) or a list of history dicts with
    ``generation``, ``best``, ``mean`` (and ``worst``). The mean includes particles whose
    run diverged (finite penalty ``~1e12``), which the log scale keeps readable.
    Returns the Figure.
    """
    plt = _pyplot()
    hist = opt_result.get("history", []) if isinstance(opt_result, dict) else opt_result
    hist = list(hist or [])
    with plt.rc_context(_STYLE):
        fig = _figure(plt, (8.0, 4.4))
        ax = fig.add_subplot()
        ax.set_xlabel("generation")
        ax.set_ylabel("cost J (–), log scale")
        if not hist:
            ax.text(0.5, 0.5, "no history recorded", ha="center", transform=ax.transAxes)
            return fig
        gen = np.array([h["generation"] for h in hist], dtype=float)
        best = np.array([h["best"] for h in hist], dtype=float)
        mean = np.array([h["mean"] for h in hist], dtype=float)
        lines = [ax.plot(gen, best, "o-", ms=3, color="tab:blue", label="best so far")[0]]
        lines.append(ax.plot(gen, mean, "-", color="tab:orange", label="population mean")[0])
        if worst and "worst" in hist[0]:
            w = np.array([h["worst"] for h in hist], dtype=float)
            lines.append(ax.plot(gen, w, ":", color="0.5", label="population worst")[0])
        ax.set_yscale("log")
        # A linear axis's default locator is an AutoLocator, i.e. a MaxNLocator.
        cast("MaxNLocator", ax.xaxis.get_major_locator()).set_params(integer=True)
        span = [
            float(v)
            for ln in lines
            for v in np.asarray(ln.get_ydata(), dtype=np.float64)
            if np.isfinite(v) and v > 0
        ]
        if span and max(span) < 10 * min(span):
            # Under a decade the default labels read "4 x 10^1"; plain numbers are clearer.
            from matplotlib.ticker import FuncFormatter

            plain = FuncFormatter(lambda v, _: f"{v:.4g}")
            ax.yaxis.set_major_formatter(plain)
            ax.yaxis.set_minor_formatter(plain)
        ax.annotate(
            f"final best J = {best[-1]:.5g}",
            (gen[-1], best[-1]),
            xytext=(-8, 10),
            textcoords="offset points",
            ha="right",
            va="bottom",
            color="tab:blue",
        )
        settings = opt_result.get("settings", {}) if isinstance(opt_result, dict) else {}
        size = f"{settings['n_particles']} particles, " if "n_particles" in settings else ""
        ax.set_title(f"PSO convergence ({size}{len(hist)} generations)")
        _figure_legend(fig, lines, [str(ln.get_label()) for ln in lines])
    return fig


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
    plt = _pyplot()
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
        colors.append(_FIXED_COLOR if r.gain is None else _FUZZY_COLORS[n_fuzzy % 5])
        n_fuzzy += r.gain is not None
    t_all = (0.0, max(float(r.scenario.t_end) for r in runs))
    windows = [t_range or t_all] + ([(0.0, float(zoom))] if zoom else [])
    # Clipping only makes sense when some run stayed finite to set the scale.
    scale_runs = [r for r in runs if not r.diverged] if clip else runs
    scale_runs = scale_runs or runs

    with plt.rc_context(_STYLE):
        width = 10.0 if len(windows) == 1 else 13.0
        fig = _figure(plt, figsize or (width, 1.0 + 2.1 * len(keys)))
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
        _figure_legend(fig, list(handles.values()), list(handles))
        if title:
            fig.suptitle(title)
    return fig
