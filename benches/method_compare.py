"""PSO, CMA-ES and differential evolution at an equal budget of evaluations on paper case 1.

    python benches/method_compare.py [--seeds 5] [--particles 16] [--iters 20] [--t-end 2]
                                     [--workers 2] [--out docs/figures/optimize_methods.png]

Each method tunes the paper's 9 output parameters over ``PAPER_BOUNDS`` (the same
problem, the same batched evaluation: one core call per generation) with the same
population and number of generations, so every run spends ``particles × iters``
evaluations. For each method: the median and the spread (min, max) over the seeds of the
best J found, a markdown table on stdout, and a figure of the best J against evaluations
(median line, min-max band).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import fuzzy_l1 as fl

METHODS = ("pso", "cmaes", "de")


def curves(method: str, seeds: int, args: argparse.Namespace, sc: fl.Scenario) -> np.ndarray:
    """``(seeds, iters)`` best J after each generation."""
    out = []
    for seed in range(seeds):
        res = fl.optimize(
            sc,
            n_particles=args.particles,
            iters=args.iters,
            rng=seed,
            method=method,
            workers=args.workers,
            progress=False,
        )
        out.append(res.history_array("best"))
    return np.array(out)


def figure(results: dict[str, np.ndarray], particles: int, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for method, c in results.items():
        evals = particles * np.arange(1, c.shape[1] + 1)
        med = np.median(c, axis=0)
        ax.plot(evals, med, label=method)
        ax.fill_between(evals, c.min(axis=0), c.max(axis=0), alpha=0.2)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("best J found")
    ax.set_title("Paper case 1: best J against evaluations (median, min–max over seeds)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--particles", type=int, default=16)
    p.add_argument("--iters", type=int, default=20)
    p.add_argument("--t-end", type=float, default=2.0)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", type=Path, default=Path("docs/figures/optimize_methods.png"))
    args = p.parse_args(argv)
    sc = fl.paper_scenario(1, t_end=args.t_end, integrator="multirate")
    results, times = {}, {}
    for method in METHODS:
        t0 = time.perf_counter()
        results[method] = curves(method, args.seeds, args, sc)
        times[method] = time.perf_counter() - t0
    budget = args.particles * args.iters
    print(f"## Methods at {budget} evaluations (case 1, {args.t_end:g} s, {args.seeds} seeds)\n")
    print("| method | median best J | min | max | wall s |")
    print("|---|---|---|---|---|")
    for method, c in results.items():
        final = c[:, -1]
        print(
            f"| {method} | {np.median(final):.6g} | {final.min():.6g} | {final.max():.6g} "
            f"| {times[method]:.0f} |"
        )
    figure(results, args.particles, args.out)
    data = {m: c.tolist() for m, c in results.items()}
    args.out.with_suffix(".json").write_text(
        json.dumps({"settings": vars(args) | {"out": str(args.out)}, "best": data})
    )
    print(f"\nwrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
