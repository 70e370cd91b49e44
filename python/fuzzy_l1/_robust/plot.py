"""The Monte Carlo figure: distributions, envelopes, and where divergence happens."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

__all__ = ["influential_parameter", "plot_monte_carlo"]


class _Result(Protocol):
    """What the figure reads of a :class:`~fuzzy_l1.MonteCarloResult`."""

    @property
    def params(self) -> dict[str, NDArray[Any]]: ...
    @property
    def cost(self) -> NDArray[np.float64]: ...
    @property
    def metrics(self) -> dict[str, NDArray[np.float64]]: ...
    @property
    def diverged(self) -> NDArray[np.bool_]: ...
    @property
    def t(self) -> NDArray[np.float64] | None: ...
    @property
    def y(self) -> NDArray[np.float64] | None: ...
    @property
    def u(self) -> NDArray[np.float64] | None: ...
    @property
    def label(self) -> str: ...


def influential_parameter(result: _Result) -> str | None:
    """The numeric parameter most correlated (rank correlation, absolute) with divergence,
    or with J when nothing diverged; ``None`` if no parameter varies."""
    target = result.diverged.astype(np.float64)
    if np.all(target == target[0]):
        target = result.cost
    best, score = None, -1.0
    for path, v in result.params.items():
        if v.dtype.kind != "f" or np.all(v == v[0]):
            continue
        rv = np.argsort(np.argsort(v)).astype(np.float64)
        rt = np.argsort(np.argsort(target, kind="stable"), kind="stable").astype(np.float64)
        c = abs(float(np.corrcoef(rv, rt)[0, 1])) if np.std(rt) > 0 else 0.0
        if c > score:
            best, score = path, c
    return best


def _envelope(ax: Any, t: NDArray[np.float64], v: NDArray[np.float64], name: str) -> None:
    tt = np.nanmax(t, axis=0)
    with np.errstate(all="ignore"):
        qs = np.nanquantile(v, [0.05, 0.5, 0.95], axis=0)
    ax.fill_between(tt, qs[0], qs[2], alpha=0.3, label="5–95 %")
    ax.plot(tt, qs[1], label="median")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(name)
    ax.legend(fontsize="small")


def plot_monte_carlo(result: _Result, *, bins: int = 40, fig: Any = None) -> Any:
    """A 2 × 2 figure: histograms of J and max|u| (draws that did not diverge), the 5–95 %
    envelope and median of ``y`` (or of ``u`` when ``y`` is not kept: then the
    divergence panel only), and the divergence flag against the most influential
    parameter. Needs matplotlib; returns the figure."""
    import matplotlib.pyplot as plt

    fig = fig or plt.figure(figsize=(10, 7))
    axes = fig.subplots(2, 2)
    ok = ~result.diverged
    for ax, (key, name) in zip(axes[0], (("cost", "J"), ("max_abs_u", "max|u|")), strict=True):
        v = result.cost[ok] if key == "cost" else result.metrics[key][ok]
        ax.hist(v, bins=bins)
        ax.set_xlabel(name)
        ax.set_ylabel("draws")
    if result.t is not None and result.y is not None and result.u is not None:
        _envelope(axes[1, 0], result.t, result.y, "y")
        twin = axes[1, 0].inset_axes((0.55, 0.08, 0.42, 0.35))
        _envelope(twin, result.t, result.u, "u")
    else:
        axes[1, 0].set_axis_off()
    ax = axes[1, 1]
    path = influential_parameter(result)
    if path is not None:
        ax.scatter(result.params[path], result.diverged.astype(float), s=6, alpha=0.5)
        ax.set_xlabel(path)
    ax.set_ylabel("diverged")
    fig.suptitle(f"Monte Carlo: {result.label}, n = {len(result.cost)}")
    fig.tight_layout()
    return fig
