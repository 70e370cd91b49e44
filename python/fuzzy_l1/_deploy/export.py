"""Writing a discrete controller out as C or as a Rust crate, with recorded test vectors:
the steps behind ``DiscreteController.export_c`` and ``export_rust`` (docs/DEPLOY.md).

Order: the export folder is checked first (missing, empty, or an earlier export's files,
unchanged; anything else is an :class:`~fuzzy_l1.errors.OutputError` naming ``field`` and
nothing is written); then the design is read from the core's controller, the vectors are
recorded (:mod:`fuzzy_l1._deploy.vectors`), the files generated, and written with their
manifest (:mod:`fuzzy_l1._deploy.export_dir`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._checks import check_int
from .._model.scenario import Scenario
from .._native import _core
from .export_c import c_sources, c_vectors
from .export_dir import check_export, write_export
from .export_rust import rust_sources
from .literals import DTYPES
from .vectors import Vectors, record_vectors, recorded_inputs

__all__ = ["DEFAULT_VECTOR_STEPS", "ExportSource", "export_c", "export_rust"]

#: Samples recorded as test vectors by default (2 s at 1 kHz).
DEFAULT_VECTOR_STEPS = 2000
#: The most samples an export records (the C source grows by about 0.3 kB per sample).
MAX_VECTOR_STEPS = 100_000


@dataclass(frozen=True)
class ExportSource:
    """What an export is generated from: the scenario, the fuzzy system (``None`` for the
    fixed gain) and its label, the sample time ``ts`` (s), and the core's controller of
    exactly that design in its float type (``core_ctl.dtype``: ``"f32"``, ``"f64"``)."""

    scenario: Scenario
    system: Any
    label: str
    ts: float
    core_ctl: Any

    def about(self) -> dict[str, str]:
        """The header lines of every generated file."""
        dtype = self.core_ctl.dtype
        return {
            "scenario": self.scenario.name,
            "gain": self.label,
            "Ts": f"{self.ts!r} s",
            "dtype": f"{dtype} ({DTYPES[dtype][0]})",
            "fuzzy_l1": str(_core.__version__),
        }


def _vectors(src: ExportSource, design: dict[str, Any], steps: int) -> Vectors:
    inputs = recorded_inputs(src.scenario, src.system, src.ts, src.core_ctl.dtype, steps)
    return record_vectors(src.core_ctl, inputs, int(design["filter"]["order"]))


def _steps(steps: int) -> int:
    return check_int(steps, "vector_steps", 1, MAX_VECTOR_STEPS)


def export_c(
    src: ExportSource,
    out: str | os.PathLike[str],
    vector_steps: int = DEFAULT_VECTOR_STEPS,
    field: str = "dir",
) -> Path:
    """Write ``l1_ctrl.h``, ``l1_ctrl.c`` (the controller), ``l1_ctrl_vectors.h``,
    ``l1_ctrl_vectors.c`` (the first ``vector_steps`` samples of the simulation) and
    ``l1_ctrl_test.c`` (their replay) into the folder ``out``. Returns the folder."""
    steps = _steps(vector_steps)
    check_export(out, field)
    design = src.core_ctl.design()
    dtype = src.core_ctl.dtype
    vec = _vectors(src, design, steps)
    about = src.about()
    files = c_sources(design, dtype, about)
    files.update(c_vectors(dtype, vec.inputs, vec.outputs, vec.no_rule, about))
    return write_export(out, files, field)


def export_rust(
    src: ExportSource,
    out: str | os.PathLike[str],
    vector_steps: int = DEFAULT_VECTOR_STEPS,
    field: str = "dir",
) -> Path:
    """Write the crate ``l1_ctrl`` into the folder ``out``: the design as a ``const``, the
    controller crate ``fuzzy-l1-deploy`` vendored beside it, and a test replaying the
    first ``vector_steps`` samples of the simulation (``cargo test`` there). Returns the
    folder."""
    steps = _steps(vector_steps)
    check_export(out, field)
    design = src.core_ctl.design()
    vec = _vectors(src, design, steps)
    files = rust_sources(
        design,
        src.core_ctl.dtype,
        src.about(),
        _core.deploy_sources(),
        (vec.inputs, vec.outputs, vec.no_rule),
    )
    return write_export(out, files, field)
