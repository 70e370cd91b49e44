"""Throughput of the paper FLC: fuzzy_l1's exact engine vs scikit-fuzzy and pyfuzzylite.

All contenders evaluate the same controller (docs/MODEL.md §3–§4, hand-picked output MFs) on the
same seeded random points in [0, 1]^2, side by side in one process. fuzzy_l1 runs all
``--n`` points (default 10^6) through ``FuzzyGain.evaluate_many``; the Python tools are
timed on fewer points and **extrapolated** linearly to ``--n`` (their cost is per point,
or per point and grid cell), which the table says in its "timed on" column. The sampling
tools use an output universe of 1201 points / 1200 cells (spacing 0.01), where they agree
with the exact centroid to ~5e-3 (see tests/test_fuzzy_oracles.py); the "max |Δ|" column
is measured on the points each tool was timed on.

Contenders:

* ``skfuzzy.control`` — ``ControlSystemSimulation.compute()`` per point.
* skfuzzy low-level, per point — ``trimf`` memberships, ``np.fmin``/``np.fmax`` over the
  universe, ``skfuzzy.defuzz(..., "centroid")``: what a hand-written skfuzzy FLC does.
* skfuzzy-style batch numpy — ``trimf`` term tables and the same trapezoid centroid,
  vectorised over chunks of points (the fastest skfuzzy-based formulation we know).
* pyfuzzylite — ``Engine.process()`` per point (scalar inputs), and vectorised (array
  inputs, one ``process()`` call).

Usage: ``python benches/flc_compare.py [--n 1000000] [--seed 0] [--out table.md]``.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "oracles"))

import _fuzzy_reference as ref  # noqa: E402

import fuzzy_l1  # noqa: E402

UNIVERSE_POINTS = 1201  # skfuzzy universe -> h = 0.01
FL_CELLS = 1200  # pyfuzzylite Centroid resolution -> h = 0.01


def timed(fn, repeat: int = 1):
    """Best wall time of ``repeat`` runs and the last result."""
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def skfuzzy_lowlevel_per_point(params):
    import skfuzzy

    y, table = ref.skfuzzy_term_table(ref.output_mfs(params), UNIVERSE_POINTS)
    in_terms = [ref.INPUT_TERMS[lab] for lab in ref.LABELS]
    rules = [
        (ref.LABELS.index(a), ref.LABELS.index(b), ref.LABELS.index(c))
        for (a, b), c in ref.RULES.items()
    ]

    def run(points) -> np.ndarray:
        out = np.empty(len(points))
        for n, (e, de) in enumerate(points):
            out[n] = one(e, de)
        return out

    def one(e, de) -> float:
        xe, xde = np.array([e]), np.array([de])
        mu_e = [skfuzzy.trimf(xe, t)[0] for t in in_terms]
        mu_de = [skfuzzy.trimf(xde, t)[0] for t in in_terms]
        levels = np.zeros(5)
        for i, j, k in rules:
            levels[k] = max(levels[k], min(mu_e[i], mu_de[j]))
        agg = np.zeros_like(y)
        for k in range(5):
            if levels[k] > 0:
                agg = np.fmax(agg, np.fmin(levels[k], table[k]))
        return skfuzzy.defuzz(y, agg, "centroid")

    return run


def skfuzzy_control_per_point(params):
    sim = ref.skfuzzy_control_system(params, UNIVERSE_POINTS)

    def run(points) -> np.ndarray:
        out = np.empty(len(points))
        for n, (e, de) in enumerate(points):
            sim.input["e"] = e
            sim.input["de"] = de
            sim.compute()
            out[n] = sim.output["k"]
        return out

    return run


def skfuzzy_batch(params):
    return lambda points: ref.skfuzzy_centroids(params, points, UNIVERSE_POINTS)


def fuzzylite_per_point(params):
    eng = ref.fuzzylite_engine(params, FL_CELLS)
    e_var, de_var = eng.input_variables
    k_var = eng.output_variables[0]

    def run(points) -> np.ndarray:
        out = np.empty(len(points))
        for n, (e, de) in enumerate(points):
            e_var.value = float(e)
            de_var.value = float(de)
            eng.process()
            out[n] = float(np.asarray(k_var.value).reshape(()))
        return out

    return run


def fuzzylite_vectorised(params):
    eng = ref.fuzzylite_engine(params, FL_CELLS)
    return lambda points: ref.fuzzylite_evaluate(eng, points)


def main(argv=None) -> str:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1_000_000, help="points for fuzzy_l1 (default 1e6)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=None, help="also write the markdown table here")
    ap.add_argument(
        "--scale",
        type=float,
        default=1.0,
        help="multiply the (extrapolated) sample sizes of the Python tools (e.g. 0.1 to smoke-test)",
    )
    args = ap.parse_args(argv)

    import fuzzylite
    import skfuzzy

    params = np.asarray(fuzzy_l1.PAPER_REFERENCE_PARAMS)
    rng = np.random.default_rng(args.seed)
    pts = rng.random((args.n, 2))
    gain = fuzzy_l1.FuzzyGain.paper(params)

    gain.evaluate_many(pts[:1000])  # warm-up
    t_ours, ours = timed(lambda: gain.evaluate_many(pts), repeat=3)

    def sample(m: int) -> int:
        return max(10, min(args.n, int(m * args.scale)))

    # (name, points timed, factory(params) -> run(points), resolution); building the
    # system is not timed, and each runner is warmed up on a few points first.
    contenders = [
        ("skfuzzy.control, per point", sample(1_000), skfuzzy_control_per_point, "1201 pts"),
        ("skfuzzy low-level, per point", sample(2_000), skfuzzy_lowlevel_per_point, "1201 pts"),
        ("skfuzzy-style batch numpy", sample(50_000), skfuzzy_batch, "1201 pts"),
        ("pyfuzzylite, per point", sample(1_000), fuzzylite_per_point, "1200 cells"),
        ("pyfuzzylite, vectorised", sample(10_000), fuzzylite_vectorised, "1200 cells"),
    ]

    rows = [
        (
            "**fuzzy_l1 `evaluate_many` (exact)**",
            f"{args.n:,}",
            "exact",
            t_ours * 1.0,
            args.n / t_ours,
            1.0,
            0.0,
        )
    ]
    for name, m, factory, res in contenders:
        run = factory(params)
        run(pts[-5:])  # warm-up
        x = pts[:m]
        t, theirs = timed(lambda run=run, x=x: run(x))
        rate = m / t
        err = float(np.max(np.abs(np.asarray(theirs) - ours[:m])))
        rows.append((name, f"{m:,}", res, t * args.n / m, rate, (args.n / t_ours) / rate, err))

    head = (
        f"Paper FLC, {args.n:,} random points in [0, 1]^2 (seed {args.seed}); "
        f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
        f"fuzzy_l1 single thread, scikit-fuzzy {skfuzzy.__version__}, "
        f"pyfuzzylite {fuzzylite.__version__}. Times for the Python tools are extrapolated "
        f"from the 'timed on' sample to {args.n:,} points.\n"
    )
    lines = [
        "| implementation | timed on | output resolution | time for n (s) | evaluations/s "
        "| fuzzy_l1 speed-up | max abs diff vs exact |",
        "|---|---:|---|---:|---:|---:|---:|",
    ]
    for name, m, res, t, rate, ratio, err in rows:
        lines.append(f"| {name} | {m} | {res} | {t:.3g} | {rate:.3g} | {ratio:.3g}x | {err:.2e} |")
    table = head + "\n" + "\n".join(lines) + "\n"
    print(table)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(table)
    return table


if __name__ == "__main__":
    main()
