"""fuzzy_l1 against its peers, side by side in one run: writes benches/RESULTS.md.

Sections (each measured in this one process, the contenders interleaved round by round,
best of N; ratios are what to quote, the machine is shared and noisy):

1. FLC evaluations/s: ``FuzzyGain.evaluate_many`` on 10^6 points vs scikit-fuzzy and
   pyfuzzylite (the contenders of benches/flc_compare.py, imported from there) and a
   numba exact-centroid FLC.
2. One 8 s fitness of paper case 1: fuzzy_l1 (``"rk4"`` and ``"multirate"``, fixed and
   fuzzy gain) vs the peers of benches/peers/ (the plain numpy loop and the scikit-fuzzy
   loop on a short horizon, **extrapolated linearly** to 8 s; the numba loop over the
   full 8 s), with ``J`` and its relative difference to fuzzy_l1's RK4.
3. Peer agreement: each peer's ``J`` on a short horizon, cases 1 and 2, against
   ``fuzzy_l1.simulate(replace(paper_scenario(case, integrator="rk4"), t_end=T), gain)``;
   should be ≲ 1e-6 relative (the same algorithm, so in practice ~1e-15, or ~1e-7 for the
   sampled scikit-fuzzy centroid).
4. Parallel efficiency of ``cost_batch`` (150 seeded random particles, multirate, 8 s)
   with ``workers=1`` and ``workers=2``.
5. The paper PSO (150 particles × 100 generations, multirate): with ``--full-pso`` the
   real run; by default 150 × 5 **extrapolated** to 100 generations.
6. The defaults: ``simulate(paper_scenario(1))`` and ``cost_batch(paper_scenario(1), P)``
   exactly as a user calls them (multirate integrator, trajectory recorded, all cores)
   against the numba RK4 loop, interleaved, and the wall time of ``fuzzy-l1 reproduce``
   (``--reproduce full|sims|quick|none``: full = the paper PSO and the 40 s runs, then
   again from its result.json, which times the simulations and figures alone; sims = a
   quick run, then the full-size 40 s runs from its result).

Usage: ``python benches/compare.py [--full-pso] [--quick] [--out benches/RESULTS.md]``.
``--quick`` is a smoke mode (tiny horizons, few points, a 4 × 2 PSO) whose numbers mean
nothing but whose table has every row; tests/test_benches.py runs it.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime as _dt
import math
import os
import platform
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import flc_compare  # noqa: E402  (benches/flc_compare.py, by its own author)
from peers import numba_loop, numpy_loop, skfuzzy_loop  # noqa: E402

import fuzzy_l1  # noqa: E402

PARAMS = np.asarray(fuzzy_l1.PAPER_REFERENCE_PARAMS, dtype=float)


@dataclasses.dataclass(frozen=True)
class Config:
    """Sizes of one run; ``quick`` shrinks every one of them."""

    quick: bool
    full_pso: bool
    seed: int
    repeat: int  # best-of for the fast contenders
    flc_points: int
    flc_scale: float  # sample sizes of the Python FLCs (see flc_compare)
    horizon: float  # fuzzy_l1 and numba fitness horizon (8 s for real)
    peer_horizon: float  # numpy / scikit-fuzzy peers, extrapolated to `horizon`
    check_horizon: float  # peer agreement table
    batch: int
    pso_particles: int
    pso_iters: int
    pso_target_iters: int


def make_config(args) -> Config:
    if args.quick:
        return Config(True, False, args.seed, 1, 2_000, 0.01, 0.1, 0.02, 0.02, 4, 4, 2, 2)
    return Config(
        False,
        args.full_pso,
        args.seed,
        args.repeat,
        args.flc_points,
        1.0,
        8.0,
        args.peer_horizon,
        0.05,
        150,
        150,
        100 if args.full_pso else 5,
        100,
    )


# ------------------------------------------------------------------------ machine


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(mod: str) -> str:
    try:
        m = __import__(mod)
        return str(getattr(m, "__version__", "?"))
    except ImportError:
        return "not installed"


def _git_commit() -> str:
    try:
        head = subprocess.run(
            ["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(HERE), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        return head + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def machine_info() -> dict:
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        affinity = os.cpu_count()
    return {
        "CPU": _cpu_model(),
        "cores": f"{os.cpu_count()} logical ({affinity} usable by this process)",
        "Python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": _version("scipy"),
        "scikit-fuzzy": _version("skfuzzy"),
        "pyfuzzylite": _version("fuzzylite"),
        "numba": numba_loop.VERSION or "not installed (numba peer left out)",
        "fuzzy_l1": f"{fuzzy_l1.__version__}, commit {_git_commit()}",
        "OS": platform.platform(),
        "date": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
    }


def _load() -> tuple[float, float, float]:
    try:
        return os.getloadavg()
    except OSError:  # pragma: no cover
        return (math.nan, math.nan, math.nan)


# ------------------------------------------------------------------------ timing


def interleaved(contenders: dict[str, tuple[Callable[[], object], int]]) -> dict:
    """Runs ``{name: (fn, repeats)}`` round-robin until each has had its repeats;
    returns ``{name: (best seconds, last result)}``. A result that is a
    :class:`peers.PeerResult` is timed by its own ``seconds`` (set-up excluded)."""
    best: dict[str, tuple[float, object]] = {}
    rounds = max(r for _, r in contenders.values())
    for rnd in range(rounds):
        for name, (fn, reps) in contenders.items():
            if rnd >= reps:
                continue
            t0 = time.perf_counter()
            out = fn()
            t = time.perf_counter() - t0
            t = getattr(out, "seconds", t)
            if name not in best or t < best[name][0]:
                best[name] = (t, out)
            else:
                best[name] = (best[name][0], out)
    return best


def _rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b)


# ------------------------------------------------------------------------ 1. FLC


def bench_flc(cfg: Config) -> list[dict]:
    rng = np.random.default_rng(cfg.seed)
    pts = rng.random((cfg.flc_points, 2))
    gain = fuzzy_l1.FuzzyGain.paper(PARAMS)
    gain.evaluate_many(pts[:1000])  # warm-up
    exact = gain.evaluate_many(pts)

    def sample(m: int) -> int:
        return max(10, min(cfg.flc_points, int(m * cfg.flc_scale)))

    # (name, points timed, factory, output resolution) — the contenders of flc_compare.
    specs = [
        ("skfuzzy.control, per point", sample(1_000), flc_compare.skfuzzy_control_per_point),
        ("skfuzzy low-level, per point", sample(2_000), flc_compare.skfuzzy_lowlevel_per_point),
        ("skfuzzy-style batch numpy", sample(50_000), flc_compare.skfuzzy_batch),
        ("pyfuzzylite, per point", sample(1_000), flc_compare.fuzzylite_per_point),
        ("pyfuzzylite, vectorised", sample(10_000), flc_compare.fuzzylite_vectorised),
    ]
    res = {
        "skfuzzy.control, per point": f"{flc_compare.UNIVERSE_POINTS} pts",
        "skfuzzy low-level, per point": f"{flc_compare.UNIVERSE_POINTS} pts",
        "skfuzzy-style batch numpy": f"{flc_compare.UNIVERSE_POINTS} pts",
        "pyfuzzylite, per point": f"{flc_compare.FL_CELLS} cells",
        "pyfuzzylite, vectorised": f"{flc_compare.FL_CELLS} cells",
    }
    contenders: dict = {"fuzzy_l1": (lambda: gain.evaluate_many(pts), max(cfg.repeat, 2))}
    sizes = {"fuzzy_l1": cfg.flc_points}
    if numba_loop.AVAILABLE:
        numba_loop.warm_up()
        contenders["numba exact FLC"] = (
            lambda: numba_loop.evaluate_many(pts, PARAMS),
            max(cfg.repeat, 2),
        )
        sizes["numba exact FLC"] = cfg.flc_points
        res["numba exact FLC"] = "exact"
    for name, m, factory in specs:
        run = factory(PARAMS)
        run(pts[-5:])  # warm-up
        x = pts[:m]
        contenders[name] = (lambda run=run, x=x: run(x), 1)
        sizes[name] = m
    best = interleaved(contenders)
    t_ours = best["fuzzy_l1"][0]
    rows = []
    for name, (t, out) in best.items():
        m = sizes[name]
        rate = m / t
        err = float(np.nanmax(np.abs(np.asarray(out, dtype=float) - exact[:m])))
        rows.append(
            {
                "implementation": "**fuzzy_l1 `evaluate_many`**" if name == "fuzzy_l1" else name,
                "points timed": m,
                "resolution": res.get(name, "exact"),
                "evaluations/s": rate,
                "fuzzy_l1 speed-up": (cfg.flc_points / t_ours) / rate,
                "max abs diff vs fuzzy_l1": err,
            }
        )
    return rows


# ------------------------------------------------------------------------ 2. fitness


def bench_fitness(cfg: Config) -> list[dict]:
    T, Tp = cfg.horizon, cfg.peer_horizon
    sc_rk = dataclasses.replace(fuzzy_l1.paper_scenario(1, integrator="rk4"), t_end=T)
    sc_mr = dataclasses.replace(fuzzy_l1.paper_scenario(1, integrator="multirate"), t_end=T)
    sc_rk_p = dataclasses.replace(sc_rk, t_end=Tp)
    P = PARAMS[None, :]
    core = fuzzy_l1._core

    def ours(sc, fuzzy):
        if fuzzy:
            return lambda: float(fuzzy_l1.cost_batch(sc, P, workers=1)[0])
        return lambda: float(core.cost(sc.model, None))

    numba_loop.warm_up()
    # (implementation, gain, integrator, horizon timed) -> (fn, repeats)
    ours_name = "**fuzzy_l1**"
    contenders: dict = {
        (ours_name, "fixed", "rk4", T): (ours(sc_rk, False), cfg.repeat),
        (ours_name, "fixed", "multirate", T): (ours(sc_mr, False), cfg.repeat),
        (ours_name, "fuzzy", "rk4", T): (ours(sc_rk, True), cfg.repeat),
        (ours_name, "fuzzy", "multirate", T): (ours(sc_mr, True), cfg.repeat),
    }
    if numba_loop.AVAILABLE:
        contenders[("numba loop", "fixed", "rk4", T)] = (
            lambda: numba_loop.run(1, T, None),
            cfg.repeat,
        )
        contenders[("numba loop", "fuzzy", "rk4", T)] = (
            lambda: numba_loop.run(1, T, PARAMS),
            cfg.repeat,
        )
    slow = 1 if cfg.quick else 2
    contenders[("numpy loop", "fixed", "rk4", Tp)] = (lambda: numpy_loop.run(1, Tp, None), slow)
    contenders[("numpy loop + scikit-fuzzy FLC", "fuzzy", "rk4", Tp)] = (
        lambda: skfuzzy_loop.run(1, Tp, PARAMS),
        slow,
    )
    best = interleaved(contenders)

    # Reference J: fuzzy_l1 RK4 at the fitness horizon and at the peers' horizon.
    j_ref = {
        ("fixed", T): fuzzy_l1.simulate(sc_rk).cost,
        ("fuzzy", T): fuzzy_l1.simulate(sc_rk, PARAMS).cost,
        ("fixed", Tp): fuzzy_l1.simulate(sc_rk_p).cost,
        ("fuzzy", Tp): fuzzy_l1.simulate(sc_rk_p, PARAMS).cost,
    }
    per_fit = {key: t * T / key[3] for key, (t, _) in best.items()}
    t_rk = {g: per_fit[(ours_name, g, "rk4", T)] for g in ("fixed", "fuzzy")}
    t_mr = {g: per_fit[(ours_name, g, "multirate", T)] for g in ("fixed", "fuzzy")}
    rows = []
    for key, (_, out) in best.items():
        name, gain, integ, h = key
        j = float(getattr(out, "cost", out))
        rows.append(
            {
                "implementation": name,
                "gain": gain,
                "integrator": integ,
                "horizon timed (s)": h,
                "extrapolated": "yes" if h != T else "no",
                f"time per {T:g} s fitness (s)": per_fit[key],
                "fitnesses/s": 1.0 / per_fit[key],
                "time ÷ fuzzy_l1 rk4": per_fit[key] / t_rk[gain],
                "time ÷ fuzzy_l1 multirate": per_fit[key] / t_mr[gain],
                "J (at horizon timed)": j,
                "rel. diff to fuzzy_l1 rk4 J": _rel(j, j_ref[(gain, h)]),
            }
        )
    return rows


# ------------------------------------------------------------------------ 3. agreement


def bench_agreement(cfg: Config) -> list[dict]:
    T = cfg.check_horizon
    rows = []
    for case in (1, 2):
        sc = dataclasses.replace(fuzzy_l1.paper_scenario(case, integrator="rk4"), t_end=T)
        ref = {"fixed": fuzzy_l1.simulate(sc).cost, "fuzzy": fuzzy_l1.simulate(sc, PARAMS).cost}
        peers = [
            ("numpy loop", "fixed", lambda c=case: numpy_loop.run(c, T, None)),
            (
                "numpy loop, exact FLC (pure Python)",
                "fuzzy",
                lambda c=case: numpy_loop.run(c, T, numpy_loop.exact_gain(PARAMS)),
            ),
            (
                "numpy loop + scikit-fuzzy FLC",
                "fuzzy",
                lambda c=case: skfuzzy_loop.run(c, T, PARAMS),
            ),
        ]
        if numba_loop.AVAILABLE:
            peers += [
                ("numba loop", "fixed", lambda c=case: numba_loop.run(c, T, None)),
                ("numba loop, exact FLC", "fuzzy", lambda c=case: numba_loop.run(c, T, PARAMS)),
            ]
        for name, gain, fn in peers:
            out = fn()
            rows.append(
                {
                    "peer": name,
                    "case": case,
                    "gain": gain,
                    "horizon (s)": T,
                    "J peer": out.cost,
                    "J fuzzy_l1 rk4": ref[gain],
                    "rel. diff": _rel(out.cost, ref[gain]),
                    "≤ 1e-6": "yes" if _rel(out.cost, ref[gain]) <= 1e-6 else "**NO**",
                }
            )
    return rows


# ------------------------------------------------------------------------ 6. defaults


def bench_defaults(cfg: Config) -> list[dict]:
    """The public calls with their defaults against the numba RK4 loop, interleaved."""
    T = cfg.horizon
    sc = fuzzy_l1.paper_scenario(1, t_end=T)  # defaults: multirate, 1 ms macro step
    rk = dataclasses.replace(sc, integrator=fuzzy_l1.Integrator(kind="rk4"))
    batch = np.tile(PARAMS, (cfg.batch, 1))
    numba_loop.warm_up()
    contenders: dict = {
        ("`simulate(paper_scenario(1))`", "fixed", 1): (lambda: fuzzy_l1.simulate(sc), cfg.repeat),
        ("`simulate(paper_scenario(1), P)`", "fuzzy", 1): (
            lambda: fuzzy_l1.simulate(sc, PARAMS),
            cfg.repeat,
        ),
        (f"`cost_batch(paper_scenario(1), P)`, {cfg.batch} rows, all cores", "fuzzy", cfg.batch): (
            lambda: float(fuzzy_l1.cost_batch(sc, batch)[0]),
            cfg.repeat,
        ),
    }
    if numba_loop.AVAILABLE:
        contenders[("numba loop (RK4, dt = 1e-5 s, one thread)", "fixed", 1)] = (
            lambda: numba_loop.run(1, T, None),
            cfg.repeat,
        )
        contenders[("numba loop (RK4, dt = 1e-5 s, one thread)", "fuzzy", 1)] = (
            lambda: numba_loop.run(1, T, PARAMS),
            cfg.repeat,
        )
    best = interleaved(contenders)
    j_rk = {"fixed": fuzzy_l1.simulate(rk).cost, "fuzzy": fuzzy_l1.simulate(rk, PARAMS).cost}
    numba = {k[1]: t for k, (t, _) in best.items() if k[0].startswith("numba")}
    rows = []
    for (name, gain, runs), (t, out) in best.items():
        j = float(getattr(out, "cost", out))
        per_run = t / runs
        rows.append(
            {
                "call": name,
                "gain": gain,
                "integrator used": sc.model.integrator if "numba" not in name else "rk4",
                f"time per {T:g} s run (s)": per_run,
                "numba time ÷ this": numba[gain] / per_run if gain in numba else float("nan"),
                "J": j,
                "rel. diff to fuzzy_l1 rk4 J": _rel(j, j_rk[gain]),
            }
        )
    return rows


def bench_reproduce(mode: str) -> list[dict]:
    """Wall time of ``fuzzy-l1 reproduce`` in a fresh process (its defaults)."""
    import subprocess
    import tempfile

    if mode == "none":
        return []
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        base = [sys.executable, "-m", "fuzzy_l1", "reproduce", "--out", str(out), "--no-progress"]
        first_quick = mode in ("quick", "sims")
        runs = [("`fuzzy-l1 reproduce" + (" --quick`" if first_quick else "`"), [])]
        runs.append(
            (
                "`fuzzy-l1 reproduce"
                + (" --quick" if mode == "quick" else "")
                + " --from` that result.json (PSO skipped: simulations, figures, report)",
                ["--from", str(out / "result.json")],
            )
        )
        for label, extra in runs:
            quick = first_quick if not extra else mode == "quick"
            args = base + (["--quick"] if quick else []) + extra
            if extra:
                args[args.index(str(out))] = str(Path(tmp) / "again")
            t0 = time.perf_counter()
            proc = subprocess.run(args, capture_output=True, text=True)
            wall = time.perf_counter() - t0
            rows.append(
                {
                    "command": label,
                    "wall time (s)": wall,
                    "exit status": proc.returncode,
                }
            )
    return rows


# ------------------------------------------------------------------------ 4. parallel


def bench_parallel(cfg: Config) -> list[dict]:
    sc = dataclasses.replace(fuzzy_l1.paper_scenario(1), t_end=cfg.horizon)
    b = fuzzy_l1.PAPER_BOUNDS
    rng = np.random.default_rng(cfg.seed)
    params = b[:, 0] + rng.random((cfg.batch, 9)) * (b[:, 1] - b[:, 0])
    fuzzy_l1.cost_batch(sc, params[:2], workers=2)  # warm-up (thread pool)
    reps = 1 if cfg.quick else max(1, cfg.repeat - 1)
    best = interleaved(
        {
            1: (lambda: fuzzy_l1.cost_batch(sc, params, workers=1), reps),
            2: (lambda: fuzzy_l1.cost_batch(sc, params, workers=2), reps),
        }
    )
    same = bool(np.array_equal(best[1][1], best[2][1]))
    t1 = best[1][0]
    rows = []
    for w in (1, 2):
        t = best[w][0]
        rows.append(
            {
                "workers": w,
                "particles": cfg.batch,
                "wall (s)": t,
                "evaluations/s": cfg.batch / t,
                "speed-up": t1 / t,
                "efficiency t1/(w·tw)": t1 / (w * t),
                "costs bit-identical to workers=1": "yes" if same else "**NO**",
            }
        )
    return rows


# ------------------------------------------------------------------------ 5. PSO


def bench_pso(cfg: Config, fitness_rows: list[dict]) -> tuple[list[dict], dict | None]:
    sc = dataclasses.replace(fuzzy_l1.paper_scenario(1), t_end=cfg.horizon)
    t0 = time.perf_counter()
    res = fuzzy_l1.optimize(
        sc, n_particles=cfg.pso_particles, iters=cfg.pso_iters, rng=0, progress=False
    )
    wall = time.perf_counter() - t0
    scale = cfg.pso_target_iters / cfg.pso_iters
    full = cfg.pso_iters == cfg.pso_target_iters
    n_eval = cfg.pso_particles * cfg.pso_target_iters
    rows = [
        {
            "run": f"**fuzzy_l1.optimize**, {cfg.pso_particles} × {cfg.pso_iters}"
            + ("" if full else f", extrapolated to {cfg.pso_target_iters} generations"),
            "evaluations": n_eval,
            "wall (s)": wall * scale,
            "measured": "yes" if full else f"{wall:.3g} s for {cfg.pso_iters} generations",
            "best J": float(res.fun),
        }
    ]
    key = next(k for k in fitness_rows[0] if k.startswith("time per"))
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 1
    for r in fitness_rows:
        if r["gain"] != "fuzzy" or r["implementation"].startswith("**"):
            continue
        rows.append(
            {
                "run": f"{r['implementation']} (estimate: evaluations × fitness time / "
                f"{cores} cores, perfect scaling)",
                "evaluations": n_eval,
                "wall (s)": n_eval * r[key] / cores,
                "measured": "no",
                "best J": math.nan,
            }
        )
    tuned = None
    if full:
        tuned = dict(zip(fuzzy_l1.PAPER_PARAM_NAMES, map(float, res.x), strict=True))
    return rows, tuned


# ------------------------------------------------------------------------ output


def _fmt(v) -> str:
    if isinstance(v, bool | str):
        return str(v)
    if isinstance(v, int | np.integer):
        return f"{int(v):,}"
    v = float(v)
    if math.isnan(v):
        return "—"
    if v == 0.0:
        return "0"
    if abs(v) < 1e-3 or abs(v) >= 1e6:
        return f"{v:.2e}"
    return f"{v:.4g}"


def table(rows: list[dict]) -> str:
    head = list(rows[0])
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for r in rows:
        lines.append("| " + " | ".join(_fmt(r[h]) for h in head) + " |")
    return "\n".join(lines)


def render(cfg, info, load0, load1, flc, fit, agree, par, pso, tuned, dflt, repro, elapsed) -> str:
    T = cfg.horizon
    out = ["# fuzzy_l1 vs its peers (benches/compare.py)", ""]
    if cfg.quick:
        out += ["**`--quick` smoke run: tiny sizes, the numbers mean nothing.**", ""]
    out += ["## Machine", "", "| | |", "|---|---|"]
    out += [f"| {k} | {v} |" for k, v in info.items()]
    busy = max(load0[0], load1[0]) > 0.5 * (os.cpu_count() or 1)
    out += [
        f"| load average (1, 5, 15 min) before | {load0[0]:.2f}, {load0[1]:.2f}, {load0[2]:.2f} |",
        f"| load average after | {load1[0]:.2f}, {load1[1]:.2f}, {load1[2]:.2f} |",
        f"| machine loaded by other work? | {'yes — absolute times are noisy; quote the ratios' if busy else 'no (light load)'} |",
        f"| this run took | {elapsed:.0f} s |",
        "",
        "## 1. Paper FLC evaluations/s",
        "",
        f"{cfg.flc_points:,} seeded random points in [0, 1]² (seed {cfg.seed}), hand-picked "
        "output MFs. fuzzy_l1 (exact centroid, one thread)"
        + (" and the numba FLC run" if numba_loop.AVAILABLE else " runs")
        + " all points; the Python tools run the 'points timed' sample (the contenders of "
        "benches/flc_compare.py); evaluations/s is measured on the points timed. "
        "Best of the interleaved rounds.",
        "",
        table(flc),
        "",
        f"## 2. One {T:g} s fitness, paper case 1",
        "",
        "Single thread. fuzzy_l1: `_core.cost(model, None)` (fixed k = 20) and "
        "`cost_batch(sc, params[None], workers=1)` (fuzzy, hand-picked MFs). Peers: "
        "benches/peers/ — the same RK4 at dt = 1e-5 s with the gain held over 1 ms. "
        f"**Rows marked extrapolated ran {cfg.peer_horizon:g} s of simulated time and are scaled "
        f"linearly to {T:g} s**; their J and its difference are at the horizon they ran, against "
        "fuzzy_l1 RK4 on the same horizon. Ratios compare against fuzzy_l1 with the same gain.",
        "",
        table(fit),
        "",
        "## 3. Peer agreement (apples to apples)",
        "",
        "J of each peer against `fuzzy_l1.simulate(replace(paper_scenario(case, "
        "integrator='rk4'), t_end=T), gain)` (RK4).",
        "",
        table(agree),
        "",
        "## 4. Parallel efficiency of `cost_batch`",
        "",
        f"{cfg.batch} random particles in PAPER_BOUNDS (seed {cfg.seed}), multirate, {T:g} s.",
        "",
        table(par),
        "",
        f"## 5. Paper PSO ({cfg.pso_particles} particles × {cfg.pso_target_iters} generations, "
        "multirate)",
        "",
        "`fuzzy_l1.optimize(paper_scenario(1), n_particles=150, "
        "iters=100, rng=0, progress=False)` on all cores"
        + (
            "."
            if cfg.pso_iters == cfg.pso_target_iters
            else f"; **this run did {cfg.pso_particles} × {cfg.pso_iters} and scaled the wall "
            f"time linearly to {cfg.pso_target_iters} generations** (`--full-pso` for the real "
            "run); its best J is that of the short run."
        )
        + " Peer rows are estimates from section 2.",
        "",
        table(pso),
        "",
    ]
    if tuned is not None:
        out += [
            "Tuned output-MF parameters (PAPER_PARAM_NAMES order):",
            "",
            table([{k: v for k, v in tuned.items()}]),
            "",
        ]
    out += [
        "## 6. The defaults against the numba loop",
        "",
        f"The calls as a user writes them, {T:g} s, paper case 1: `simulate` records the "
        "trajectory; `cost_batch` runs the hand-picked MFs in every row on all cores (time per "
        "run = batch time ÷ rows). The numba loop is RK4 at dt = 1e-5 s on one thread. "
        "Interleaved, best of the rounds.",
        "",
        table(dflt),
        "",
    ]
    if repro:
        out += [
            "`fuzzy-l1 reproduce` wall time (a fresh process; the 40 s case 1–3 runs on the "
            "multirate integrator):",
            "",
            table(repro),
            "",
        ]
    return "\n".join(out)


def main(argv=None) -> str:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--full-pso", action="store_true", help="run the full 150 × 100 paper PSO")
    ap.add_argument("--quick", action="store_true", help="tiny smoke run (numbers meaningless)")
    ap.add_argument("--out", type=Path, default=HERE / "RESULTS.md")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=3, help="best of N for fast measurements")
    ap.add_argument("--flc-points", type=int, default=1_000_000)
    ap.add_argument(
        "--peer-horizon",
        type=float,
        default=0.1,
        help="simulated seconds for the numpy/scikit-fuzzy peers (extrapolated to 8 s)",
    )
    ap.add_argument(
        "--reproduce",
        choices=("full", "sims", "quick", "none"),
        default=None,
        help="time `fuzzy-l1 reproduce`: full; sims (a quick run, then the full-size "
        "simulations from its result); quick; none (default full, none with --quick)",
    )
    args = ap.parse_args(argv)
    cfg = make_config(args)
    repro_mode = args.reproduce or ("none" if args.quick else "full")

    t_start = time.perf_counter()
    load0 = _load()
    info = machine_info()
    flc = bench_flc(cfg)
    fit = bench_fitness(cfg)
    agree = bench_agreement(cfg)
    par = bench_parallel(cfg)
    pso, tuned = bench_pso(cfg, fit)
    dflt = bench_defaults(cfg)
    repro = bench_reproduce(repro_mode)
    load1 = _load()
    elapsed = time.perf_counter() - t_start
    text = render(cfg, info, load0, load1, flc, fit, agree, par, pso, tuned, dflt, repro, elapsed)
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    return text


if __name__ == "__main__":
    main()
