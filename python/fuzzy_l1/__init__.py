"""fuzzy_l1: design, simulate and PSO-tune fuzzy-gain L1 adaptive controllers.

The model is that of Hashim, El-Ferik & Abido (2015): an L1 adaptive controller whose
low-pass filter gain ``k`` is scheduled online by a Mamdani fuzzy system on ``|e|`` and
``|ė|``, with the fuzzy output membership functions tuned offline by particle swarm
optimisation. The simulation core is Rust; this package is the Python front.

>>> import fuzzy_l1
>>> sc = fuzzy_l1.paper_scenario(1)
>>> res = fuzzy_l1.simulate(sc)                       # fixed gain k = 20
>>> res = fuzzy_l1.simulate(sc, fuzzy_l1.PAPER_REFERENCE_PARAMS)   # fuzzy gain
"""

from ._analysis import L1Analysis, analyze, delay_margin, l1_norm
from ._core import __version__
from ._deploy import DiscreteCheck, DiscreteController, deploy
from ._experiment import Experiment, load_experiment
from ._model.fuzzy_gain import FuzzyGain, FuzzyRule, FuzzyVariable, Term
from ._model.fuzzy_spec import FuzzySpec, PaperOutput
from ._model.paper import PAPER_ORDER, PAPER_RULE_TABLE
from ._model.pso_settings import PsoSettings
from ._model.scenario import (
    Disturbance,
    GainScheduleSettings,
    InputChannel,
    Integrator,
    L1Settings,
    Plant,
    Reference,
    Scenario,
    Sensor,
    SensorNoise,
    Unmodeled,
)
from ._presets import (
    PAPER_BOUNDS,
    PAPER_PARAM_NAMES,
    PAPER_REFERENCE_PARAMS,
    paper_case_path,
    paper_output_mfs,
    paper_scenario,
)
from ._robust.distributions import (
    Choice,
    Fixed,
    LogUniform,
    Normal,
    TruncatedNormal,
    Uniform,
    Values,
)
from ._robust.monte_carlo import monte_carlo
from ._robust.result import MonteCarloResult
from ._robust.uncertainty import Uncertainty
from ._simulation import SimResult, cost_batch, simulate
from ._tune.optimize import optimize
from ._tune.pso import ParticleSwarm
from ._tune.result import OptimizeResult
from ._tune.tunable import tunable
from .errors import (
    CheckpointError,
    ConfigError,
    DesignError,
    DrawError,
    FuzzyFileError,
    FuzzyL1Error,
    NonFiniteError,
    OutOfRangeError,
    ScenarioFileError,
    ShapeError,
)

__all__ = [
    "__version__",
    "CheckpointError",
    "ConfigError",
    "Choice",
    "DesignError",
    "DiscreteCheck",
    "DiscreteController",
    "DrawError",
    "Experiment",
    "FuzzyGain",
    "FuzzyL1Error",
    "FuzzyRule",
    "FuzzySpec",
    "FuzzyVariable",
    "Fixed",
    "GainScheduleSettings",
    "InputChannel",
    "Disturbance",
    "Sensor",
    "SensorNoise",
    "L1Analysis",
    "Integrator",
    "L1Settings",
    "LogUniform",
    "MonteCarloResult",
    "NonFiniteError",
    "Normal",
    "OptimizeResult",
    "OutOfRangeError",
    "PaperOutput",
    "PAPER_BOUNDS",
    "PAPER_ORDER",
    "PAPER_RULE_TABLE",
    "PAPER_PARAM_NAMES",
    "PAPER_REFERENCE_PARAMS",
    "ParticleSwarm",
    "PsoSettings",
    "Plant",
    "Reference",
    "Scenario",
    "ScenarioFileError",
    "FuzzyFileError",
    "ShapeError",
    "SimResult",
    "Term",
    "TruncatedNormal",
    "Uncertainty",
    "Uniform",
    "Unmodeled",
    "Values",
    "analyze",
    "cost_batch",
    "delay_margin",
    "deploy",
    "l1_norm",
    "load_experiment",
    "monte_carlo",
    "optimize",
    "tunable",
    "paper_case_path",
    "paper_output_mfs",
    "paper_scenario",
    "simulate",
]
