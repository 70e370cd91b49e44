"""What every figure family shares: the style, the gain types the figures accept, and
matplotlib imported on first use (the optional ``plot`` extra)."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray
from .._model.fuzzy_gain import FuzzyGain

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.figure import Figure


__all__ = [
    "FIXED_COLOR",
    "FUZZY_COLORS",
    "GainLike",
    "OutputMfsLike",
    "STYLE",
    "TermSpec",
    "figure",
    "figure_legend",
    "masked_invalid",
    "pyplot",
]

# Sizes chosen for a 150 dpi PNG that stays readable when scaled to a page width.
STYLE = {
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.4,
}
FIXED_COLOR = "tab:red"
FUZZY_COLORS = ("tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown")

#: A fuzzy gain as the figures accept it: a :class:`FuzzyGain`, an ``OptimizeResult``
#: (a mapping with ``"x"``), the 9 paper output-MF parameters, or ``None`` (the paper's).
GainLike: TypeAlias = "FuzzyGain | Mapping[str, Any] | ArrayLike | None"
#: Output MFs as :func:`plot_output_mfs` accepts them: a :class:`FuzzyGain`, an
#: ``OptimizeResult``, 9 paper parameters or an ``(n, 3)`` array of triangles (1/s).
OutputMfsLike: TypeAlias = "FuzzyGain | Mapping[str, Any] | ArrayLike"
#: One membership function to draw: ``(label, kind, params)``.
TermSpec: TypeAlias = tuple[str, str, Sequence[float]]


# numpy.ma carries no annotations in numpy 1.x: its one function used here, typed.
masked_invalid: Callable[[FloatArray], FloatArray] = np.ma.masked_invalid


def pyplot() -> ModuleType:
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "fuzzy_l1.plotting needs matplotlib: pip install 'fuzzy_l1[plot]'"
        ) from exc
    return plt


def figure(plt: ModuleType, figsize: tuple[float, float]) -> Figure:
    # Constrained layout keeps labels, colour bars and the outside legend from overlapping.
    fig: Figure = plt.figure(figsize=figsize, layout="constrained")
    return fig


def figure_legend(fig: Figure, handles: Sequence[Artist], labels: Sequence[str]) -> None:
    """One legend for the whole figure, below the axes, so it never covers data (below, not
    above: matplotlib's constrained layout would stack an "outside upper" legend on top of
    the suptitle)."""
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 5))
