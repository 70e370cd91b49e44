"""Bad input: every invalid scenario raises the right typed error naming its field."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import fuzzy_l1 as f
from fuzzy_l1 import errors as E

BASE = f.paper_scenario(1)


def _plant(**kw):
    return dataclasses.replace(BASE.plant, **kw)


def _l1(**kw):
    return dataclasses.replace(BASE.l1, **kw)


def _sched(**kw):
    return dataclasses.replace(BASE.schedule, **kw)


# (id, callable building the bad scenario, expected class, substring of .field)
CASES = [
    ("dt_nan", lambda: dataclasses.replace(BASE, dt=math.nan), E.NonFiniteError, "dt"),
    ("dt_zero", lambda: dataclasses.replace(BASE, dt=0.0), E.OutOfRangeError, "dt"),
    ("dt_negative", lambda: dataclasses.replace(BASE, dt=-1e-5), E.OutOfRangeError, "dt"),
    ("t_end_inf", lambda: dataclasses.replace(BASE, t_end=math.inf), E.NonFiniteError, "t_end"),
    (
        "sample_not_multiple",
        lambda: dataclasses.replace(BASE, sample_dt=0.010005),
        E.ConfigError,
        "sample_dt",
    ),
    (
        "gain_period_not_multiple",
        lambda: dataclasses.replace(BASE, schedule=_sched(gain_period=1.5e-5)),
        E.ConfigError,
        "schedule.gain_period",
    ),
    (
        "t_end_not_multiple",
        lambda: dataclasses.replace(BASE, t_end=1.000003),
        E.ConfigError,
        "t_end",
    ),
    (
        "velocity_output",
        lambda: dataclasses.replace(BASE, plant=_plant(c=(0.0, 1.0))),
        E.DesignError,
        "plant.c",
    ),
    (
        "non_hurwitz_km",
        lambda: dataclasses.replace(BASE, plant=_plant(poles=None, km=(0.0, 0.0))),
        E.DesignError,
        "plant",
    ),
    (
        "unstable_poles",
        lambda: dataclasses.replace(BASE, plant=_plant(poles=(1 + 0j, -2 + 0j))),
        E.DesignError,
        "plant",
    ),
    (
        "uncontrollable",
        lambda: dataclasses.replace(
            BASE, plant=_plant(A=((-1.0, 0.0), (0.0, -2.0)), b=(1.0, 0.0), c=(1.0, 1.0))
        ),
        E.DesignError,
        "plant",
    ),
    (
        "A_wrong_shape",
        lambda: dataclasses.replace(BASE, plant=_plant(A=((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))),
        E.ShapeError,
        "plant.A",
    ),
    (
        "A_1d",
        lambda: dataclasses.replace(BASE, plant=_plant(A=(0.0, 1.0))),
        E.ShapeError,
        "plant.A",
    ),
    (
        "c_wrong_length",
        lambda: dataclasses.replace(BASE, plant=_plant(c=(1.0, 0.0, 0.0))),
        E.ShapeError,
        "plant.c",
    ),
    (
        "A_nan",
        lambda: dataclasses.replace(BASE, plant=_plant(A=((0.0, math.nan), (0.0, 0.0)))),
        E.NonFiniteError,
        "plant.A",
    ),
    (
        "wrong_pole_count",
        lambda: dataclasses.replace(BASE, plant=_plant(poles=(-1 + 0j,))),
        E.ShapeError,
        "plant.poles",
    ),
    (
        "unpaired_complex_pole",
        lambda: dataclasses.replace(BASE, plant=_plant(poles=(-1 + 1j, -2 + 0j))),
        E.ConfigError,
        "plant.poles",
    ),
    (
        "both_poles_and_km",
        lambda: dataclasses.replace(BASE, plant=_plant(km=(1.0, 1.0))),
        E.ConfigError,
        "plant.poles",
    ),
    (
        "omega_lower_zero",
        lambda: dataclasses.replace(BASE, l1=_l1(omega_bounds=(0.0, 10.0))),
        E.OutOfRangeError,
        "l1.omega_bounds",
    ),
    (
        "omega_reversed",
        lambda: dataclasses.replace(BASE, l1=_l1(omega_bounds=(10.0, 0.1))),
        E.OutOfRangeError,
        "l1.omega_bounds",
    ),
    (
        "omega_three_numbers",
        lambda: dataclasses.replace(BASE, l1=_l1(omega_bounds=(0.1, 1.0, 10.0))),
        E.ShapeError,
        "l1.omega_bounds",
    ),
    (
        "gamma_negative",
        lambda: dataclasses.replace(BASE, l1=_l1(gamma=-1.0)),
        E.OutOfRangeError,
        "l1.gamma",
    ),
    ("eps_zero", lambda: dataclasses.replace(BASE, l1=_l1(eps=0.0)), E.OutOfRangeError, "l1.eps"),
    (
        "theta_bound_nan",
        lambda: dataclasses.replace(BASE, l1=_l1(theta_bound=math.nan)),
        E.NonFiniteError,
        "l1.theta_bound",
    ),
    (
        "Q_not_spd",
        lambda: dataclasses.replace(BASE, l1=_l1(Q=((1.0, 0.0), (0.0, -1.0)))),
        E.ConfigError,
        "l1.Q",
    ),
    (
        "Q_wrong_shape",
        lambda: dataclasses.replace(BASE, l1=_l1(Q=((1.0, 0.0, 0.0),) * 3)),
        E.ShapeError,
        "l1.Q",
    ),
    (
        "filter_not_strictly_proper",
        lambda: dataclasses.replace(BASE, l1=_l1(filter_num=(1.0, 0.0), filter_den=(1.0, 1.0))),
        E.ConfigError,
        "l1.filter",
    ),
    (
        "k_fixed_zero",
        lambda: dataclasses.replace(BASE, schedule=_sched(k_fixed=0.0)),
        E.OutOfRangeError,
        "schedule.k_fixed",
    ),
    (
        "ke_negative",
        lambda: dataclasses.replace(BASE, schedule=_sched(ke=-0.1)),
        E.OutOfRangeError,
        "schedule.ke",
    ),
    (
        "gamma2_negative",
        lambda: dataclasses.replace(BASE, gamma2=-1.0),
        E.OutOfRangeError,
        "gamma2",
    ),
    (
        "unstable_unmodeled",
        lambda: dataclasses.replace(
            f.paper_scenario(2),
            plant=dataclasses.replace(
                f.paper_scenario(2).plant, unmodeled=f.Unmodeled(num=(1.0,), den=(1.0, -1.0))
            ),
        ),
        E.DesignError,
        "plant.unmodeled",
    ),
    (
        "paper2_without_unmodeled",
        lambda: dataclasses.replace(BASE, plant=_plant(nonlinearity="paper2")),
        E.ConfigError,
        "plant.unmodeled",
    ),
    (
        "unknown_nonlinearity",
        lambda: dataclasses.replace(BASE, plant=_plant(nonlinearity="cubic")),
        E.ConfigError,
        "plant.nonlinearity",
    ),
    (
        "channel_unknown_kind",
        lambda: dataclasses.replace(BASE, plant=_plant(input_channel=f.InputChannel(kind="delay"))),
        E.ConfigError,
        "plant.input_channel.kind",
    ),
    (
        "lag_negative",
        lambda: dataclasses.replace(
            BASE, plant=_plant(input_channel=f.InputChannel(kind="lag", omega_a=-5.0))
        ),
        E.OutOfRangeError,
        "plant.input_channel.omega_a",
    ),
    (
        "reference_kind",
        lambda: dataclasses.replace(BASE, reference=f.Reference(kind="ramp")),
        E.ConfigError,
        "reference.kind",
    ),
    (
        "reference_amplitude_nan",
        lambda: dataclasses.replace(BASE, reference=f.Reference(amplitude=math.nan)),
        E.NonFiniteError,
        "reference.amplitude",
    ),
    ("t_end_string", lambda: dataclasses.replace(BASE, t_end="long"), E.ConfigError, "t_end"),
]


@pytest.mark.parametrize(
    ("build", "cls", "field"), [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_bad_scenario_raises_typed_error(build, cls, field):
    with pytest.raises(cls) as info:
        build()
    err = info.value
    assert isinstance(err, f.FuzzyL1Error)
    assert isinstance(err, ValueError)
    assert err.field is not None and err.field.startswith(field), (err.field, str(err))
    assert field.split(".")[0] in str(err)


def test_velocity_output_message_explains_cause():
    with pytest.raises(f.DesignError, match=r"C = \[0 1\]") as info:
        dataclasses.replace(BASE, plant=_plant(c=(0.0, 1.0)))
    assert "zero DC gain" in str(info.value)


def test_enough_distinct_bad_inputs():
    assert len({c[0] for c in CASES}) >= 15


def test_paper_case_out_of_range():
    for bad in (0, 4, True, "1"):
        with pytest.raises(f.OutOfRangeError):
            f.paper_scenario(bad)


@pytest.mark.parametrize(
    "params",
    [np.zeros(8), np.zeros((2, 9)), np.full(9, np.nan)],
    ids=["short", "2d", "nan"],
)
def test_simulate_rejects_bad_gain_vectors(params):
    with pytest.raises(f.FuzzyL1Error):
        f.simulate(dataclasses.replace(BASE, t_end=0.01), params)


def test_cost_batch_rejects_bad_shapes_and_rows():
    sc = dataclasses.replace(BASE, t_end=0.01)
    with pytest.raises(f.ShapeError):
        f.cost_batch(sc, np.zeros((3, 8)))
    rows = np.tile(f.PAPER_REFERENCE_PARAMS, (3, 1))
    rows[1, 0] = 13.0  # VL_c above its bound of 12
    with pytest.raises(f.OutOfRangeError, match=r"params\[1\]"):
        f.cost_batch(sc, rows)
    with pytest.raises(f.OutOfRangeError):
        f.cost_batch(sc, rows[:1], workers=0)


def test_simulate_rejects_non_scenarios():
    with pytest.raises(f.ConfigError):
        f.simulate({"t_end": 1.0})
