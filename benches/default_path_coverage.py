"""How the guarded default path does on random accepted scenarios of every shape.

    python benches/default_path_coverage.py [--n 200] [--start 0] [--t-end 2.0]

Draws ``n`` scenarios with ``random_plant_scenario`` of tests/simulation/_random_plants.py
(seeds ``[SEED, i]`` for ``i`` in ``start .. start + n``; the test suite uses 9000 and up),
runs each with the default integrator and with RK4 at a quarter of the scenario's ``dt``
(the reference), and prints one line per draw: the relative J error, whether both agree on
divergence, the integrator the default used and the start of its note. Where the default
and the reference disagree, RK4 at an eighth of ``dt`` is run too and printed, so that a
reference that is itself too coarse shows as such. Ends with the counts the acceptance
criterion reads: within 1e-6, beyond 1e-5, divergence disagreements.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

import fuzzy_l1 as f

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "simulation"))
from _random_plants import SEED, random_plant_scenario  # noqa: E402

REL, WORST = 1e-6, 1e-5


def _rk4(sc: f.Scenario, dt: float) -> f.SimResult:
    return f.simulate(dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"), dt=dt))


def _compare(got: f.SimResult, ref: f.SimResult) -> tuple[float, bool]:
    """Relative J error (0 when both diverge) and whether they agree on divergence."""
    if got.diverged or ref.diverged:
        return 0.0, got.diverged == ref.diverged
    return abs(got.cost - ref.cost) / abs(ref.cost), True


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--start", type=int, default=0)
    ap.add_argument("--t-end", type=float, default=2.0)
    args = ap.parse_args(argv)
    within = beyond = disagree = 0
    worst = 0.0
    used: dict[str, int] = {}
    for i in range(args.start, args.start + args.n):
        sc = random_plant_scenario(np.random.default_rng([SEED, i]), i, t_end=args.t_end)
        t0 = time.perf_counter()
        got = f.simulate(sc)
        t_default = time.perf_counter() - t0
        ref = _rk4(sc, sc.dt / 4)
        err, same = _compare(got, ref)
        extra = ""
        if err > REL or not same:
            fine = _rk4(sc, sc.dt / 8)
            err8, same8 = _compare(got, fine)
            extra = f" | rk4 dt/8: rel {err8:.2e} same-fate {same8} div {fine.t_diverged}"
        within += err <= REL and same
        beyond += err > WORST
        disagree += not same
        worst = max(worst, err)
        used[got.integrator] = used.get(got.integrator, 0) + 1
        note = (got.integrator_note or "")[:110]
        print(
            f"{i}: rel {err:.2e} same-fate {same} div {got.t_diverged} / {ref.t_diverged} "
            f"{got.integrator} {t_default:.2f}s {sc.name} -- {note}{extra}",
            flush=True,
        )
    print(
        f"seeds [{SEED}, {args.start}..{args.start + args.n - 1}], t_end {args.t_end} s: "
        f"{within}/{args.n} within {REL:g} and same fate, {beyond} beyond {WORST:g}, "
        f"{disagree} divergence disagreements, worst {worst:.2e}, integrators {used}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
