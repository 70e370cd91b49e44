"""Cost of the plant signals on the multirate path: paper case 1 (8 s) with and without
all of them (x0, a sine disturbance, sensor noise; and an input delay of 3 ms with
the fallback off), timed side by side,
interleaved, best of ``--repeat``. Prints one markdown table; the ratio is what counts.

    python benches/signals_speed.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import fuzzy_l1 as f
from fuzzy_l1._native import _core


def scenarios() -> dict[str, f.Scenario]:
    base = f.paper_scenario(1)
    plant = dataclasses.replace(
        base.plant,
        x0=(0.2, -0.5),
        disturbance=f.Disturbance(kind="sine", amplitude=2.0, frequency=3.0),
    )
    noise = f.SensorNoise(std=(1e-3, 1e-2), correlation_time=5e-3, seed=1)
    signals = dataclasses.replace(base, plant=plant, sensor=f.Sensor(noise=noise))
    # A delayed model runs RK4 unless the fallback is off (docs/MODEL.md §1).
    delayed = dataclasses.replace(
        signals,
        plant=dataclasses.replace(signals.plant, input_delay=3e-3),
        integrator=dataclasses.replace(signals.integrator, fallback=False),
    )
    return {"none": base, "x0 + d + noise": signals, "x0 + d + noise + delay": delayed}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    runs = scenarios()
    for sc in runs.values():
        assert sc.model.integrator == "multirate"
    best = {k: float("inf") for k in runs}
    for _ in range(args.repeat):
        for name, sc in runs.items():
            t0 = time.perf_counter()
            _core.simulate(sc.model, None, False)
            best[name] = min(best[name], time.perf_counter() - t0)
    print("| signals | best time (ms) | ratio to none |\n|---|---|---|")
    for name, t in best.items():
        print(f"| {name} | {1e3 * t:.1f} | {t / best['none']:.3f} |")


if __name__ == "__main__":
    main()
