"""Robustness studies: uncertainty descriptions, their distributions, Monte Carlo runs."""

from ._robust.distributions import (
    Choice,
    Distribution,
    Fixed,
    LogUniform,
    Normal,
    TruncatedNormal,
    Uniform,
    Values,
    distribution_from_spec,
)
from ._robust.monte_carlo import monte_carlo
from ._robust.plot import influential_parameter, plot_monte_carlo
from ._robust.result import MonteCarloResult
from ._robust.stats import aggregate, wilson_interval
from ._robust.uncertainty import Draws, Uncertainty

__all__ = [
    "Choice",
    "Distribution",
    "Draws",
    "Fixed",
    "LogUniform",
    "MonteCarloResult",
    "Normal",
    "TruncatedNormal",
    "Uncertainty",
    "Uniform",
    "Values",
    "aggregate",
    "distribution_from_spec",
    "influential_parameter",
    "monte_carlo",
    "plot_monte_carlo",
    "wilson_interval",
]
