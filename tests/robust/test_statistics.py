"""The statistics against known answers: sample moments of a J that is exactly linear in
the drawn parameter, and the coverage of the Wilson interval."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import fuzzy_l1 as fl
from fuzzy_l1.robust import aggregate, wilson_interval

# A linear plant (f = w·x) under the fixed gain: the trajectory does not depend on the
# objective's weight gamma1, so J = gamma1·S_e + gamma2·S_u exactly, with S_e, S_u the
# sums of e² and u² over the samples.
SC = fl.Scenario(
    plant=fl.Plant(nonlinearity="linear", nonlinearity_weights=(1.0, -0.5)),
    t_end=0.5,
    integrator=fl.Integrator(kind="multirate"),
)


def test_sample_moments_match_the_analytic_ones_within_their_standard_error():
    ref = fl.simulate(SC)
    s_e = float(np.sum(ref.e**2))
    s_u = float(np.sum(ref.u**2))
    lo, hi, n = 0.5, 2.5, 400
    mc = fl.monte_carlo(SC, None, fl.Uncertainty({"gamma1": fl.Uniform(lo, hi)}), n=n, rng=4)
    g1 = mc.params["gamma1"]
    # Each draw is the linear function of its gamma1 (to rounding).
    assert np.allclose(mc.cost, g1 * s_e + SC.gamma2 * s_u, rtol=1e-12)
    mean = (lo + hi) / 2 * s_e + SC.gamma2 * s_u
    std = (hi - lo) / math.sqrt(12) * s_e
    se_mean = std / math.sqrt(n)
    assert abs(mc.cost.mean() - mean) < 3 * se_mean
    # Standard error of the sample variance of a uniform: var·sqrt((κ − 1)/n), κ = 9/5.
    var, se_var = std**2, std**2 * math.sqrt((9 / 5 - 1) / n)
    assert abs(mc.cost.var(ddof=1) - var) < 3 * se_var


def test_choice_weights_give_the_weighted_mean():
    amps = (0.5, 1.0, 2.0)
    weights = (0.2, 0.5, 0.3)
    costs = [
        fl.simulate(
            dataclasses.replace(SC, reference=dataclasses.replace(SC.reference, amplitude=a))
        ).cost
        for a in amps
    ]
    mc = fl.monte_carlo(
        SC, None, fl.Uncertainty({"reference.amplitude": fl.Choice(amps, weights)}), n=300, rng=8
    )
    exact = float(np.dot(weights, costs))
    sd = math.sqrt(float(np.dot(weights, (np.asarray(costs) - exact) ** 2)))
    assert abs(mc.cost.mean() - exact) < 3 * sd / math.sqrt(300)
    assert set(np.round(mc.cost, 12)) <= set(np.round(costs, 12))


def test_wilson_interval_known_values_and_coverage():
    lo, hi = wilson_interval(0, 10)
    assert lo == pytest.approx(0.0, abs=1e-15) and hi == pytest.approx(0.2775, abs=1e-4)
    lo, hi = wilson_interval(5, 10)
    assert (lo, hi) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    rng = np.random.default_rng(2024)
    for p, n in ((0.05, 100), (0.3, 40)):
        k = rng.binomial(n, p, size=4000)
        covered = np.mean([a <= p <= b for a, b in (wilson_interval(int(x), n) for x in k)])
        assert 0.93 <= covered <= 0.975, (p, n, covered)


def test_aggregates():
    c = np.array([[1.0, 2.0, 3.0, 10.0], [4.0, 4.0, 4.0, 4.0]])
    assert aggregate(c, "mean").tolist() == [4.0, 4.0]
    assert aggregate(c, "max").tolist() == [10.0, 4.0]
    assert aggregate(c, "cvar:0.5").tolist() == [6.5, 4.0]
    assert aggregate(c, "cvar:0.9").tolist() == [10.0, 4.0]
    assert aggregate(c, "cvar:0").tolist() == [4.0, 4.0]
    for bad in ("median", "cvar:1", "cvar:x", "cvar:-0.1"):
        with pytest.raises(fl.ConfigError) as e:
            aggregate(c, bad)
        assert e.value.field == "aggregate"
