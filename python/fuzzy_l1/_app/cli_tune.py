"""``fuzzy-l1 tune``: tune any Mamdani gain schedule (a ``.fis``/``.fll`` file) on a
scenario, and write the tuned system back.

    fuzzy-l1 tune my.fis --scenario plant.toml --tune outputs,inputs --method cmaes --out tuned.fis
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path
from typing import Any

from .._files import check_output_file
from .._model.scenario import Scenario
from .._presets import paper_scenario
from .._simulation import simulate
from .._tune.methods import METHODS
from .._tune.optimize import optimize
from .._tune.tunable import load_gain, tunable
from ..errors import ConfigError, OutputError

__all__ = ["add_tune", "cmd_tune"]

_GROUPS = ("inputs", "outputs", "rules", "scalings")


def add_tune(sub: Any) -> None:
    """The ``tune`` sub-command's parser."""
    p = sub.add_parser("tune", help="tune a .fis/.fll gain schedule (its sets, rules, scalings)")
    p.add_argument("gain", type=Path, help="the Mamdani system to tune: a .fis or .fll file")
    p.add_argument("--scenario", type=Path, default=None, help="scenario file (default: case 1)")
    p.add_argument(
        "--t-end", type=float, default=None, help="horizon in s (default the scenario's)"
    )
    p.add_argument(
        "--tune",
        default="outputs",
        help=f"what to tune, comma-separated from {','.join(_GROUPS)} (default outputs)",
    )
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="PATH=LOW:HIGH",
        help="a further path and its bounds, e.g. schedule.k_fixed=10:30 (repeatable)",
    )
    p.add_argument("--margin", type=float, default=None, help="bounds: value ± margin·width")
    p.add_argument("--method", choices=METHODS, default="pso")
    p.add_argument("--particles", type=int, default=30)
    p.add_argument("--iters", type=int, default=30)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=None, help="threads for the fitness")
    p.add_argument("--out", type=Path, required=True, help="the tuned system (.fis or .fll)")
    p.add_argument("--scenario-out", type=Path, default=None, help="the tuned scenario (TOML)")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.add_argument("--no-progress", action="store_true")


def _groups(text: str) -> dict[str, bool]:
    names = [t.strip() for t in text.split(",") if t.strip()]
    bad = [n for n in names if n not in _GROUPS]
    if bad or not names:
        raise ConfigError(f"--tune: {bad or text!r} not in {', '.join(_GROUPS)}", "tune")
    return {g: g in names for g in _GROUPS}


def _extra(items: list[str]) -> dict[str, tuple[float, float]]:
    out = {}
    for item in items:
        path, _, rng = item.partition("=")
        low, _, high = rng.partition(":")
        try:
            out[path.strip()] = (float(low), float(high))
        except ValueError:
            raise ConfigError(f"--param: {item!r} is not PATH=LOW:HIGH", "param") from None
    return out


def _check_out(path: Path | None, force: bool, suffixes: tuple[str, ...]) -> None:
    """Refuses, before any work, an output that is not of the kind or would be replaced."""
    if path is None:
        return
    if path.suffix.lower() not in suffixes:
        raise ConfigError(f"--out: {str(path)!r} must end in {' or '.join(suffixes)}", "out")

    def error(message: str) -> OutputError:
        return OutputError(f"out: {message}", "out")

    check_output_file(path, error, (lambda p: force), "file to overwrite (give --force)")


def cmd_tune(args: argparse.Namespace) -> int:
    """Tunes the system of ``args.gain`` and writes it (and the scenario) back."""
    _check_out(args.out, args.force, (".fis", ".fll"))
    _check_out(args.scenario_out, args.force, (".toml",))
    sc = paper_scenario(1) if args.scenario is None else Scenario.from_toml(args.scenario)
    if args.t_end is not None:
        sc = dataclasses.replace(sc, t_end=args.t_end)
    gain = load_gain(args.gain)
    params = tunable(gain, **_groups(args.tune), margin=args.margin, schedule=sc) | _extra(
        args.param
    )
    before = simulate(sc, gain).cost
    res = optimize(
        sc,
        gain=gain,
        params=params,
        method=args.method,
        n_particles=args.particles,
        iters=args.iters,
        rng=args.seed,
        workers=args.workers,
        progress=not args.no_progress,
    )
    res.write_gain(args.out, overwrite=True)
    print(f"{len(params)} parameters, {res.nfev} evaluations ({args.method})")
    print(f"J untuned = {before:.6g}; tuned J = {res.fun:.6g}")
    print(f"wrote {args.out}")
    if args.scenario_out is not None:
        res.write_scenario(args.scenario_out)
        print(f"wrote {args.scenario_out}")
    sys.stdout.flush()
    return 0
