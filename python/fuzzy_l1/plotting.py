"""Figures for fuzzy-gain L1 results (the optional ``plot`` extra, i.e. matplotlib).

The public home of the figure functions; they live in :mod:`fuzzy_l1._plotting`.
"""

from ._plotting import (
    PANELS,
    plot_control_surface,
    plot_convergence,
    plot_input_mfs,
    plot_output_mfs,
    plot_response,
)

__all__ = [
    "plot_input_mfs",
    "plot_output_mfs",
    "plot_control_surface",
    "plot_convergence",
    "plot_response",
    "PANELS",
]
