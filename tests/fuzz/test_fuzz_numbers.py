"""Random numbers across the whole float range (NaN, ±inf, subnormals, ±1e308 included)
in every numeric field of a scenario, then a short simulate and cost_batch: each case
succeeds or raises a FuzzyL1Error."""

from __future__ import annotations

import pytest
from harness import check
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import OUTCOMES

SPECIAL = [
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    1e-310,
    1e-300,
    1e-12,
    1e-5,
    1e-4,
    0.01,
    0.05,
    0.5,
    1.0,
    2.0,
    20.0,
    1e6,
    1e12,
    1e300,
    1.7976931348623157e308,
    float("inf"),
    float("-inf"),
    float("nan"),
    -1.0,
    -1e300,
]
number = st.one_of(st.sampled_from(SPECIAL), st.floats(), st.floats(-1e3, 1e3))

FIELDS = [
    "t_end",
    "dt",
    "sample_dt",
    "gamma1",
    "gamma2",
    "schedule.k_fixed",
    "schedule.kp",
    "schedule.kd",
    "schedule.ke",
    "schedule.gain_period",
    "l1.gamma",
    "l1.eps",
    "l1.theta_bound",
    "l1.sigma_bound",
    "reference.amplitude",
    "reference.omega",
    "reference.phase",
    "reference.offset",
    "reference.value",
    "reference.start",
    "reference.period",
    "reference.rise",
    "integrator.macro_step",
    "integrator.ratio",
    "integrator.startup_step",
    "integrator.startup_ratio",
    "integrator.startup_time",
]
PAIRS = ["l1.omega_bounds", "l1.filter_den", "plant.poles", "plant.b", "plant.c"]


def changes():
    scalar = st.dictionaries(st.sampled_from(FIELDS), number, min_size=1, max_size=3)
    pair = st.dictionaries(
        st.sampled_from(PAIRS), st.lists(number, min_size=2, max_size=2), max_size=1
    )
    kind = st.sampled_from(["cosine", "sine", "step", "square"])
    return st.builds(
        lambda s, p, k: (
            {**s, **p, "reference.kind": k}
            if any(f.startswith("reference.") for f in s)
            else {**s, **p}
        ),
        scalar,
        pair,
        kind,
    )


def cases():
    return st.fixed_dictionaries(
        {
            "family": st.just("scenario"),
            "changes": changes(),
            "row": st.lists(number, min_size=9, max_size=9),
            "workers": st.sampled_from([1, 2]),
        }
    )


def run(worker, case) -> None:
    OUTCOMES[check(worker, case)] += 1


@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))
@given(case=cases())
def test_numbers_small(worker, case):
    run(worker, case)


@pytest.mark.fuzz
@settings(max_examples=20_000, deadline=None, suppress_health_check=list(HealthCheck))
@given(case=cases())
def test_numbers_large(worker, case):
    run(worker, case)
