"""Random expressions — well formed, garbage, long chains, deep nesting, huge products —
through the public compiler: each compiles and evaluates, or raises a FuzzyL1Error."""

from __future__ import annotations

import pytest
from harness import check
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import OUTCOMES

ATOMS = ["x1", "x2", "x3", "z", "t", "u", "pi", "1", "0", "2.5", "1e308", "1e-320", ".5"]
FUNCS = ["sin", "cos", "tan", "exp", "log", "sqrt", "abs", "tanh", "sign"]
BINOPS = ["+", "-", "*", "/", "^", "**"]
GARBAGE = list("+-*/^(),.eE $#@[]{}") + ["x0", "x9", "x01", "foo", "min", "max(", "1..2", "é"]
CONTEXTS = ["plant", "drive", "reference"]


def tree(depth: int):
    leaf = st.sampled_from(ATOMS)
    if depth == 0:
        return leaf
    sub = tree(depth - 1)
    return st.one_of(
        leaf,
        st.builds(lambda a, op, b: f"({a}{op}{b})", sub, st.sampled_from(BINOPS), sub),
        st.builds(lambda f, a: f"{f}({a})", st.sampled_from(FUNCS), sub),
        st.builds(lambda a: f"-{a}", sub),
        st.builds(lambda f, a, b: f"{f}({a}, {b})", st.sampled_from(["min", "max"]), sub, sub),
    )


def chain(max_len: int):
    """`a op a op …`: flat, nested, prefixed or product-of-functions chains."""
    return st.builds(
        lambda kind, atom, op, n: {
            "flat": f"{atom}{op}" * n + atom,
            "parens": "(" * n + atom + ")" * n,
            "signs": "-" * n + atom,
            "power": f"{atom}^" * n + "1",
            "product": "sin(t)*" * n + "t",
            "calls": "sin(" * n + atom + ")" * n,
        }[kind],
        st.sampled_from(["flat", "parens", "signs", "power", "product", "calls"]),
        st.sampled_from(["x1", "t", "2"]),
        st.sampled_from(BINOPS),
        st.integers(0, max_len),
    )


garbage = st.lists(st.sampled_from(ATOMS + FUNCS + BINOPS + GARBAGE), max_size=40).map("".join)


def expressions(max_len: int):
    return st.one_of(tree(4), chain(max_len), garbage, st.text(max_size=60))


def run(worker, src: str, context: str) -> None:
    OUTCOMES[check(worker, {"family": "expr", "src": src, "context": context})] += 1


@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck))
@given(src=expressions(3000), context=st.sampled_from(CONTEXTS))
def test_expressions_small(worker, src, context):
    run(worker, src, context)


@pytest.mark.fuzz
@settings(max_examples=20_000, deadline=None, suppress_health_check=list(HealthCheck))
@given(src=expressions(150_000), context=st.sampled_from(CONTEXTS))
def test_expressions_large(worker, src, context):
    run(worker, src, context)
