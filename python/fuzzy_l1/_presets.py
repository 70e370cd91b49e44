"""The paper's three test cases (docs/MODEL.md §1) and its 9-parameter output-MF family
(§4).

The shipped files ``fuzzy_l1/data/paper_case{1,2,3}.toml`` are the package's one
definition of the three cases: :func:`paper_scenario` reads them. They are exactly what
``Experiment.to_toml`` writes, and they design the same models as the core's own
definition (``ModelSpec::paper``, exposed as ``_core.paper_model``); tests check both.
The constants of the output family come from the core (:mod:`fuzzy_l1._model.paper`) and
are re-exported here.
"""

from __future__ import annotations

import dataclasses
import functools
from importlib import resources
from pathlib import Path
from typing import Any, cast

from ._io.experiment_file import read_parts
from ._model.paper import (
    PAPER_BOUNDS,
    PAPER_PARAM_NAMES,
    PAPER_REFERENCE_PARAMS,
    paper_output_mfs,
)
from ._model.scenario import Integrator, Scenario
from .errors import OutOfRangeError

__all__ = [
    "PAPER_BOUNDS",
    "PAPER_PARAM_NAMES",
    "PAPER_REFERENCE_PARAMS",
    "paper_case_path",
    "paper_output_mfs",
    "paper_scenario",
]


def paper_scenario(
    case: int = 1, *, t_end: float = 8.0, integrator: str | Integrator | None = None
) -> Scenario:
    """The paper's test case 1, 2 or 3 (docs/MODEL.md §1) with horizon ``t_end`` (s).

    Read from the scenario file shipped with the package,
    ``fuzzy_l1/data/paper_case{case}.toml`` (see :func:`paper_case_path`; ``fuzzy-l1 init``
    copies them out as starting points).

    ``integrator``: ``None`` (the file's: the guarded multirate default of
    docs/MODEL.md §6.4, macro step 1e-3 s, 2e-4 s for case 3), ``"multirate"`` (the
    same), ``"rk4"`` (the reference, fixed step ``dt``), or an
    :class:`Integrator`.

    Case 1: poles −21 ± 0.743j, ``f = 2x₁² + 2x₂² + x₁ sin x₁² + x₂ cos x₂²``.
    Case 2: time-varying ``f`` with unmodeled dynamics ``(s − 1)/(s² + 3s + 2)``.
    Case 3: case 2 with poles −84 ± 0.743j (RK4 step 2e-6 s, multirate macro step
    2e-4 s; 1e-5 s and 1e-3 s elsewhere).
    All use ``A = [[0, 1], [0, 0]]``, ``b = [0, 1]``, ``c = [1, 0]``, ``W = 75/(s + 75)``,
    ``r = cos 0.5t``, Γ = 1e6, ``k = 20``.
    """
    if isinstance(case, bool) or case not in (1, 2, 3):
        raise OutOfRangeError(f"case: {case!r} is not one of 1, 2, 3", field="case")
    base = _paper_file_scenario(case)
    if integrator is None:
        integrator = base.integrator
    elif not isinstance(integrator, Integrator):
        integrator = _paper_integrator(case, integrator)
    return dataclasses.replace(base, t_end=t_end, integrator=integrator)


def _paper_integrator(case: int, kind: str) -> Integrator:
    if kind == "rk4":
        return Integrator(kind="rk4")
    # The plant macro step scales with the poles (|p|·H ≈ 0.02).
    # Any other kind is refused by Integrator itself, naming the field.
    return Integrator(kind=cast(Any, kind), macro_step=2e-4 if case == 3 else 1e-3)


def paper_case_path(case: int) -> Path:
    """Path of the shipped scenario file of paper case ``case`` (inside the package)."""
    if isinstance(case, bool) or case not in (1, 2, 3):
        raise OutOfRangeError(f"case: {case!r} is not one of 1, 2, 3", field="case")
    return Path(str(resources.files("fuzzy_l1") / "data" / f"paper_case{case}.toml"))


@functools.lru_cache(maxsize=3)
def _paper_file_scenario(case: int) -> Scenario:
    # Scenarios are immutable, so one parsed copy per case serves every call.
    return read_parts(paper_case_path(case))[0]
