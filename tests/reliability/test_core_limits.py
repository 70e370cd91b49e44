"""Inputs that used to crash the process, run unboundedly or give a silently wrong result:
each now ends in a typed error that names its field and limit, or in a finite result."""

from __future__ import annotations

import dataclasses
import importlib
import time

import numpy as np
import pytest

import fuzzy_l1 as fl
from fuzzy_l1 import errors

expressions = importlib.import_module("fuzzy_l1.expressions")


def paper(t_end=0.2, **changes):
    sc = fl.paper_scenario(1, t_end=t_end)
    return dataclasses.replace(sc, **changes) if changes else sc


def with_nonlinearity(expr: str):
    return paper(plant=dataclasses.replace(paper().plant, nonlinearity=expr))


# --- 1. size of expressions -------------------------------------------------------------


@pytest.mark.parametrize(
    "src, words",
    [
        ("x1+" * 100_000 + "x1", "bytes long"),
        ("x1+" * 5_000 + "x1", "chain of more than 1000"),
        ("x1*" * 40_000 + "x1", "bytes long"),
        ("-" * 5_000 + "x1", "nested deeper"),
        ("(" * 5_000 + "x1" + ")" * 5_000, "nested deeper"),
    ],
)
def test_long_expressions_are_typed_errors(src, words):
    with pytest.raises(errors.ConfigError, match=words) as e:
        with_nonlinearity(src)
    assert e.value.field == "plant.nonlinearity"
    with pytest.raises(errors.ConfigError, match=words):
        expressions.evaluate(src, x=[0.5, 0.5])


def test_long_expression_through_a_scenario_file(tmp_path):
    sc = with_nonlinearity("x1 + x2")
    path = tmp_path / "s.toml"
    text = sc.to_toml().replace('"x1 + x2"', '"' + "x1+" * 5_000 + 'x1"')
    assert "x1+x1+" in text
    path.write_text(text)
    with pytest.raises(errors.FuzzyL1Error, match="chain of more than 1000"):
        fl.Scenario.from_toml(path)


def test_rate_of_a_huge_product_is_refused_quickly():
    start = time.perf_counter()
    for n in (7000, 600):
        with pytest.raises(errors.ConfigError):
            expressions.rate("sin(t)*" * n + "t")
        ref = fl.Reference(kind="expr", expr="sin(t)*" * n + "t")
        with pytest.raises(errors.ConfigError) as e:
            paper(reference=ref)
        assert e.value.field == "reference.expr"
    assert time.perf_counter() - start < 2.0
    # A reference whose rate fits is still differentiated exactly.
    assert "cos" in expressions.rate("sin(t)*" * 20 + "t")


def test_chain_at_the_limit_works():
    sc = with_nonlinearity("+".join(["0*x1"] * 998))
    assert np.isfinite(fl.simulate(sc).cost)


# --- 2. numbers that ask for unbounded work ---------------------------------------------


@pytest.mark.parametrize(
    "changes, field",
    [
        ({"dt": 1e-300}, "dt"),
        ({"t_end": 1e9}, "dt"),
        ({"sample_dt": 1e300}, "sample_dt"),
    ],
)
def test_step_count_is_bounded(changes, field):
    # RK4 counts steps of dt (case 1 runs the multirate scheme by default).
    with pytest.raises(errors.OutOfRangeError, match="2147483648") as e:
        rk4 = fl.paper_scenario(1, t_end=0.2, integrator="rk4")
        dataclasses.replace(rk4, **changes)
    assert e.value.field == field


def test_huge_startup_time_gives_the_whole_run_careful():
    def run(ts):
        integ = fl.Integrator(kind="multirate", startup_time=ts)
        return fl.simulate(paper(t_end=0.2, integrator=integ)).cost

    whole = run(0.2)
    for ts in (10.0, 1e30, 1e300):
        assert run(ts) == whole


@pytest.mark.parametrize("workers", [1025, 10**6, 2**63])
def test_workers_are_bounded(workers):
    with pytest.raises(errors.OutOfRangeError) as e:
        fl.cost_batch(paper(), np.tile(fl.PAPER_REFERENCE_PARAMS, (2, 1)), workers=workers)
    assert e.value.field == "workers"


def test_rows_are_bounded_before_work():
    huge = np.broadcast_to(np.asarray(fl.PAPER_REFERENCE_PARAMS, float), (10_000_001, 9))
    with pytest.raises(errors.OutOfRangeError) as e:
        fl.cost_batch(paper(), huge)
    assert e.value.field == "params"


# --- 3. silently wrong results ----------------------------------------------------------


def test_huge_weights_give_a_finite_or_flagged_cost():
    r = fl.simulate(paper(gamma1=1e308, gamma2=1e308))
    assert np.isfinite(r.cost) and r.diverged
    r = fl.simulate(paper())
    assert np.isfinite(r.cost) and not r.diverged


@pytest.mark.parametrize("den", [(1.0, -5.0), (1.0, 0.0, 0.0), (1.0, 0.0, 4.0)])
def test_unstable_filter_is_refused(den):
    with pytest.raises(errors.DesignError) as e:
        paper(l1=dataclasses.replace(paper().l1, filter_den=den))
    assert e.value.field == "l1.filter.den"


def test_unstable_unmodeled_block_is_refused():
    plant = dataclasses.replace(paper().plant, unmodeled=fl.Unmodeled(num=(1.0,), den=(1.0, -1.0)))
    with pytest.raises(errors.DesignError):
        paper(plant=plant)


def test_nan_fuzzy_input_is_refused():
    g = fl.FuzzyGain.paper()
    for args in [(float("nan"), 0.1), (0.1, float("nan"))]:
        with pytest.raises(errors.NonFiniteError):
            g.evaluate(*args)
    # ±inf saturates to the end of the universe, as before.
    assert g.evaluate(0.1, float("inf")) == g.evaluate(0.1, 1.0)


def test_subnormal_output_edge_keeps_the_centroid():
    def gain(edge):
        var = fl.FuzzyVariable
        inp = var("e", (0.0, 1.0), [fl.Term("A", "triangle", (0.0, 0.0, 1.0))])
        out = var("k", (-1.0, 1.0), [fl.Term("U", "triangle", (0.0, edge, 1.0))])
        return fl.FuzzyGain([inp], out, [fl.FuzzyRule(("A",), "U")])

    want = gain(0.0).evaluate(0.3)
    for edge in (5e-324, 1e-310):
        got = gain(edge).evaluate(0.3)
        assert got == pytest.approx(want, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize(
    "ref",
    [
        fl.Reference(kind="step", omega=float("nan")),
        fl.Reference(kind="cosine", value=float("inf")),
        fl.Reference(kind="cosine", times=(0.0, float("nan"))),
    ],
)
def test_nan_in_ignored_reference_fields_is_refused(ref):
    with pytest.raises(errors.NonFiniteError) as e:
        paper(reference=ref)
    assert e.value.field.startswith("reference.")


def test_nan_dt_under_multirate_is_refused():
    with pytest.raises(errors.NonFiniteError) as e:
        paper(dt=float("nan"), integrator=fl.Integrator(kind="multirate"))
    assert e.value.field == "dt"
