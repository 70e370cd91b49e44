"""Sensor noise (``Scenario.sensor.noise``, docs/MODEL.md §1): a function of t and the
seed alone, the same whatever integrator and step read it; the statistics it states;
the controller sees it, the score does not."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import fuzzy_l1 as f


def noisy(sc, std=(1e-3, 5e-3), seed=11, **kw):
    return dataclasses.replace(sc, sensor=f.Sensor(noise=f.SensorNoise(std=std, seed=seed, **kw)))


def test_same_seed_same_noise_for_every_integrator_and_step():
    sc = noisy(f.paper_scenario(1, t_end=0.5), correlation_time=5e-3)
    runs = [
        f.simulate(sc),  # multirate
        f.simulate(dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"))),
        f.simulate(dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"), dt=5e-6)),
    ]
    assert runs[0].integrator == "multirate"
    for r in runs[1:]:
        assert np.array_equal(r.noise, runs[0].noise)  # sample by sample, bit for bit
    assert np.abs(runs[0].noise).max() > 0.0
    other = f.simulate(noisy(sc, seed=12, correlation_time=5e-3))
    assert not np.array_equal(other.noise, runs[0].noise)
    # The run itself agrees across integrators to the integrators' accuracy.
    assert runs[0].cost == pytest.approx(runs[2].cost, rel=1e-4)


def test_sample_statistics_match_the_stated_ones():
    """Hold instants every 1 ms, sampled every 10 ms: lag-1 samples are 10 hold periods
    apart, autocorrelation e^{−10 T_h/τ}; variance std² (AR(1) standard errors)."""
    tau, sd = 8e-3, 1e-3
    sc = noisy(f.paper_scenario(1, t_end=100.0), std=(sd, sd), correlation_time=tau)
    n = f.simulate(sc).noise[:, 0]
    rho = np.exp(-1e-2 / tau)
    m = n.size
    var = n.var(ddof=1)
    se_var = sd**2 * np.sqrt(2 * (1 + rho**2) / (m * (1 - rho**2)))
    assert abs(var - sd**2) < 3 * se_var
    r1 = np.corrcoef(n[:-1], n[1:])[0, 1]
    assert abs(r1 - rho) < 3 * np.sqrt((1 - rho**2) / m)


def test_noise_reaches_the_controller_not_the_score():
    sc = f.paper_scenario(1, t_end=1.0)
    clean, dirty = f.simulate(sc), f.simulate(noisy(sc))
    # The true output is scored: J moves only through what the controller did.
    assert dirty.cost != clean.cost
    np.testing.assert_allclose(dirty.e, dirty.r - dirty.y, rtol=0, atol=0)
    assert dirty.metrics["noise_rms"] == pytest.approx(np.sqrt(np.mean(dirty.noise[:, 0] ** 2)))
    assert clean.metrics["noise_rms"] == 0.0


def test_noise_inflates_the_fuzzy_schedule_rate_input():
    """The schedule reads ė = ṙ − c(ẋ + ṅ): noise with a short correlation time makes
    the gain move where the clean run holds it."""
    sc = f.paper_scenario(1, t_end=2.0)
    g = f.PAPER_REFERENCE_PARAMS
    clean = f.simulate(sc, g)
    dirty = f.simulate(noisy(sc, std=(2e-3, 0.0), correlation_time=1e-3), g)
    assert np.std(np.diff(dirty.k)) > np.std(np.diff(clean.k))
