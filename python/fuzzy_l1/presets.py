"""The paper's test cases and its 9-parameter output-MF family (SPEC §1, §4)."""

from __future__ import annotations

import dataclasses
import functools
from importlib import resources
from pathlib import Path

import numpy as np

from . import _core
from .errors import OutOfRangeError
from .scenario import Integrator, Plant, Scenario, Unmodeled

__all__ = [
    "PAPER_BOUNDS",
    "PAPER_PARAM_NAMES",
    "PAPER_REFERENCE_PARAMS",
    "paper_case_path",
    "paper_output_mfs",
    "paper_scenario",
]

#: Box bounds of the 9 tuned output-MF parameters, shape (9, 2): ``[lower, upper]``.
PAPER_BOUNDS: np.ndarray = np.array(_core.PAPER_BOUNDS, dtype=float)
PAPER_BOUNDS.setflags(write=False)

#: Names of the 9 parameters, in order.
PAPER_PARAM_NAMES: tuple[str, ...] = (
    "VL_c",
    "VL_l",
    "L_l",
    "L_c",
    "L_h",
    "S_l",
    "S_c",
    "VS_l",
    "VS_c",
)

#: The hand-picked reference set (box mid-points, ``VS_l = 0``).
PAPER_REFERENCE_PARAMS: np.ndarray = np.array(_core.PAPER_REFERENCE_PARAMS, dtype=float)
PAPER_REFERENCE_PARAMS.setflags(write=False)


def paper_output_mfs(params) -> np.ndarray:
    """The five output triangles ``[l, c, h]`` (rows Z, VS, S, L, VL), shape (5, 3),
    built from the 9 free parameters (SPEC §4). Raises if a parameter is outside
    :data:`PAPER_BOUNDS`."""
    return np.asarray(_core.paper_output_mfs(np.asarray(params, dtype=float)))


def paper_scenario(case: int = 1, *, t_end: float = 8.0, integrator=None) -> Scenario:
    """The paper's test case 1, 2 or 3 (SPEC §1) with horizon ``t_end`` (s).

    Read from the scenario file shipped with the package,
    ``fuzzy_l1/data/paper_case{case}.toml`` (see :func:`paper_case_path`; ``fuzzy-l1 init``
    copies them out as starting points).

    ``integrator``: ``None`` (the file's: the multirate scheme, macro step 1e-3 s, 2e-4 s
    for case 3), ``"multirate"`` (the same), ``"rk4"`` (the reference, fixed step
    ``dt``), or an :class:`Integrator`.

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


def _paper_integrator(case: int, kind) -> Integrator:
    if kind == "rk4":
        return Integrator(kind="rk4")
    # The plant macro step scales with the poles (|p|·H ≈ 0.02).
    return Integrator(kind=kind, macro_step=2e-4 if case == 3 else 1e-3)


def paper_case_path(case: int) -> Path:
    """Path of the shipped scenario file of paper case ``case`` (inside the package)."""
    if isinstance(case, bool) or case not in (1, 2, 3):
        raise OutOfRangeError(f"case: {case!r} is not one of 1, 2, 3", field="case")
    return Path(str(resources.files("fuzzy_l1") / "data" / f"paper_case{case}.toml"))


@functools.lru_cache(maxsize=3)
def _paper_file_scenario(case: int) -> Scenario:
    # Scenarios are immutable, so one parsed copy per case serves every call.
    return Scenario.from_toml(paper_case_path(case))


def paper_experiment_from_code(case: int):
    """The paper case built directly from SPEC §1 (not from the shipped file), with the
    paper's fuzzy controller and PSO settings: what the shipped files must contain
    (a test checks they do; also regenerates them)."""
    from .experiment import Experiment, PsoSettings
    from .fuzzy_spec import FuzzySpec

    re = -84.0 if case == 3 else -21.0
    plant = Plant(
        poles=(complex(re, 0.743), complex(re, -0.743)),
        unmodeled=None if case == 1 else Unmodeled(),
        nonlinearity="paper1" if case == 1 else "paper2",
    )
    sc = Scenario(
        name=f"paper case {case}",
        plant=plant,
        t_end=8.0,
        dt=2e-6 if case == 3 else 1e-5,
        integrator=_paper_integrator(case, "multirate"),
    )
    return Experiment(sc, FuzzySpec.paper(), PsoSettings())
