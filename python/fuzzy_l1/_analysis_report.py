"""The words that go with an :class:`~fuzzy_l1._analysis.L1Analysis`: its notes (what is
and is not proven), a plain-text summary, and the report section of ``fuzzy-l1 reproduce``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["notes_for", "summary", "report_section"]


def _interval_text(runs) -> str:
    if not runs:
        return "none of the grid"
    return ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in runs)


def notes_for(res) -> tuple[str, ...]:
    """One sentence per guarantee or non-guarantee of ``res``."""
    form = (
        "the plant's own form (A, km, input channel inside the reference loop)"
        if res.form == "model"
        else "the standard form ẋ = Am x + b(ω u + f)"
    )
    notes = [
        f"The reference loop is built in {form}, with the adaptive estimate replaced by the "
        "true uncertainty (the limit Γ → ∞).",
        f"Certified at each fixed k in {_interval_text(res.certified_k)} for every ω in "
        f"{np.array2string(res.omega, precision=4)}: the loop is Hurwitz and L·‖T_f‖_L1 < 1 "
        f"with L = {res.lipschitz:g}, using the upper end of a rigorous bracket.",
        "A frozen-gain certificate says nothing about a gain that switches with the state "
        "(the fuzzy schedule); it is not a proof that the scheduled loop is stable.",
        "Only the ω values of the grid are checked; λ need not be monotone in ω between them.",
        f"The certificate assumes |f(x) − f(y)| ≤ L‖x − y‖∞ with L = {res.lipschitz:g} on the "
        "region the trajectory visits; it is not checked by the analysis itself.",
        "The margins are of the reference loop opened at the plant input (linear, Γ → ∞); the "
        "delay margin is the smallest input delay at which that loop loses stability.",
    ]
    chk = res.lipschitz_check
    if chk is not None:
        verdict = "within" if chk["holds_on_samples"] else "ABOVE"
        extra = (
            " (the simulation diverged; slopes are from before it stopped)"
            if chk["diverged"]
            else ""
        )
        notes.append(
            f"Sampled premise: the largest local slope ‖∇ₓf‖₁ along the fixed-gain simulation "
            f"(k = {chk['k']:g}) is {chk['max_slope']:.4g} at t = {chk['t_max_slope']:.3g} s, "
            f"{verdict} L = {chk['lipschitz']:g}{extra}; samples can refute the premise, "
            "never prove it, and z is held at its sampled value."
        )
    if not res.hurwitz.all():
        notes.append(
            "Where the reference loop is not Hurwitz its L1 norm is infinite and "
            "nothing is certified there."
        )
    return tuple(notes)


def _fmt(v: float) -> str:
    return "∞" if math.isinf(v) else f"{v:.4g}"


def summary(res) -> str:
    """Plain text: certified ranges, λ and margins at the ends of the k grid."""
    lines = [
        f"form: {res.form}; L = {res.lipschitz:g}; k in [{res.k[0]:.4g}, {res.k[-1]:.4g}] "
        f"({res.k.size} values); ω = {np.array2string(res.omega, precision=4)}",
        f"certified at each fixed k in {_interval_text(res.certified_k)}",
    ]
    for j, w in enumerate(res.omega):
        i = int(np.argmin(res.tdm[:, j]))
        lines.append(
            f"ω = {w:.4g}: λ from {_fmt(res.lam[0, j])} to {_fmt(res.lam[-1, j])}; "
            f"smallest delay margin {_fmt(res.tdm[i, j])} s at k = {res.k[i]:.4g}"
        )
    return "\n".join(lines)


def report_section(
    analyses: dict, figure_dir: str | Path | None = None, heading: str = "##"
) -> str:
    """Markdown for the reproduction report: one row per analysed case (``analyses`` maps
    a case label to its :class:`L1Analysis`), the certified ranges, and a verdict on the
    paper's stability remark (that the fixed gain k = 20 is inside the stable range).
    With ``figure_dir`` a figure per case is written there and linked."""
    out = [f"{heading} Design analysis (frozen-gain L1 condition and margins)", ""]
    out.append(
        "| case | form | certified k (every ω of the grid) | λ at k_fixed | "
        "TDM at k_fixed (s) | k_fixed certified |"
    )
    out.append("|---|---|---|---|---|---|")
    for label, res in analyses.items():
        kf = _k_fixed(res)
        i = int(np.argmin(np.abs(res.k - kf)))
        lam = max(res.lam[i, :])
        tdm = min(res.tdm[i, :])
        ok = bool(res.certified[i, :].all())
        out.append(
            f"| {label} | {res.form} | {_interval_text(res.certified_k)} | {_fmt(lam)} | "
            f"{_fmt(tdm)} | {'yes' if ok else 'no'} |"
        )
        if figure_dir is not None:
            path = Path(figure_dir) / f"analysis_{label}.png"
            fig = res.plot()
            fig.savefig(path, dpi=110)
            import matplotlib.pyplot as plt

            plt.close(fig)
            out.append("")
            out.append(f"![analysis {label}]({path.name})")
    out.append("")
    out.append(
        "The certificate holds at each fixed k; it does not cover the switching fuzzy "
        "schedule, and it assumes the Lipschitz bound (notes of each analysis)."
    )
    return "\n".join(out)


def _k_fixed(res) -> float:
    # k="schedule" puts k_fixed on the grid; otherwise the nearest grid value is used.
    return float(res.k_fixed)
