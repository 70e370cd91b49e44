"""CMA-ES and differential evolution beside the PSO: each finds the known minimum of an
analytic objective, tunes the paper problem at a small size, and is deterministic for a
seed whatever the number of workers; bad methods and options are typed errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from _objectives import rosenbrock, sphere

import fuzzy_l1 as fl
from fuzzy_l1 import optimize
from fuzzy_l1.errors import ConfigError

METHODS = ("pso", "cmaes", "de")


@pytest.mark.parametrize("method", METHODS)
def test_sphere_minimum_is_found(method):
    box = [[-2.0, 3.0]] * 4
    res = optimize(
        objective=sphere,
        bounds=box,
        n_particles=20,
        iters=120,
        rng=5,
        method=method,
        progress=False,
    )
    assert res.fun < 1e-6 and np.max(np.abs(res.x)) < 1e-3
    assert res.nfev == res.nit * 20 and res.nit == len(res.history)
    assert res.history[-1]["best"] == res.fun


@pytest.mark.parametrize("method", ("cmaes", "de"))
def test_rosenbrock_minimum_is_found(method):
    res = optimize(
        objective=rosenbrock,
        bounds=[[-2.0, 2.0]] * 3,
        n_particles=24,
        iters=400,
        rng=2,
        method=method,
        progress=False,
    )
    assert res.fun < 1e-6 and np.allclose(res.x, 1.0, atol=1e-2)


@pytest.mark.parametrize("method", ("cmaes", "de"))
def test_paper_problem_small_and_deterministic_across_workers(method):
    sc = dataclasses.replace(fl.paper_scenario(1), t_end=0.5)
    one = optimize(sc, n_particles=6, iters=3, rng=9, method=method, workers=1, progress=False)
    two = optimize(sc, n_particles=6, iters=3, rng=9, method=method, workers=2, progress=False)
    assert one.x.tobytes() == two.x.tobytes() and one.fun == two.fun
    assert [h["best"] for h in one.history] == [h["best"] for h in two.history]
    assert one.nfev == 18 and one.settings["method"] == method
    assert fl.cost_batch(sc, one.x[None, :])[0] == one.fun
    assert one.gain is not None and one.problem == "paper"
    # Improves on the first generation's best (or matches it).
    assert one.fun <= one.history[0]["best"]


@pytest.mark.parametrize("method", ("cmaes", "de"))
def test_callback_stop_and_max_stall(method):
    seen = []

    def cb(info):
        seen.append(info.nit)
        if info.nit == 3:
            raise StopIteration

    res = optimize(
        objective=sphere,
        bounds=[[-1, 1]] * 3,
        n_particles=8,
        iters=50,
        rng=1,
        method=method,
        callback=cb,
        progress=False,
    )
    assert res.status == 2 and res.nit == 3 and seen == [1, 2, 3]


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"method": "nelder"}, "method"),
        ({"method": "cmaes", "options": {"sigma0": "big"}}, "options.sigma0"),
        ({"method": "cmaes", "options": {"sigma0": 2.0}}, "options.sigma0"),
        ({"method": "de", "options": {"mutation": True}}, "options.mutation"),
        ({"method": "de", "options": {"popsize": 3}}, "options.popsize"),
        ({"method": "pso", "options": {"sigma0": 0.3}}, "options.sigma0"),
        ({"method": "cmaes", "options": [1]}, "options"),
    ],
)
def test_bad_method_or_option_names_it(kw, field):
    with pytest.raises(ConfigError) as e:
        optimize(
            objective=sphere, bounds=[[-1, 1]] * 3, n_particles=8, iters=2, progress=False, **kw
        )
    assert e.value.field == field


def test_checkpoints_are_pso_only(tmp_path):
    with pytest.raises(ConfigError) as e:
        optimize(
            objective=sphere,
            bounds=[[-1, 1]] * 3,
            iters=2,
            method="de",
            checkpoint=tmp_path / "c",
            progress=False,
        )
    assert e.value.field == "checkpoint"
