"""Uncertainty descriptions: paths, distributions, validated draws, typed errors."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzy_l1 as fl
from fuzzy_l1.errors import ConfigError, DrawError, NonFiniteError, OutOfRangeError
from fuzzy_l1.robust import distribution_from_spec

SC = fl.paper_scenario(1, t_end=0.2, integrator="multirate")
LINEAR = fl.Scenario(
    plant=fl.Plant(nonlinearity="linear", nonlinearity_weights=(1.0, -0.5)), t_end=0.2
)


def test_paths_reach_nested_fields_and_tuple_entries():
    u = fl.Uncertainty(
        {
            "plant.input_channel.omega_a": fl.Fixed(60.0),
            "plant.nonlinearity_weights[1]": fl.Fixed(0.25),
            "reference.amplitude": fl.Fixed(2.0),
        }
    )
    sc = u.apply(LINEAR, u.draw_values(np.random.default_rng(0), 0))
    assert sc.plant.input_channel.omega_a == 60.0
    assert sc.plant.nonlinearity_weights == (1.0, 0.25)
    assert sc.reference.amplitude == 2.0
    assert sc.plant.A == LINEAR.plant.A


def test_whole_vectors_and_whole_objects():
    u = fl.Uncertainty(
        {
            "plant.nonlinearity_weights": fl.Choice(([1.0, 0.0], [0.0, 1.0])),
            "plant.unmodeled": fl.Values((None, fl.Unmodeled())),
        }
    )
    d = u.sample(LINEAR, 4, np.random.default_rng(1))
    assert [s.plant.unmodeled is None for s in d.scenarios] == [True, False, True, False]
    assert all(s.plant.nonlinearity_weights in ((1.0, 0.0), (0.0, 1.0)) for s in d.scenarios)


@pytest.mark.parametrize(
    "path",
    ["plant.gain", "plant.input_channel.gian", "reference.amplitude.x", "bogus", "plant..A", ""],
)
def test_unknown_path_is_a_typed_error_naming_it(path):
    with pytest.raises(ConfigError) as exc:
        fl.Uncertainty({path: fl.Uniform(0.0, 1.0)})
    assert exc.value.field == (path or "path")


@pytest.mark.parametrize(
    ("dist", "error"),
    [
        (fl.Uniform(2.0, 1.0), OutOfRangeError),
        (fl.Uniform(float("nan"), 1.0), NonFiniteError),
        (fl.LogUniform(0.0, 1.0), OutOfRangeError),
        (fl.Normal(0.0, -1.0), OutOfRangeError),
        (fl.Normal(float("nan"), 1.0), NonFiniteError),
        (fl.TruncatedNormal(0.0, 1.0, 3.0, 2.0), OutOfRangeError),
        (fl.TruncatedNormal(0.0, 1.0, 50.0, 60.0), OutOfRangeError),
        (fl.Choice(()), ConfigError),
        (fl.Choice((1.0, 2.0), (1.0,)), ConfigError),
        (fl.Choice((1.0, 2.0), (-1.0, 2.0)), OutOfRangeError),
    ],
)
def test_bad_distribution_parameters_name_the_path(dist, error):
    with pytest.raises(error) as exc:
        fl.Uncertainty({"reference.amplitude": dist})
    assert exc.value.field.startswith("reference.amplitude")


def test_invalid_draw_is_a_draw_error_naming_the_path():
    u = fl.Uncertainty({"l1.gamma": fl.Uniform(-2.0, -1.0)})
    with pytest.raises(DrawError) as exc:
        u.sample(SC, 3, np.random.default_rng(0))
    assert exc.value.field == "l1.gamma"
    assert isinstance(exc.value, ValueError)


def test_varying_a_field_the_scenario_lacks_names_the_path():
    u = fl.Uncertainty({"plant.unmodeled.num": fl.Fixed((1.0, 2.0))})
    with pytest.raises(ConfigError) as exc:
        u.sample(SC, 1, np.random.default_rng(0))
    assert "plant.unmodeled" in str(exc.value)


def test_resample_replaces_and_counts_invalid_draws():
    # omega_bounds must be increasing: about half of these draws are invalid.
    u = fl.Uncertainty({"l1.omega_bounds[0]": fl.Uniform(5.0, 15.0)})
    with pytest.raises(DrawError):
        u.sample(SC, 50, np.random.default_rng(3))
    d = u.sample(SC, 50, np.random.default_rng(3), on_invalid="resample")
    assert len(d.scenarios) == 50 and d.resampled > 5
    assert all(v < 10.0 for v in d.values["l1.omega_bounds[0]"])
    again = u.sample(SC, 50, np.random.default_rng(3), on_invalid="resample")
    assert again.values == d.values and again.resampled == d.resampled


def test_distributions_draw_what_they_say():
    rng = np.random.default_rng(7)
    n = 4000
    tn = fl.TruncatedNormal(1.0, 0.5, 0.8, 2.0)
    x = np.array([tn.sample(rng, i) for i in range(n)])
    assert x.min() >= 0.8 and x.max() <= 2.0
    lu = fl.LogUniform(1.0, 100.0)
    y = np.log10([lu.sample(rng, i) for i in range(n)])
    assert abs(y.mean() - 1.0) < 4 * (2 / np.sqrt(12)) / np.sqrt(n)
    ch = fl.Choice(("a", "b"), (3.0, 1.0))
    z = np.array([ch.sample(rng, i) for i in range(n)])
    assert abs(np.mean(z == "a") - 0.75) < 4 * np.sqrt(0.75 * 0.25 / n)
    assert [fl.Values((1, 2, 3)).sample(rng, i) for i in range(5)] == [1, 2, 3, 1, 2]


def test_spec_form_as_in_scenario_files():
    assert distribution_from_spec({"uniform": [0.5, 2.0]}, "p") == fl.Uniform(0.5, 2.0)
    assert distribution_from_spec({"truncnormal": [1, 0.1, 0.5, 1.5]}, "p") == fl.TruncatedNormal(
        1, 0.1, 0.5, 1.5
    )
    assert distribution_from_spec(3.0, "p") == fl.Fixed(3.0)
    assert distribution_from_spec([1.0, 2.0], "p") == fl.Choice((1.0, 2.0))
    assert distribution_from_spec({"choice": [1, 2], "weights": [1, 3]}, "p") == fl.Choice(
        (1, 2), (1, 3)
    )
    with pytest.raises(ConfigError) as exc:
        distribution_from_spec({"gamma": [1, 2]}, "reference.amplitude")
    assert exc.value.field == "reference.amplitude"
    u = fl.Uncertainty({"reference.amplitude": {"loguniform": [0.5, 2.0]}})
    assert fl.Uncertainty(u.to_dict()).distributions == u.distributions


def test_from_toml_reads_the_uncertainty_table(tmp_path):
    path = tmp_path / "u.toml"
    path.write_text(
        '[uncertainty]\n"reference.amplitude" = {uniform = [0.5, 1.5]}\n"l1.gamma" = [1e5, 1e6]\n',
        encoding="utf-8",
    )
    u = fl.Uncertainty.from_toml(path)
    assert u.distributions == {
        "reference.amplitude": fl.Uniform(0.5, 1.5),
        "l1.gamma": fl.Choice((1e5, 1e6)),
    }
    (tmp_path / "none.toml").write_text("t_end = 1.0\n", encoding="utf-8")
    with pytest.raises(fl.ScenarioFileError) as exc:
        fl.Uncertainty.from_toml(tmp_path / "none.toml")
    assert exc.value.field == "uncertainty"
