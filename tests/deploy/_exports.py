"""Exports of the paper's cases for the deploy tests, made once per session and shared:
each is the controller of ``deploy(case, gain, Ts = 1 ms, dtype)`` written as C (or Rust)
with the first :data:`STEPS` samples of ``simulate(controller="discrete")`` as vectors."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from fuzzy_l1 import FuzzyGain, deploy, paper_scenario
from fuzzy_l1._deploy.export import ExportSource
from fuzzy_l1._native import _core

#: Samples per case: thousands of controller steps, a few seconds under QEMU in f64.
STEPS = 3000
TS = 1e-3
CASES = [(case, gain) for case in (1, 2, 3) for gain in ("fixed", "fuzzy")]


def source(case: int, gain: str, dtype: str, ts: float = TS) -> ExportSource:
    """The export source of a paper case under the fixed gain or the paper's FLC."""
    sc = dataclasses.replace(paper_scenario(case), sample_dt=ts)
    fuzzy = FuzzyGain.paper() if gain == "fuzzy" else None
    system = None if fuzzy is None else fuzzy.system
    ctl = _core.DiscreteController(sc.model, system, ts, dtype)
    return ExportSource(scenario=sc, system=system, label=gain, ts=ts, core_ctl=ctl)


def write(root: Path, case: int, gain: str, dtype: str, lang: str = "c") -> Path:
    """The export folder of one case (``root/<lang>_<case>_<gain>_<dtype>``)."""
    out = root / f"{lang}_{case}_{gain}_{dtype}"
    if not (out / "fuzzy_l1_export.json").exists():
        fuzzy = FuzzyGain.paper() if gain == "fuzzy" else None
        # Case 3 under the fixed gain diverges (its vectors stop there): built anyway.
        ctl = deploy(paper_scenario(case), fuzzy, sample_time=TS, dtype=dtype, allow_unstable=True)
        write = ctl.export_c if lang == "c" else ctl.export_rust
        write(out, vector_steps=STEPS)
    return out
