"""The ``fuzzy-l1`` command line (also ``python -m fuzzy_l1``).

Examples::

    fuzzy-l1 show --case 1
    fuzzy-l1 simulate --case 1                     # fixed gain, prints the metrics
    fuzzy-l1 simulate --case 3 --gain fuzzy --t-end 40
    fuzzy-l1 optimize                              # the paper's PSO: case 1, 150 x 100
    fuzzy-l1 optimize --particles 20 --iters 10 --seed 1 --out run1
    fuzzy-l1 analyze --case 3 --k 0.5:25:100       # certified k range, margins
    fuzzy-l1 analyze --case 3 --omega 1 --json --plot analysis.png
    fuzzy-l1 montecarlo --case 1 --gain fuzzy --n 1000   # over the plant's uncertainty
    fuzzy-l1 optimize --robust --n-draws 16 --aggregate cvar:0.9
    fuzzy-l1 reproduce --out paper_run             # the paper's figures, table, report
    fuzzy-l1 reproduce --quick --out smoke         # tiny sizes, seconds
    fuzzy-l1 export --gain run1/result.json --format fis -o flc.fis   # docs/INTEROP.md
    fuzzy-l1 simulate --case 1 --fis flc.fis       # a MATLAB/Octave Mamdani FLC
    fuzzy-l1 tune flc.fis --tune outputs,inputs --method cmaes --out tuned.fis   # docs/OPTIMIZE.md
    fuzzy-l1 deploy --case 1 --gain fuzzy --ts 1e-3 --dtype f32 --lang c --out flc_c

Your own plant (scenario files, docs/SCENARIO_FILES.md):

    fuzzy-l1 init my_plant                         # the paper's cases as files to edit
    fuzzy-l1 show my_plant/paper_case1.toml        # resolved model: km, Am, P, kg, poles
    fuzzy-l1 simulate my_plant/paper_case1.toml --gain fuzzy --plot
    fuzzy-l1 simulate plant.toml --gain run1/result.json --json
    fuzzy-l1 optimize plant.toml --iters 20 --out run1   # the file's [pso], overridden
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import platform
import sys
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn

import numpy as np

from .._analysis import analyze
from .._checks import FloatArray
from .._files import check_output_dir, check_output_file
from .._io.experiment_file import check_experiment_path
from .._jsonable import to_jsonable
from .._model.fuzzy_gain import FuzzyGain
from .._model.scenario import Scenario
from .._native import _core
from .._presets import paper_scenario
from .._simulation import simulate
from .._tune.optimize import optimize
from .._tune.result import check_result_path
from ..errors import ConfigError, FuzzyL1Error, OutputError
from .cli_deploy import add_deploy, cmd_deploy
from .cli_files import add_examples, cmd_init, experiment_of, gain_of, pso_overrides, show_file
from .cli_robust import add_montecarlo, add_robust_options, cmd_montecarlo, uncertainty_of
from .cli_tune import add_tune, cmd_tune
from .reproduce import reproduce

__all__ = ["main", "build_parser"]


def _add_case(p: argparse.ArgumentParser, integrator: str = "multirate") -> None:
    p.add_argument(
        "scenario",
        nargs="?",
        type=Path,
        default=None,
        help="a scenario file (TOML, see 'fuzzy-l1 init'); without it, --case is used",
    )
    p.add_argument("--case", type=int, default=1, choices=(1, 2, 3), help="paper test case")
    p.add_argument("--t-end", type=float, default=None, help="horizon in s (default 8)")
    p.add_argument(
        "--dt", type=float, default=None, help="RK4 integration step in s (also the fallback's)"
    )
    p.add_argument(
        "--integrator",
        choices=("rk4", "multirate"),
        default=None,
        help=f"rk4 (reference, fixed step dt) or multirate (fast, RK4 at dt on shapes it is "
        f"not checked on); default {integrator}, or the file's",
    )
    p.set_defaults(default_integrator=integrator)


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors on one line, like every other error of the command
    (the sub-command parsers are of this class too)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"fuzzy-l1: error: {message} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="fuzzy-l1",
        description="Simulate and tune fuzzy-gain L1 adaptive controllers.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=__doc__.split("Examples::", 1)[1],
    )
    parser.add_argument("--version", action="version", version=f"fuzzy-l1 {_core.__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    show = sub.add_parser("show", help="print the designed controller (km, Am, P, kg, poles)")
    _add_case(show)

    sim = sub.add_parser("simulate", help="simulate a paper case and print its metrics")
    _add_case(sim)
    sim.add_argument(
        "--gain",
        default="fixed",
        help="'fixed' (k = 20), 'fuzzy' (the file's [fuzzy], else the hand-picked output "
        "MFs), or a result.json from 'fuzzy-l1 optimize'",
    )
    sim.add_argument("--json", action="store_true", help="print the metrics as JSON")
    sim.add_argument(
        "--plot",
        nargs="?",
        const="response.png",
        default=None,
        metavar="PNG",
        help="save the response figure (default name response.png; needs matplotlib)",
    )

    opt = sub.add_parser("optimize", help="tune the output MFs with PSO (paper defaults)")
    _add_case(opt)
    opt.add_argument("--particles", type=int, default=None, help="default 150 or the file's")
    opt.add_argument("--iters", type=int, default=None, help="default 100 or the file's")
    opt.add_argument("--seed", type=int, default=None, help="default 0 or the file's")
    opt.add_argument("--workers", type=int, default=None, help="threads for the fitness")
    opt.add_argument("--checkpoint", type=Path, default=None)
    opt.add_argument("--resume", action="store_true")
    opt.add_argument("--out", type=Path, default=Path("fuzzy_l1_out"))
    opt.add_argument("--scheduler", default=None, help="dask scheduler address")
    opt.add_argument("--no-progress", action="store_true")
    add_robust_options(opt)
    add_tune(sub)
    add_montecarlo(sub, _add_case)

    _add_analyze(sub)
    _add_interop(sub, sim)
    add_deploy(sub, _add_case)

    ini = sub.add_parser("init", help="write the paper's three cases as scenario files")
    ini.add_argument("dir", type=Path, help="folder to write paper_case{1,2,3}.toml into")
    ini.add_argument("--force", action="store_true", help="overwrite existing files")

    rep = sub.add_parser(
        "reproduce", help="regenerate the paper's figures, metrics table and report"
    )
    rep.add_argument("--out", type=Path, required=True, help="output folder")
    rep.add_argument("--quick", action="store_true", help="tiny sizes for tests and CI")
    rep.add_argument(
        "--from",
        dest="from_result",
        metavar="RESULT_JSON",
        type=Path,
        default=None,
        help="a result.json from 'fuzzy-l1 optimize' or an earlier run: skip the PSO",
    )
    rep.add_argument("--seed", type=int, default=0)
    rep.add_argument("--workers", type=int, default=None, help="threads (default: all)")
    rep.add_argument("--no-progress", action="store_true")
    add_examples(parser)
    return parser


def _add_analyze(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    ana = sub.add_parser(
        "analyze",
        help="certified filter-gain range and margins of the L1 design (docs/ANALYSIS.md)",
    )
    _add_case(ana)
    ana.add_argument(
        "--k",
        default="0.5:20:200",
        metavar="START:STOP:COUNT",
        help="frozen filter gains (1/s), evenly spaced; or one number (default 0.5:20:200)",
    )
    ana.add_argument(
        "--omega",
        default="ends",
        help="'ends' (the bounds of the scenario's ω set) or a comma-separated list",
    )
    ana.add_argument("--form", choices=("model", "standard"), default="model")
    ana.add_argument("--json", action="store_true", help="print the arrays and notes as JSON")
    ana.add_argument("--plot", default=None, metavar="PNG", help="save λ and TDM against k")


def _k_values(spec: str) -> FloatArray:
    parts = spec.split(":")
    try:
        if len(parts) == 1:
            return np.array([float(parts[0])])
        if len(parts) == 3:
            return np.linspace(float(parts[0]), float(parts[1]), int(parts[2]))
    except ValueError:
        pass
    raise ConfigError(f"--k: {spec!r} is not START:STOP:COUNT or a number", field="k")


def _omega_values(spec: str) -> str | FloatArray:
    if spec == "ends":
        return spec
    try:
        return np.array([float(v) for v in spec.split(",")])
    except ValueError:
        raise ConfigError(
            f"--omega: {spec!r} is not 'ends' or a list of numbers", "omega"
        ) from None


def _cmd_analyze(args: argparse.Namespace) -> int:
    sc = _scenario(args)
    res = analyze(sc, k=_k_values(args.k), omega=_omega_values(args.omega), form=args.form)
    if args.json:
        # Unstable points carry λ = ∞, written as JSON's non-standard Infinity.
        print(json.dumps(to_jsonable(res), indent=1))
    else:
        print(res.summary())
        for note in res.notes:
            print(f"- {note}")
    if args.plot:
        res.plot().savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}", file=sys.stderr if args.json else sys.stdout)
    return 0


def _add_interop(sub: argparse._SubParsersAction, sim: argparse.ArgumentParser) -> None:  # type: ignore[type-arg]
    """``simulate --fis`` and the ``export`` sub-command (docs/INTEROP.md)."""
    sim.add_argument(
        "--fis",
        type=Path,
        default=None,
        metavar="FILE",
        help="schedule with the Mamdani system of a MATLAB/Octave .fis file (instead of --gain)",
    )
    exp = sub.add_parser("export", help="write a tuned FLC as a .fis or .fll file")
    exp.add_argument("--gain", required=True, help="'fuzzy' or a result.json from optimize")
    exp.add_argument("--format", choices=("fis", "fll"), required=True)
    exp.add_argument("-o", "--out", type=Path, required=True, metavar="FILE")
    exp.add_argument("--force", action="store_true", help="overwrite an existing file")


def _cmd_export(args: argparse.Namespace) -> int:
    """Writes the fuzzy schedule named by ``--gain`` as .fis or .fll."""
    gain = gain_of(args.gain)
    if gain is None:
        raise ConfigError("--gain: the fixed gain has no fuzzy system to export", field="gain")
    getattr(gain, f"to_{args.format}")(args.out, overwrite=args.force)
    print(f"wrote {args.out}")
    return 0


def _scenario(args: argparse.Namespace) -> Scenario:
    if args.scenario is not None:
        return experiment_of(args).scenario
    sc = paper_scenario(args.case, integrator=args.integrator or args.default_integrator)
    if args.t_end is None and args.dt is None:
        return sc
    t_end = sc.t_end if args.t_end is None else args.t_end
    dt = sc.dt if args.dt is None else args.dt
    return dataclasses.replace(sc, t_end=t_end, dt=dt)


def _fmt(v: object) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def _cmd_show(args: argparse.Namespace) -> int:
    sc = _scenario(args)
    d = sc.describe()
    np.set_printoptions(precision=6, suppress=False)
    print(f"scenario: {sc.name}  (t_end = {sc.t_end} s, dt = {sc.dt} s)")
    for key in ("km", "Am", "P"):
        print(f"{key} =\n{d[key]}")
    print(f"kg = {d['kg']:.9g}")
    print("poles of Am = " + ", ".join(f"{p.real:.6g}{p.imag:+.6g}j" for p in d["poles"]))
    if args.scenario is not None:
        show_file(experiment_of(args))
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    if args.plot:
        check_output_file(args.plot, _usage("--plot"))
    sc = _scenario(args)
    if args.fis is not None:
        res = simulate(sc, FuzzyGain.from_fis(args.fis))
    elif args.scenario is not None:
        res = simulate(sc, gain_of(args.gain, experiment_of(args)))
    else:
        res = simulate(sc, gain_of(args.gain))
    report = {
        "scenario": sc.name,
        "gain": res.label,
        "cost": res.cost,
        "diverged": res.diverged,
        "t_diverged": res.t_diverged,
        **res.metrics,
    }
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        width = max(len(k) for k in report)
        for k, v in report.items():
            print(f"{k:<{width}}  {_fmt(v)}")
    if args.plot:
        res.plot().savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}", file=sys.stderr if args.json else sys.stdout)
    return 0


def _usage(option: str) -> Callable[[str], OutputError]:
    """The error factory for a command-line option (an :class:`OutputError` naming it)."""

    def error(message: str) -> OutputError:
        return OutputError(f"{option}: {message}", option.lstrip("-"))

    return error


def _check_out(args: argparse.Namespace) -> tuple[Path, Path, Path]:
    """``--out`` checked before any work: a folder (or creatable), whose result.json and
    tuned.toml, if there, were written by fuzzy_l1. Returns the folder and the two paths."""
    out = check_output_dir(args.out, _usage("--out"))
    path, tuned = out / "result.json", out / "tuned.toml"
    if out.is_dir():
        check_result_path(path)
        if args.scenario is not None:
            check_experiment_path(tuned)
    return out, path, tuned


def _cmd_optimize(args: argparse.Namespace) -> int:
    out, path, tuned = _check_out(args)
    sc = _scenario(args)
    executor = None
    if args.scheduler:
        from dask.distributed import Client

        executor = Client(args.scheduler)  # type: ignore[no-untyped-call]
    # Created before the run, so that a --checkpoint inside it can be written.
    out.mkdir(parents=True, exist_ok=True)
    common = dict(
        workers=args.workers,
        executor=executor,
        checkpoint=args.checkpoint,
        resume=args.resume,
        progress=not args.no_progress,
    )
    if args.robust:
        common.update(
            uncertainty=uncertainty_of(args.scenario),
            n_draws=args.n_draws,
            aggregate=args.aggregate,
        )
    if args.scenario is not None:
        exp = experiment_of(args)
        res = exp.optimize(**pso_overrides(args), **common)
    else:
        res = optimize(
            sc,
            n_particles=150 if args.particles is None else args.particles,
            iters=100 if args.iters is None else args.iters,
            rng=0 if args.seed is None else args.seed,
            **common,
        )
    res["versions"] = _versions()
    res.to_json(path)
    if args.scenario is not None:
        exp.with_params(res.x).to_toml(tuned)
        print(f"wrote {tuned} (the experiment with the tuned output MFs)")
    fixed = simulate(sc)
    print(res)
    print(f"\nfixed gain J = {fixed.cost:.6g}; tuned fuzzy J = {res.fun:.6g}")
    print(f"wrote {path}")
    return 0


def _cmd_montecarlo(args: argparse.Namespace) -> int:
    sc = _scenario(args)
    exp = experiment_of(args) if args.scenario is not None else None
    gain = gain_of(args.gain, exp)
    return cmd_montecarlo(args, sc, gain)


def _cmd_reproduce(args: argparse.Namespace) -> int:
    out = reproduce(
        args.out,
        quick=args.quick,
        from_result=args.from_result,
        seed=args.seed,
        workers=args.workers,
        progress=not args.no_progress,
    )
    for key, v in out["verdicts"].items():
        print(f"claim ({key}) {v['verdict']}: {v['numbers']}")
    print(f"wrote {out['out_dir'] / 'report.md'}")
    return 0


def _cmd_deploy(args: argparse.Namespace) -> int:
    sc = _scenario(args)
    exp = experiment_of(args) if args.scenario is not None else None
    return cmd_deploy(args, sc, gain_of(args.gain, exp))


def _cmd_init(args: argparse.Namespace) -> int:
    return cmd_init(args)


def _versions() -> dict[str, str]:
    """Versions that produced a result, for the record in result.json."""
    return {
        "fuzzy_l1": _core.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
    }


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split("\n")).strip()
    return text or type(exc).__name__


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the process exit status.

    Exit status: 0 done; 2 a usage error, i.e. the command line or an input it names is
    wrong (argparse's own errors, and every :class:`~fuzzy_l1.errors.FuzzyL1Error`:
    a bad option value, scenario file, checkpoint or output path); 1 a failure of the
    run itself (an ``OSError`` such as a full disk, or ``MemoryError``); 130 Ctrl-C.
    Errors are one line on stderr, ``fuzzy-l1: error: ...``, never a traceback.
    """
    args = build_parser().parse_args(argv)
    handlers = {"show": _cmd_show, "simulate": _cmd_simulate, "optimize": _cmd_optimize}
    handlers["reproduce"] = _cmd_reproduce
    handlers["init"] = _cmd_init
    handlers["analyze"] = _cmd_analyze
    handlers["export"] = _cmd_export
    handlers["montecarlo"] = _cmd_montecarlo
    handlers["tune"] = cmd_tune
    handlers["deploy"] = _cmd_deploy
    try:
        return handlers[args.command](args)
    except FuzzyL1Error as exc:
        print(f"fuzzy-l1: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except OSError as exc:
        where = f" {exc.filename!r}" if getattr(exc, "filename", None) else ""
        print(f"fuzzy-l1: error:{where} {exc.strerror or _one_line(exc)}", file=sys.stderr)
        return 1
    except MemoryError:
        print("fuzzy-l1: error: out of memory", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("fuzzy-l1: interrupted", file=sys.stderr)
        return 130
