"""Tests of the ask/tell particle swarm (fuzzy_l1.pso); pure Python, no compiled core."""

from __future__ import annotations

import json

import numpy as np
import pytest
from _objectives import rastrigin, rastrigin_shift, rosenbrock, sphere
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzy_l1._tune.pso import ParticleSwarm
from fuzzy_l1.errors import (
    ConfigError,
    FuzzyL1Error,
    NonFiniteError,
    OutOfRangeError,
    ShapeError,
)


def run(swarm: ParticleSwarm, f, generations: int) -> ParticleSwarm:
    for _ in range(generations):
        swarm.tell(f(swarm.ask()))
    return swarm


def snapshot(swarm: ParticleSwarm) -> dict:
    return {
        "x": swarm.positions.copy(),
        "v": swarm.velocities.copy(),
        "pbest_x": swarm.pbest_x.copy(),
        "pbest_cost": swarm.pbest_cost.copy(),
        "best_x": None if swarm.best_x is None else swarm.best_x.copy(),
        "best_cost": swarm.best_cost,
        "iteration": swarm.iteration,
    }


def assert_same(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for k, value in a.items():
        if isinstance(value, np.ndarray):
            # Bit-for-bit, not approximately.
            assert value.tobytes() == b[k].tobytes(), k
        else:
            assert value == b[k], k


# --------------------------------------------------------------------- convergence
# Settings are the paper defaults (w0=1, decay 0.99, c1=c2=2, lambda=10) with N=150.
# The inertia is explorative early (w > 0.5 for ~70 generations), so budgets are a few
# hundred generations. Random search with the same 45-75k evaluations reaches only
# ~80 on Rosenbrock and ~50 on Rastrigin in 9-D.


@pytest.mark.parametrize("seed", range(5))
def test_sphere_9d_converges(seed: int) -> None:
    # 200 generations x 150 particles on [-5, 5]^9: observed f ~ 1e-24.
    sw = run(ParticleSwarm([[-5.0, 5.0]] * 9, rng=seed), sphere, 200)
    assert sw.best_cost < 1e-12
    assert np.max(np.abs(sw.best_x)) < 1e-6


@pytest.mark.parametrize("seed", range(5))
def test_rosenbrock_9d_reaches_valley(seed: int) -> None:
    # Global-best PSO with these constants stalls in Rosenbrock's curved valley; 500
    # generations on [-2, 2]^9 reach f ~ 2.2-2.8 (from ~1e3 at start). Assert < 5.
    sw = run(ParticleSwarm([[-2.0, 2.0]] * 9, rng=seed), rosenbrock, 500)
    assert sw.best_cost < 5.0
    assert sw.best_x[0] > 0.5  # on the valley's branch that leads to (1, ..., 1)


@pytest.mark.parametrize("seed", range(5))
def test_rastrigin_9d_near_global_basin(seed: int) -> None:
    # Shifted Rastrigin on [-5.12, 5.12]^9, 400 generations: the swarm ends in a local
    # minimum a few unit cells from the optimum (observed f 5.0-9.0, every coordinate
    # within 2 cells). The exact global basin (f < 1) is not reached reliably by
    # global-best PSO at this budget, so it is not asserted.
    sw = run(ParticleSwarm([[-5.12, 5.12]] * 9, rng=seed), rastrigin, 400)
    assert sw.best_cost < 12.0
    assert np.max(np.abs(sw.best_x - rastrigin_shift(9))) < 2.5


# --------------------------------------------------------------------- invariants
@st.composite
def problems(draw):
    d = draw(st.integers(1, 5))
    lb = np.array(draw(st.lists(st.floats(-1e3, 1e3), min_size=d, max_size=d)))
    width = np.array(draw(st.lists(st.floats(1e-3, 1e3), min_size=d, max_size=d)))
    # Optimum possibly far outside the box, so particles keep hitting the walls.
    target = lb + width * np.array(draw(st.lists(st.floats(-3, 4), min_size=d, max_size=d)))
    return np.stack([lb, lb + width], axis=1), target


@settings(max_examples=60, deadline=None)
@given(
    problem=problems(),
    n=st.integers(2, 12),
    seed=st.integers(0, 2**32 - 1),
    decay=st.floats(0.5, 1.0),
    c=st.floats(0.0, 4.0),
    lam=st.floats(0.5, 20.0),
)
def test_box_and_velocity_limits_hold(problem, n, seed, decay, c, lam) -> None:
    bounds, target = problem
    lb, ub = bounds[:, 0], bounds[:, 1]
    sw = ParticleSwarm(
        bounds,
        n_particles=n,
        rng=seed,
        inertia_decay=decay,
        c1=c,
        c2=c,
        vmax_divisor=lam,
    )
    vmax = (ub - lb) / lam
    prev_pbest = sw.pbest_cost.copy()
    for _ in range(15):
        x = sw.ask()
        assert np.all((x >= lb) & (x <= ub))
        assert np.all(np.abs(sw.velocities) <= vmax)
        sw.tell(np.sum((x - target) ** 2, axis=1))
        assert np.all(sw.pbest_cost <= prev_pbest)  # personal bests never get worse
        assert sw.best_cost == np.min(sw.pbest_cost)
        assert np.all((sw.best_x >= lb) & (sw.best_x <= ub))
        prev_pbest = sw.pbest_cost.copy()
    assert np.all((sw.positions >= lb) & (sw.positions <= ub))


def test_update_rule_and_draw_order_match_the_paper() -> None:
    """Replays one generation by hand from a twin generator."""
    bounds = np.array([[-1.0, 1.0], [0.0, 10.0], [5.0, 6.0]])
    n, lam = 7, 10.0
    sw = ParticleSwarm(bounds, n_particles=n, rng=123, inertia_decay=0.9, w0=0.8)
    twin = np.random.default_rng(123)
    lb, ub = bounds[:, 0], bounds[:, 1]
    vmax = (ub - lb) / lam
    x = lb + (ub - lb) * twin.random((n, 3))
    v = vmax * (2.0 * twin.random((n, 3)) - 1.0)
    assert_same({"x": sw.positions, "v": sw.velocities}, {"x": x, "v": v})
    costs = np.arange(n, 0, -1, dtype=float)  # last particle best
    sw.tell(costs)
    assert sw.best_cost == 1.0 and np.array_equal(sw.best_x, x[-1])
    r1, r2 = twin.random((n, 3)), twin.random((n, 3))
    v = 0.8 * v + 2.0 * r1 * (x - x) + 2.0 * r2 * (x[-1] - x)  # pbest == x after tell 1
    v = np.clip(v, -vmax, vmax)
    x = x + v
    out = (x < lb) | (x > ub)
    x = np.clip(x, lb, ub)
    v[out] = 0.0
    assert_same({"x": sw.positions, "v": sw.velocities}, {"x": x, "v": v})
    assert sw.inertia == 0.8 * 0.9


def test_inertia_decays_geometrically() -> None:
    sw = ParticleSwarm([[0.0, 1.0]], n_particles=3, rng=0)
    for t in range(20):
        assert sw.inertia == 1.0 * 0.99**t
        sw.tell(np.zeros(3))
    assert sw.iteration == 20


def test_ties_keep_the_earliest() -> None:
    sw = ParticleSwarm([[0.0, 1.0]] * 2, n_particles=4, rng=1)
    x0 = sw.ask()
    sw.tell(np.ones(4))
    assert np.array_equal(sw.best_x, x0[0])  # lowest index on ties
    sw.tell(np.ones(4))  # equal, not better: nothing moves
    assert np.array_equal(sw.pbest_x, x0)
    assert np.array_equal(sw.best_x, x0[0])
    x2 = sw.ask()
    sw.tell(np.array([1.0, 1.0, 0.5, 0.5]))
    assert np.array_equal(sw.best_x, x2[2]) and sw.best_cost == 0.5


def test_ask_returns_a_copy() -> None:
    sw = ParticleSwarm([[0.0, 1.0]] * 2, n_particles=4, rng=1)
    a = sw.ask()
    a[:] = 99.0
    assert np.all(sw.ask() <= 1.0)


# --------------------------------------------------------------------- determinism
def test_same_seed_same_trajectory() -> None:
    a = run(ParticleSwarm([[-5.0, 5.0]] * 9, n_particles=20, rng=7), rastrigin, 30)
    b = run(
        ParticleSwarm([[-5.0, 5.0]] * 9, n_particles=20, rng=np.random.default_rng(7)),
        rastrigin,
        30,
    )
    c = run(ParticleSwarm([[-5.0, 5.0]] * 9, n_particles=20, rng=8), rastrigin, 30)
    assert_same(snapshot(a), snapshot(b))
    assert not np.array_equal(a.positions, c.positions)


@pytest.mark.parametrize("bitgen", ["PCG64", "MT19937", "Philox", "SFC64"])
def test_state_json_round_trip_continues_bit_identically(bitgen: str) -> None:
    rng = np.random.Generator(getattr(np.random, bitgen)(42))
    a = run(ParticleSwarm([[-5.0, 5.0]] * 9, n_particles=15, rng=rng), rastrigin, 5)
    b = ParticleSwarm.from_state(json.loads(json.dumps(a.state)))
    assert_same(snapshot(a), snapshot(b))
    run(a, rastrigin, 10)
    run(b, rastrigin, 10)
    assert_same(snapshot(a), snapshot(b))
    assert a.inertia == b.inertia


def test_state_before_first_tell_round_trips() -> None:
    a = ParticleSwarm([[0.0, 1.0]] * 3, n_particles=5, rng=3)
    text = json.dumps(a.state, allow_nan=False)  # strict JSON: no inf in the state
    b = ParticleSwarm.from_state(json.loads(text))
    assert b.best_x is None and b.best_cost == np.inf
    assert_same(snapshot(run(a, sphere, 4)), snapshot(run(b, sphere, 4)))


def test_from_state_rejects_malformed() -> None:
    good = run(ParticleSwarm([[0.0, 1.0]] * 3, n_particles=5, rng=3), sphere, 2).state
    for mutate in (
        lambda s: s.pop("positions"),
        lambda s: s.__setitem__("version", 99),
        lambda s: s.__setitem__("positions", [[0.0]]),
        lambda s: s.__setitem__("rng", {"bit_generator": "Nope"}),
    ):
        bad = json.loads(json.dumps(good))
        mutate(bad)
        with pytest.raises(ConfigError) as info:
            ParticleSwarm.from_state(bad)
        assert info.value.field == "state"


# --------------------------------------------------------------------- validation
@pytest.mark.parametrize(
    ("kwargs", "error", "field"),
    [
        ({"bounds": [0.0, 1.0]}, ShapeError, "bounds"),
        ({"bounds": [[0.0, 1.0, 2.0]]}, ShapeError, "bounds"),
        ({"bounds": np.zeros((0, 2))}, ShapeError, "bounds"),
        ({"bounds": [["a", "b"]]}, ShapeError, "bounds"),
        ({"bounds": [[1.0, 1.0]]}, OutOfRangeError, "bounds"),
        ({"bounds": [[2.0, 1.0]]}, OutOfRangeError, "bounds"),
        ({"bounds": [[0.0, np.inf]]}, NonFiniteError, "bounds"),
        ({"bounds": [[np.nan, 1.0]]}, NonFiniteError, "bounds"),
        ({"n_particles": 1}, OutOfRangeError, "n_particles"),
        ({"n_particles": 2.5}, ConfigError, "n_particles"),
        ({"n_particles": True}, ConfigError, "n_particles"),
        ({"w0": -0.1}, OutOfRangeError, "w0"),
        ({"w0": np.nan}, NonFiniteError, "w0"),
        ({"inertia_decay": 0.0}, OutOfRangeError, "inertia_decay"),
        ({"inertia_decay": 1.01}, OutOfRangeError, "inertia_decay"),
        ({"c1": -1.0}, OutOfRangeError, "c1"),
        ({"c2": np.inf}, NonFiniteError, "c2"),
        ({"c2": "2"}, ConfigError, "c2"),
        ({"vmax_divisor": 0.0}, OutOfRangeError, "vmax_divisor"),
        ({"rng": -1}, OutOfRangeError, "rng"),
        ({"rng": "seed"}, ConfigError, "rng"),
    ],
)
def test_bad_arguments_raise_typed_errors(kwargs, error, field) -> None:
    args = {"bounds": [[0.0, 1.0]] * 2, **kwargs}
    bounds = args.pop("bounds")
    with pytest.raises(error) as info:
        ParticleSwarm(bounds, **args)
    assert info.value.field == field
    assert isinstance(info.value, (FuzzyL1Error, ValueError))


@pytest.mark.parametrize(
    ("costs", "error"),
    [
        (np.zeros(3), ShapeError),
        (np.zeros((4, 1)), ShapeError),
        (np.array([0.0, np.nan, 0.0, 0.0]), NonFiniteError),
        (np.array([0.0, np.inf, 0.0, 0.0]), NonFiniteError),
    ],
)
def test_bad_costs_raise(costs, error) -> None:
    sw = ParticleSwarm([[0.0, 1.0]], n_particles=4, rng=0)
    with pytest.raises(error) as info:
        sw.tell(costs)
    assert info.value.field == "costs"
    assert sw.iteration == 0  # a rejected tell changes nothing
