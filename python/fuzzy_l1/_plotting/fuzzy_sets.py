"""Figures of a fuzzy gain schedule: input and output membership functions and the
control surface ``k(e_n, ė_n)`` (1/s)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .._checks import FloatArray, real_array
from .._model.fuzzy_gain import FuzzyGain
from .._model.paper import PAPER_OUTPUT_UNIVERSE, PAPER_TERMS, paper_output_mfs
from ..errors import ConfigError, ShapeError
from .base import (
    STYLE,
    GainLike,
    OutputMfsLike,
    TermSpec,
    figure,
    figure_legend,
    masked_invalid,
    pyplot,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D


__all__ = ["plot_control_surface", "plot_input_mfs", "plot_output_mfs"]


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
    terms: Sequence[TermSpec],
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
    plt = pyplot()
    g = _default_gain(gain)
    names = {"e": "normalised error e_n = min(kp·|e|, 1) (–)",
             "de": "normalised error rate ė_n = min(kd·|ė|, 1) (–)"}  # fmt: skip
    titles = {"e": "input 1: error |e|", "de": "input 2: error rate |ė|"}
    with plt.rc_context(STYLE):
        fig = figure(plt, (10.0, 3.6))
        axes = fig.subplots(1, len(g.inputs), squeeze=False)[0]
        for ax, var in zip(axes, g.inputs, strict=True):
            terms = [(t.label, t.kind, t.params) for t in var.terms]
            _draw_terms(ax, terms, var.universe)
            ax.set_xlabel(names.get(var.name, f"{var.name} (–)"))
            ax.set_title(titles.get(var.name, f"input {var.name!r}"))
        fig.suptitle("Input membership functions (both inputs, triangles)")
    return fig


def _as_output_terms(obj: OutputMfsLike) -> tuple[list[TermSpec], tuple[float, float]]:
    """``(label, kind, params)`` terms and the universe of an output-MF description: a
    FuzzyGain, an OptimizeResult, 9 paper parameters or a ``(5, 3)`` triangle array."""
    if isinstance(obj, FuzzyGain):
        terms: list[TermSpec] = [(t.label, t.kind, t.params) for t in obj.output.terms]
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
    rows: list[TermSpec] = [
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
    plt = pyplot()
    sets = [params_before] if params_after is None else [params_before, params_after]
    with plt.rc_context(STYLE):
        fig = figure(plt, (10.0, 2.9 * len(sets) + 0.6))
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
            figure_legend(fig, handles, [str(h.get_label()) for h in handles])
        fig.suptitle("Output membership functions of the gain k")
    return fig


def _describe_terms(terms: Sequence[TermSpec]) -> str:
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
    plt = pyplot()
    g = _default_gain(gain)
    x0, x1, k = g.surface(n)
    km = masked_invalid(k)
    xl = f"{g.inputs[0].name}_n (–)"
    yl = f"{g.inputs[1].name}_n (–)".replace("de_n", "ė_n")
    kinds = ("3d", "heatmap") if kind == "both" else (kind,)
    with plt.rc_context(STYLE):
        fig = figure(plt, (6.0 * len(kinds), 5.4))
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
