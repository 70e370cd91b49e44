"""Times ``analyze`` on a dense k grid with margins, as a user calls it.

    python benches/analysis_grid.py [--n 100000] [--case 1] [--repeat 1] [--save FILE.npz]

The call is ``analyze(paper_scenario(case), k=np.linspace(1, 40, n), omega=[0.1, 1, 10],
check_lipschitz=False)``. It prints the wall time, the CPU time of all threads (less sensitive to other work on a
shared machine) and per (k, ω) point, the intervals
walked by the L1 brackets of a sample of the grid, and the load average (the machine may be
shared: compare two builds by running this script for each, alternately, one after the other).
``--save`` writes every array of the result, so two builds can be compared bit for bit.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import fuzzy_l1
from fuzzy_l1 import _core

FIELDS = (
    "hurwitz",
    "certified",
    "abscissa",
    "l1",
    "l1_lower",
    "l1_upper",
    "lam",
    "lam_upper",
    "tdm",
    "tdm_crossover",
    "phase_margin",
    "crossover",
    "gain_margin_upper",
    "gain_margin_lower",
)


def sample_intervals(sc: fuzzy_l1.Scenario, ks: np.ndarray, omegas: list[float]) -> float:
    """Mean number of intervals of the L1 walk over 40 grid values (unstable loops: 0)."""
    counts = []
    for k in ks[:: max(1, ks.size // 40)]:
        for w in omegas:
            d = _core.reference_loop(sc.model, float(k), w, "model")
            a = np.asarray(d["a_closed"])
            if np.linalg.eigvals(a).real.max() >= 0:
                counts.append(0)
                continue
            c = np.asarray(d["c_x"])
            counts.append(_core.l1_norm(a, d["b_f"], c, [0.0] * c.shape[0])[3]["intervals"])
    return float(np.mean(counts))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="k values")
    ap.add_argument("--case", type=int, default=1, help="paper case")
    ap.add_argument("--repeat", type=int, default=1, help="timed calls (best is reported)")
    ap.add_argument("--save", help="write the result's arrays to this .npz")
    args = ap.parse_args()
    sc = fuzzy_l1.paper_scenario(args.case)
    ks = np.linspace(1.0, 40.0, args.n)
    omegas = [0.1, 1.0, 10.0]
    best, cpu, res = float("inf"), float("inf"), None
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        res = fuzzy_l1.analyze(sc, k=ks, omega=omegas, check_lipschitz=False)
        best = min(best, time.perf_counter() - t0)
        cpu = min(cpu, time.process_time() - c0)
    assert res is not None
    points = ks.size * len(omegas)
    load = ", ".join(f"{v:.1f}" for v in os.getloadavg())
    print(
        f"case {args.case}, {args.n} k x 3 omega: {best:.3f} s wall, {cpu:.3f} s CPU "
        f"({cpu / points * 1e6:.1f} us CPU per point); mean L1 intervals {sample_intervals(sc, ks, omegas):.0f}; "
        f"certified_k {res.certified_k}; load average {load}"
    )
    if args.save:
        np.savez(args.save, k=res.k, **{name: getattr(res, name) for name in FIELDS})


if __name__ == "__main__":
    main()
