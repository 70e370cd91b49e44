"""Bad input to the discrete controller: typed errors naming the field."""

from __future__ import annotations

import pytest

import fuzzy_l1 as fl
from fuzzy_l1 import FuzzyGain, FuzzyRule, FuzzyVariable, Term

SC = fl.paper_scenario(1, integrator="rk4")
P = fl.PAPER_REFERENCE_PARAMS


@pytest.mark.parametrize(
    ("kwargs", "cls"),
    [
        ({"sample_time": 0.0}, fl.OutOfRangeError),
        ({"sample_time": -1e-3}, fl.OutOfRangeError),
        ({"sample_time": float("nan")}, fl.NonFiniteError),
        ({"sample_time": "1e-3"}, fl.ConfigError),
        ({"sample_time": 3e-4}, fl.ConfigError),  # does not divide the 1 ms gain period
    ],
)
def test_bad_sample_time(kwargs: dict, cls: type) -> None:
    with pytest.raises(cls) as err:
        fl.deploy(SC, P, **kwargs)
    assert err.value.field == "sample_time"
    assert isinstance(err.value, ValueError)


def test_unstable_discretisation_is_a_design_error() -> None:
    with pytest.raises(fl.DesignError) as err:
        fl.deploy(fl.paper_scenario(3), None, sample_time=5e-3)
    assert err.value.field == "sample_time" and "largest stable Ts" in str(err.value)
    # On request it is built anyway (to study the divergence).
    fl.deploy(fl.paper_scenario(3), None, sample_time=5e-3, allow_unstable=True)


def test_unknown_dtype() -> None:
    with pytest.raises(fl.ConfigError) as err:
        fl.deploy(SC, P, sample_time=1e-3, dtype="f16")
    assert err.value.field == "dtype"
    with pytest.raises(fl.ConfigError) as err:
        fl.simulate(SC, P, controller="discrete", sample_time=1e-3, dtype="float")
    assert err.value.field == "dtype"


def test_simulate_discrete_bad_arguments() -> None:
    for kwargs, field in [
        ({"controller": "sampled", "sample_time": 1e-3}, "controller"),
        ({"controller": "discrete"}, "sample_time"),
        ({"controller": "discrete", "sample_time": 1e-3, "delay_samples": -1}, "delay_samples"),
        ({"controller": "discrete", "sample_time": 1.5e-5}, "sample_time"),  # not k·dt
    ]:
        with pytest.raises(fl.FuzzyL1Error) as err:
            fl.simulate(SC, None, **kwargs)
        assert err.value.field == field, kwargs


def test_a_shape_the_controller_cannot_hold_is_named() -> None:
    tri = lambda label, p: Term(label, "triangle", p)  # noqa: E731
    e = FuzzyVariable("e", (0.0, 1.0), (tri("Z", (0, 0, 1)),))
    de = FuzzyVariable("de", (0.0, 1.0), (tri("Z", (0, 0, 1)),))
    out = FuzzyVariable("k", (0.0, 12.0), (Term("G", "gaussian", (6.0, 2.0)),))
    gain = FuzzyGain([e, de], out, [FuzzyRule(("Z", "Z"), "G")])
    with pytest.raises(fl.ConfigError) as err:
        fl.deploy(SC, gain, sample_time=1e-3)
    assert err.value.field == "fuzzy.output.G" and "gaussian" in str(err.value)
