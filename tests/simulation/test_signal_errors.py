"""Bad signal settings are typed errors naming the path, from the dataclasses, from
Uncertainty paths and from scenario files (docs/MODEL.md §1, docs/SCENARIO_FILES.md)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import fuzzy_l1 as f
from fuzzy_l1.robust import Uncertainty


def sc1():
    return f.paper_scenario(1, t_end=0.5)


def plant(**kw):
    s = sc1()
    return dataclasses.replace(s, plant=dataclasses.replace(s.plant, **kw))


def noise(**kw):
    base = {"std": (0.01, 0.01), **kw}
    return dataclasses.replace(sc1(), sensor=f.Sensor(noise=f.SensorNoise(**base)))


CASES = [
    (lambda: plant(x0=(1.0,)), "plant.x0", f.errors.ShapeError),
    (lambda: plant(x0=(np.nan, 0.0)), "plant.x0", ValueError),
    (
        lambda: plant(disturbance=f.Disturbance(kind="expr", expr="sin(2*t")),
        "plant.disturbance.expr",
        ValueError,
    ),
    (
        lambda: plant(disturbance=f.Disturbance(kind="expr", expr="x1*t")),
        "plant.disturbance.expr",
        ValueError,
    ),
    (lambda: noise(std=(0.1, -0.1)), "sensor.noise.std[1]", ValueError),
    (lambda: noise(correlation_time=0.0), "sensor.noise.correlation_time", ValueError),
    (lambda: noise(correlation_time=-1.0), "sensor.noise.correlation_time", ValueError),
    (lambda: noise(noise_dt=1.5e-4), "sensor.noise.noise_dt", ValueError),
    (lambda: plant(input_delay=0.5), "plant.input_delay", ValueError),
]


@pytest.mark.parametrize("build, field, builtin", CASES)
def test_bad_signal_is_a_typed_error(build, field, builtin):
    with pytest.raises(f.FuzzyL1Error) as info:
        build()
    assert info.value.field.startswith(field)  # the entry, where one is to blame
    assert field in str(info.value)
    assert isinstance(info.value, builtin)


@pytest.mark.parametrize(
    "path, value, field",
    [
        ("plant.x0", (1.0, 2.0, 3.0), "plant.x0"),
        ("plant.x0[1]", float("nan"), "plant.x0"),
        ("plant.input_delay", 1.0, "plant.input_delay"),
        ("sensor.noise.correlation_time", -1.0, "sensor.noise.correlation_time"),
    ],
)
def test_bad_draws_name_the_path(path, value, field):
    base = noise(correlation_time=1e-2)
    unc = Uncertainty({path: value})
    with pytest.raises(f.errors.DrawError) as info:
        unc.sample(base, 1, np.random.default_rng(0))
    assert field in str(info.value)


def test_uncertainty_paths_vary_the_signals():
    base = dataclasses.replace(
        noise(correlation_time=1e-2),
        plant=dataclasses.replace(
            sc1().plant, disturbance=f.Disturbance(kind="sine", amplitude=1.0, frequency=2.0)
        ),
    )
    unc = Uncertainty(
        {
            "plant.x0[1]": {"uniform": [-1.0, 1.0]},
            "plant.disturbance.amplitude": {"uniform": [0.0, 2.0]},
            "plant.disturbance.frequency": [1.0, 5.0],
        }
    )
    draws = unc.sample(base, 4, np.random.default_rng(1))
    x1 = [s.plant.x0[1] for s in draws.scenarios]
    assert x1 == draws.values["plant.x0[1]"] and all(s.plant.x0[0] == 0.0 for s in draws.scenarios)
    seeds = {s.sensor.noise.seed for s in draws.scenarios}
    assert len(seeds) == 4  # drawn per sample by default
    again = unc.sample(base, 4, np.random.default_rng(1))
    assert [s.sensor.noise.seed for s in again.scenarios] == [
        s.sensor.noise.seed for s in draws.scenarios
    ]
    fixed = Uncertainty({"sensor.noise.seed": 5}).sample(base, 3, np.random.default_rng(0))
    assert {s.sensor.noise.seed for s in fixed.scenarios} == {5}


def test_signals_roundtrip_through_a_scenario_file(tmp_path):
    base = dataclasses.replace(
        noise(correlation_time=1e-2, seed=9),
        plant=dataclasses.replace(
            sc1().plant,
            x0=(0.1, -0.2),
            disturbance=f.Disturbance(
                kind="chirp", amplitude=0.5, frequency=1.0, frequency_end=4.0
            ),
        ),
        l1=dataclasses.replace(sc1().l1, xhat0=(0.0, 0.0)),
    )
    path = tmp_path / "s.toml"
    base.to_toml(path)
    text = path.read_text()
    assert "[plant.disturbance]" in text and "[sensor.noise]" in text
    assert f.Scenario.from_toml(path) == base
    assert "disturbance" not in sc1().to_toml() and "sensor" not in sc1().to_toml()


def test_bad_signal_in_a_file_names_file_and_key(tmp_path):
    path = tmp_path / "bad.toml"
    sc1().to_toml(path)
    path.write_text(
        path.read_text() + "\n[sensor.noise]\nstd = [0.1, 0.1]\ncorrelation_time = 0.0\n"
    )
    with pytest.raises(f.FuzzyL1Error, match="sensor.noise.correlation_time") as info:
        f.Scenario.from_toml(path)
    assert str(path) in str(info.value)
    path.write_text(path.read_text().replace("correlation_time = 0.0", "colour = 1"))
    with pytest.raises(f.FuzzyL1Error, match="colour"):
        f.Scenario.from_toml(path)
