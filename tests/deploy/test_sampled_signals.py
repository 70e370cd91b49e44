"""The plant signals in the sampled-data loop: the initial state and the predictor's start,
an external disturbance, and sensor noise read at the controller's sample instants."""

from __future__ import annotations

import dataclasses as dc

import numpy as np

import fuzzy_l1 as fl

P = fl.PAPER_REFERENCE_PARAMS


def _case1(t_end: float = 1.0) -> fl.Scenario:
    return fl.paper_scenario(1, integrator="rk4", t_end=t_end)


def _noisy(sc: fl.Scenario, std: tuple[float, float]) -> fl.Scenario:
    noise = fl.SensorNoise(std=std, noise_dt=1e-3, seed=7)
    return dc.replace(sc, sensor=fl.Sensor(noise=noise))


def test_zero_noise_is_the_noise_free_run_bit_for_bit() -> None:
    sc = _case1()
    a = fl.simulate(sc, P, controller="discrete", sample_time=1e-3)
    b = fl.simulate(_noisy(sc, (0.0, 0.0)), P, controller="discrete", sample_time=1e-3)
    assert a.cost == b.cost
    assert np.array_equal(a.u, b.u) and np.array_equal(a.k, b.k)
    assert not b.noise.any()


def test_noise_is_the_continuous_runs_noise_sample_by_sample() -> None:
    # n(t) is a function of t and the seed: the sampled run reads the same values at the
    # same instants as the continuous run, and the controller sees it (u changes).
    sc = _noisy(_case1(), (0.01, 0.05))
    cont = fl.simulate(sc, P)
    disc = fl.simulate(sc, P, controller="discrete", sample_time=1e-3)
    assert np.array_equal(cont.noise, disc.noise)
    assert disc.metrics["noise_rms"] == cont.metrics["noise_rms"] > 0.005
    clean = fl.simulate(_case1(), P, controller="discrete", sample_time=1e-3)
    assert not np.array_equal(disc.u, clean.u)
    # J is scored on the true output: noise of 1 % barely moves it.
    assert abs(disc.cost - clean.cost) < 0.05 * clean.cost


def test_initial_state_and_predictor_start() -> None:
    sc = _case1()
    x0 = dc.replace(sc, plant=dc.replace(sc.plant, x0=(0.3, -0.2)))
    r = fl.simulate(x0, controller="discrete", sample_time=1e-3)
    assert np.array_equal(r.x[0], [0.3, -0.2])
    # x̂(0) = x(0) by default: no prediction error, no estimate at the first sample.
    assert r.sigma_hat[0] == 0.0
    apart = dc.replace(x0, l1=dc.replace(x0.l1, xhat0=(0.0, 0.0)))
    r1 = fl.simulate(apart, controller="discrete", sample_time=1e-3)
    assert np.array_equal(r1.x[0], [0.3, -0.2])
    assert abs(r1.sigma_hat[0]) > 1.0 and r1.cost != r.cost


def test_matched_disturbance_tracks_the_continuous_run() -> None:
    # A constant matched disturbance is estimated and rejected by both loops; at
    # Ts = 0.1 ms the sampled J stays within 1 % of the continuous J, as without it.
    sc = _case1()
    sd = dc.replace(
        sc, plant=dc.replace(sc.plant, disturbance=fl.Disturbance(kind="step", amplitude=0.5))
    )
    jc = fl.simulate(sd).cost
    disc = fl.simulate(sd, controller="discrete", sample_time=1e-4)
    assert abs(disc.cost - jc) / jc < 0.01
    assert disc.cost != fl.simulate(sc, controller="discrete", sample_time=1e-4).cost
