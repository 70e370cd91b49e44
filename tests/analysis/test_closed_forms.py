"""The L1 norm and the delay margin against closed forms and a fine numeric integral."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

import fuzzy_l1
from fuzzy_l1 import DesignError, NonFiniteError, OutOfRangeError


def companion(den_low_first, num_low_first):
    """Controllable canonical form of num/den (den monic, coefficients lowest power first)."""
    n = len(den_low_first)
    a = np.eye(n, k=1)
    a[-1, :] = -np.asarray(den_low_first, float)
    b = np.zeros(n)
    b[-1] = 1.0
    return a, b, np.asarray(num_low_first, float)[None, :]


@pytest.mark.parametrize("a", [0.3, 1.0, 4.0, 250.0])
def test_first_order(a):
    value, lower, upper = fuzzy_l1.l1_norm([[-a]], [1.0], [[1.0]])
    assert lower <= 1.0 / a <= upper
    assert (upper - lower) / upper <= 1e-6
    assert value == pytest.approx(1.0 / a, rel=1e-6)


def test_one_sign_change():
    # (s − 1)/((s + 1)(s + 2)) = −2e^{−t} + 3e^{−2t}: norm 5/6.
    a, b, c = companion([2.0, 3.0], [-1.0, 1.0])
    value, lower, upper = fuzzy_l1.l1_norm(a, b, c)
    assert lower <= 5 / 6 <= upper
    assert (upper - lower) / upper <= 1e-6


def test_underdamped_against_fine_integral():
    # 1/(s² + 0.6 s + 9): h = e^{−0.3t} sin(ωd t)/ωd, sign changes every π/ωd.
    a, b, c = companion([9.0, 0.6], [1.0, 0.0])
    wd = math.sqrt(9.0 - 0.09)
    exact = 0.0
    for j in range(400):
        t0, t1 = j * math.pi / wd, (j + 1) * math.pi / wd
        part, _ = quad(
            lambda t: math.exp(-0.3 * t) * math.sin(wd * t) / wd, t0, t1, epsabs=0, epsrel=1e-13
        )
        exact += abs(part)
    value, lower, upper = fuzzy_l1.l1_norm(a, b, c)
    assert lower <= exact * (1 + 1e-10) and exact <= upper * (1 + 1e-10)
    assert (upper - lower) / upper <= 1e-6


def test_feedthrough_and_outputs():
    a, b, c = companion([2.0, 3.0], [-1.0, 1.0])
    c2 = np.vstack([c, [[1.0, 0.0]]])
    # Second output 1/((s+1)(s+2)) has a positive response: norm = DC gain 1/2; max is 5/6 + |D|.
    value, lower, upper = fuzzy_l1.l1_norm(a, b, c2, [0.25, 0.0])
    assert lower <= 5 / 6 + 0.25 <= upper


@pytest.mark.parametrize("k, omega", [(20.0, 1.0), (5.0, 0.1), (60.0, 10.0)])
def test_standard_form_delay_margin(k, omega):
    # θ = 0: L = ωk/s, crossover ωk, phase −π/2, TDM = π/(2ωk).
    sc = fuzzy_l1.paper_scenario(1)
    tdm = fuzzy_l1.delay_margin(sc, k, omega, form="standard")
    assert tdm == pytest.approx(math.pi / (2 * omega * k), rel=1e-9)


def test_bad_inputs_are_typed():
    with pytest.raises(DesignError):
        fuzzy_l1.l1_norm([[0.5]], [1.0], [[1.0]])
    with pytest.raises(NonFiniteError):
        fuzzy_l1.l1_norm([[np.nan]], [1.0], [[1.0]])
    with pytest.raises(fuzzy_l1.ShapeError):
        fuzzy_l1.l1_norm([[-1.0, 0.0], [0.0, -2.0]], [1.0], [[1.0, 1.0]])
    sc = fuzzy_l1.paper_scenario(1)
    with pytest.raises(OutOfRangeError):
        fuzzy_l1.analyze(sc, k=[0.0, 1.0], check_lipschitz=False)
    with pytest.raises(OutOfRangeError):
        fuzzy_l1.analyze(sc, k=[-1.0], check_lipschitz=False)
    with pytest.raises(OutOfRangeError):
        fuzzy_l1.analyze(sc, k=[1.0], omega=[0.0, 1.0], check_lipschitz=False)
    with pytest.raises(NonFiniteError):
        fuzzy_l1.analyze(sc, k=[np.nan], check_lipschitz=False)
    with pytest.raises(fuzzy_l1.ConfigError):
        fuzzy_l1.analyze(sc, k=[1.0], form="other", check_lipschitz=False)
    for exc in (DesignError, NonFiniteError, OutOfRangeError):
        assert issubclass(exc, fuzzy_l1.FuzzyL1Error) and issubclass(exc, ValueError)
