"""Type stubs of the compiled core ``fuzzy_l1._core`` (Rust, PyO3).

The dicts crossing the boundary are typed here: :class:`ModelSpec` is what
``Model(spec)`` reads (the layout of ``Scenario.to_core()``), :class:`VariableSpec` a
fuzzy variable of ``FuzzySystem``, :class:`SimulateOutput` what ``simulate`` returns. A
section's ``kind`` picks the keys the core reads; the others may be present and are
ignored (``Scenario.to_core()`` writes every field of every section).
"""

from typing import Any, Literal, NotRequired, Required, TypeAlias, TypedDict, final, type_check_only

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "Model",
    "FuzzySystem",
    "simulate",
    "cost_batch",
    "simulate_models",
    "cost_matrix",
    "cost_pairs",
    "cost",
    "DiscreteController",
    "simulate_discrete",
    "discrete_radius",
    "discrete_loop_matrix",
    "largest_stable_ts",
    "project",
    "expr_eval",
    "expr_rate",
    "reference_eval",
    "deploy_sources",
    "paper_output_mfs",
    "PAPER_BOUNDS",
    "PAPER_REFERENCE_PARAMS",
    "paper_family_mfs",
    "paper_model",
    "PAPER_PARAM_NAMES",
    "PAPER_TERMS",
    "PAPER_INPUT_MFS",
    "PAPER_INPUT_UNIVERSE",
    "PAPER_OUTPUT_UNIVERSE",
    "PAPER_TABLE_ORDER",
    "PAPER_RULE_TABLE",
    "PAPER_OPERATORS",
    "KINDS",
    "l1_norm",
    "loop_margins",
    "reference_loop",
    "analysis_grid",
    "lipschitz_slopes",
    "__version__",
]

__version__: str

# ------------------------------------------------------------------ the paper's controller
#: Box bounds of the 9 paper output-MF parameters, 9 rows of ``[lower, upper]``.
PAPER_BOUNDS: list[list[float]]
#: The hand-picked reference parameter set (9 numbers).
PAPER_REFERENCE_PARAMS: list[float]
#: Names of the 9 parameters, in vector order.
PAPER_PARAM_NAMES: list[str]
#: Term labels of every paper variable, in term order (Z, VS, S, L, VL).
PAPER_TERMS: list[str]
#: Input triangles ``[l, c, h]`` of both inputs, in term order.
PAPER_INPUT_MFS: list[list[float]]
#: ``[lo, hi]`` of both inputs.
PAPER_INPUT_UNIVERSE: list[float]
#: ``[lo, hi]`` of the output (the gain, 1/s).
PAPER_OUTPUT_UNIVERSE: list[float]
#: Order of the rows (terms of ``de``) and columns (terms of ``e``) of the rule table.
PAPER_TABLE_ORDER: list[str]
#: Output label for ``de`` = row, ``e`` = column.
PAPER_RULE_TABLE: list[list[str]]

@type_check_only
class PaperOperators(TypedDict):
    and_op: Literal["min"]
    implication: Literal["min"]
    aggregation: Literal["max"]
    defuzzifier: Literal["centroid"]
    resolution: int

#: Mamdani operators of the paper's controller (keyword arguments of ``FuzzySystem``).
PAPER_OPERATORS: PaperOperators

# ---------------------------------------------------------------------- the model spec
@type_check_only
class Kinds(TypedDict):
    nonlinearity: list[str]
    drive: list[str]
    input_channel: list[str]
    reference: list[str]
    interpolation: list[str]
    integrator: list[str]
    term: list[str]

#: The ``kind`` strings each section accepts, in the order messages list them.
KINDS: Kinds

@type_check_only
class SignalSpec(TypedDict, total=False):
    """A plant nonlinearity or an unmodeled-dynamics drive: a built-in or an expression."""

    kind: Required[Literal["zero", "paper1", "paper2", "linear", "expr"]]
    weights: list[float]  # kind "linear"
    expr: str  # kind "expr"

@type_check_only
class InputChannelSpec(TypedDict, total=False):
    kind: Required[Literal["identity", "lag", "gain"]]
    omega_a: float  # kind "lag", rad/s
    gain: float  # kind "gain"

@type_check_only
class UnmodeledSpec(TypedDict):
    num: list[float]
    den: list[float]
    drive: SignalSpec

@type_check_only
class PlantSpec(TypedDict):
    A: list[list[float]]
    b: list[float]
    c: list[float]
    #: Exactly one of ``poles`` (``[re, im]`` pairs, rad/s) and ``km`` is not None.
    poles: NotRequired[list[list[float]] | None]
    km: NotRequired[list[float] | None]
    input_channel: InputChannelSpec
    unmodeled: NotRequired[UnmodeledSpec | None]
    nonlinearity: SignalSpec
    #: Transport delay of ``u`` at the plant input (s), default 0.
    input_delay: NotRequired[float]
    #: Initial state (length n); None or absent: zeros.
    x0: NotRequired[list[float] | None]
    disturbance: NotRequired[DisturbanceSpec | None]

@type_check_only
class DisturbanceSpec(TypedDict, total=False):
    """``d(t)``; ``kind`` picks the keys read."""

    kind: Required[Literal["step", "sine", "chirp", "expr", "table"]]
    amplitude: float
    frequency: float
    phase: float
    start: float
    frequency_end: float
    duration: float
    expr: str
    times: list[float]
    values: list[float]
    direction: list[float] | None

@type_check_only
class NoiseSpec(TypedDict):
    std: list[float]
    noise_dt: float
    bandwidth: float | None
    correlation_time: float | None
    seed: int

@type_check_only
class SensorSpec(TypedDict):
    noise: NoiseSpec | None

@type_check_only
class L1Spec(TypedDict):
    gamma: float
    Q: list[list[float]]
    omega_bounds: list[float]
    theta_bound: float
    sigma_bound: float
    eps: float
    filter_num: list[float]
    filter_den: list[float]
    #: Predictor start (length n); None or absent: equal to ``plant.x0``.
    xhat0: NotRequired[list[float] | None]

@type_check_only
class ScheduleSpec(TypedDict):
    k_fixed: float
    kp: float
    kd: float
    ke: float
    gain_period: float

@type_check_only
class ReferenceSpec(TypedDict, total=False):
    """``r(t)``; ``kind`` picks the keys read."""

    kind: Required[Literal["cosine", "sine", "step", "square", "sum", "expr", "sampled"]]
    amplitude: float
    omega: float
    phase: float
    offset: float
    value: float
    start: float
    period: float
    rise: float
    terms: list[ReferenceSpec]
    expr: str | None
    rate_expr: str | None
    times: list[float] | tuple[float, ...] | None
    values: list[float] | tuple[float, ...] | None
    interpolation: Literal["linear", "pchip"]

@type_check_only
class IntegratorSpec(TypedDict, total=False):
    kind: Required[Literal["rk4", "multirate"]]
    macro_step: float
    ratio: float
    correctors: int
    startup_step: float
    startup_ratio: float
    startup_correctors: int
    startup_time: float | None
    fallback: bool

@type_check_only
class ModelSpec(TypedDict):
    """What ``Model(spec)`` reads: ``Scenario.to_core()``."""

    plant: PlantSpec
    l1: L1Spec
    schedule: ScheduleSpec
    reference: ReferenceSpec
    t_end: float
    dt: float
    integrator: NotRequired[IntegratorSpec | None]
    sample_dt: float
    gamma1: float
    gamma2: float
    sensor: NotRequired[SensorSpec | None]

@final
class Model:
    """A validated, designed model built from ``Scenario.to_core()``."""

    def __new__(cls, spec: ModelSpec) -> Model: ...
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
    @property
    def integrator(self) -> Literal["rk4", "multirate"]: ...
    @property
    def integrator_note(self) -> str | None: ...

# ------------------------------------------------------------------------- fuzzy systems
_TermKind: TypeAlias = Literal[
    "triangle",
    "trapezoid",
    "gaussian",
    "gauss2mf",
    "gbellmf",
    "sigmf",
    "dsigmf",
    "psigmf",
    "smf",
    "zmf",
    "pimf",
    "constant",
]

@type_check_only
class VariableSpec(TypedDict):
    """A fuzzy variable: ``terms`` are ``(label, kind, params)`` with kind triangle
    ``(l, c, h)``, trapezoid ``(a, b, c, d)``, gaussian ``(mean, sigma)`` or one of
    MATLAB's other shapes with MATLAB's parameters (docs/INTEROP.md)."""

    name: str
    universe: list[float] | tuple[float, float]
    terms: list[tuple[str, _TermKind, list[float]]]

@final
class FuzzySystem:
    """A Mamdani system; see ``fuzzy_l1.FuzzyGain`` for the friendly constructor."""

    def __new__(
        cls,
        inputs: list[VariableSpec],
        output: VariableSpec,
        rules: list[tuple[list[int | None], int, float]],
        and_op: Literal["min", "product"] = "min",
        implication: Literal["min", "product"] = "min",
        aggregation: Literal["max", "bounded_sum", "sum", "unbounded_sum", "probor"] = "max",
        defuzzifier: Literal[
            "centroid", "bisector", "mom", "som", "lom", "weighted_average"
        ] = "centroid",
        resolution: int = 1001,
        or_op: Literal["max", "probor"] = "max",
        logic: list[tuple[Literal["and", "or"], list[bool]]] | None = None,
    ) -> FuzzySystem: ...
    @staticmethod
    def paper(params: list[float]) -> FuzzySystem: ...
    @property
    def n_inputs(self) -> int: ...
    def evaluate(self, inputs: list[float]) -> float | None: ...
    def evaluate_many(self, points: NDArray[np.float64]) -> NDArray[np.float64]: ...

# ---------------------------------------------------------------------------- simulation
@type_check_only
class Metrics(TypedDict):
    cost: float
    ise: float
    iae: float
    rms_e: float
    max_abs_e: float
    max_abs_u: float
    peak_abs_u: float
    tv_u: float
    k_min: float
    k_max: float
    noise_rms: float
    clamp_count: int
    no_rule_count: int
    gain_updates: int
    n_samples: int
    steps: int
    substeps: int

@type_check_only
class SimulateOutput(TypedDict):
    """The trajectory keys (``(n_samples,)`` arrays; ``x``, ``x_hat`` ``(n_samples, n)``)
    are present only with ``record=True``."""

    cost: float
    metrics: Metrics
    diverged: bool
    t_diverged: float | None
    above_penalty: bool
    integrator: str
    integrator_note: str | None
    t: NotRequired[NDArray[np.float64]]
    r: NotRequired[NDArray[np.float64]]
    y: NotRequired[NDArray[np.float64]]
    e: NotRequired[NDArray[np.float64]]
    u: NotRequired[NDArray[np.float64]]
    u_ad: NotRequired[NDArray[np.float64]]
    k: NotRequired[NDArray[np.float64]]
    omega_hat: NotRequired[NDArray[np.float64]]
    theta_hat: NotRequired[NDArray[np.float64]]
    sigma_hat: NotRequired[NDArray[np.float64]]
    x: NotRequired[NDArray[np.float64]]
    x_hat: NotRequired[NDArray[np.float64]]
    noise: NotRequired[NDArray[np.float64]]

def simulate(
    model: Model, system: FuzzySystem | None = None, record: bool = True
) -> SimulateOutput: ...
def cost_batch(
    model: Model, params: NDArray[np.float64], workers: int | None = None
) -> NDArray[np.float64]: ...
def cost(model: Model, system: FuzzySystem | None = None) -> float: ...

@final
class DiscreteController:
    """The deployed controller of a model and gain at a sample time, in f32 or f64."""

    def __new__(
        cls, model: Model, system: FuzzySystem | None, ts: float, dtype: str
    ) -> DiscreteController: ...
    def step(self, x: list[float], r: float, r_dot: float) -> float: ...
    def reset(self) -> None: ...
    @property
    def dtype(self) -> str: ...
    def telemetry(self) -> dict[str, Any]: ...
    def design(self) -> dict[str, Any]: ...
    def filter_step(self, k: float) -> tuple[list[list[float]], list[float], list[float]]: ...

def simulate_discrete(
    model: Model,
    system: FuzzySystem | None,
    ts: float,
    dtype: str = "f64",
    delay_samples: int = 0,
    record: bool = True,
) -> SimulateOutput: ...
def discrete_radius(
    model: Model, ts: float, ks: list[float], delay_samples: int = 0
) -> list[float]: ...
def discrete_loop_matrix(
    model: Model, ts: float, k: float, delay_samples: int = 0
) -> NDArray[np.float64]: ...
def largest_stable_ts(
    model: Model,
    ks: list[float],
    delay_samples: int,
    lo: float,
    hi: float,
    scan: int = 120,
) -> float | None: ...

@type_check_only
class ManyModelsOutput(TypedDict, total=False):
    """What ``simulate_models`` returns: one entry per model (``t, y, u`` with ``stride``)."""

    cost: Required[NDArray[np.float64]]
    diverged: Required[NDArray[np.bool_]]
    t_diverged: Required[NDArray[np.float64]]
    metrics: Required[dict[str, NDArray[np.float64]]]
    t: NDArray[np.float64]
    y: NDArray[np.float64]
    u: NDArray[np.float64]

def simulate_models(
    models: list[Model],
    system: FuzzySystem | None = None,
    stride: int | None = None,
    workers: int | None = None,
) -> ManyModelsOutput:
    """One run per model under one gain; arrays of one entry per model."""

def cost_matrix(
    models: list[Model], params: NDArray[np.float64], workers: int | None = None
) -> NDArray[np.float64]:
    """Costs of each row of ``params`` (P, 9) on each model: shape (P, M)."""

def cost_pairs(
    models: list[Model],
    systems: list[FuzzySystem | None],
    pairs: list[tuple[int, int]],
    workers: int | None = None,
) -> NDArray[np.float64]:
    """Costs of ``systems[s]`` on ``models[m]`` for each pair ``(m, s)``: shape (n,)."""

def project(lower: float, upper: float, eps: float, p: float, y: float) -> float: ...
def paper_output_mfs(params: NDArray[np.float64] | list[float]) -> list[list[float]]:
    """The five output triangles of the paper family; raises outside ``PAPER_BOUNDS``."""

def paper_family_mfs(params: list[float]) -> list[list[float]]:
    """The five output triangles of the paper family from any 9 numbers (no checks)."""

def paper_model(case: int) -> Model:
    """The core's own definition of paper case 1, 2 or 3 (8 s, RK4), designed."""

def expr_eval(
    source: str,
    context: Literal["plant", "drive", "reference"],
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
    spec: ReferenceSpec, t: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(r(t), ṙ(t))`` of the reference ``spec`` (layout of ``Reference.to_core()``)."""

def deploy_sources() -> list[tuple[str, str]]:
    """``(path, text)`` of every file of the controller crate ``fuzzy-l1-deploy`` as
    compiled into this extension (``Cargo.toml``, ``src/*.rs``), for the Rust export."""

# ------------------------------------------------------------------- design analysis
@type_check_only
class L1NormInfo(TypedDict):
    output_lower: list[float]
    output_upper: list[float]
    horizon: float
    intervals: int
    sign_changes: int

@type_check_only
class LoopMargins(TypedDict):
    tdm: float
    tdm_crossover: float
    phase_margin: float
    crossover: float
    gain_margin_upper: float
    gain_margin_lower: float
    phase_crossover: float
    stable: bool

@type_check_only
class ReferenceLoopMatrices(TypedDict):
    a_open: list[list[float]]
    b_open: list[float]
    c_open: list[float]
    a_closed: list[list[float]]
    b_f: list[float]
    b_r: list[float]
    c_x: list[list[float]]

def l1_norm(
    a: NDArray[np.float64],
    b: list[float],
    c: NDArray[np.float64],
    d: list[float],
    rtol: float = ...,
) -> tuple[float, float, float, L1NormInfo]:
    """``(value, lower, upper, info)`` of ``‖(A, b, C, D)‖_L1``; ``a`` (n, n), ``c`` (p, n)."""

def loop_margins(a: NDArray[np.float64], b: list[float], c: list[float]) -> LoopMargins:
    """Margins of ``L = −c(sI − a)⁻¹b`` closed by unit negative feedback."""

def reference_loop(
    model: Model, k: float, omega: float = 1.0, form: str = "model"
) -> ReferenceLoopMatrices:
    """The reference loop of ``model`` at ``(k, omega)`` as dense matrices."""

def analysis_grid(
    model: Model,
    ks: list[float],
    omegas: list[float],
    lipschitz: float,
    form: str = "model",
    rtol: float = ...,
    workers: int | None = None,
) -> dict[str, NDArray[np.float64]]:
    """The analysis over ``ks × omegas`` (k outer): flat arrays of ``len(ks)*len(omegas)``
    under ``hurwitz``, ``abscissa``, ``l1``, ``l1_lower``, ``l1_upper``, ``lambda``,
    ``lambda_upper``, ``certified``, ``tdm``, ``tdm_crossover``, ``phase_margin``,
    ``crossover``, ``gain_margin_upper``, ``gain_margin_lower``, ``sign_changes``."""

def lipschitz_slopes(
    model: Model, t: list[float], x: NDArray[np.float64], u: list[float]
) -> NDArray[np.float64]:
    """Local slopes ``‖∇ₓf‖₁`` at the samples ``t`` (ns,), ``x`` (ns, n), ``u`` (ns,)."""
