"""Four designs over the paper's uncertainty set: divergence rate, J and max|u| quantiles.

    python examples/robustness_study.py [--out docs] [--n 400] [--quick]

Designs: the fixed gain k = 20, the hand-picked output MFs, the PSO tuned on the nominal
plant (case 1), and the PSO tuned robustly (mean J over draws of the set). The set holds
the three paper cases (picked with equal weight, each on its own multirate step), the
input-channel bandwidth ω_a log-uniform on [30, 200] rad/s (75 in the paper) and the
reference amplitude uniform on [0.5, 1.5] (1 in the paper); every design meets the same
draws (seed 1). Writes ``ROBUSTNESS_table.md`` and figures into ``--out``/figures.
``--quick`` runs tiny sizes on a 1-s horizon (seconds; for tests).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # a script writing files needs no window

import numpy as np  # noqa: E402

import fuzzy_l1 as fl  # noqa: E402


def uncertainty(t_end: float) -> fl.Uncertainty:
    """The study's set: the three paper cases, ω_a and the reference amplitude."""
    cases = tuple(fl.paper_scenario(c, t_end=t_end, integrator="multirate") for c in (1, 2, 3))
    return fl.Uncertainty(
        {
            "scenario": fl.Choice(cases),
            "plant.input_channel.omega_a": fl.LogUniform(30.0, 200.0),
            "reference.amplitude": fl.Uniform(0.5, 1.5),
        }
    )


def tune(sc, unc, args) -> dict[str, np.ndarray]:
    """The two PSO designs (same swarm settings and seed)."""
    kw = dict(n_particles=args.particles, iters=args.iters, rng=0, progress=False)
    nominal = fl.optimize(sc, **kw)
    robust = fl.optimize(sc, uncertainty=unc, n_draws=args.draws, aggregate="mean", **kw)
    return {"PSO nominal": nominal.x, "PSO robust": robust.x}


def table(results: dict[str, fl.MonteCarloResult]) -> str:
    """The markdown table of the study."""
    rows = [
        "| design | diverged | 95 % interval | J 5 % | J 50 % | J 95 % | max\\|u\\| 50 % | max\\|u\\| 95 % |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, r in results.items():
        rate, lo, hi = r.divergence_rate()
        j = r.quantiles("cost")
        u = r.quantiles("max_abs_u", (0.5, 0.95))
        rows.append(
            f"| {name} | {rate:.1%} | [{lo:.1%}, {hi:.1%}] | {j[0]:.4g} | {j[1]:.4g} | "
            f"{j[2]:.4g} | {u[0]:.4g} | {u[1]:.4g} |"
        )
    return "\n".join(rows) + "\n"


def figures(results: dict[str, fl.MonteCarloResult], out: Path) -> None:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for name, r in results.items():
        ok = ~r.diverged
        axes[0].hist(np.log10(r.cost[ok]), bins=40, histtype="step", label=name)
        axes[1].hist(r.metrics["max_abs_u"][ok], bins=40, histtype="step", label=name)
    axes[0].set_xlabel("log10 J (draws that did not diverge)")
    axes[1].set_xlabel("max|u|")
    for ax in axes:
        ax.set_ylabel("draws")
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out / "robustness_distributions.png", dpi=110)
    plt.close(fig)
    for name, r in results.items():
        f = r.plot()
        f.savefig(out / f"robustness_{name.replace(' ', '_').replace('=', '').lower()}.png", dpi=90)
        plt.close(f)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=Path("docs"))
    p.add_argument("--n", type=int, default=400, help="Monte Carlo draws per design")
    p.add_argument("--t-end", type=float, default=8.0)
    p.add_argument("--particles", type=int, default=24)
    p.add_argument("--iters", type=int, default=20)
    p.add_argument("--draws", type=int, default=8, help="draws of the robust fitness")
    p.add_argument("--quick", action="store_true", help="tiny sizes, 1-s horizon")
    args = p.parse_args(argv)
    if args.quick:
        args.n, args.t_end, args.particles, args.iters, args.draws = 12, 1.0, 4, 2, 2
    start = time.perf_counter()
    sc = fl.paper_scenario(1, t_end=args.t_end, integrator="multirate")
    unc = uncertainty(args.t_end)
    designs: dict[str, np.ndarray | None] = {
        "fixed k = 20": None,
        "hand-picked": np.asarray(fl.PAPER_REFERENCE_PARAMS),
    }
    designs.update(tune(sc, unc, args))
    draws = unc.sample(sc, args.n, np.random.default_rng(1))
    results = {
        name: fl.monte_carlo(sc, g, unc, n=args.n, draws=draws, keep="trajectories")
        for name, g in designs.items()
    }
    figs = args.out / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    text = table(results)
    (args.out / "ROBUSTNESS_table.md").write_text(text, encoding="utf-8")
    figures(results, figs)
    tuned = {k: v.tolist() for k, v in designs.items() if v is not None}
    (args.out / "ROBUSTNESS_designs.json").write_text(json.dumps(tuned, indent=1) + "\n")
    print(text)
    print(f"took {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
