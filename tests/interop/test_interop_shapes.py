"""Every membership shape of the engine against independent implementations:
scikit-fuzzy's ``*mf`` functions and pyfuzzylite's terms, evaluated through the compiled
core; and the norms the file formats name against pyfuzzylite's (the engine's use of
them is checked against closed forms in rust/fuzzy/tests/logic.rs)."""

from __future__ import annotations

import numpy as np
import pytest
from _interop_systems import SHAPES, random_params

from fuzzy_l1 import FuzzyVariable, Term, _core
from fuzzy_l1._interop.fll import _KIND_TO_CLASS

skf = pytest.importorskip("skfuzzy")
fl = pytest.importorskip("fuzzylite")


def _membership(kind: str, params, xs: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """mu(x) as the engine computes it, read back from a compiled system."""
    var = FuzzyVariable("x", (lo, hi), (Term("t", kind, tuple(params)),))
    return np.array([_strength_via_sum(var, float(x)) for x in xs])


def _strength_via_sum(var: FuzzyVariable, x: float) -> float:
    """The firing strength s = mu(x) of a rule on the term, from the exact centroid of
    s * ramp + 1 * flat on [0, 1] (product implication, unbounded sum), which is
    (s/3 + 1/2) / (s/2 + 1), solved for s."""
    inp = var.to_core()
    inp["terms"] = [*inp["terms"], ("all", "constant", [1.0])]
    out = {
        "name": "y",
        "universe": [0.0, 1.0],
        "terms": [("ramp", "triangle", [0.0, 1.0, 1.0]), ("flat", "constant", [1.0])],
    }
    sys = _core.FuzzySystem(
        [inp],
        out,
        [([0], 0, 1.0), ([1], 1, 1.0)],
        implication="product",
        aggregation="unbounded_sum",
    )
    c = sys.evaluate([x])
    return (c - 0.5) / (1.0 / 3.0 - c / 2.0)


SKF = {
    "triangle": lambda x, p: skf.trimf(x, list(p)),
    "trapezoid": lambda x, p: skf.trapmf(x, list(p)),
    "gaussian": lambda x, p: skf.gaussmf(x, p[0], p[1]),
    "gauss2mf": lambda x, p: skf.gauss2mf(x, p[1], p[0], p[3], p[2]),
    "gbellmf": lambda x, p: skf.gbellmf(x, p[0], p[1], p[2]),
    "sigmf": lambda x, p: skf.sigmf(x, p[1], p[0]),
    "psigmf": lambda x, p: skf.psigmf(x, p[1], p[0], p[3], p[2]),
    "smf": lambda x, p: skf.smf(x, p[0], p[1]),
    "zmf": lambda x, p: skf.zmf(x, p[0], p[1]),
    "pimf": lambda x, p: skf.pimf(x, *p),
}


def _fuzzylite(kind: str, p, xs):
    cls, order = _KIND_TO_CLASS[kind]
    fll = [0.0] * len(order)
    for desc_i, fll_i in enumerate(order):
        fll[fll_i] = p[desc_i]
    term = getattr(fl, cls)("t", *fll)
    return np.array([float(term.membership(float(x))) for x in xs])


@pytest.mark.parametrize("kind", SHAPES)
def test_shape_matches_fuzzylite_and_scikit_fuzzy(kind):
    rng = np.random.default_rng(7)
    lo, hi = -1.0, 2.0
    for _ in range(5):
        p = random_params(rng, kind, lo, hi, octave=True)
        xs = np.linspace(lo, hi, 41)
        ours = _membership(kind, p, xs, lo, hi)
        theirs = _fuzzylite(kind, p, xs)
        np.testing.assert_allclose(ours, theirs, atol=1e-9, err_msg=f"{kind} {p}")
        if kind in SKF:
            np.testing.assert_allclose(ours, SKF[kind](xs, p), atol=1e-9, err_msg=kind)


def test_dsigmf_is_the_absolute_difference():
    # scikit-fuzzy and Octave clip the difference at 0; MATLAB and fuzzylite take |f1-f2|.
    p = (8.0, 0.0, 3.0, 1.0)
    xs = np.linspace(-1, 2, 31)
    sig = lambda x, a, c: 1 / (1 + np.exp(-a * (x - c)))  # noqa: E731
    want = np.abs(sig(xs, 8.0, 0.0) - sig(xs, 3.0, 1.0))
    np.testing.assert_allclose(_membership("dsigmf", p, xs, -1, 2), want, atol=1e-9)


def test_norms_match_fuzzylite():
    rng = np.random.default_rng(3)
    a, b = rng.random(50), rng.random(50)
    pairs = (
        (np.minimum, fl.Minimum()),
        (lambda u, v: u * v, fl.AlgebraicProduct()),
        (np.maximum, fl.Maximum()),
        (lambda u, v: u + v - u * v, fl.AlgebraicSum()),
        (lambda u, v: u + v, fl.UnboundedSum()),
    )
    for ours, theirs in pairs:
        got = np.array(
            [float(theirs.compute(float(u), float(v))) for u, v in zip(a, b, strict=True)]
        )
        np.testing.assert_allclose(ours(a, b), got, atol=1e-15)
