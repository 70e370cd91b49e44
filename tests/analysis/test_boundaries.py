"""Boundaries of the analysis refined between grid values (``L1Analysis.k_boundaries``):
against a dense grid, the documented value of docs/ANALYSIS.md §6, and numpy's eigenvalues
of the reference loop (an independent test of where the delay margin reaches zero)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import fuzzy_l1
from fuzzy_l1 import _core, errors
from fuzzy_l1._analysis.boundaries import bisect_change, refine_changes

TOL = 1e-6


def one(sc, k, w):
    return fuzzy_l1.analyze(sc, k=[k], omega=[w], check_lipschitz=False)


def test_bisection_finds_a_known_change_to_the_tolerance():
    calls = []

    def pred(k):
        calls.append(k)
        return k < math.pi

    got = bisect_change(pred, 3.0, 3.5, TOL)
    assert abs(got - math.pi) <= TOL / 2
    assert len(calls) <= 1 + math.ceil(math.log2(0.5 / TOL))
    k = np.linspace(0.0, 10.0, 11)
    assert refine_changes(k, (k > 2.5) & (k < 7.5), lambda v: 2.5 < v < 7.5, TOL) == (
        pytest.approx(2.5, abs=TOL),
        pytest.approx(7.5, abs=TOL),
    )


def test_case3_certified_end_matches_a_dense_grid_and_the_documented_value():
    sc = fuzzy_l1.paper_scenario(3)
    res = fuzzy_l1.analyze(sc, k=np.arange(5, 251) / 10.0, omega=[1.0], check_lipschitz=False)
    assert res.certified_k == ((0.5, 18.4),) or res.certified_k[0][1] == 18.4
    bounds = res.k_boundaries()
    ((lo, hi),) = bounds["certified_k"]
    assert lo == res.k[0]  # the grid's first value is certified: not a boundary
    assert abs(hi - 18.4186) < 5e-5  # docs/ANALYSIS.md §6: certified up to 18.4186
    # Within tol / 2 of the change: certified just below, not just above.
    assert one(sc, hi - TOL, 1.0).certified[0, 0]
    assert not one(sc, hi + TOL, 1.0).certified[0, 0]
    # A dense grid (1e-5 apart) puts the last certified value next to it.
    dense = fuzzy_l1.analyze(
        sc, k=np.linspace(18.417, 18.419, 201), omega=[1.0], check_lipschitz=False
    )
    last = dense.certified_k[0][1]
    assert last <= hi + TOL and hi - last <= 1e-5 + TOL
    assert bounds["tdm_zero"] == ((),)  # Hurwitz on the whole grid at ω = 1


def test_delay_margin_zero_matches_the_eigenvalue_crossing():
    sc = fuzzy_l1.paper_scenario(3)
    res = fuzzy_l1.analyze(sc, k=np.arange(4, 10, 0.5), omega=[0.1], check_lipschitz=False)
    (zero,) = res.k_boundaries()["tdm_zero"][0]
    assert res.tdm[0, 0] > 0 and res.tdm[-1, 0] == 0  # stable at k = 4, unstable at 9.5

    def abscissa(k):
        a = np.asarray(_core.reference_loop(sc.model, k, 0.1, "model")["a_closed"])
        return float(np.linalg.eigvals(a).real.max())

    lo = res.k[np.flatnonzero(res.tdm[:, 0] > 0)[-1]]
    want = brentq(abscissa, lo, lo + 0.5, xtol=1e-10)
    assert abs(zero - want) <= TOL
    assert one(sc, zero - TOL, 0.1).tdm[0, 0] > 0
    assert one(sc, zero + TOL, 0.1).tdm[0, 0] == 0


def test_both_ends_inside_the_grid_are_refined():
    sc = fuzzy_l1.paper_scenario(3)
    res = fuzzy_l1.analyze(sc, k=np.arange(10, 26, 1.0), omega=[1.0], check_lipschitz=False)
    assert res.certified_k == ((10.0, 18.0),)
    ((lo, hi),) = res.k_boundaries(tol=1e-4)["certified_k"]
    assert lo == 10.0 and abs(hi - 18.4186) < 1e-4


def test_bad_tolerance_is_a_typed_error():
    res = one(fuzzy_l1.paper_scenario(1), 20.0, 1.0)
    for tol in (0.0, -1.0, math.nan, "1e-6"):
        with pytest.raises(errors.OutOfRangeError, match="tol"):
            res.k_boundaries(tol=tol)
