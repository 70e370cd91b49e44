"""Throughput of a population over named paths against cost_batch (paper case 1, multirate).

    python benches/tune_bench.py [--n 200] [--rounds 3] [--workers 2] [--t-end 8]

Times, on the same horizon and the same ``n`` rows of the paper family's parameters:
``cost_batch`` (the paper problem: 9 numbers a row, the system built in the core) and
the population cost of ``optimize(params=...)`` over the general paths of the same
system (every output-set parameter and rule weight of ``FuzzyGain.paper()``: a
:class:`FuzzyGain` decoded and compiled per row in Python, then all rows in one
``_core.cost_pairs`` call), and the paper-family paths with ``gain.ke`` (a scenario
number, so one model per row). Best of ``rounds`` interleaved rounds; prints a markdown
section with the ratios to ``cost_batch``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import fuzzy_l1 as fl
from fuzzy_l1._tune.path_problem import PathProblem
from fuzzy_l1._tune.paths import resolve


def timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def problem(sc: fl.Scenario, params: dict, w: int) -> PathProblem:
    gain = fl.FuzzyGain.paper()
    return PathProblem(sc, gain, tuple(resolve(params, gain, sc)), workers=w)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=200)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--t-end", type=float, default=8.0)
    args = p.parse_args(argv)
    sc = fl.paper_scenario(1, t_end=args.t_end, integrator="multirate")
    rng = np.random.default_rng(0)
    box = np.asarray(fl.PAPER_BOUNDS)
    rows = box[:, 0] + rng.random((args.n, 9)) * (box[:, 1] - box[:, 0])
    general = problem(
        sc,
        fl.tunable(inputs=False, outputs=False, rules=True)
        | {
            f'gain.output.terms["{t}"].params[{j}]': (0.0, 12.0)
            for t in ("Z", "VS", "S", "L", "VL")
            for j in range(3)
        },
        args.workers,
    )
    # The general rows: the same output sets as the paper rows, all weights 1.
    mfs = np.array([fl.paper_output_mfs(r).ravel() for r in rows])
    grows = np.hstack([np.ones((args.n, 25)), mfs])
    with_ke = problem(
        sc,
        {f"gain.params[{j}]": tuple(box[j]) for j in range(9)} | {"gain.ke": (0.05, 0.2)},
        args.workers,
    )
    krows = np.hstack([rows, np.full((args.n, 1), sc.schedule.ke)])
    ref = np.asarray(fl.cost_batch(sc, rows, workers=args.workers))
    assert np.array_equal(general(grows), ref) and np.array_equal(with_ke(krows), ref)
    contenders = {
        "cost_batch (paper problem)": lambda: fl.cost_batch(sc, rows, workers=args.workers),
        "paths: output sets + rule weights (40 numbers)": lambda: general(grows),
        "paths: paper family + gain.ke (one model a row)": lambda: with_ke(krows),
    }
    best = dict.fromkeys(contenders, np.inf)
    for _ in range(args.rounds):  # interleaved, so load spikes hit every contender
        for name, fn in contenders.items():
            best[name] = min(best[name], timed(fn))
    base = best["cost_batch (paper problem)"]
    print(
        f"## Population cost over paths ({args.n} rows, case 1, {args.t_end:g} s, "
        f"{args.workers} workers)\n"
    )
    print("| evaluation | s | rows/s | time / cost_batch |")
    print("|---|---|---|---|")
    for name, t in best.items():
        print(f"| {name} | {t:.3f} | {args.n / t:.0f} | {t / base:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
