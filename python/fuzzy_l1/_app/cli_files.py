"""The scenario-file side of the ``fuzzy-l1`` command: resolving a scenario file, its
gain and PSO settings from the arguments, ``show`` for a file, and ``init``.

Kept apart from :mod:`fuzzy_l1._app.cli` (which wires the sub-commands) so that the paper
``--case`` behaviour there stays as it was.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from .._checks import real_array
from .._experiment import load_experiment
from .._files import atomic_write, check_output_dir, check_output_file, read_json
from .._limits import MAX_DATA_FILE_BYTES
from .._model.expressions import rate
from .._model.fuzzy_gain import FuzzyGain
from .._model.fuzzy_spec import FuzzySpec
from .._model.scenario import Integrator
from .._presets import paper_case_path
from ..errors import ConfigError, FuzzyL1Error, InputFileError, OutputError

__all__ = ["experiment_of", "gain_of", "show_file", "cmd_init", "pso_overrides"]


def experiment_of(args):
    """The experiment of ``args.scenario`` with ``--t-end``, ``--dt``, ``--integrator``
    applied when given."""
    exp = load_experiment(args.scenario)
    changes = {}
    if getattr(args, "t_end", None) is not None:
        changes["t_end"] = args.t_end
    if getattr(args, "dt", None) is not None:
        changes["dt"] = args.dt
    if getattr(args, "integrator", None) is not None:
        changes["integrator"] = Integrator(kind=args.integrator)
    if changes:
        exp = dataclasses.replace(exp, scenario=dataclasses.replace(exp.scenario, **changes))
    return exp


def gain_of(spec: str, exp=None):
    """``--gain``: ``fixed`` → None; ``fuzzy`` → the file's ``[fuzzy]`` (else the paper's
    hand-picked controller); a ``result.json`` → its tuned parameters in the file's
    ``[fuzzy]`` system (else in the paper's)."""
    fuzzy = None if exp is None else exp.fuzzy
    if spec == "fixed":
        return None
    if spec == "fuzzy":
        return FuzzyGain.paper() if fuzzy is None else fuzzy.gain()

    def error(message: str) -> InputFileError:
        return InputFileError(f"--gain: {message}", field="gain")

    data = read_json(_result_path(spec), MAX_DATA_FILE_BYTES, error)
    if not isinstance(data, dict) or "x" not in data:
        raise error(f"{spec}: not a result.json with 'x'")
    try:
        x = real_array(data["x"], "gain", 1)
    except FuzzyL1Error as exc:
        raise error(f"{spec}: not a result.json with 'x' ({exc})") from None
    return (fuzzy or FuzzySpec.paper()).gain(x)


def _result_path(spec: str) -> Path:
    path = Path(spec)
    if not (path.exists() or path.is_symlink()):
        raise ConfigError(
            f"--gain: {spec!r} is not fixed, fuzzy or an existing result.json", field="gain"
        )
    return path


def pso_overrides(args) -> dict:
    """Command-line PSO settings that were given (they override the file's ``[pso]``)."""
    out = {}
    for arg, key in (("particles", "n_particles"), ("iters", "iters"), ("seed", "rng")):
        v = getattr(args, arg, None)
        if v is not None:
            out[key] = v
    return out


def show_file(exp) -> None:
    """Prints what the file resolves to beyond the design: signals, schedule, PSO."""
    sc = exp.scenario
    p = sc.plant
    print(f"plant: n = {p.n}, input channel {p.input_channel.kind}, f = {p.nonlinearity}")
    if p.unmodeled is not None:
        print(
            f"unmodeled: {list(p.unmodeled.num)}/{list(p.unmodeled.den)}, v = {p.unmodeled.drive}"
        )
    ref = sc.reference
    print(f"reference: {ref.kind}", end="")
    if ref.kind == "expr":
        print(f", r = {ref.expr}, dr/dt = {ref.rate_expr or rate(ref.expr)}", end="")
    print()
    print(f"integrator: {sc.model.integrator}; samples: {sc.n_samples} every {sc.sample_dt} s")
    if sc.model.integrator_note:
        print(f"  ({sc.model.integrator_note})")
    if exp.fuzzy is None:
        print("fuzzy: none in the file (--gain fuzzy uses the paper's controller)")
    else:
        f = exp.fuzzy
        kind = "the paper's controller" if f.is_paper else "a general Mamdani system"
        out = f"output params {list(f.output.params)}" if f.tunable else "explicit output terms"
        print(f"fuzzy: {kind}, {len(f.inputs)} inputs, {len(f._rules)} rules, {out}")
    if exp.pso is not None:
        s = exp.pso
        print(f"pso: {s.n_particles} particles x {s.iters} iterations, seed {s.seed}")


def cmd_init(args) -> int:
    """Writes the paper's three case files into ``args.dir`` (refuses to overwrite
    unless ``--force``)."""

    def error(message: str) -> OutputError:
        return OutputError(f"init: {message}", field="dir")

    out = check_output_dir(args.dir, error)
    targets = [(paper_case_path(c), out / f"paper_case{c}.toml") for c in (1, 2, 3)]
    existing = [str(t) for _, t in targets if t.exists() or t.is_symlink()]
    if existing and not args.force:
        raise ConfigError(f"init: {', '.join(existing)} exist (use --force)", field="dir")
    out.mkdir(parents=True, exist_ok=True)
    for _, dst in targets:
        check_output_file(dst, error)  # even with --force: no links, folders or devices
    for src, dst in targets:
        atomic_write(dst, src.read_bytes())
        print(f"wrote {dst}")
    return 0


#: Examples shown under each sub-command's ``--help``.
SUBCOMMAND_EXAMPLES = {
    "show": "examples:\n  fuzzy-l1 show --case 3\n  fuzzy-l1 show examples/third_order.toml",
    "simulate": "examples:\n  fuzzy-l1 simulate --case 1 --gain fuzzy\n"
    "  fuzzy-l1 simulate plant.toml --gain fuzzy --plot response.png\n"
    "  fuzzy-l1 simulate plant.toml --gain run1/result.json --t-end 40 --json",
    "optimize": "examples:\n  fuzzy-l1 optimize --particles 20 --iters 10 --out run1\n"
    "  fuzzy-l1 optimize plant.toml --out run1        # the file's [pso]\n"
    "  fuzzy-l1 optimize plant.toml --iters 5 --seed 2 --out quick",
    "init": "examples:\n  fuzzy-l1 init my_plant\n  fuzzy-l1 show my_plant/paper_case1.toml",
}


def add_examples(parser) -> None:
    """Puts :data:`SUBCOMMAND_EXAMPLES` under the sub-commands' ``--help``."""
    for action in parser._subparsers._group_actions:  # the sub-command table
        for name, sub in getattr(action, "choices", {}).items():
            if name in SUBCOMMAND_EXAMPLES:
                sub.epilog = SUBCOMMAND_EXAMPLES[name]
                sub.formatter_class = argparse.RawDescriptionHelpFormatter
