"""Tuning inside the certified gain range (``optimize(..., certify=True)``, docs/ANALYSIS.md
§5): the frozen-gain L1 analysis gives the range ``[a, b]`` of filter gains certified for
the scenario, and a particle is admissible only if its fuzzy system cannot leave it.

The bound on the output is sound: a Mamdani output (centroid, bisector or mean of maxima
of clipped terms) lies between the smallest left foot and the largest right foot of the
output terms, so a parameter row whose feet lie in ``[a, b]`` keeps ``k`` there at every
state. Rows outside are not simulated; they get the finite cost
``CERTIFY_PENALTY · (1 + excess)``, above every simulated cost (a diverged run costs at
most 2e12), so that the swarm is pushed back by how far a row is out.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from .._analysis import analyze
from .._checks import FloatArray
from .._model.paper import PAPER_OUTPUT_UNIVERSE, paper_output_mfs
from ..errors import ConfigError

__all__ = ["CERTIFY_PENALTY", "certified_gain_range", "certified_objective", "output_feet"]

#: Cost of a row whose output range leaves the certified k range, per unit of excess.
CERTIFY_PENALTY = 3e12

#: Number of filter gains of the certifying grid.
_GRID = 200


def certified_gain_range(scenario: Any) -> tuple[float, float]:
    """The certified k interval (1/s) of ``scenario`` at the simulated plant's ω = 1, in
    this model's form, on a 200-point grid from near 0 to the larger of the output universe's top and
    ``k_fixed``:
    the first certified run. Its lower end is returned as 0 when the run starts at the
    first grid gain (1e-3 of the universe's top; the output's lower feet are then left
    free, the upper foot is what the cut bounds). Warns when ``k_fixed`` is outside it.
    Raises :class:`ConfigError` if no grid gain is certified."""
    lo, hi = PAPER_OUTPUT_UNIVERSE
    k_fixed = float(scenario.schedule.k_fixed)
    # The grid spans k_fixed too, so that no gap between grid gains is taken as checked.
    top = max(hi, k_fixed)
    ks = np.linspace(max(lo, 1e-3 * top), top, _GRID)
    res = analyze(scenario, k=ks, omega=[1.0], check_lipschitz=False)
    if not res.certified_k:
        raise ConfigError("certify: no filter gain of the grid is certified", "certify")
    a, b = res.certified_k[0]
    a = 0.0 if a == ks[0] else a
    if not a <= k_fixed <= b:
        warnings.warn(
            f"k_fixed = {k_fixed:g} is outside the certified range [{a:.4g}, {b:.4g}] "
            "(the gain used while |e| <= ke)",
            RuntimeWarning,
            stacklevel=3,
        )
    return float(a), float(b)


def output_feet(params: FloatArray) -> FloatArray:
    """``(smallest left foot, largest right foot)`` of the output terms of each row of
    ``params`` (n, 9): shape (n, 2), in 1/s."""
    rows = np.atleast_2d(np.asarray(params, dtype=float))
    out = np.empty((rows.shape[0], 2))
    for i, row in enumerate(rows):
        mfs = np.asarray(paper_output_mfs(row))
        out[i] = (mfs[:, 0].min(), mfs[:, 2].max())
    feet: FloatArray = out
    return feet


def certified_objective(
    evaluate: Callable[[FloatArray], FloatArray], k_range: tuple[float, float]
) -> Callable[[FloatArray], FloatArray]:
    """``evaluate`` restricted to rows whose output feet lie in ``k_range``; the others
    cost ``CERTIFY_PENALTY · (1 + excess)``, excess in 1/s. Row order is kept."""
    a, b = k_range

    def restricted(x: FloatArray) -> FloatArray:
        feet = output_feet(x)
        excess = np.maximum(a - feet[:, 0], 0.0) + np.maximum(feet[:, 1] - b, 0.0)
        ok = excess <= 0.0
        costs: FloatArray = CERTIFY_PENALTY * (1.0 + excess)
        if ok.any():
            costs[ok] = np.asarray(evaluate(x[ok]), dtype=float)
        return costs

    return restricted
