"""The controller as a self-contained Rust crate: the sources of ``fuzzy-l1-deploy`` (the
controller the simulation runs) vendored as they were compiled into this package, the
design as one ``const``, and the recorded test vectors with a test that replays them.

The crate has no dependencies and its own empty ``[workspace]``, so ``cargo test`` works
offline wherever it is written, also inside another workspace's folder.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from importlib import resources
from string import Template
from typing import Any

import numpy as np

from .literals import DTYPES, comment_lines, rust_literal

__all__ = ["rust_design", "rust_sources"]

MAX_TERMS = 8
MAX_RULES = 64
FILTER_MAX = 4
_AND = {"min": "AndOp::Min", "product": "AndOp::Product"}
_CLIP = {"min": "Clip::Min", "product": "Clip::Product"}
_COMBINE = {"max": "Combine::Max", "bounded_sum": "Combine::BoundedSum", "sum": "Combine::Sum"}


class _Writer:
    """Formats the design's numbers as Rust literals of one float type."""

    def __init__(self, dtype: str) -> None:
        self.dtype = dtype

    def num(self, v: float) -> str:
        return rust_literal(v, self.dtype)

    def vec(self, values: Sequence[float], width: int | None = None) -> str:
        vals = list(values) + [0.0] * ((width or len(values)) - len(values))
        return "[" + ", ".join(self.num(v) for v in vals) + "]"

    def mat(self, rows: Sequence[Sequence[float]]) -> str:
        return "[" + ", ".join(self.vec(r) for r in rows) + "]"

    def term(self, term: Sequence[Any]) -> str:
        kind, params = term
        p = [self.num(float(v)) for v in params]
        if kind == "triangle":
            return f"Pwl::Triangle {{ l: {p[0]}, c: {p[1]}, h: {p[2]} }}"
        return f"Pwl::Trapezoid {{ a: {p[0]}, b: {p[1]}, c: {p[2]}, d: {p[3]} }}"

    def terms(self, terms: Sequence[Sequence[Any]]) -> str:
        filler = self.term(("triangle", [0.0, 0.0, 0.0]))
        items = [self.term(t) for t in terms] + [filler] * (MAX_TERMS - len(terms))
        return "[\n            " + ",\n            ".join(items) + ",\n        ]"


def _flc(w: _Writer, flc: Mapping[str, Any]) -> str:
    n_rules = len(flc["consequents"])

    def ante(t: int) -> str:
        return "NO_TERM" if int(t) == int(flc["no_term"]) else str(int(t))

    antecedents = [f"[{ante(a0)}, {ante(a1)}]" for a0, a1 in flc["antecedents"]]
    antecedents += ["[0, 0]"] * (MAX_RULES - n_rules)
    consequents = [str(int(c)) for c in flc["consequents"]] + ["0"] * (MAX_RULES - n_rules)
    fields = [
        ("in_universe", "[" + ", ".join(w.vec(u) for u in flc["in_universe"]) + "]"),
        ("in_terms", "[" + ", ".join(w.terms(t) for t in flc["in_terms"]) + "]"),
        ("n_in_terms", "[" + ", ".join(str(len(t)) for t in flc["in_terms"]) + "]"),
        ("out_universe", w.vec(flc["out_universe"])),
        ("out_terms", w.terms(flc["out_terms"])),
        ("n_out_terms", str(len(flc["out_terms"]))),
        ("antecedents", "[" + ", ".join(antecedents) + "]"),
        ("consequents", "[" + ", ".join(consequents) + "]"),
        ("weights", w.vec([float(v) for v in flc["weights"]], MAX_RULES)),
        ("n_rules", str(n_rules)),
        ("and", _AND[flc["and"]]),
        ("clip", _CLIP[flc["implication"]]),
        ("combine", _COMBINE[flc["aggregation"]]),
    ]
    body = "".join(f"        {k}: {v},\n" for k, v in fields)
    return "Some(FlcTables {\n" + body + "    })"


def rust_design(design: Mapping[str, Any], dtype: str, name: str = "DESIGN") -> str:
    """``pub const <name>: Design<F, N> = Design { … };`` for ``design`` (the plain
    description of the core's ``DiscreteController.design()``) in ``dtype``."""
    w = _Writer(dtype)
    f, s = design["filter"], design["schedule"]
    n = len(design["km"])
    flc = "None" if s["flc"] is None else _flc(w, s["flc"])
    fields = [
        ("ts", w.num(design["ts"])),
        ("gain_every", str(int(design["gain_every"]))),
        ("e", w.mat(design["e"])),
        ("h", w.mat(design["h"])),
        ("g", w.mat(design["g"])),
        ("km", w.vec(design["km"])),
        ("c", w.vec(design["c"])),
        ("kg", w.num(design["kg"])),
        ("c_am", w.vec(design["c_am"])),
        ("c_bbar", w.vec(design["c_bbar"])),
        (
            "filter",
            f"FilterDesign {{ order: {int(f['order'])}, den: {w.vec(f['den'], FILTER_MAX)}, "
            f"num: {w.vec(f['num'], FILTER_MAX)} }}",
        ),
        (
            "schedule",
            f"Schedule {{\n    k_fixed: {w.num(s['k_fixed'])},\n    kp: {w.num(s['kp'])},\n"
            f"    kd: {w.num(s['kd'])},\n    ke: {w.num(s['ke'])},\n    flc: {flc},\n    }}",
        ),
    ]
    body = "".join(f"    {k}: {v},\n" for k, v in fields)
    ty = DTYPES[dtype][1]
    return f"pub const {name}: Design<{ty}, {n}> = Design {{\n{body}}};\n"


def _template(name: str) -> Template:
    text = resources.files(__package__).joinpath("rust").joinpath(name).read_text("utf-8")
    return Template(text)


def _banner(about: Mapping[str, str], inner: bool = True) -> str:
    mark = "//!" if inner else "//"
    lines = ["The discrete-time fuzzy-gain L1 controller, generated by fuzzy_l1."]
    lines += comment_lines(about)
    lines.append("Regenerate it rather than editing it (fuzzy-l1 deploy, docs/DEPLOY.md).")
    return "\n".join(f"{mark} {line}" for line in lines)


def _vector_bytes(dtype: str, inputs: Any, outputs: Any) -> bytes:
    """Per step the inputs then the outputs, each little-endian in ``dtype``."""
    rows = np.hstack([np.asarray(inputs, float), np.asarray(outputs, float)])
    return rows.astype("<f4" if dtype == "f32" else "<f8").tobytes()


def rust_sources(
    design: Mapping[str, Any],
    dtype: str,
    about: Mapping[str, str],
    vendored: Sequence[tuple[str, str]],
    vectors: tuple[Any, Any, int],
) -> dict[str, bytes]:
    """The crate's files: ``Cargo.toml``, ``src/lib.rs``, ``src/design.rs``,
    ``tests/vectors.rs`` and ``tests/vectors.bin``, and ``vendored`` (relative path,
    text: the controller crate's own files) under ``fuzzy-l1-deploy/``. ``vectors`` is
    ``(inputs, outputs, no_rule)`` as for :func:`fuzzy_l1._deploy.export_c.c_vectors`."""
    inputs, outputs, no_rule = vectors
    title = "; ".join(comment_lines(about))
    files = {
        "Cargo.toml": _template("Cargo.toml.in").substitute(title=title),
        "src/lib.rs": _template("lib.rs.in").substitute(
            banner=_banner(about),
            rust_type=DTYPES[dtype][1],
            n=len(design["km"]),
            filter_order=int(design["filter"]["order"]),
        ),
        "src/design.rs": _template("design.rs.in").substitute(
            banner=_banner(about), design=rust_design(design, dtype)
        ),
        "tests/vectors.rs": _template("vectors.rs.in").substitute(
            banner=_banner(about), steps=len(inputs), no_rule=int(no_rule)
        ),
    }
    out = {k: v.encode("utf-8") for k, v in files.items()}
    out["tests/vectors.bin"] = _vector_bytes(dtype, inputs, outputs)
    for rel, text in vendored:
        out[f"fuzzy-l1-deploy/{rel}"] = text.encode("utf-8")
    return out
