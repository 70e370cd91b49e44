"""Inputs that once got through to numpy, tomlkit or a misleading result, each now a typed
``FuzzyL1Error`` naming its field (or, for a cost above the divergence penalties, a flag):
the paper's output sets of a wrong shape, a scenario name that is not a string, a
``[fuzzy]`` key the paper family does not use, a horizon shorter than one sample, operator
names that are not strings, numbers in messages, the Octave dialect of ``.fis``, and the
feed-through of ``l1_norm``."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import fuzzy_l1
from fuzzy_l1 import FuzzyGain, FuzzySpec, errors
from fuzzy_l1._checks import check_real, num_text
from fuzzy_l1._interop import dumps_fis
from fuzzy_l1._io.fuzzy_tables import fuzzy_from_table, fuzzy_to_table
from fuzzy_l1._io.toml import Table


def test_paper_output_mfs_of_a_matrix_names_params():
    with pytest.raises(errors.ShapeError, match=r"params: expected 9 values, got shape \(3, 3\)"):
        fuzzy_l1.paper_output_mfs(np.ones((3, 3)))
    with pytest.raises(errors.ShapeError, match="params"):
        fuzzy_l1.paper_output_mfs([1.0, 2.0])
    assert fuzzy_l1.paper_output_mfs(fuzzy_l1.PAPER_REFERENCE_PARAMS).shape == (5, 3)


@pytest.mark.parametrize("name", [None, 3, b"case"])
def test_scenario_name_must_be_a_string(name):
    with pytest.raises(errors.ConfigError, match="name: expected a string") as exc:
        dataclasses.replace(fuzzy_l1.paper_scenario(1), name=name)
    assert exc.value.field == "name"


def test_paper_family_refuses_a_resolution_it_does_not_use():
    with pytest.raises(errors.OutOfRangeError, match="not used by the paper family") as exc:
        dataclasses.replace(FuzzySpec.paper(), resolution=5)
    assert exc.value.field == "fuzzy.resolution"
    with pytest.raises(errors.OutOfRangeError, match="fuzzy.resolution"):
        dataclasses.replace(FuzzySpec.paper(), resolution=-1)
    table = fuzzy_to_table(FuzzySpec.paper())
    assert fuzzy_from_table(Table(table, "fuzzy", "f.toml")) == FuzzySpec.paper()
    table["resolution"] = -1
    with pytest.raises(errors.FuzzyL1Error, match="fuzzy.resolution"):
        fuzzy_from_table(Table(table, "fuzzy", "f.toml"))


def test_a_run_needs_two_samples():
    sc = fuzzy_l1.paper_scenario(1)
    with pytest.raises(errors.OutOfRangeError, match="at least two samples") as exc:
        dataclasses.replace(sc, t_end=0.01, sample_dt=0.02)
    assert exc.value.field == "sample_dt"
    short = dataclasses.replace(sc, t_end=0.01, sample_dt=0.01)
    assert short.n_samples == 2


def test_a_bounded_cost_above_the_penalties_is_flagged_and_kept():
    sc = fuzzy_l1.paper_scenario(1, integrator="rk4")
    base = fuzzy_l1.simulate(sc)
    heavy = fuzzy_l1.simulate(dataclasses.replace(sc, gamma2=1e12))
    assert not heavy.diverged and heavy.above_penalty and heavy.cost > 2e12
    assert "above the divergence penalty" in repr(heavy)
    assert not base.above_penalty and base.cost == 339.84396596253566  # J kept bit for bit
    # J is the same sums with another weight: the flag changes no number.
    m = base.metrics
    assert heavy.metrics["ise"] == m["ise"] and heavy.metrics["max_abs_u"] == m["max_abs_u"]


@pytest.mark.parametrize("op", ["and_op", "or_op", "implication", "aggregation", "defuzzifier"])
def test_operator_names_must_be_strings(op):
    g = FuzzyGain.paper()
    with pytest.raises(errors.ConfigError, match=f"fuzzy.{op}: expected a string") as exc:
        FuzzyGain(g.inputs, g.output, g.rules, **{op: None})
    assert exc.value.field == f"fuzzy.{op}"


@pytest.mark.parametrize(
    ("field", "value", "shown"),
    [("dt", -1e-300, "-1e-300"), ("t_end", 1e-300, "1e-300"), ("gamma1", -1e-300, "-1e-300")],
)
def test_tiny_numbers_in_messages_are_short(field, value, shown):
    with pytest.raises(errors.ConfigError) as exc:
        dataclasses.replace(fuzzy_l1.paper_scenario(1), **{field: value})
    assert shown in str(exc.value) and len(str(exc.value)) < 200, str(exc.value)


def test_octave_dialect_widens_only_the_vertical_side():
    desc = FuzzyGain.paper().description()
    matlab, octave = dumps_fis(desc), dumps_fis(desc, "octave")
    assert "MF5='VL':'trimf',[6 10 10]" in matlab
    assert "MF5='VL':'trimf',[6 10 10.000000012]" in octave
    assert "written for GNU Octave" in octave and "written for GNU Octave" not in matlab
    differ = [a for a, b in zip(matlab.splitlines(), octave.splitlines(), strict=True) if a != b]
    assert all("VL" in line for line in differ), differ
    with pytest.raises(errors.FuzzyL1Error, match="dialect"):
        dumps_fis(desc, "scilab")


def test_l1_norm_takes_python_controls_feedthrough_shape():
    a, b, c = [[-2.0]], [1.0], [[1.0]]
    plain = fuzzy_l1.l1_norm(a, b, c, [0.25])
    assert fuzzy_l1.l1_norm(a, b, c, [[0.25]]) == plain == fuzzy_l1.l1_norm(a, b, c, 0.25)
    assert math.isclose(plain[0], 0.75, rel_tol=1e-6)
    two = [[1.0], [2.0]]
    assert fuzzy_l1.l1_norm(a, b, two, [[0.0], [1.0]])[0] == pytest.approx(2.0, rel=1e-6)
    for bad in ([[0.0, 0.0]], [0.0, 0.0, 0.0], np.zeros((1, 1, 1))):
        with pytest.raises(errors.ShapeError, match="D: expected") as exc:
            fuzzy_l1.l1_norm(a, b, c, bad)
        assert exc.value.field == "D"


def test_python_checks_show_numbers_in_g_style():
    assert [num_text(v) for v in (np.float64(1e-300), 0.01, 1e20, 8.0)] == [
        "1e-300",
        "0.01",
        "1e+20",
        "8.0",
    ]
    with pytest.raises(errors.OutOfRangeError, match=r"x must be > 0.0, got -1e-300$"):
        check_real(np.float64(-1e-300), "x", low=0.0, low_open=True)
