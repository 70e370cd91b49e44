"""Monte Carlo throughput against cost_batch on the same horizon (paper case 1, multirate).

    python benches/robust_bench.py [--n 1000] [--rounds 3] [--workers 2]

Times ``cost_batch`` of ``n`` rows of the hand-picked output MFs (one model), and
``monte_carlo`` of the same gain over ``n`` draws (the reference amplitude uniform on
[0.9, 1.1], so every run does the same work as a ``cost_batch`` row; one model per draw,
drawing and validating included) and the core's many-model call on
those draws alone. Best of ``rounds`` interleaved rounds. Prints a markdown section.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import fuzzy_l1 as fl
from fuzzy_l1._native import _core


def best(fn, rounds: int) -> float:
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=1000)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--t-end", type=float, default=8.0)
    args = p.parse_args(argv)
    sc = fl.paper_scenario(1, t_end=args.t_end, integrator="multirate")
    params = np.tile(np.asarray(fl.PAPER_REFERENCE_PARAMS), (args.n, 1))
    unc = fl.Uncertainty({"reference.amplitude": fl.Uniform(0.9, 1.1)})
    draws = unc.sample(sc, args.n, np.random.default_rng(0))
    gain = fl.FuzzyGain.paper(fl.PAPER_REFERENCE_PARAMS)
    models = [s.model for s in draws.scenarios]
    w = args.workers
    t_sample = best(lambda: unc.sample(sc, args.n, np.random.default_rng(0)), 1)
    rows = {"cost_batch (one model)": 0.0, "simulate_models (draws)": 0.0, "monte_carlo": 0.0}
    for _ in range(args.rounds):  # interleaved, so load spikes hit every contender
        rows["cost_batch (one model)"] = min(
            rows["cost_batch (one model)"] or 1e99,
            best(lambda: fl.cost_batch(sc, params, workers=w), 1),
        )
        rows["simulate_models (draws)"] = min(
            rows["simulate_models (draws)"] or 1e99,
            best(lambda: _core.simulate_models(models, gain.system, None, w), 1),
        )
        rows["monte_carlo"] = min(
            rows["monte_carlo"] or 1e99,
            best(lambda: fl.monte_carlo(sc, gain, unc, n=args.n, rng=0, workers=w), 1),
        )
    base = rows["cost_batch (one model)"]
    mc = fl.monte_carlo(sc, gain, unc, n=args.n, rng=0, workers=w)
    diverged = int(np.count_nonzero(mc.diverged))
    load = os.getloadavg()
    print("## Monte Carlo throughput (benches/robust_bench.py)\n")
    print(
        f"Paper case 1, multirate, {args.t_end:g} s, hand-picked output MFs, {args.n} runs, "
        f"{w} workers, best of {args.rounds} interleaved rounds; load average "
        f"{load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f}. Drawing and validating the "
        f"{args.n} scenarios alone: {t_sample:.2f} s; diverged draws: {diverged}.\n"
    )
    print("| call | wall (s) | runs/s | time ÷ cost_batch |")
    print("|---|---|---|---|")
    for name, t in rows.items():
        print(f"| {name} | {t:.3f} | {args.n / t:.1f} | {t / base:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
