"""How accurate the multirate default is on random scenarios of the shapes it covers.

    python benches/multirate_coverage.py [--n 100] [--start 1000] [--t-end 1.0] [--all]

Draws ``n`` scenarios with ``random_scenario`` of tests/simulation/test_multirate_default.py
(seeds ``[RANDOM_SEED, i]`` for ``i`` in ``start .. start + n``, a range the test does not
use) and runs each with the multirate scheme and with RK4 at a quarter of the scenario's
``dt``. Draws the coverage predicate rejects are counted and skipped (the run would use RK4
anyway); ``--all`` forces the multirate scheme on them too, to measure what the predicate
excludes. Prints one line per failure (relative J error above 1e-6, or a divergence that
RK4 does not share) with its parameters, and the largest error.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import sys
from pathlib import Path

import numpy as np

import fuzzy_l1 as f

TEST = Path(__file__).resolve().parents[1] / "tests/simulation/test_multirate_default.py"
REL = 1e-6


def _load_generator():
    spec = importlib.util.spec_from_file_location("multirate_default_test", TEST)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.random_scenario, mod.RANDOM_SEED


def _params(sc: f.Scenario) -> str:
    """The quantities the coverage predicate reads or may read, as one line."""
    ref = sc.reference
    poles = sc.plant.poles
    ref_text = ref.kind
    if ref.kind == "sum":
        ref_text += "(" + "+".join(t.kind for t in ref.terms) + ")"
    return (
        f"omega_a={sc.plant.input_channel.omega_a:.1f} |p|max={max(abs(p) for p in poles):.1f} "
        f"k={sc.schedule.k_fixed:.1f} c={sc.l1.filter_num[0]:.2f} ref={ref_text} "
        f"unmodeled={sc.plant.unmodeled is not None} nl={sc.plant.nonlinearity}"
    )


def measure(sc: f.Scenario) -> tuple[float, str]:
    """Relative J error of the multirate run against RK4 at ``dt/4`` and a status word."""
    fine = dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"), dt=sc.dt / 4)
    ref = f.simulate(fine)
    got = f.simulate(sc)
    if ref.diverged or got.diverged:
        same = ref.diverged and got.diverged
        ok = same and abs(got.t_diverged - ref.t_diverged) <= 1e-2 * ref.t_diverged
        status = f"diverged: rk4 {ref.t_diverged}, multirate {got.t_diverged}"
        return (0.0 if ok else float("inf")), status
    return abs(got.cost - ref.cost) / abs(ref.cost), "ok"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--start", type=int, default=1000)
    ap.add_argument("--t-end", type=float, default=1.0)
    ap.add_argument("--all", action="store_true", help="force multirate on excluded draws too")
    args = ap.parse_args(argv)
    random_scenario, seed = _load_generator()
    worst, fails, excluded, checked = 0.0, 0, 0, 0
    for i in range(args.start, args.start + args.n):
        sc = random_scenario(np.random.default_rng([seed, i]), i, t_end=args.t_end)
        note = sc.model.integrator_note
        if note is not None:
            excluded += 1
            print(f"excluded {i}: {_params(sc)} -- {note}", flush=True)
            if not args.all:
                continue
            sc = dataclasses.replace(sc, integrator=f.Integrator(fallback=False))
        err, status = measure(sc)
        checked += 1
        if note is None:
            worst = max(worst, err)
        if err > REL:
            fails += note is None
            tag = "FAIL" if note is None else "excluded-fail"
            print(f"{tag} {i}: rel {err:.3e} ({status}) {_params(sc)}", flush=True)
        else:
            print(f"pass {i}: rel {err:.3e} ({status}) {_params(sc)}", flush=True)
    covered = args.n - excluded
    print(
        f"seeds [{seed}, {args.start}..{args.start + args.n - 1}], t_end {args.t_end} s: "
        f"{covered} covered, {excluded} excluded, {fails} covered above {REL:g}, "
        f"max relative J error on covered {worst:.3e}"
    )
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
