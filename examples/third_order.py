"""Tune and track a third-order plant given as a scenario file.

The plant (examples/third_order.toml): a mass-spring-damper with a hardening cubic spring,
driven through a first-order actuator whose gain is 20 % lower than modelled; the
reference is a smoothed square wave. The script simulates the fixed gain and the paper's
hand-picked fuzzy gain, tunes the 9 output-MF parameters with the file's [pso] settings,
and writes the tuned experiment (and a response figure with --plot).

    python examples/third_order.py                 # [pso] of the file: 12 x 6
    python examples/third_order.py --quick         # 6 particles x 3 generations
    python examples/third_order.py --out tuned3 --plot
"""

from __future__ import annotations

import argparse
from pathlib import Path

import fuzzy_l1

HERE = Path(__file__).resolve().parent


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--file", type=Path, default=HERE / "third_order.toml")
    ap.add_argument("--out", type=Path, default=Path("third_order_out"))
    ap.add_argument("--quick", action="store_true", help="a smaller swarm (seconds)")
    ap.add_argument("--plot", action="store_true", help="write response.png (matplotlib)")
    args = ap.parse_args()

    exp = fuzzy_l1.load_experiment(args.file)
    scenario, gain, pso = exp
    print(f"{scenario.name}: n = {scenario.plant.n}, poles {scenario.describe()['poles']}")
    fixed = fuzzy_l1.simulate(scenario)
    hand = fuzzy_l1.simulate(scenario, gain)
    overrides = {"n_particles": 6, "iters": 3} if args.quick else {}
    res = exp.optimize(progress=False, **overrides)
    tuned_exp = exp.with_params(res.x)
    tuned = fuzzy_l1.simulate(scenario, tuned_exp.gain)
    for label, r in (("fixed k", fixed), ("hand-picked fuzzy", hand), ("tuned fuzzy", tuned)):
        print(
            f"{label:<18} J = {r.cost:9.4f}  max|u| = {r.metrics['max_abs_u']:6.3f}  "
            f"|e| at t = 3.9 s, 7.9 s: {abs(r.e[390]):.4f}, {abs(r.e[790]):.4f}"
        )
    print(f"PSO: {res.nit} generations x {pso.n_particles if not args.quick else 6} particles, "
          f"best J = {res.fun:.4f}")  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    tuned_exp.to_toml(args.out / "tuned.toml")
    res.to_json(args.out / "result.json")
    print(f"wrote {args.out / 'tuned.toml'} and {args.out / 'result.json'}")
    if args.plot:
        from fuzzy_l1.plotting import plot_response

        fig = plot_response([fixed, tuned], labels=["fixed k", "tuned fuzzy"])
        fig.savefig(args.out / "response.png", dpi=120)
        print(f"wrote {args.out / 'response.png'}")


if __name__ == "__main__":
    main()
