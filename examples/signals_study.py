"""The four designs of the robustness study under the plant signals: initial state,
disturbance, sensor noise and input delay.

    python examples/signals_study.py [--out docs] [--n 200] [--quick]

Designs: the fixed gain k = 20, the hand-picked output MFs, and the two PSO designs of
``examples/robustness_study.py`` (tuned on the nominal case 1, and robustly), read from
``docs/ROBUSTNESS_designs.json`` so that they are not tuned again. The set, on case 1:
x(0) uniform in [−0.3, 0.3] × [−1, 1]; a matched sine disturbance of amplitude uniform on
[0, 3] and frequency log-uniform on [0.5, 20] rad/s; sensor noise of std 2e-3 on x1 and
2e-2 on x2 with correlation time 2 ms, its seed drawn per sample; and an input delay
uniform on [0, 0.9] of the reference loop's delay margin at k = 20. Every design meets
the same draws (seed 2). Writes ``SIGNALS_table.md`` and a figure into ``--out``.
``--quick`` runs tiny sizes on a 1-s horizon (seconds; for tests).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # a script writing files needs no window

import numpy as np  # noqa: E402

import fuzzy_l1 as fl  # noqa: E402

DESIGNS = Path(__file__).resolve().parents[1] / "docs" / "ROBUSTNESS_designs.json"


def base_scenario(t_end: float) -> fl.Scenario:
    """Case 1 with a disturbance and noise switched on (their draws set the values)."""
    sc = fl.paper_scenario(1, t_end=t_end)
    plant = dataclasses.replace(
        sc.plant, disturbance=fl.Disturbance(kind="sine", amplitude=1.0, frequency=1.0)
    )
    noise = fl.SensorNoise(std=(2e-3, 2e-2), correlation_time=2e-3, seed=2)
    return dataclasses.replace(sc, plant=plant, sensor=fl.Sensor(noise=noise))


def uncertainty(sc: fl.Scenario, quick: bool) -> fl.Uncertainty:
    """x0, the disturbance band and delays up to 0.9 of the delay margin."""
    margin = 0.0109 if quick else fl.delay_margin(fl.paper_scenario(1), k=20.0)
    return fl.Uncertainty(
        {
            "plant.x0[0]": fl.Uniform(-0.3, 0.3),
            "plant.x0[1]": fl.Uniform(-1.0, 1.0),
            "plant.disturbance.amplitude": fl.Uniform(0.0, 3.0),
            "plant.disturbance.frequency": fl.LogUniform(0.5, 20.0),
            "plant.input_delay": fl.Uniform(0.0, 0.9 * margin),
        }
    )


def table(results: dict[str, fl.MonteCarloResult]) -> str:
    rows = [
        "| design | diverged | 95 % interval | J 5 % | J 50 % | J 95 % | max\\|u\\| 50 % "
        "| max\\|u\\| 95 % | noise rms |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, r in results.items():
        rate, lo, hi = r.divergence_rate()
        j = r.quantiles("cost")
        u = r.quantiles("max_abs_u", (0.5, 0.95))
        nz = float(np.median(r.metrics["noise_rms"]))
        rows.append(
            f"| {name} | {rate:.1%} | [{lo:.1%}, {hi:.1%}] | {j[0]:.4g} | {j[1]:.4g} | "
            f"{j[2]:.4g} | {u[0]:.4g} | {u[1]:.4g} | {nz:.2g} |"
        )
    return "\n".join(rows) + "\n"


def figure(results: dict[str, fl.MonteCarloResult], out: Path) -> None:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for name, r in results.items():
        ok = ~r.diverged
        axes[0].hist(np.log10(r.cost[ok]), bins=30, histtype="step", label=name)
        axes[1].hist(r.metrics["max_abs_u"][ok], bins=30, histtype="step", label=name)
    axes[0].set_xlabel("log10 J (draws that did not diverge)")
    axes[1].set_xlabel("max|u|")
    for ax in axes:
        ax.set_ylabel("draws")
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out / "signals_distributions.png", dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=Path("docs"))
    p.add_argument("--n", type=int, default=200, help="Monte Carlo draws per design")
    p.add_argument("--t-end", type=float, default=8.0)
    p.add_argument("--quick", action="store_true", help="tiny sizes, 1-s horizon")
    args = p.parse_args(argv)
    if args.quick:
        args.n, args.t_end = 8, 1.0
    start = time.perf_counter()
    sc = base_scenario(args.t_end)
    unc = uncertainty(sc, args.quick)
    tuned = json.loads(DESIGNS.read_text(encoding="utf-8"))
    designs: dict[str, np.ndarray | None] = {"fixed k = 20": None}
    designs.update({k: np.asarray(v) for k, v in tuned.items()})
    draws = unc.sample(sc, args.n, np.random.default_rng(2), on_invalid="resample")
    results = {
        name: fl.monte_carlo(sc, g, unc, n=args.n, draws=draws) for name, g in designs.items()
    }
    figs = args.out / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    text = table(results)
    (args.out / "SIGNALS_table.md").write_text(text, encoding="utf-8")
    figure(results, figs)
    print(text)
    print(f"took {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
