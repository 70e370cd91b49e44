"""Numeric fields take real numbers only: a bool, a numeric string, a complex number
(even with a zero imaginary part), None or a container is refused with a typed error
naming the field, never converted; real numbers of any Python or numpy type are taken
exactly. Checked over random Python values for every numeric field of the public
dataclasses and of the optimiser."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any, cast

import numpy as np
import pytest
from _objectives import sphere
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzy_l1 as f
from fuzzy_l1.errors import ConfigError, FuzzyL1Error, ShapeError

#: Values no numeric field may take.
NOT_NUMBERS = st.one_of(
    st.booleans(),
    st.builds(np.bool_, st.booleans()),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),  # "1.0"
    st.integers(-5, 5).map(str),
    st.complex_numbers(allow_nan=False, allow_infinity=False, max_magnitude=10),
    st.floats(-10, 10).map(np.complex128),
    st.none(),
    st.lists(st.floats(0, 1), max_size=2),
    st.binary(max_size=3),
)
#: Real numbers of several types; these are taken as the same float.
REALS = st.one_of(
    st.floats(0.5, 2.0),
    st.integers(1, 2),
    st.floats(0.5, 2.0).map(np.float64),
    st.floats(0.5, 2.0).map(np.float32),
    st.integers(1, 2).map(np.int64),
)

SCALAR_FIELDS: list[tuple[str, Callable[[Any], Any]]] = [
    ("t_end", lambda v: dataclasses.replace(f.paper_scenario(1, t_end=0.1), t_end=v)),
    ("dt", lambda v: dataclasses.replace(f.paper_scenario(1, t_end=0.1), dt=v)),
    ("gamma1", lambda v: dataclasses.replace(f.paper_scenario(1, t_end=0.1), gamma1=v)),
    ("schedule.kp", lambda v: f.GainScheduleSettings(kp=v)),
    ("l1.gamma", lambda v: f.L1Settings(gamma=v)),
    ("plant.input_channel.omega_a", lambda v: f.InputChannel(omega_a=v)),
    ("reference.amplitude", lambda v: f.Reference(amplitude=v)),
    ("integrator.ratio", lambda v: f.Integrator(kind="multirate", ratio=v)),
    ("pso.w0", lambda v: f.PsoSettings(w0=v)),
    ("w0", lambda v: f.ParticleSwarm([[0.0, 1.0]], n_particles=2, w0=v)),
    ("c1", lambda v: f.optimize(objective=sphere, bounds=[[0, 1]], c1=v, progress=False)),
    ("fuzzy.rules.weight", lambda v: f.FuzzyRule(("Z",), "Z", weight=v)),
]
ARRAY_FIELDS: list[tuple[str, Callable[[Any], Any]]] = [
    ("plant.b", lambda v: f.Plant(b=(0.0, v))),
    ("plant.A", lambda v: f.Plant(A=((0.0, 1.0), (v, 0.0)))),
    ("l1.omega_bounds", lambda v: f.L1Settings(omega_bounds=(0.1, v))),
    ("plant.unmodeled.den", lambda v: f.Unmodeled(den=(1.0, v, 2.0))),
    ("params", lambda v: f.FuzzyGain.paper([v] + list(f.PAPER_REFERENCE_PARAMS[1:]))),
    ("bounds", lambda v: f.ParticleSwarm([[0.0, v]], n_particles=2)),
    ("fuzzy.t", lambda v: f.Term("t", "triangle", (0.0, v, 3.0))),
]


@pytest.mark.parametrize(("field", "build"), SCALAR_FIELDS + ARRAY_FIELDS)
@settings(max_examples=25, derandomize=True, deadline=None)
@given(value=NOT_NUMBERS)
def test_non_numbers_are_refused_naming_the_field(
    field: str, build: Callable[[Any], Any], value: Any
) -> None:
    with pytest.raises(ConfigError) as info:
        build(value)
    assert info.value.field is not None and field.split(".")[-1] in info.value.field


@pytest.mark.parametrize(("field", "build"), SCALAR_FIELDS[:9])
@settings(max_examples=10, derandomize=True, deadline=None)
@given(value=REALS)
def test_real_numbers_of_any_type_are_taken_exactly(
    field: str, build: Callable[[Any], Any], value: Any
) -> None:
    try:
        obj = build(value)
    except FuzzyL1Error:
        return  # out of the field's range: refused, typed
    leaf = field.split(".")[-1]
    stored = getattr(obj, leaf)
    assert type(stored) is float and stored == float(value)


def test_complex_arrays_are_refused_not_truncated() -> None:
    with pytest.raises(ShapeError, match="complex"):
        f.cost_batch(f.paper_scenario(1, t_end=0.1), np.ones((2, 9), dtype=complex))
    with pytest.raises(ShapeError, match="complex"):
        f.FuzzyGain.paper().evaluate_many(np.zeros((3, 2), dtype=complex))
    with pytest.raises(ShapeError, match="complex"):
        f.Reference().evaluate(np.array([0.0 + 1j]))
    with pytest.raises(ShapeError, match="complex"):
        f.ParticleSwarm([[0.0, 1.0]] * 2, n_particles=2, rng=0).tell(np.ones(2) * (1 + 0j))


def test_bool_arrays_are_refused() -> None:
    with pytest.raises(ShapeError, match="bool"):
        f.Plant(b=cast(Any, np.array([False, True])))
    with pytest.raises(ShapeError, match="bool"):
        f.cost_batch(f.paper_scenario(1, t_end=0.1), np.ones((1, 9), dtype=bool))


def test_poles_must_be_numbers() -> None:
    with pytest.raises(ShapeError, match="poles"):
        f.Plant(poles=("-21+0.743j", "-21-0.743j"))
    with pytest.raises(ShapeError, match="poles"):
        f.Plant(poles=(True, -2.0))
    assert f.Plant(poles=(-3.0, np.complex128(-4.0))).poles == (-3 + 0j, -4 + 0j)


@pytest.mark.parametrize("value", [True, 3.0, "3", 2**70])
def test_integer_fields_are_strict(value: Any) -> None:
    with pytest.raises(ConfigError):
        f.optimize(objective=sphere, bounds=[[0, 1]], n_particles=value, progress=False)


def test_int_beyond_the_float_range_is_typed() -> None:
    with pytest.raises(ConfigError, match="float range"):
        f.GainScheduleSettings(kp=10**400)
    assert math.isfinite(f.GainScheduleSettings(kp=10**3).kp)
