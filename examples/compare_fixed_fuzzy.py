"""One paper case with the fixed gain k = 20 and with the fuzzy gain: metrics and a figure.

    python examples/compare_fixed_fuzzy.py [--case 3] [--t-end 40] [--params result.json]
                                           [--out compare.png] [--quick]

``--params``: a ``result.json`` from ``fuzzy-l1 optimize`` / ``reproduce`` (default: the
hand-picked output MFs). Case 3 shows the fixed gain diverging (dt = 2e-6 s there, so
a 40-s run takes a while; ``--quick`` runs 0.5 s).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # a script writing files needs no window

import fuzzy_l1  # noqa: E402
from fuzzy_l1 import plotting  # noqa: E402

KEYS = ("cost", "rms_e", "max_abs_e", "max_abs_u", "peak_abs_u", "tv_u", "k_min", "k_max")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--case", type=int, default=1, choices=(1, 2, 3))
    p.add_argument("--t-end", type=float, default=8.0, help="horizon in s")
    p.add_argument("--params", type=Path, default=None, help="result.json with tuned x")
    p.add_argument("--out", type=Path, default=Path("compare.png"))
    p.add_argument("--quick", action="store_true", help="0.5-s horizon")
    args = p.parse_args(argv)
    t_end = 0.5 if args.quick else args.t_end

    params = fuzzy_l1.PAPER_REFERENCE_PARAMS
    if args.params is not None:
        params = fuzzy_l1.OptimizeResult.from_json(args.params).x
    sc = fuzzy_l1.paper_scenario(args.case, t_end=t_end)
    runs = [fuzzy_l1.simulate(sc), fuzzy_l1.simulate(sc, params)]

    print(f"{sc.name}, {t_end:g} s")
    print(f"{'metric':12s}" + "".join(f"{r.label:>16s}" for r in runs))
    for key in KEYS:
        print(f"{key:12s}" + "".join(f"{r.metrics[key]:16.6g}" for r in runs))
    for r in runs:
        if r.diverged:
            print(f"{r.label} diverged at t = {r.t_diverged:.4g} s")

    fig = plotting.plot_response(runs, zoom=min(2.0, t_end / 2), title=f"{sc.name}, {t_end:g} s")
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
