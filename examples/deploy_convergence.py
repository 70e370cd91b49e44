"""ΔJ of the deployed (sampled-data) controller against the continuous one, for the paper
cases 1–3, the fixed and the hand-picked fuzzy gain, over a range of sample times; the
table of docs/DEPLOY.md.

    python examples/deploy_convergence.py [--t-end 8] [--quick] [--out table.md]

For a sample time above the schedule's 1 ms gain period the gain period is set to the
sample time (the discrete schedule updates on samples), in the continuous reference too.
The full table takes a few minutes (case 3 runs RK4 at 2e-6 s); ``--quick`` runs 0.5 s
and two sample times. Not run by the docs gallery (it draws no figure).
"""

from __future__ import annotations

import argparse
import dataclasses as dc
from pathlib import Path

import fuzzy_l1

TS = (1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3)
QUICK_TS = (1e-4, 1e-3)


def _scenario(case: int, t_end: float, ts: float) -> fuzzy_l1.Scenario:
    sc = fuzzy_l1.paper_scenario(case, integrator="rk4", t_end=t_end)
    period = max(sc.schedule.gain_period, ts)
    return dc.replace(sc, schedule=dc.replace(sc.schedule, gain_period=period))


def _cell(case: int, gain, t_end: float, ts: float) -> str:
    sc = _scenario(case, t_end, ts)
    cont = fuzzy_l1.simulate(sc, gain)
    if cont.diverged:
        return "— (continuous diverges)"
    disc = fuzzy_l1.simulate(sc, gain, controller="discrete", sample_time=ts)
    if disc.diverged:
        return f"diverges at {disc.t_diverged:.3g} s"
    return f"{(disc.cost - cont.cost) / cont.cost:+.3%}"


def table(t_end: float, steps: tuple[float, ...]) -> str:
    """The markdown table: one row per case and gain, one column per sample time."""
    head = "| case, gain | " + " | ".join(f"Ts = {ts * 1e3:g} ms" for ts in steps) + " |"
    lines = [head, "|" + "---|" * (len(steps) + 1)]
    for case in (1, 2, 3):
        for name, gain in (("fixed k = 20", None), ("fuzzy", fuzzy_l1.PAPER_REFERENCE_PARAMS)):
            cells = [_cell(case, gain, t_end, ts) for ts in steps]
            lines.append(f"| {case}, {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--t-end", type=float, default=8.0, help="horizon in s")
    p.add_argument("--quick", action="store_true", help="0.5 s and two sample times")
    p.add_argument("--out", type=Path, default=None, help="also write the table here")
    a = p.parse_args(argv)
    t_end, steps = (0.5, QUICK_TS) if a.quick else (a.t_end, TS)
    text = table(t_end, steps)
    print(text)
    if a.out is not None:
        a.out.write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
