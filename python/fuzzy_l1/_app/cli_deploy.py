"""``fuzzy-l1 deploy``: a scenario and its gain as the discrete controller, checked and
written out as C or Rust with recorded test vectors (docs/DEPLOY.md)."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from .._deploy import deploy
from .._deploy.export import DEFAULT_VECTOR_STEPS
from .._deploy.export_dir import check_export
from .._model.fuzzy_gain import FuzzyGain
from .._model.scenario import Scenario

__all__ = ["add_deploy", "cmd_deploy"]

EXAMPLES = (
    "examples:\n"
    "  fuzzy-l1 deploy --case 1 --gain fuzzy --ts 1e-3 --dtype f32 --lang c --out flc_c\n"
    "  fuzzy-l1 deploy plant.toml --gain run1/result.json --lang rust --out flc_rs"
)


def add_deploy(
    sub: argparse._SubParsersAction,  # type: ignore[type-arg]
    add_case: Callable[[argparse.ArgumentParser], None],
) -> None:
    """The ``deploy`` sub-command and its options."""
    p = sub.add_parser(
        "deploy",
        help="write the discrete controller as C or Rust, with test vectors (docs/DEPLOY.md)",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_case(p)
    p.add_argument(
        "--gain",
        default="fixed",
        help="'fixed', 'fuzzy' (the file's [fuzzy], else the paper's FLC) or a result.json",
    )
    p.add_argument("--ts", type=float, default=1e-3, help="sample time in s (default 1e-3)")
    p.add_argument("--dtype", choices=("f32", "f64"), default="f32", help="float type")
    p.add_argument("--lang", choices=("c", "rust"), default="c", help="C99 or a Rust crate")
    p.add_argument("--out", type=Path, required=True, help="export folder (new, empty or ours)")
    p.add_argument(
        "--vector-steps",
        type=int,
        default=DEFAULT_VECTOR_STEPS,
        help=f"samples recorded as test vectors (default {DEFAULT_VECTOR_STEPS})",
    )
    p.add_argument(
        "--allow-unstable",
        action="store_true",
        help="write it even when check() finds the frozen-gain loop unstable at --ts",
    )


def cmd_deploy(args: argparse.Namespace, scenario: Scenario, gain: FuzzyGain | None) -> int:
    """Checks the export folder, builds the controller, prints ``check()``'s verdict and
    writes the export."""
    check_export(args.out, "out")
    ctl = deploy(
        scenario,
        gain,
        sample_time=args.ts,
        dtype=args.dtype,
        allow_unstable=args.allow_unstable,
    )
    verdict = ctl.check()
    print(f"{ctl!r}")
    print(verdict.summary())
    for note in verdict.notes:
        print(f"- {note}")
    write = ctl.export_c if args.lang == "c" else ctl.export_rust
    folder = write(args.out, vector_steps=args.vector_steps)
    print(f"wrote {folder}")
    return 0
