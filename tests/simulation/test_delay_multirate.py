"""The input delay on the multirate scheme (docs/MODEL.md §1): J within 1e-6 of RK4 at a
quarter of its step for delays up to the delay margin, and a divergence beyond it where
RK4 diverges."""

from __future__ import annotations

import dataclasses

import pytest

import fuzzy_l1 as f


def delayed(sc, tau):
    return dataclasses.replace(sc, plant=dataclasses.replace(sc.plant, input_delay=tau))


def fine_rk4(sc):
    return dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"), dt=sc.dt / 4)


@pytest.fixture(scope="module")
def margin():
    return f.delay_margin(f.paper_scenario(1), k=20.0)


@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9])
def test_multirate_matches_rk4_below_the_margin(margin, fraction):
    sc = delayed(f.paper_scenario(1, t_end=1.0), fraction * margin)
    got, ref = f.simulate(sc), f.simulate(fine_rk4(sc))
    assert got.integrator == "multirate" and not ref.diverged and not got.diverged
    assert abs(got.cost - ref.cost) / ref.cost < 1e-6, (got.cost, ref.cost)


def test_multirate_diverges_beyond_the_margin_as_rk4_does(margin):
    sc = delayed(f.paper_scenario(1, t_end=3.0), 1.1 * margin)
    got, ref = f.simulate(sc), f.simulate(dataclasses.replace(sc, integrator=f.Integrator(kind="rk4")))
    assert ref.diverged and got.diverged
    assert got.t_diverged == pytest.approx(ref.t_diverged, rel=2e-2)
