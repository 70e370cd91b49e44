"""Expression-defined signals: the compiled evaluator against Python's ``math`` on random
expressions and inputs, IEEE edge cases, errors with positions, and the paper
nonlinearities as expressions against the built-ins (same J to 1e-12)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuzzy_l1 as f
from fuzzy_l1 import errors as E
from fuzzy_l1.expressions import evaluate, rate

INF, NAN = math.inf, math.nan

PAPER1 = "2*x1^2 + 2*x2^2 + x1*sin(x1^2) + x2*cos(x2^2)"
PAPER2 = (
    "(sin(0.4*t) + 1)*x1^2 + (2*cos(0.35*t) + 0.5)*x2^2 + (sin(0.3*t) + 0.3)*x1*sin(x1^2)"
    " + sin(0.35*t)*cos(0.4*t) + 0.5*x2*cos(x2^2 + 0.5*cos(0.3*t)) + sin(0.3*t)*cos(0.4*t)*z^2"
)


# ------------------------------------------------------------------ IEEE versions of math
def p_div(a, b):
    if b == 0.0:
        if a == 0.0 or a != a:
            return NAN
        return math.copysign(INF, a) * math.copysign(1.0, b)
    return a / b


def _odd_integer(b):
    return math.isfinite(b) and b == int(b) and int(b) % 2 == 1


def p_pow(a, b):
    if b == 2.0:  # the language defines a^2 as a*a
        return a * a
    try:
        return math.pow(a, b)
    except OverflowError:
        return -INF if a < 0 and _odd_integer(b) else INF
    except ValueError:
        if a == 0.0 and b < 0:
            return math.copysign(INF, a) if _odd_integer(b) else INF
        return NAN


def _guard(fn):
    def g(x):
        try:
            return fn(x)
        except ValueError:  # sin(inf), log(-1), ...
            return NAN
        except OverflowError:
            return INF

    return g


def p_log(x):
    if x == 0.0:
        return -INF
    return _guard(math.log)(x)


def p_sign(x):
    return 1.0 if x > 0 else (-1.0 if x < 0 else x)


def p_min(a, b):
    return a if a <= b else (b if b < a else NAN)


def p_max(a, b):
    return a if a >= b else (b if b > a else NAN)


NS = {
    "p_div": p_div,
    "p_pow": p_pow,
    "sin": _guard(math.sin),
    "cos": _guard(math.cos),
    "tan": _guard(math.tan),
    "exp": _guard(math.exp),
    "log": p_log,
    "sqrt": _guard(math.sqrt),
    "abs": abs,
    "tanh": math.tanh,
    "sign": p_sign,
    "min": p_min,
    "max": p_max,
}


#: Results below this magnitude are compared absolutely: under the smallest normal number
#: (2.2e-308) digits are lost to gradual underflow, and 1e-300 leaves room for a product
#: whose factors were rounded before it underflowed.
TINY = 1e-300


def close(a: float, b: float, rel: float = 1e-14) -> bool:
    """Equal as IEEE values, within ``rel`` scaled by the result's conditioning.

    A value far from 1 in magnitude is an exponential of its logarithm (``a^b =
    exp(b ln a)``, ``exp``, the products that reach 1e-173): an error ``δ`` in the argument
    of that exponential (one ulp of a ``sin`` that the core and libm round differently) is a
    relative error ``|ln v|·δ`` of the value, so the tolerance grows with ``|ln v|``, at most
    745× near underflow or overflow (``2.1e-173 ^ sin(x1)`` differs by 4e-14 relative).
    """
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    big = max(abs(a), abs(b))
    if abs(a - b) < TINY:
        return True
    return abs(a - b) <= rel * max(1.0, abs(math.log(big))) * big


# ---------------------------------------------------------------- random expression trees
def _num(c: float) -> tuple[str, str]:
    text = repr(c)
    return (f"({text})", f"({text})") if c < 0 or text.startswith("-") else (text, text)


LEAVES = st.one_of(
    st.sampled_from(["x1", "x2", "x3", "z", "t", "u"]).map(lambda v: (v, v)),
    st.floats(-50, 50, allow_nan=False).map(_num),
    st.sampled_from([0.0, 1.0, 2.0, 0.5, 3.0, 1e-3]).map(_num),
)


def _bin(parts):
    (a, pa), op, (b, pb) = parts
    ours = f"({a} {op} {b})"
    if op == "/":
        return ours, f"p_div({pa}, {pb})"
    if op == "^":
        return ours, f"p_pow({pa}, {pb})"
    return ours, f"({pa} {op} {pb})"


def _call(parts):
    name, (a, pa) = parts
    return f"{name}({a})", f"{name}({pa})"


def _call2(parts):
    name, (a, pa), (b, pb) = parts
    return f"{name}({a}, {b})", f"{name}({pa}, {pb})"


EXPRS = st.recursive(
    LEAVES,
    lambda kids: st.one_of(
        st.tuples(kids, st.sampled_from(["+", "-", "*", "/", "^"]), kids).map(_bin),
        st.tuples(
            st.sampled_from(["sin", "cos", "tan", "exp", "log", "sqrt", "abs", "tanh", "sign"]),
            kids,
        ).map(_call),
        st.tuples(st.sampled_from(["min", "max"]), kids, kids).map(_call2),
        kids.map(lambda k: (f"(-{k[0]})", f"(-{k[1]})")),
    ),
    max_leaves=14,
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(expr=EXPRS, seed=st.integers(0, 2**32 - 1))
def test_evaluator_matches_python_math(expr, seed):
    ours, py = expr
    rng = np.random.default_rng(seed)
    m = 16
    x = rng.uniform(-3, 3, (m, 3))
    z, u = rng.uniform(-3, 3, m), rng.uniform(-3, 3, m)
    t = rng.uniform(0, 10, m)
    got = evaluate(ours, x=x, z=z, t=t, u=u)
    fn = eval(f"lambda x1, x2, x3, z, t, u: {py}", dict(NS))  # noqa: S307 - test oracle
    for i in range(m):
        want = float(fn(x[i, 0], x[i, 1], x[i, 2], z[i], t[i], u[i]))
        assert close(got[i], want), (ours, i, got[i], want)


def test_power_of_a_tiny_base_within_its_conditioning():
    # The case hypothesis once found: the core's sin and libm's differ by an ulp, which
    # a^b = exp(b ln a) turns into |ln v| ulps of the result (4e-14 relative here).
    x = np.random.default_rng(0).uniform(-3, 3, (2000, 1))
    got = evaluate("(2.1e-173) ^ sin(x1)", x=x)
    want = [math.pow(2.1e-173, math.sin(v)) for v in x[:, 0]]
    assert all(close(g, w) for g, w in zip(got, want, strict=True))
    assert close(1e-300 * 0.5, 0.0) and not close(1e-10, 2e-10)


@pytest.mark.parametrize(
    ("src", "want"),
    [
        ("1/(x1 - x1)", INF),
        ("-1/(x1 - x1)", -INF),
        ("0/(x1 - x1)", NAN),
        ("log(x1 - x1)", -INF),
        ("log(-1)", NAN),
        ("sqrt(-1 - x1^2)", NAN),
        ("exp(1000)", INF),
        ("min(log(-1), 1)", NAN),
        ("max(1, log(-1))", NAN),
        ("sign(0)", 0.0),
        ("sign(log(-1))", NAN),
        ("0*(1/(x1 - x1))", NAN),
        ("tanh(1/(x1 - x1))", 1.0),
        ("(-8)^(1/3)", NAN),
        ("10^400", INF),
    ],
)
def test_ieee_edge_cases(src, want):
    got = float(evaluate(src, x=[[0.7, 0.1]])[0])
    assert close(got, want), (src, got)


def test_x_index_beyond_n_and_syntax_errors_carry_position():
    with pytest.raises(E.ConfigError, match=r"x3 is beyond the plant order n = 2 .* column 8"):
        evaluate("x1 + 2*x3", x=[[0.0, 0.0]])
    with pytest.raises(E.ConfigError, match=r"unknown variable \"y\" .*column 6"):
        evaluate("x1 + y", x=[[0.0]])
    with pytest.raises(E.ConfigError, match="column 4"):
        evaluate("1 +* 2")
    with pytest.raises(E.ConfigError, match="cannot be used in the drive"):
        evaluate("x1*u", x=[[0.0]], context="drive")
    assert rate("cos(0.5*t)") == "-(sin(0.5*t)*0.5)"


def _sc(case, t_end):
    return f.paper_scenario(case, t_end=t_end)


@pytest.mark.parametrize("case", [1, 2])
@pytest.mark.parametrize("gain", [None, "fuzzy"])
def test_paper_nonlinearities_as_expressions_give_the_same_cost(case, gain):
    base = _sc(case, 2.0)
    plant = dataclasses.replace(base.plant, nonlinearity=PAPER1 if case == 1 else PAPER2)
    if case == 2:
        plant = dataclasses.replace(
            plant, unmodeled=dataclasses.replace(plant.unmodeled, drive="x1*sin(0.2*t) + x2")
        )
    sc = dataclasses.replace(base, plant=plant)
    g = None if gain is None else f.PAPER_REFERENCE_PARAMS
    a, b = f.simulate(base, g), f.simulate(sc, g)
    assert not a.diverged and not b.diverged
    assert b.cost == pytest.approx(a.cost, rel=1e-12)
    np.testing.assert_allclose(b.y, a.y, rtol=1e-10, atol=1e-12)


def test_expression_using_u_and_z():
    # f = -0.3 u: a 30 % loss of actuator effectiveness, the same plant as a gain channel.
    base = _sc(1, 0.5)
    ident = dataclasses.replace(
        base.plant, input_channel=f.InputChannel(kind="identity"), nonlinearity="zero"
    )
    lossy = dataclasses.replace(ident, nonlinearity="-0.3*u")
    gain = dataclasses.replace(ident, input_channel=f.InputChannel(kind="gain", gain=0.7))
    a = f.simulate(dataclasses.replace(base, plant=lossy))
    b = f.simulate(dataclasses.replace(base, plant=gain))
    assert a.cost == pytest.approx(b.cost, rel=1e-12)
    with pytest.raises(E.ConfigError, match="plant.unmodeled"):
        dataclasses.replace(base, plant=dataclasses.replace(base.plant, nonlinearity="z^2"))


@pytest.mark.parametrize("src", ["1/(x1 - x1)", "sqrt(-1 - x1^2)", "log(x1)", "exp(1e3*x2)"])
def test_non_finite_nonlinearity_is_a_divergence_not_a_crash(src):
    sc = _sc(1, 0.5)
    bad = dataclasses.replace(sc, plant=dataclasses.replace(sc.plant, nonlinearity=src))
    res = f.simulate(bad)
    assert res.diverged and res.t_diverged is not None and res.t_diverged <= 0.5
    assert math.isfinite(res.cost) and res.cost >= 1e12
    costs = f.cost_batch(bad, np.tile(f.PAPER_REFERENCE_PARAMS, (2, 1)))
    assert np.all(costs >= 1e12)


def test_expression_errors_in_a_scenario_name_the_field():
    sc = _sc(1, 0.5)
    with pytest.raises(E.ConfigError, match=r"plant\.nonlinearity: .*x3 is beyond") as info:
        dataclasses.replace(sc, plant=dataclasses.replace(sc.plant, nonlinearity="x3"))
    assert info.value.field == "plant.nonlinearity"
    sc2 = _sc(2, 0.5)
    um = dataclasses.replace(sc2.plant.unmodeled, drive="x1 * (t")
    with pytest.raises(E.ConfigError, match="never closed") as info:
        dataclasses.replace(sc2, plant=dataclasses.replace(sc2.plant, unmodeled=um))
    assert info.value.field == "plant.unmodeled.drive"
    with pytest.raises(E.ConfigError) as info:
        dataclasses.replace(sc, reference=f.Reference(kind="expr", expr="cos(x1)"))
    assert info.value.field == "reference.expr"
