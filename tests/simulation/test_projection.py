"""Pomet–Praly projection (docs/MODEL.md §2): property tests on the operator itself and on the
estimates of simulated runs."""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzy_l1 as f
from fuzzy_l1 import _core

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
widths = st.floats(1e-2, 1e3, allow_nan=False, allow_infinity=False)
epsilons = st.floats(1e-3, 1.0, allow_nan=False, allow_infinity=False)


@given(centre=finite, half=widths, eps=epsilons, frac=st.floats(-1.0, 1.0), y=finite)
def test_inner_set_leaves_update_alone(centre, half, eps, frac, y):
    # |p − m| ≤ r = R/√(1+ε): the projection is the identity there.
    r = half / np.sqrt(1.0 + eps)
    p = centre + 0.999 * frac * r
    assert _core.project(centre - half, centre + half, eps, p, y) == y


@given(centre=finite, half=widths, eps=epsilons, side=st.sampled_from([-1.0, 1.0]), y=finite)
def test_boundary_never_points_outward(centre, half, eps, side, y):
    p = centre + side * half
    out = _core.project(centre - half, centre + half, eps, p, y)
    # The outward component (along p − m) is removed up to rounding; inward passes.
    assert out * side <= 1e-9 * max(1.0, abs(y))
    if y * side < 0:
        assert out == y


@given(
    centre=finite,
    half=widths,
    eps=epsilons,
    frac=st.floats(0.0, 1.0),
    side=st.sampled_from([-1.0, 1.0]),
    y=finite,
)
def test_between_sets_update_is_scaled_not_flipped(centre, half, eps, frac, side, y):
    r = half / np.sqrt(1.0 + eps)
    p = centre + side * (r + frac * (half - r))
    out = _core.project(centre - half, centre + half, eps, p, y)
    # Outward updates shrink towards zero but keep their sign; inward ones are untouched.
    if y * side > 0:
        # On the outer boundary itself (frac = 1) g = 1 up to rounding: out ≈ 0.
        assert -1e-9 <= out / y <= 1.0 + 1e-12
    else:
        assert out == y


@settings(max_examples=8, deadline=None)
@given(
    case=st.sampled_from([1, 2]),
    omega_hi=st.floats(1.5, 10.0),
    theta_b=st.floats(0.5, 10.0),
    sigma_b=st.floats(0.5, 100.0),
)
def test_simulated_estimates_stay_in_their_sets(case, omega_hi, theta_b, sigma_b):
    sc = f.paper_scenario(case, t_end=0.5)
    sc = dataclasses.replace(
        sc,
        l1=dataclasses.replace(
            sc.l1, omega_bounds=(0.1, omega_hi), theta_bound=theta_b, sigma_bound=sigma_b
        ),
    )
    res = f.simulate(sc)
    assert res.omega_hat.min() >= 0.1 and res.omega_hat.max() <= omega_hi
    assert np.abs(res.theta_hat).max() <= theta_b
    assert np.abs(res.sigma_hat).max() <= sigma_b
