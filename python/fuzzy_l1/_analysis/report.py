"""The design-analysis section of the reproduction report (``fuzzy-l1 reproduce``): a table
per case, a figure per case, and a verdict on the paper's stability remark computed from
the analyses."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .result import L1Analysis, fmt, interval_text

__all__ = ["report_section", "stability_verdict"]


def _nominal_text(res: L1Analysis) -> str:
    """The certified k runs at ω = 1 (the simulated plant), or ``–`` if ω = 1 is off the grid."""
    j = np.flatnonzero(res.omega == 1.0)
    if j.size == 0:
        return "–"
    mask = res.certified[:, int(j[0])]
    runs, start = [], None
    for i, ok in enumerate(list(mask) + [False]):
        if ok and start is None:
            start = i
        elif not ok and start is not None:
            runs.append((float(res.k[start]), float(res.k[i - 1])))
            start = None
    return interval_text(tuple(runs))


def _at_k_fixed(res: L1Analysis) -> tuple[float, float, bool]:
    """λ (worst ω), TDM (smallest over ω) and whether every ω is certified, at the grid
    value nearest ``k_fixed``."""
    i = int(np.argmin(np.abs(res.k - res.k_fixed)))
    return float(res.lam[i, :].max()), float(res.tdm[i, :].min()), bool(res.certified[i, :].all())


def _nominal_at_k_fixed(res: L1Analysis) -> bool:
    j = np.flatnonzero(res.omega == 1.0)
    i = int(np.argmin(np.abs(res.k - res.k_fixed)))
    return bool(j.size and res.certified[i, int(j[0])])


def stability_verdict(
    model_form: Mapping[str, L1Analysis], standard_form: Mapping[str, L1Analysis] | None = None
) -> str:
    """One paragraph on the paper's remark that its fixed gain satisfies the L1 stability
    condition, decided per case from the analyses (each maps a case label to a result)."""
    std = standard_form or {}
    std_ok = [c for c, r in std.items() if _at_k_fixed(r)[2]]
    held = [c for c, r in model_form.items() if _at_k_fixed(r)[2]]
    failed = [c for c in model_form if c not in held]
    parts = []
    if std:
        which = "every case" if len(std_ok) == len(std) else ", ".join(std_ok) or "no case"
        parts.append(f"In the standard form the condition holds at k_fixed for {which}.")
    if not failed:
        parts.append(
            "In this model's form (lag and nominal feedback inside the loop) it holds at "
            "k_fixed for every case, so the remark is **supported** at the fixed gain."
        )
    else:
        parts.append(
            f"In this model's form it holds at k_fixed for {', '.join(held) or 'no case'} and "
            f"**fails** for {', '.join(failed)}, so the remark is **not supported** for "
            f"{'that case' if len(failed) == 1 else 'those cases'}."
        )
    nominal = [c for c, r in model_form.items() if _nominal_at_k_fixed(r)]
    if any(np.any(r.omega == 1.0) for r in model_form.values()):
        parts.append(
            f"At the simulated plant's ω = 1 alone it holds at k_fixed for "
            f"{', '.join(nominal) or 'no case'}."
        )
    broken = [
        c
        for c, r in model_form.items()
        if r.lipschitz_check and not r.lipschitz_check["holds_on_samples"]
    ]
    if broken:
        parts.append(
            f"The Lipschitz premise L = θ_b is exceeded along the simulated trajectory of "
            f"{', '.join(broken)}, so even where the condition holds it certifies the "
            "reference system with a slope-bounded uncertainty, not the paper's plant."
        )
    return "**Verdict on the paper's stability remark.** " + " ".join(parts)


def _figure(res: L1Analysis, label: str, figure_dir: Path) -> str:
    import matplotlib.pyplot as plt

    path = figure_dir / f"analysis_{label}.png"
    fig = res.plot()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return f"![analysis {label}]({path.name})"


def report_section(
    analyses: Mapping[str, L1Analysis],
    figure_dir: str | Path | None = None,
    heading: str = "##",
    standard: Mapping[str, L1Analysis] | None = None,
) -> str:
    """Markdown for the reproduction report: one row per analysed case (``analyses`` maps
    a case label to its :class:`L1Analysis`; ``standard`` optionally the same cases in the
    standard form), the certified ranges, a figure per case written to ``figure_dir`` and
    linked, and the verdict of :func:`stability_verdict`."""
    out = [f"{heading} Design analysis (frozen-gain L1 condition and margins)", ""]
    out.append(
        "| case | form | ω grid | certified k (every ω) | certified k (ω = 1) | "
        "λ at k_fixed | TDM at k_fixed (s) | k_fixed certified |"
    )
    out.append("|---|---|---|---|---|---|---|---|")
    rows = [(c, r) for c, r in analyses.items()] + [(c, r) for c, r in (standard or {}).items()]
    for label, res in rows:
        lam, tdm, ok = _at_k_fixed(res)
        out.append(
            f"| {label} | {res.form} | {', '.join(f'{w:g}' for w in res.omega)} | "
            f"{interval_text(res.certified_k)} | {_nominal_text(res)} | {fmt(lam)} | "
            f"{fmt(tdm)} | {'yes' if ok else 'no'} |"
        )
    if figure_dir is not None:
        for label, res in analyses.items():
            out += ["", _figure(res, label, Path(figure_dir))]
    out += ["", stability_verdict(analyses, standard), ""]
    out.append(
        "The certificate holds at each fixed k; it does not cover the switching fuzzy "
        "schedule, and it assumes the Lipschitz bound (notes of each analysis)."
    )
    return "\n".join(out)
