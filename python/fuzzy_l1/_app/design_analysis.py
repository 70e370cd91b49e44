"""The design-analysis part of the reproduction: cases 1–3 analysed at frozen filter gains
in this model's form (over the ω bounds) and in the standard form, their figures, and the
report section with its verdict on the paper's stability remark (docs/ANALYSIS.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .._analysis import L1Analysis, analyze, report_section
from .._presets import paper_scenario

__all__ = ["analyse_cases", "CASES"]

#: The paper cases analysed.
CASES = (1, 2, 3)


def analyse_cases(
    out: Path, *, quick: bool = False, workers: int | None = None
) -> tuple[str, dict[str, Path], dict[str, L1Analysis]]:
    """Analyses cases 1–3 on a k grid from 0.5 to 25 1/s (100 values, 10 with ``quick``)
    plus ``k_fixed``, at the bounds of each case's ω set and at ω = 1 (the simulated plant); writes ``analysis_case{N}.png``
    into ``out``. Returns the report section (Markdown), the figures written (name →
    path) and the model-form analyses (label → result)."""
    n = 10 if quick else 100
    model: dict[str, L1Analysis] = {}
    standard: dict[str, L1Analysis] = {}
    for case in CASES:
        sc = paper_scenario(case)
        ks = np.unique(np.append(np.linspace(0.5, 25.0, n), sc.schedule.k_fixed))
        lo, hi = sc.l1.omega_bounds
        ws = np.array([lo, 1.0, hi])
        model[f"case{case}"] = analyze(sc, k=ks, omega=ws, workers=workers)
        standard[f"case{case}"] = analyze(
            sc, k=ks, omega=ws, form="standard", check_lipschitz=False, workers=workers
        )
    text = report_section(model, out, heading="##", standard=standard)
    files = {f"analysis_{label}.png": out / f"analysis_{label}.png" for label in model}
    return text, files, model
