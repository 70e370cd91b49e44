"""Design analysis of the L1 controller (docs/ANALYSIS.md): the L1-norm stability
condition, the time-delay, phase and gain margins, and the certified gain range.

Inside the package modules import only downwards: ``grid`` (the analysis of a scenario)
over ``report`` and ``notes`` (its words) over ``result`` (the frozen result and its
figure) over ``norms`` (plain matrices)."""

from __future__ import annotations

from .grid import analyze, certified_range, delay_margin, schedule_range
from .norms import l1_norm, loop_margins
from .report import report_section, stability_verdict
from .result import L1Analysis

__all__ = [
    "L1Analysis",
    "analyze",
    "certified_range",
    "delay_margin",
    "l1_norm",
    "loop_margins",
    "report_section",
    "schedule_range",
    "stability_verdict",
]
