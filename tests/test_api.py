"""The public contract of docs/MODEL.md §9 seen from Python."""

from __future__ import annotations

import dataclasses
import pickle
import subprocess
import sys

import numpy as np
import pytest

import fuzzy_l1 as f


def test_paper_scenario_is_frozen_and_replaceable():
    sc = f.paper_scenario(1)
    assert sc.t_end == 8.0 and sc.dt == 1e-5 and sc.n_samples == 801
    with pytest.raises(dataclasses.FrozenInstanceError):
        sc.t_end = 1.0  # type: ignore[misc]
    short = dataclasses.replace(sc, t_end=1.0)
    assert short.n_samples == 101 and sc.t_end == 8.0
    assert f.paper_scenario(3).dt == 2e-6


def test_design_matches_spec():
    for case, km0, km1 in ((1, 441.552049, 42.0), (3, 7056.552049, 168.0)):
        d = f.paper_scenario(case).describe()
        np.testing.assert_allclose(d["km"], [km0, km1], rtol=1e-12)
        np.testing.assert_allclose(d["kg"], km0, rtol=1e-9)
        am = d["Am"]
        p = d["P"]
        np.testing.assert_allclose(am.T @ p + p @ am, -np.eye(2), atol=1e-11)
        np.testing.assert_allclose(sorted(d["poles"].imag), [-0.743, 0.743], rtol=1e-9)


def test_simresult_arrays_and_metrics():
    sc = f.paper_scenario(1, t_end=0.5, integrator="rk4")
    res = f.simulate(sc)
    n = sc.n_samples
    for name in ("t", "r", "y", "e", "u", "u_ad", "k", "omega_hat", "theta_hat", "sigma_hat"):
        arr = getattr(res, name)
        assert isinstance(arr, np.ndarray) and arr.shape == (n,), name
    assert res.x.shape == (n, 2) and res.x_hat.shape == (n, 2)
    np.testing.assert_allclose(res.t, np.arange(n) * 0.01, atol=1e-12)
    np.testing.assert_allclose(res.r, np.cos(0.5 * res.t), atol=1e-15)
    np.testing.assert_array_equal(res.e, res.r - res.y)
    np.testing.assert_array_equal(res.y, res.x[:, 0])
    km = sc.describe()["km"]
    np.testing.assert_allclose(res.u, res.u_ad - res.x @ km, rtol=1e-12, atol=1e-12)
    j = np.sum(res.e**2 + 1e-3 * res.u**2)
    assert res.cost == pytest.approx(j, rel=1e-12)
    m = res.metrics
    assert m["max_abs_u"] == pytest.approx(np.abs(res.u).max(), rel=1e-15)
    assert m["peak_abs_u"] >= m["max_abs_u"]
    assert m["ise"] == pytest.approx(np.sum(res.e**2) * 0.01, rel=1e-12)
    assert m["tv_u"] == pytest.approx(np.abs(np.diff(res.u)).sum(), rel=1e-12)
    assert m["steps"] == 50_000 and m["n_samples"] == n
    assert np.all(res.k == 20.0) and not res.diverged and res.t_diverged is None


def test_fuzzy_gain_forms_agree():
    sc = f.paper_scenario(1, t_end=0.3)
    by_vector = f.simulate(sc, f.PAPER_REFERENCE_PARAMS)
    by_object = f.simulate(sc, f.FuzzyGain.paper(f.PAPER_REFERENCE_PARAMS))
    assert by_vector.cost == by_object.cost
    np.testing.assert_array_equal(by_vector.u, by_object.u)
    batch = f.cost_batch(sc, np.tile(f.PAPER_REFERENCE_PARAMS, (3, 1)))
    assert np.all(batch == by_vector.cost)


def test_bit_identical_for_any_thread_count():
    sc = f.paper_scenario(1, t_end=0.3)
    rng = np.random.default_rng(3)
    lo, hi = f.PAPER_BOUNDS[:, 0], f.PAPER_BOUNDS[:, 1]
    params = lo + rng.random((6, 9)) * (hi - lo)
    one = f.cost_batch(sc, params, workers=1)
    two = f.cost_batch(sc, params, workers=2)
    default = f.cost_batch(sc, params)
    np.testing.assert_array_equal(one, two)
    np.testing.assert_array_equal(one, default)
    singles = [f.simulate(sc, p).cost for p in params]
    np.testing.assert_array_equal(one, singles)


def test_scenario_pickles_and_revalidates():
    sc = f.paper_scenario(2, t_end=0.2)
    back = pickle.loads(pickle.dumps(sc))
    assert back == sc
    assert f.simulate(back).cost == f.simulate(sc).cost


def test_paper_output_mfs_and_bounds():
    assert f.PAPER_BOUNDS.shape == (9, 2)
    mfs = f.paper_output_mfs(f.PAPER_REFERENCE_PARAMS)
    np.testing.assert_array_equal(
        mfs,
        [[0, 0, 0.9], [0, 1, 2.25], [0.9, 2.75, 6], [2.25, 4.5, 8], [6, 10, 10]],
    )


def test_cli_simulate_prints_metrics():
    out = subprocess.run(
        [sys.executable, "-m", "fuzzy_l1", "simulate", "--case", "1", "--t-end", "0.5", "--json"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    import json

    data = json.loads(out)
    want = f.simulate(f.paper_scenario(1, t_end=0.5))
    assert data["cost"] == pytest.approx(want.cost, rel=1e-12)
    assert data["diverged"] is False


def test_cli_reports_errors_cleanly():
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzy_l1", "simulate", "--dt", "-1"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert "dt" in proc.stderr and "Traceback" not in proc.stderr
