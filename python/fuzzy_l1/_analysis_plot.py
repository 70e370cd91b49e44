"""The figure of an :class:`~fuzzy_l1._analysis.L1Analysis`: λ and the time-delay margin
against k, the certified range shaded. matplotlib is imported only when called."""

from __future__ import annotations

import numpy as np


def plot_analysis(res, ax=None):
    """Two panels (λ, TDM) against k, one line per ω; returns the figure."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, (ax_l, ax_t) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 5.6))
    else:
        ax_l, ax_t = ax
        fig = ax_l.figure
    for j, w in enumerate(res.omega):
        lam = np.where(np.isfinite(res.lam[:, j]), res.lam[:, j], np.nan)
        ax_l.plot(res.k, lam, label=f"ω = {w:g}")
        ax_t.semilogy(res.k, np.where(res.tdm[:, j] > 0, res.tdm[:, j], np.nan), label=f"ω = {w:g}")
    ax_l.axhline(1.0, color="k", lw=0.8, ls="--")
    for a, b in res.certified_k:
        for axis in (ax_l, ax_t):
            axis.axvspan(a, b, color="tab:green", alpha=0.15, lw=0)
    ax_l.set_ylabel("λ = L ‖T_f‖_L1")
    ax_t.set_ylabel("time-delay margin (s)")
    ax_t.set_xlabel("filter gain k (frozen)")
    ax_l.legend(loc="best", fontsize="small")
    ax_l.set_title(f"{res.form} form; shaded: certified at each fixed k")
    fig.tight_layout()
    return fig
