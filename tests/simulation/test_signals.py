"""The plant signals (docs/MODEL.md §1): the initial state against the closed-form
response, the disturbance against the reference system's transfer function, the
multirate scheme against RK4 with a disturbance, and defaults that change nothing."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy import signal
from scipy.linalg import expm

import fuzzy_l1 as f


def linear_identity(t_end=2.0, poles=None, **l1):
    """Case 1's plant made linear (f = 0) with the identity input channel, on RK4: with
    the reference at 0 its L1 loop has a closed form (below)."""
    sc = f.paper_scenario(1, t_end=t_end, integrator="rk4")
    plant = dataclasses.replace(
        sc.plant, nonlinearity="zero", input_channel=f.InputChannel(kind="identity")
    )
    if poles is not None:
        plant = dataclasses.replace(plant, poles=poles)
    return dataclasses.replace(
        sc,
        plant=plant,
        reference=f.Reference(amplitude=0.0),
        l1=dataclasses.replace(sc.l1, **l1),
    )


def with_plant(sc, **kw):
    return dataclasses.replace(sc, plant=dataclasses.replace(sc.plant, **kw))


def test_x0_follows_the_closed_form():
    """With r = 0, f = 0, W = 1 and x̂(0) = x(0), the predictor error stays 0, the
    estimates stay at their start and u_ad = 0, so x(t) = e^{Am t} x0 exactly."""
    x0 = np.array([0.5, -2.0])
    sc = with_plant(linear_identity(), x0=tuple(x0))
    res = f.simulate(sc)
    am = sc.describe()["Am"]
    want = np.array([expm(am * t) @ x0 for t in res.t])
    assert np.abs(res.x - want).max() < 1e-10
    assert np.array_equal(res.x_hat, res.x) and np.all(res.u_ad == 0.0)
    np.testing.assert_array_equal(sc.describe()["x0"], x0)


def test_predictor_start_mismatch_is_a_start_up():
    sc = with_plant(linear_identity(t_end=0.5), x0=(0.5, 0.0))
    mism = dataclasses.replace(sc, l1=dataclasses.replace(sc.l1, xhat0=(0.0, 0.0)))
    a, b = f.simulate(sc), f.simulate(mism)
    np.testing.assert_array_equal(b.x_hat[0], [0.0, 0.0])
    assert np.all(a.u_ad == 0.0) and np.abs(b.u_ad).max() > 1e-3


SLOW = (complex(-3.0, 1.0), complex(-3.0, -1.0))


def d_to_y(sc, k):
    """The reference system's transfer function from a matched d to y (Γ → ∞, ω = 1,
    D = 1/s): η = u_ad + d, u̇_ad = −k η, so y = c (sI − Am)⁻¹ b · s/(s + k) · d."""
    d = sc.describe()
    ss = signal.StateSpace(d["Am"], np.array(sc.plant.b)[:, None], np.array([sc.plant.c]), 0)
    tf = ss.to_tf()
    num = np.trim_zeros(np.polymul(tf.num.ravel(), [1.0, 0.0]), "f")
    den = np.polymul(tf.den, [1.0, k])
    return num, den


@pytest.mark.parametrize("a", [0.0, 5.0])
def test_constant_disturbance_error_is_what_the_filter_predicts(a):
    """D(s) = 1/(s + a): at steady state a·u_ad = −k η and η = u_ad + d, so
    y = c(−Am)⁻¹b · a/(a + k) · d = a d /((a + k) kg); zero for the paper's 1/s.

    Slower poles of Am than the paper's: the adaptation settles the last part of a
    constant error at a rate ∝ Γ·|Am⁻¹b|², about 0.01/s for poles at −21 (kg = 441)."""
    k, d = 20.0, 1.0
    sc = linear_identity(t_end=6.0, poles=SLOW, filter_den=(1.0, a))
    sc = with_plant(sc, disturbance=f.Disturbance(kind="step", amplitude=d))
    res = f.simulate(sc)
    kg = sc.describe()["kg"]
    want = a * d / ((a + k) * kg)
    # abs: 1e-5 of the offset d/kg the disturbance leaves without adaptation.
    assert res.y[-1] == pytest.approx(want, rel=1e-3, abs=1e-5 * d / kg)
    assert np.abs(res.y).max() > 1e-2 * d / kg  # it was disturbed


def test_sine_disturbance_attenuated_as_the_reference_system_says():
    """Amplitude and phase of y against |G(jw)|, arg G(jw) of the reference system (the
    Γ → ∞ limit), within 1e-3. The L1 loop approaches it as 1/Γ: measured gaps 1.9e-3
    at Γ = 1e6 and 1.8e-4 at Γ = 1e7 (here, with RK4 at 2e-6 s)."""
    k, w = 20.0, 3.0
    sc = linear_identity(t_end=6.0, poles=SLOW, gamma=1e7)
    sc = dataclasses.replace(sc, dt=2e-6)
    sc = with_plant(sc, disturbance=f.Disturbance(kind="sine", amplitude=1.0, frequency=w))
    res = f.simulate(sc)
    tail = res.t >= 3.0
    basis = np.column_stack([np.sin(w * res.t[tail]), np.cos(w * res.t[tail])])
    coef, *_ = np.linalg.lstsq(basis, res.y[tail], rcond=None)
    _, h = signal.freqs(*d_to_y(sc, k), worN=[w])
    assert np.hypot(*coef) == pytest.approx(abs(h[0]), rel=1e-3)
    assert np.arctan2(coef[1], coef[0]) == pytest.approx(np.angle(h[0]), abs=1e-3)


def test_unmatched_direction_enters_where_given():
    sc = linear_identity(t_end=0.2)
    push = f.Disturbance(kind="step", amplitude=1.0, direction=(1.0, 0.0))
    res = f.simulate(with_plant(sc, disturbance=push))
    # ẋ1 = x2 + d: at first x1 grows like t, x2 stays 0 to first order.
    assert res.x[1, 0] == pytest.approx(res.t[1], rel=0.05)


@pytest.mark.parametrize("case", [1, 2])
def test_multirate_matches_fine_rk4_with_a_chirp(case):
    sc = f.paper_scenario(case, t_end=1.0)
    chirp = f.Disturbance(kind="chirp", amplitude=2.0, frequency=1.0, frequency_end=20.0)
    sc = with_plant(sc, disturbance=chirp)
    fine = dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"), dt=sc.dt / 4)
    got, ref = f.simulate(sc), f.simulate(fine)
    assert got.integrator == "multirate" and not ref.diverged
    base = f.simulate(f.paper_scenario(case, t_end=1.0))
    assert abs(base.cost - ref.cost) > 1e-3 * ref.cost  # the chirp matters
    assert abs(got.cost - ref.cost) / ref.cost < 1e-6


def test_expression_and_table_disturbances():
    sc = linear_identity(t_end=0.5)
    e = f.simulate(with_plant(sc, disturbance=f.Disturbance(kind="expr", expr="0.5*sin(3*t)")))
    s = f.simulate(
        with_plant(sc, disturbance=f.Disturbance(kind="sine", amplitude=0.5, frequency=3.0))
    )
    assert np.abs(e.y - s.y).max() < 1e-12
    times = np.linspace(0.0, 0.5, 5001)
    tab = f.Disturbance(kind="table", times=tuple(times), values=tuple(0.5 * np.sin(3 * times)))
    t = f.simulate(with_plant(sc, disturbance=tab))
    assert np.abs(t.y - s.y).max() < 1e-6 * np.abs(s.y).max()


def test_defaults_reproduce_todays_results():
    sc = f.paper_scenario(1, t_end=1.0)
    explicit = with_plant(sc, x0=(0.0, 0.0))
    a, b = f.simulate(sc), f.simulate(explicit)
    assert a.cost == b.cost and np.array_equal(a.u, b.u)
    zero = f.SensorNoise(std=(0.0, 0.0), seed=3)
    c = f.simulate(dataclasses.replace(sc, sensor=f.Sensor(noise=zero)))
    assert c.cost == a.cost and np.array_equal(c.x, a.x)
