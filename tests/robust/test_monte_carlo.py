"""monte_carlo(): equal to simulate() draw by draw, deterministic, typed errors, files."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzy_l1 as fl
from fuzzy_l1.errors import ConfigError, OutOfRangeError, ShapeError

SC = fl.paper_scenario(1, t_end=0.3, integrator="multirate")
UNC = fl.Uncertainty(
    {
        "plant.input_channel.omega_a": fl.LogUniform(30.0, 200.0),
        "reference.amplitude": fl.Uniform(0.5, 1.5),
    }
)
FUZZY = np.asarray(fl.PAPER_REFERENCE_PARAMS)


def bits(a):
    return np.asarray(a, dtype=np.float64).view(np.uint64)


def same(a: fl.MonteCarloResult, b: fl.MonteCarloResult) -> None:
    assert np.array_equal(bits(a.cost), bits(b.cost))
    assert np.array_equal(a.diverged, b.diverged)
    for k in a.metrics:
        assert np.array_equal(bits(a.metrics[k]), bits(b.metrics[k])), k
    for p in a.params:
        assert np.array_equal(a.params[p], b.params[p])


@pytest.mark.parametrize("gain", [None, FUZZY])
def test_nominal_draw_reproduces_simulate_bit_for_bit(gain):
    nominal = fl.Uncertainty(
        {"plant.input_channel.omega_a": fl.Fixed(75.0), "reference.amplitude": fl.Fixed(1.0)}
    )
    mc = fl.monte_carlo(SC, gain, nominal, n=2, rng=0)
    ref = fl.simulate(SC, gain)
    assert bits(mc.cost).tolist() == [bits(ref.cost).item()] * 2
    for k, v in ref.metrics.items():
        assert bits(mc.metrics[k][0]) == bits(float(v)), k


def test_a_sample_equals_a_loop_of_simulate():
    mc = fl.monte_carlo(SC, FUZZY, UNC, n=6, rng=5, keep="trajectories")
    draws = UNC.sample(SC, 6, np.random.default_rng(5))
    for i, sc in enumerate(draws.scenarios):
        ref = fl.simulate(sc, FUZZY)
        assert bits(mc.cost[i]) == bits(ref.cost)
        assert mc.params["reference.amplitude"][i] == sc.reference.amplitude
        stride = max(1, SC.n_samples // 200)
        m = len(ref.t[::stride])
        assert np.array_equal(bits(mc.y[i, :m]), bits(ref.y[::stride]))
        assert np.array_equal(bits(mc.u[i, :m]), bits(ref.u[::stride]))


def test_same_seed_same_result_for_any_workers_and_chunks():
    a = fl.monte_carlo(SC, FUZZY, UNC, n=12, rng=11, workers=1)
    b = fl.monte_carlo(SC, FUZZY, UNC, n=12, rng=11, workers=2, chunk_size=5)
    same(a, b)
    c = fl.monte_carlo(SC, FUZZY, UNC, n=12, rng=12, workers=2)
    assert not np.array_equal(a.cost, c.cost)


def test_same_seed_same_result_on_a_dask_cluster():
    distributed = pytest.importorskip("distributed")
    local = fl.monte_carlo(SC, FUZZY, UNC, n=8, rng=3, workers=1)
    with (
        distributed.LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = fl.monte_carlo(SC, FUZZY, UNC, n=8, rng=3, executor=client, chunk_size=3)
    same(local, remote)


def test_divergence_is_flagged_and_counted():
    wild = fl.Uncertainty({"schedule.k_fixed": fl.Choice((20.0, 1e5))})
    mc = fl.monte_carlo(SC, None, wild, n=20, rng=0)
    assert mc.diverged.any() and not mc.diverged.all()
    assert np.all(np.isfinite(mc.t_diverged[mc.diverged]))
    assert np.all(np.isnan(mc.t_diverged[~mc.diverged]))
    rate, lo, hi = mc.divergence_rate()
    assert lo <= rate <= hi and rate == mc.diverged.mean()


def test_compare_pairs_the_same_draws():
    fixed = fl.monte_carlo(SC, None, UNC, n=10, rng=2)
    fuzzy = fl.monte_carlo(SC, FUZZY, UNC, n=10, rng=2)
    c = fixed.compare(fuzzy)
    both = ~fixed.diverged & ~fuzzy.diverged
    d = (fuzzy.cost - fixed.cost)[both]
    assert c["n_paired"] == both.sum() > 5 and c["mean_diff"] == pytest.approx(d.mean())
    with pytest.raises(ConfigError):
        fixed.compare(fl.monte_carlo(SC, FUZZY, UNC, n=10, rng=9))


@pytest.mark.parametrize("suffix", [".json", ".npz"])
def test_save_and_load_round_trip(tmp_path, suffix):
    mc = fl.monte_carlo(SC, FUZZY, UNC, n=5, rng=1, keep="trajectories")
    back = fl.MonteCarloResult.load(mc.save(tmp_path / f"mc{suffix}"))
    same(mc, back)
    assert np.array_equal(bits(mc.y), bits(back.y), equal_nan=False) or np.allclose(
        mc.y, back.y, equal_nan=True
    )
    assert back.seed == 1 and back.label == "fuzzy"


def test_dataframe_summary_and_plot():
    pytest.importorskip("pandas")
    mc = fl.monte_carlo(SC, None, UNC, n=6, rng=1, keep="trajectories")
    df = mc.to_dataframe()
    assert len(df) == 6 and {"cost", "diverged", "reference.amplitude"} <= set(df.columns)
    s = mc.summary()
    assert s["n"] == 6 and len(s["cost"]) == 3
    pytest.importorskip("matplotlib")
    fig = mc.plot()
    assert len(fig.axes) >= 4


def test_bad_arguments_are_typed_errors():
    with pytest.raises(OutOfRangeError) as e:
        fl.monte_carlo(SC, None, UNC, n=0)
    assert e.value.field == "n"
    with pytest.raises(ConfigError) as e:
        fl.monte_carlo(SC, None, UNC, n=-3)
    with pytest.raises(ConfigError) as e:
        fl.monte_carlo(SC, None, None, n=3)
    assert e.value.field == "uncertainty"
    with pytest.raises(ShapeError) as e:
        fl.monte_carlo(SC, [1.0, 2.0], UNC, n=3)
    assert e.value.field == "params"
    with pytest.raises(ConfigError) as e:
        fl.monte_carlo(SC, "fuzzy", UNC, n=3)
    assert e.value.field == "gain"
    with pytest.raises(ConfigError) as e:
        fl.monte_carlo(SC, None, UNC, n=3, keep="all")
    assert e.value.field == "keep"
    with pytest.raises(ConfigError) as e:
        fl.monte_carlo(SC, None, UNC, n=3, rng="seed")
    assert e.value.field == "rng"
