"""optimize() over named paths: the paths are checked when the problem is built (errors
name the path), the paper family through its paths is today's run bit for bit, and a
population of general systems in one core call equals one simulate() per row."""

from __future__ import annotations

import dataclasses
import pickle
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import fuzzy_l1 as fl
import fuzzy_l1.robust as flr
from fuzzy_l1 import FuzzyGain, Uncertainty, optimize, tunable
from fuzzy_l1._model.paper import PAPER_BOUNDS
from fuzzy_l1._tune.path_problem import INVALID_SCENARIO_COST, PathProblem
from fuzzy_l1._tune.paths import resolve
from fuzzy_l1.errors import ConfigError, NonFiniteError, OutOfRangeError, ShapeError

PAPER_PATHS = {f"gain.params[{j}]": tuple(PAPER_BOUNDS[j]) for j in range(9)}


@pytest.fixture(scope="module")
def short():
    """Paper case 1 on a 0.5 s horizon (the multirate scheme)."""
    return dataclasses.replace(fl.paper_scenario(1), t_end=0.5)


def _run(sc, **kw):
    return optimize(sc, n_particles=6, iters=2, rng=11, progress=False, **kw)


def test_paper_paths_give_todays_result_bit_for_bit(short):
    today = _run(short)
    paths = _run(short, params=PAPER_PATHS)
    assert paths.problem == "paper"
    assert paths.x.tobytes() == today.x.tobytes() and paths.fun == today.fun
    drop = [{k: v for k, v in h.items() if k != "elapsed"} for h in paths.history]
    assert drop == [{k: v for k, v in h.items() if k != "elapsed"} for h in today.history]
    assert paths.population_costs.tobytes() == today.population_costs.tobytes()


def test_population_in_one_call_equals_simulate_per_row(short):
    gain = FuzzyGain.paper()
    coords = resolve(PAPER_PATHS | {"gain.ke": (0.05, 0.2)}, gain, short)
    prob = PathProblem(short, gain, tuple(coords), workers=2)
    rng = np.random.default_rng(3)
    box = prob.box
    rows = box[:, 0] + rng.random((4, len(box))) * (box[:, 1] - box[:, 0])
    costs = prob(rows)
    for row, c in zip(rows, costs, strict=True):
        sc = prob.decode_scenario(row)
        assert sc.schedule.ke == row[-1]
        one = fl.simulate(sc, prob.decode_gain(row))
        assert one.cost == c  # bit for bit
    # The paper rows alone through the general batch equal cost_batch.
    only = PathProblem(short, gain, tuple(resolve(PAPER_PATHS, gain, short)))
    ref = fl.cost_batch(short, rows[:, :9])
    assert only(rows[:, :9]).tobytes() == np.asarray(ref).tobytes()


def test_general_system_paths_and_determinism_across_workers(short):
    params = tunable(FuzzyGain.paper(), inputs=False, outputs=False, rules=True)
    assert len(params) == 25 and params["gain.rules[3].weight"] == (0.0, 1.0)
    params = {"gain.rules[3].weight": (0.0, 1.0), 'gain.output.terms["S"].params[1]': (1.0, 6.0)}
    one = _run(short, gain=FuzzyGain.paper(), params=params, workers=1)
    two = _run(short, gain=FuzzyGain.paper(), params=params, workers=2)
    assert one.problem == "paths" and one.x.tobytes() == two.x.tobytes()
    assert [h["best"] for h in one.history] == [h["best"] for h in two.history]
    assert one.gain.rules[3].weight == one.x[0]
    assert one.gain.output.terms[2].params[1] == pytest.approx(one.x[1])
    assert one.settings["params"]["gain.rules[3].weight"] == [0.0, 1.0]


def test_scenario_paths_reach_the_result_scenario(short):
    params = {
        "schedule.k_fixed": (10.0, 30.0),
        "l1.filter_num[0]": (0.5, 2.0),
        "gain.kp": (0.05, 0.2),
    }
    res = _run(short, params=params)
    assert res.problem == "paths"
    assert res.scenario.schedule.k_fixed == res.x[0]
    assert res.scenario.l1.filter_num[0] == res.x[1]
    assert res.scenario.schedule.kp == res.x[2]
    assert fl.simulate(res.scenario, res.gain).cost == res.fun


def test_invalid_scenario_rows_cost_a_finite_penalty(short):
    # omega_a of the input lag must be > 0: the box reaches invalid values.
    prob = PathProblem(
        short,
        FuzzyGain.paper(),
        tuple(resolve({"plant.input_channel.omega_a": (-1.0, 80.0)}, FuzzyGain.paper(), short)),
    )
    costs = prob(np.array([[-0.5], [75.0]]))
    assert costs[0] == INVALID_SCENARIO_COST and np.isfinite(costs[1]) and costs[1] < 1e6


def test_robust_paths_aggregate_over_draws(short):
    unc = Uncertainty({"plant.input_channel.gain": flr.Uniform(0.8, 1.2)})
    params = {'gain.output.terms["S"].params[1]': (1.0, 6.0)}
    res = _run(
        short, gain=FuzzyGain.paper(), params=params, uncertainty=unc, n_draws=3, aggregate="max"
    )
    draws = unc.sample(
        short, 3, np.random.default_rng(np.random.SeedSequence(11, spawn_key=(1,)))
    ).scenarios
    worst = max(fl.simulate(s, res.gain).cost for s in draws)
    assert res.fun == worst


def test_checkpoint_fingerprint_covers_the_paths(short, tmp_path):
    ck = tmp_path / "run.ckpt"
    a = {'gain.output.terms["S"].params[1]': (1.0, 6.0)}
    optimize(
        short,
        n_particles=4,
        iters=1,
        rng=1,
        progress=False,
        gain=FuzzyGain.paper(),
        params=a,
        checkpoint=ck,
    )
    resumed = optimize(
        short,
        n_particles=4,
        iters=2,
        rng=1,
        progress=False,
        gain=FuzzyGain.paper(),
        params=a,
        checkpoint=ck,
        resume=True,
    )
    fresh = optimize(
        short, n_particles=4, iters=2, rng=1, progress=False, gain=FuzzyGain.paper(), params=a
    )
    assert resumed.x.tobytes() == fresh.x.tobytes()
    b = {'gain.output.terms["S"].params[1]': (1.0, 5.0)}
    with pytest.raises(fl.errors.CheckpointError):
        optimize(
            short,
            n_particles=4,
            iters=2,
            rng=1,
            progress=False,
            gain=FuzzyGain.paper(),
            params=b,
            checkpoint=ck,
            resume=True,
        )


def test_gain_from_a_file(short, tmp_path):
    FuzzyGain.paper().to_fis(tmp_path / "p.fis")
    params = tunable(tmp_path / "p.fis", inputs=False, margin=0.05)
    assert all(k.startswith("gain.output.terms") for k in params)
    res = _run(short, gain=tmp_path / "p.fis", params=params)
    assert res.problem == "paths" and isinstance(res.gain, FuzzyGain)
    res.gain.to_fis(tmp_path / "tuned.fis")
    back = FuzzyGain.from_fis(tmp_path / "tuned.fis")
    assert fl.simulate(res.scenario, back).cost == pytest.approx(res.fun, rel=1e-9)


@pytest.mark.parametrize(
    ("params", "error", "field"),
    [
        (
            {'gain.output.terms["S"].params[3]': (1, 2)},
            OutOfRangeError,
            'gain.output.terms["S"].params[3]',
        ),
        (
            {'gain.output.terms["XX"].params[1]': (1, 2)},
            ConfigError,
            'gain.output.terms["XX"].params[1]',
        ),
        ({"gain.rules[25].weight": (0, 1)}, OutOfRangeError, "gain.rules[25].weight"),
        (
            {"gain.inputs[2].terms[0].params": (0, 1)},
            OutOfRangeError,
            "gain.inputs[2].terms[0].params",
        ),
        (
            {'gain.output.terms["S"].params[1]': (-1, 2)},
            OutOfRangeError,
            'gain.output.terms["S"].params[1]',
        ),
        (
            {'gain.output.terms["S"].params[1]': (3, 2)},
            OutOfRangeError,
            'gain.output.terms["S"].params[1]',
        ),
        (
            {'gain.output.terms["S"].params[1]': (float("nan"), 2)},
            NonFiniteError,
            'gain.output.terms["S"].params[1]',
        ),
        ({'gain.output.terms["S"].params': [(1, 2)]}, ShapeError, 'gain.output.terms["S"].params'),
        ({"schedule.nope": (0, 1)}, ConfigError, "schedule.nope"),
        ({"plant.input_channel.kind": (0, 1)}, ConfigError, "plant.input_channel.kind"),
        ({"l1.filter_num[4]": (0, 1)}, OutOfRangeError, "l1.filter_num[4]"),
        ({"gain.rules[0].weight": (0, 2)}, OutOfRangeError, "gain.rules[0].weight"),
        ({"gain.params[0]": (0, 20)}, OutOfRangeError, "gain.params[0]"),
        ({"gain.nothing": (0, 1)}, ConfigError, "gain.nothing"),
        ({"scenario": (0, 1)}, ConfigError, "scenario"),
        ({"name": (0, 1)}, ConfigError, "name"),
        ({"gain.ke": (0.1, 0.2), "schedule.ke": (0.1, 0.2)}, ConfigError, "schedule.ke"),
    ],
)
def test_bad_paths_are_typed_errors_naming_the_path(short, params, error, field):
    with pytest.raises(error) as e:
        optimize(short, n_particles=4, iters=1, progress=False, params=params)
    assert e.value.field == field


def test_bounds_and_objective_do_not_mix_with_params(short):
    with pytest.raises(ConfigError, match="bounds"):
        optimize(short, params=PAPER_PATHS, bounds=PAPER_BOUNDS, progress=False)
    with pytest.raises(ConfigError, match="objective"):
        optimize(objective=lambda x: x[:, 0], bounds=[[0, 1]], params=PAPER_PATHS, progress=False)
    with pytest.raises(ConfigError, match="gain"):
        optimize(short, gain=3, progress=False)


def test_general_rows_compiled_from_the_layout_equal_their_decoded_gains(short):
    gain = FuzzyGain.paper()
    params = tunable(gain, inputs=True, outputs=True, rules=True)
    params.pop(next(k for k in params if k.startswith("gain.params")))  # mix paper + general
    prob = PathProblem(short, gain, tuple(resolve(params, gain, short)), workers=2)
    rng = np.random.default_rng(8)
    box = prob.box
    rows = box[:, 0] + rng.random((3, len(box))) * (box[:, 1] - box[:, 0])
    for row, c in zip(rows, prob(rows), strict=True):
        assert fl.simulate(short, prob.decode_gain(row)).cost == c


def test_paths_on_an_executor_and_pickled(short):
    params = {'gain.output.terms["S"].params[1]': (1.0, 6.0), "schedule.k_fixed": (10.0, 30.0)}
    kw = dict(gain=FuzzyGain.paper(), params=params)
    local = _run(short, **kw)
    with ThreadPoolExecutor(2) as ex:
        remote = _run(short, executor=ex, chunk_size=2, **kw)
    assert remote.x.tobytes() == local.x.tobytes() and remote.fun == local.fun
    gain = FuzzyGain.paper()
    prob = PathProblem(short, gain, tuple(resolve(params, gain, short)))
    back = pickle.loads(pickle.dumps(prob))
    rows = np.array([[2.0, 15.0], [5.0, 25.0]])
    assert back(rows).tobytes() == prob(rows).tobytes()
