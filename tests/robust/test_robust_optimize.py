"""Robust tuning: the aggregate over a fixed draw set, evaluated particles × draws."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzy_l1 as fl
from fuzzy_l1._tune.robust import RobustCost, draw_rng
from fuzzy_l1.errors import ConfigError, OutOfRangeError
from fuzzy_l1.robust import aggregate

SC = fl.paper_scenario(1, t_end=0.4, integrator="multirate")
UNC = fl.Uncertainty(
    {
        "plant.input_channel.omega_a": fl.LogUniform(30.0, 200.0),
        "reference.amplitude": fl.Uniform(0.5, 1.5),
    }
)
RUN = dict(n_particles=6, iters=3, rng=4, progress=False)


def same_run(a: fl.OptimizeResult, b: fl.OptimizeResult) -> None:
    assert np.array_equal(a.x, b.x) and a.fun == b.fun
    assert np.array_equal(a.population_costs, b.population_costs)


def test_mean_over_one_draw_equals_the_nominal_run_exactly():
    nominal = fl.optimize(SC, **RUN)
    robust = fl.optimize(SC, scenarios=[SC], aggregate="mean", **RUN)
    same_run(nominal, robust)
    assert robust.problem == "robust" and robust.gain is not None


def test_robust_tuning_is_no_worse_in_aggregate_than_nominal_on_the_same_draws():
    run = dict(n_particles=10, iters=6, rng=1, progress=False)
    robust = fl.optimize(SC, uncertainty=UNC, n_draws=4, aggregate="mean", **run)
    nominal = fl.optimize(SC, **run)
    draws = UNC.sample(SC, 4, draw_rng(1))
    cost = RobustCost(draws.scenarios, "mean")
    assert cost(robust.x[None, :])[0] == robust.fun
    assert robust.fun <= cost(nominal.x[None, :])[0]


def test_cost_matrix_columns_are_cost_batch():
    from fuzzy_l1._native import _core

    scs = UNC.sample(SC, 3, np.random.default_rng(0)).scenarios
    p = np.vstack([fl.PAPER_REFERENCE_PARAMS, fl.PAPER_BOUNDS[:, 1]])
    mat = _core.cost_matrix([s.model for s in scs], p, 2)
    for j, s in enumerate(scs):
        assert np.array_equal(mat[:, j], fl.cost_batch(s, p))
    assert aggregate(mat, "max").tolist() == mat.max(axis=1).tolist()


def test_deterministic_across_workers_and_resumable(tmp_path):
    kw = dict(uncertainty=UNC, n_draws=3, aggregate="cvar:0.5", n_particles=5, rng=2)
    one = fl.optimize(SC, iters=3, workers=1, progress=False, **kw)
    two = fl.optimize(SC, iters=3, workers=2, progress=False, **kw)
    same_run(one, two)
    ck = tmp_path / "ck.json"
    fl.optimize(SC, iters=2, checkpoint=ck, progress=False, **kw)
    resumed = fl.optimize(SC, iters=3, checkpoint=ck, resume=True, progress=False, **kw)
    same_run(one, resumed)
    with pytest.raises(fl.CheckpointError):
        fl.optimize(SC, iters=3, checkpoint=ck, resume=True, progress=False, **{**kw, "n_draws": 4})


def test_bad_robust_arguments():
    with pytest.raises(ConfigError) as e:
        fl.optimize(SC, scenarios=[SC], uncertainty=UNC, n_draws=2, **RUN)
    assert e.value.field == "scenarios"
    with pytest.raises(ConfigError) as e:
        fl.optimize(SC, uncertainty=UNC, **RUN)
    assert e.value.field == "n_draws"
    with pytest.raises(OutOfRangeError) as e:
        fl.optimize(SC, uncertainty=UNC, n_draws=0, **RUN)
    assert e.value.field == "n_draws"
    with pytest.raises(ConfigError) as e:
        fl.optimize(SC, scenarios=[SC], aggregate="median", **RUN)
    assert e.value.field == "aggregate"
    with pytest.raises(ConfigError) as e:
        fl.optimize(SC, scenarios=[SC, "case 2"], **RUN)
    assert e.value.field == "scenarios[1]"
    with pytest.raises(ConfigError) as e:
        fl.optimize(SC, n_draws=3, **RUN)
    assert e.value.field == "n_draws"
