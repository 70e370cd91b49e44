"""The input delay on the multirate scheme (``fallback=False``, docs/MODEL.md §1): J
within 1e-6 of RK4 at a quarter of its step for the small delays it is checked on.

Measured beyond them (case 1, k = 20, delay margin 10.85 ms): at 0.5 and 0.9 of the
margin the sub-steps blow up once ω̂ reaches its projection bound, where RK4 stays
bounded; so a delayed model with ``fallback`` on runs RK4."""

from __future__ import annotations

import dataclasses

import pytest

import fuzzy_l1 as f


def delayed(sc, tau):
    strict = dataclasses.replace(sc.integrator, fallback=False)
    return dataclasses.replace(
        sc, plant=dataclasses.replace(sc.plant, input_delay=tau), integrator=strict
    )


@pytest.mark.parametrize("fraction", [0.1, 0.2, 0.35])
def test_multirate_matches_rk4_for_small_delays(fraction):
    margin = f.delay_margin(f.paper_scenario(1), k=20.0)
    sc = delayed(f.paper_scenario(1, t_end=1.0), fraction * margin)
    fine = dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"), dt=sc.dt / 4)
    got, ref = f.simulate(sc), f.simulate(fine)
    assert got.integrator == "multirate" and not ref.diverged and not got.diverged
    assert abs(got.cost - ref.cost) / ref.cost < 1e-6, (got.cost, ref.cost)
    undelayed = f.simulate(f.paper_scenario(1, t_end=1.0))
    assert abs(undelayed.cost - ref.cost) > 1e-3 * ref.cost  # the delay matters
