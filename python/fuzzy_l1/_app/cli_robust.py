"""The robustness sub-commands: ``fuzzy-l1 montecarlo`` and the uncertainty behind
``fuzzy-l1 optimize --robust``.

The uncertainty is the scenario file's ``[uncertainty]`` table (``"path" = {uniform =
[lo, hi]}`` …, docs/ROBUSTNESS.md) or, for ``--case N`` (or a file without one), the
default set around the scenario: the lag bandwidth ω_a log-uniform on [30, 200] rad/s and
the reference amplitude uniform on [0.5, 1.5].
"""

from __future__ import annotations

import argparse
import json
import sys
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .._robust.distributions import LogUniform, Uniform
from .._robust.monte_carlo import monte_carlo
from .._robust.uncertainty import Uncertainty
from ..errors import ScenarioFileError

__all__ = ["add_montecarlo", "add_robust_options", "cmd_montecarlo", "uncertainty_of"]


def default_uncertainty() -> Uncertainty:
    """The set used when no ``[uncertainty]`` is given."""
    return Uncertainty(
        {
            "plant.input_channel.omega_a": LogUniform(30.0, 200.0),
            "reference.amplitude": Uniform(0.5, 1.5),
        }
    )


def uncertainty_of(path: Path | None) -> Uncertainty:
    """The ``[uncertainty]`` table of the file ``path``, or :func:`default_uncertainty`."""
    if path is None:
        return default_uncertainty()
    try:
        with open(path, "rb") as f:
            has_table = "uncertainty" in tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ScenarioFileError(f"{path}: {exc}", path=str(path)) from None
    return Uncertainty.from_toml(path) if has_table else default_uncertainty()


def add_robust_options(p: argparse.ArgumentParser) -> None:
    """``optimize --robust``: tune over draws of the uncertainty instead of one plant."""
    p.add_argument("--robust", action="store_true", help="tune over draws of the uncertainty")
    p.add_argument("--n-draws", type=int, default=16, help="draws of the robust fitness")
    p.add_argument("--aggregate", default="mean", help="mean, max or cvar:ALPHA (e.g. cvar:0.9)")


def add_montecarlo(sub: Any, add_case: Callable[..., None]) -> None:
    """The ``montecarlo`` sub-command's arguments."""
    mc = sub.add_parser("montecarlo", help="run a gain over draws of the plant's uncertainty")
    add_case(mc, integrator="multirate")
    mc.add_argument("--gain", default="fixed", help="fixed, fuzzy or a result.json")
    mc.add_argument("--n", type=int, default=1000, help="number of draws")
    mc.add_argument("--seed", type=int, default=0)
    mc.add_argument("--workers", type=int, default=None, help="threads (default: all)")
    mc.add_argument("--resample", action="store_true", help="redraw invalid draws")
    mc.add_argument("--out", type=Path, default=None, help="save the result (.json or .npz)")
    mc.add_argument("--plot", default=None, metavar="PNG", help="save the figure")
    mc.add_argument("--json", action="store_true", help="print the summary as JSON")
    mc.add_argument("--no-progress", action="store_true")


def cmd_montecarlo(args: argparse.Namespace, scenario: Any, gain: Any) -> int:
    """Runs the study and prints its summary (divergence rate, quantiles of J, max|u|)."""
    res = monte_carlo(
        scenario,
        gain,
        uncertainty_of(args.scenario),
        n=args.n,
        rng=args.seed,
        workers=args.workers,
        progress=not args.no_progress,
        keep="trajectories" if args.plot else "metrics",
        on_invalid="resample" if args.resample else "raise",
    )
    summary = res.summary()
    summary["resampled"] = res.resampled
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(res)
        for k, v in summary.items():
            print(f"{k:<14}  {v}")
    if args.out is not None:
        res.save(args.out)
        print(f"wrote {args.out}", file=sys.stderr)
    if args.plot:
        res.plot().savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0
