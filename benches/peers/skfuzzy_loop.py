"""Peer: the plain Python/numpy loop with the FLC glued together from scikit-fuzzy —
what a user would otherwise write.

The output terms are ``skfuzzy.trimf`` tables on a sampled universe ``linspace(0, 12, n)``
(built once); each 1 ms gain update takes the input memberships with
``skfuzzy.interp_membership``, fires the 25 rules (min), clips and aggregates with
``np.fmin``/``np.fmax`` and defuzzifies with ``skfuzzy.defuzz(..., "centroid")``.

The sampled centroid is not exact (its error is ~4e-3 in ``k`` at the default spacing
0.01, first order in the spacing because of the vertical output edges), but the loop
barely feels it: on the short horizons the peer is timed on, ``J`` agrees with the exact
FLC to a few 1e-7 relative (checked by benches/compare.py and tests/test_benches.py).
"""

from __future__ import annotations

import numpy as np

from . import numpy_loop
from .common import INPUT_TERMS, RULES, PeerResult, output_mfs

#: Output universe samples: 1201 points = spacing 0.01 on [0, 12] (as in flc_compare.py).
UNIVERSE_POINTS = 1201


def make_gain(params, universe_points: int = UNIVERSE_POINTS):
    """``gain(e_n, ė_n) -> k | None``: the paper FLC in scikit-fuzzy."""
    import skfuzzy

    y = np.linspace(0.0, 12.0, universe_points)
    out_terms = [skfuzzy.trimf(y, m) for m in output_mfs(params)]
    in_universe = np.linspace(0.0, 1.0, 1001)  # exact for the input triangles' corners
    in_terms = [skfuzzy.trimf(in_universe, m) for m in INPUT_TERMS]
    rules = [(i, j, int(RULES[i, j])) for i in range(5) for j in range(5)]

    def gain(e_n: float, de_n: float) -> float | None:
        mu_e = [skfuzzy.interp_membership(in_universe, m, e_n) for m in in_terms]
        mu_de = [skfuzzy.interp_membership(in_universe, m, de_n) for m in in_terms]
        levels = [0.0] * 5
        for i, j, o in rules:
            levels[o] = max(levels[o], min(mu_e[i], mu_de[j]))
        if max(levels) <= 0.0:
            return None
        agg = np.zeros_like(y)
        for lev, term in zip(levels, out_terms, strict=True):
            if lev > 0.0:
                agg = np.fmax(agg, np.fmin(lev, term))
        return float(skfuzzy.defuzz(y, agg, "centroid"))

    return gain


def run(
    case: int = 1, t_end: float = 0.1, params=None, universe_points: int = UNIVERSE_POINTS
) -> PeerResult:
    """Paper case ``case`` on ``[0, t_end]`` with the scikit-fuzzy FLC (``params``: the 9
    output-MF parameters; required)."""
    if params is None:
        raise ValueError("the scikit-fuzzy peer needs the 9 output-MF parameters")
    gain = make_gain(params, universe_points)
    return numpy_loop.run(case, t_end, gain, name="numpy loop + scikit-fuzzy FLC")
