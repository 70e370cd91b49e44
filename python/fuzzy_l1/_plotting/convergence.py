"""The PSO convergence figure of an ``OptimizeResult`` (duck-typed: its history)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .base import STYLE, figure, figure_legend, pyplot

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator


__all__ = ["plot_convergence"]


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
    plt = pyplot()
    hist = opt_result.get("history", []) if isinstance(opt_result, dict) else opt_result
    hist = list(hist or [])
    with plt.rc_context(STYLE):
        fig = figure(plt, (8.0, 4.4))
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
        figure_legend(fig, lines, [str(ln.get_label()) for ln in lines])
    return fig
