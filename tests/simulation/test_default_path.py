"""The guarded default path (docs/MODEL.md §6.4): the multirate scheme checks itself as it
runs, RK4 runs at a step the stiffness allows, and a divergence is confirmed on a finer
RK4 grid before it is reported, so that a divergence is the plant's and not the
integrator's.

Oracles: RK4 at a quarter of the step the default used (or finer), which agrees with the
LSODA reference of tests/oracles on the paper cases (docs/MODEL.md §6.3).
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest
from _random_plants import SEED, random_plant_scenario

import fuzzy_l1 as f


def _rk4(sc: f.Scenario, dt: float) -> f.Scenario:
    return dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"), dt=dt)


@pytest.mark.parametrize("case", [1, 2])
def test_paper_runs_pass_their_checks(case):
    """Cases 1 and 2 stay on the multirate scheme, every check passed (no note), and give
    the values they gave before the checks existed (the check only reads the run)."""
    sc = f.paper_scenario(case, t_end=1.0)
    for gain in (None, f.PAPER_REFERENCE_PARAMS):
        r = f.simulate(sc, gain)
        assert (r.integrator, r.integrator_note) == ("multirate", None)
        unguarded = dataclasses.replace(sc, integrator=f.Integrator(fallback=False))
        assert r.cost == f.simulate(unguarded, gain).cost


def test_case3_fuzzy_default_is_multirate_and_accurate():
    sc = f.paper_scenario(3, t_end=0.5)
    got = f.simulate(sc, f.PAPER_REFERENCE_PARAMS)
    assert (got.integrator, got.integrator_note) == ("multirate", None)
    ref = f.simulate(_rk4(sc, sc.dt / 2), f.PAPER_REFERENCE_PARAMS)
    assert got.cost == pytest.approx(ref.cost, rel=1e-6)


def test_rk4_step_follows_the_stiffness():
    """Case 3's fast mode has dt·ω_f above 1 at dt = 1e-5 s; asked for RK4 at 1e-5 s
    through the default (the 1-ms macro step is outside the covered shapes), the run
    restarts on a grid the stiffness estimate allows, says so, and matches RK4 at 1e-6 s.
    (On this fuzzy run RK4 at 1e-5 s happens to be accurate too, 6.5e-9: the watch is
    conservative.)"""
    sc = dataclasses.replace(f.paper_scenario(3, t_end=0.3), dt=1e-5, integrator=f.Integrator())
    got = f.simulate(sc, f.PAPER_REFERENCE_PARAMS)
    assert got.integrator == "rk4" and not got.diverged
    note = got.integrator_note
    assert note.startswith("multirate not used: ")
    assert "RK4 at dt = 1.000e-5 s is too coarse for the fast mode" in note
    fine = f.simulate(_rk4(sc, 1e-6), f.PAPER_REFERENCE_PARAMS)
    assert got.cost == pytest.approx(fine.cost, rel=1e-6)


def test_batch_rows_equal_their_runs_for_any_worker_count():
    sc = f.paper_scenario(3, t_end=0.15)
    rows = np.stack([f.PAPER_REFERENCE_PARAMS, f.PAPER_REFERENCE_PARAMS * 1.02])
    one = f.cost_batch(sc, rows, workers=1)
    two = f.cost_batch(sc, rows, workers=2)
    assert one.tolist() == two.tolist()
    assert one[0] == f.simulate(sc, rows[0]).cost


RANDOM_START, RANDOM_COUNT = 9000, 6


@pytest.mark.parametrize("i", range(RANDOM_START, RANDOM_START + RANDOM_COUNT))
def test_random_plants_agree_with_fine_rk4_on_fate_and_cost(i):
    """Seeded draws of every accepted shape (tests/simulation/_random_plants.py), 0.3 s:
    the default and RK4 at a quarter of the finest step the default used never disagree
    on divergence, and J agrees within 1e-5 relative. Measured: draws 9000-9003 and 9005
    diverge under both (the high-order draws blow up within milliseconds); 9004 (order 2,
    gain channel, Γ = 1e6) is bounded, and RK4 at dt = 1e-5 s, where the stiffness watch
    does not fire, is 3.8e-6 off RK4 at 2.5e-6 s: the 1e-6 criterion is not met there."""
    sc = random_plant_scenario(np.random.default_rng([SEED, i]), i, t_end=0.3)
    got = f.simulate(sc)
    ref = f.simulate(_rk4(sc, _finest_dt(got, sc.dt) / 4))
    assert got.diverged == ref.diverged, (sc.name, got.integrator_note)
    if not got.diverged:
        assert got.cost == pytest.approx(ref.cost, rel=1e-5), (sc.name, got.integrator_note)


def _finest_dt(r: f.SimResult, dt: float) -> float:
    """The finest RK4 step a result's note names (``dt`` when it names none), as ``dt``
    over the integer refinement the default used (the note prints it rounded)."""
    named = [float(v) for v in re.findall(r"dt = ([0-9.e+-]+) s", r.integrator_note or "")]
    return dt / round(dt / min([dt, *named]))
