"""Tune the fuzzy gain with a small PSO and draw the tuning figures.

    python examples/tune_and_plot.py OUT_DIR [--particles 10] [--iters 5] [--t-end 2] [--quick]

Writes ``result.json`` (reload with ``fuzzy_l1.OptimizeResult.from_json``) and PNGs of
the output MFs before/after, the PSO convergence and the tuned case-1 response. The
defaults are small (seconds); the paper uses 150 particles x 100 generations on 8 s
(``fuzzy-l1 reproduce`` runs that).
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # a script writing files needs no window

import matplotlib.pyplot as plt  # noqa: E402

import fuzzy_l1  # noqa: E402
from fuzzy_l1 import plotting  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", nargs="?", type=Path, default=Path("tune_out"))
    p.add_argument("--particles", type=int, default=10)
    p.add_argument("--iters", type=int, default=5)
    p.add_argument("--t-end", type=float, default=2.0, help="tuning horizon in s")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--quick", action="store_true", help="4 particles x 2 generations on 0.5 s")
    args = p.parse_args(argv)
    if args.quick:
        args.particles, args.iters, args.t_end = 4, 2, 0.5
    args.out.mkdir(parents=True, exist_ok=True)

    sc = dataclasses.replace(fuzzy_l1.paper_scenario(1), t_end=args.t_end)
    res = fuzzy_l1.optimize(sc, n_particles=args.particles, iters=args.iters, rng=args.seed)
    res.to_json(args.out / "result.json")
    fixed = fuzzy_l1.simulate(sc)
    tuned = fuzzy_l1.simulate(sc, res.x)
    print(f"J fixed = {fixed.cost:.6g}, hand-picked fuzzy = "
          f"{fuzzy_l1.simulate(sc, fuzzy_l1.PAPER_REFERENCE_PARAMS).cost:.6g}, "
          f"tuned fuzzy = {tuned.cost:.6g}")  # fmt: skip
    for name, pname in zip(fuzzy_l1.PAPER_PARAM_NAMES, res.x, strict=True):
        print(f"  {name:5s} = {pname:.6g}")

    figs = {
        "output_mfs": plotting.plot_output_mfs(fuzzy_l1.PAPER_REFERENCE_PARAMS, res.x),
        "convergence": plotting.plot_convergence(res),
        "response": plotting.plot_response([fixed, tuned], ("y", "u", "k", "e")),
    }
    for name, fig in figs.items():
        fig.savefig(args.out / f"{name}.png", dpi=120)
        plt.close(fig)
    print(f"wrote {len(figs)} figures and result.json to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
