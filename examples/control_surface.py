"""Draw the fuzzy control surface k_f(e_n, ė_n) of the paper's gain schedule.

    python examples/control_surface.py [--params result.json] [--kind both] [--n 61]
                                       [--out surface.png] [--quick]

Default: the hand-picked output MFs; ``--params`` takes a ``result.json`` with tuned ``x``.
``--quick`` uses a coarse 15 x 15 grid.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # a script writing files needs no window

import fuzzy_l1  # noqa: E402
from fuzzy_l1 import plotting  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--params", type=Path, default=None, help="result.json with tuned x")
    p.add_argument("--kind", default="both", choices=("3d", "heatmap", "both"))
    p.add_argument("--n", type=int, default=61, help="grid points per input")
    p.add_argument("--out", type=Path, default=Path("surface.png"))
    p.add_argument("--quick", action="store_true", help="15 x 15 grid")
    args = p.parse_args(argv)

    params = fuzzy_l1.PAPER_REFERENCE_PARAMS
    if args.params is not None:
        params = fuzzy_l1.OptimizeResult.from_json(args.params).x
    gain = fuzzy_l1.FuzzyGain.paper(params)
    n = 15 if args.quick else args.n
    _, _, k = gain.surface(n)
    print(f"k_f over the {n} x {n} grid: min {k.min():.4g}, max {k.max():.4g} (1/s)")
    fig = plotting.plot_control_surface(gain, kind=args.kind, n=n)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
