"""Type stubs of the compiled core ``fuzzy_l1._core`` (Rust, PyO3)."""

from typing import Any

import numpy as np
from numpy.typing import NDArray

__version__: str
#: Box bounds of the 9 paper output-MF parameters, 9 rows of ``[lower, upper]``.
PAPER_BOUNDS: list[list[float]]
#: The hand-picked reference parameter set.
PAPER_REFERENCE_PARAMS: list[float]

class Model:
    """A validated, designed model built from ``Scenario.to_core()``."""

    def __init__(self, spec: dict[str, Any]) -> None: ...
    @property
    def n(self) -> int: ...
    @property
    def km(self) -> list[float]: ...
    @property
    def am(self) -> list[list[float]]: ...
    @property
    def p(self) -> list[list[float]]: ...
    @property
    def kg(self) -> float: ...
    @property
    def poles(self) -> list[tuple[float, float]]: ...
    @property
    def n_samples(self) -> int: ...
    @property
    def n_ticks(self) -> int: ...

class FuzzySystem:
    """A Mamdani system; see ``fuzzy_l1.FuzzyGain`` for the friendly constructor."""

    def __init__(
        self,
        inputs: list[dict[str, Any]],
        output: dict[str, Any],
        rules: list[tuple[list[int | None], int, float]],
        and_op: str = "min",
        implication: str = "min",
        aggregation: str = "max",
        defuzzifier: str = "centroid",
        resolution: int = 1001,
    ) -> None: ...
    @staticmethod
    def paper(params: list[float]) -> FuzzySystem: ...
    @property
    def n_inputs(self) -> int: ...
    def evaluate(self, inputs: list[float]) -> float | None: ...
    def evaluate_many(self, points: NDArray[np.float64]) -> NDArray[np.float64]: ...

def simulate(
    model: Model, system: FuzzySystem | None = None, record: bool = True
) -> dict[str, Any]: ...
def cost_batch(
    model: Model, params: NDArray[np.float64], workers: int | None = None
) -> NDArray[np.float64]: ...
def cost(model: Model, system: FuzzySystem | None = None) -> float: ...
def project(lower: float, upper: float, eps: float, p: float, y: float) -> float: ...
def paper_output_mfs(params: list[float]) -> list[list[float]]: ...
def expr_eval(
    source: str,
    context: str,
    x: NDArray[np.float64],
    z: NDArray[np.float64],
    t: NDArray[np.float64],
    u: NDArray[np.float64],
    field: str = "expr",
) -> NDArray[np.float64]:
    """Compiles ``source`` for ``context`` (plant | drive | reference) against a plant of
    order ``x.shape[1]`` and evaluates it at each row of ``x`` (m, n), ``z``, ``t``, ``u``
    (m,). Errors name ``field`` and the column."""

def expr_rate(source: str, field: str = "reference.expr") -> str:
    """The exact ``d/dt`` of a reference expression, as text."""

def reference_eval(
    spec: dict[str, Any], t: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(r(t), ṙ(t))`` of the reference ``spec`` (layout of ``Reference.to_core()``)."""

def l1_norm(
    a: NDArray[np.float64],
    b: list[float],
    c: NDArray[np.float64],
    d: list[float],
    rtol: float = ...,
) -> tuple[float, float, float, dict[str, Any]]: ...
def loop_margins(a: NDArray[np.float64], b: list[float], c: list[float]) -> dict[str, Any]: ...
def reference_loop(
    model: Model, k: float, omega: float = 1.0, form: str = "model"
) -> dict[str, Any]: ...
def analysis_grid(
    model: Model,
    ks: list[float],
    omegas: list[float],
    lipschitz: float,
    form: str = "model",
    rtol: float = ...,
    workers: int | None = None,
) -> dict[str, NDArray[np.float64]]: ...
def lipschitz_slopes(
    model: Model, t: list[float], x: NDArray[np.float64], u: list[float]
) -> NDArray[np.float64]: ...
