"""fuzzy_l1.FuzzyGain: Python API, properties (hypothesis) and errors.

Hand-computed values for the other operators use a two-input system whose three output
triangles (base 2, peaks 1, 5, 9) do not overlap, so each clipped / scaled term's area and
centroid are elementary: min-clipped at level a the area is a(2 - a), scaled it is a.
"""

from __future__ import annotations

import math
import pickle

import _fuzzy_reference as ref
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fuzzy_l1 as f
from fuzzy_l1 import FuzzyGain, FuzzyRule, FuzzyVariable, Term
from fuzzy_l1.errors import FuzzyL1Error, NonFiniteError, OutOfRangeError, ShapeError

BOUNDS = np.asarray(f.PAPER_BOUNDS)
NAMES = f.PAPER_PARAM_NAMES


def var(name, universe, terms) -> FuzzyVariable:
    return FuzzyVariable(name, universe, tuple(Term(lab, kind, p) for lab, kind, p in terms))


def shoulders(name="x"):
    return var(name, (0.0, 1.0), [("N", "triangle", (0, 0, 1)), ("P", "triangle", (0, 1, 1))])


def small_system(**ops) -> FuzzyGain:
    """Rules (a, b) -> out: (N, N) L, (P, N) M, (N, P) M, (P, P) H (table rows are b)."""
    out = var(
        "y",
        (0.0, 10.0),
        [("L", "triangle", (0, 1, 2)), ("M", "triangle", (4, 5, 6)), ("H", "triangle", (8, 9, 10))],
    )
    return FuzzyGain([shoulders("a"), shoulders("b")], out, [["L", "M"], ["M", "H"]], **ops)


def raises_config(fn, field_part: str, *, exc=FuzzyL1Error, msg_part: str | None = None):
    """``fn()`` raises a FuzzyL1Error that is a ValueError, whose ``.field`` contains
    ``field_part`` and whose message contains ``msg_part`` (default: ``field_part``;
    errors raised by the Rust core start with the field, a few Python-side ones word it
    differently)."""
    with pytest.raises(exc) as info:
        fn()
    err = info.value
    assert isinstance(err, FuzzyL1Error) and isinstance(err, ValueError)
    assert err.field is not None and field_part in err.field, (err.field, str(err))
    assert (field_part if msg_part is None else msg_part) in str(err), str(err)
    return err


params_st = st.tuples(*(st.floats(float(lo), float(hi)) for lo, hi in BOUNDS)).map(np.array)
unit = st.floats(0.0, 1.0)
anywhere = st.floats(-5.0, 5.0) | st.sampled_from([-math.inf, math.inf])


def valid_params(p) -> bool:
    """Inside the box every paper triangle is ordered, but VL = [VL_l, VL_c, VL_c]
    degenerates where VL_l's upper bound meets VL_c's lower one (both 8): at
    VL_l == VL_c it is rejected, at a 1-ulp width the engine answers None (see the two
    xfail tests at the end). Properties are checked away from that corner."""
    return p[0] - p[1] > 1e-9


# ------------------------------------------------------------------ paper FLC basics


def test_paper_structure():
    g = FuzzyGain.paper(f.PAPER_REFERENCE_PARAMS)
    assert [v.name for v in g.inputs] == ["e", "de"]
    assert all(v.universe == (0.0, 1.0) for v in g.inputs)
    assert g.output.name == "k" and g.output.universe == (0.0, 12.0)
    assert g.output.labels == ref.LABELS and g.inputs[0].labels == ref.LABELS
    assert {r.antecedents: r.consequent for r in g.rules} == ref.RULES
    assert g.output_mfs.shape == (5, 3)
    np.testing.assert_array_equal(g.output_mfs, f.paper_output_mfs(f.PAPER_REFERENCE_PARAMS))
    np.testing.assert_array_equal(
        g.output_mfs,
        [[0, 0, 0.9], [0, 1, 2.25], [0.9, 2.75, 6], [2.25, 4.5, 8], [6, 10, 10]],
    )
    np.testing.assert_array_equal(FuzzyGain.paper().output_mfs, g.output_mfs)
    assert f.PAPER_BOUNDS.shape == (9, 2) and len(NAMES) == 9
    np.testing.assert_array_equal(f.PAPER_REFERENCE_PARAMS, [10, 6, 2.25, 4.5, 8, 0.9, 2.75, 0, 1])


def test_shoulders_are_one_at_the_edges():
    """Only Z×Z fires at (0, 0): the centroid of the whole Z = [0, 0, S_l] is S_l / 3.
    (1, 0): only VL×Z -> L fires, giving L's centroid. (1, 1): VL's, with its vertical
    right edge at VL_c."""
    rng = np.random.default_rng(3)
    for p in [f.PAPER_REFERENCE_PARAMS, *ref.random_params(rng, BOUNDS, 10)]:
        g = FuzzyGain.paper(p)
        z, _, _, lo, vl = ref.output_mfs(p)
        assert g.evaluate(0.0, 0.0) == pytest.approx(p[5] / 3, rel=1e-13)
        assert g.evaluate(1.0, 0.0) == pytest.approx(lo.sum() / 3, rel=1e-13)
        assert g.evaluate(0.0, 1.0) == pytest.approx(lo.sum() / 3, rel=1e-13)
        assert g.evaluate(1.0, 1.0) == pytest.approx((vl[0] + 2 * vl[1]) / 3, rel=1e-13)
    assert FuzzyGain.paper().evaluate(0.0, 0.0) == pytest.approx(0.3, rel=1e-14)
    assert FuzzyGain.paper().evaluate(1.0, 0.0) == pytest.approx(14.75 / 3, rel=1e-14)


def test_evaluate_many_matches_evaluate_and_surface():
    g = FuzzyGain.paper()
    rng = np.random.default_rng(7)
    pts = np.vstack([rng.random((300, 2)), [[0, 0], [1, 1], [0.08, 0.5], [-1, 2]]])
    many = g.evaluate_many(pts)
    assert many.shape == (len(pts),) and many.dtype == np.float64
    for (a, b), v in zip(pts, many, strict=True):
        assert g.evaluate(a, b) == v  # same engine, bit for bit
    assert g.evaluate_many(np.zeros((0, 2))).shape == (0,)
    assert g.evaluate_many([0.0, 0.0]).tolist() == [g.evaluate(0.0, 0.0)]  # one row

    x0, x1, k = g.surface(7)
    assert x0.shape == x1.shape == k.shape == (7, 7)
    np.testing.assert_array_equal(x0[0], np.linspace(0, 1, 7))  # 'xy': e along columns
    np.testing.assert_array_equal(x1[:, 0], np.linspace(0, 1, 7))  # de along rows
    for i in range(7):
        for j in range(7):
            assert k[i, j] == g.evaluate(x0[i, j], x1[i, j])
    assert [a.shape for a in g.surface(2)] == [(2, 2)] * 3


def test_nan_input_and_no_rule_fired():
    g = FuzzyGain.paper()
    # A NaN input can mean nothing: refused, not answered with "no rule fired".
    with pytest.raises(f.errors.NonFiniteError):
        g.evaluate(math.nan, 0.5)
    with pytest.raises(f.errors.NonFiniteError):
        g.evaluate_many([[math.nan, 0.5], [0.5, 0.5]])
    # A system with a gap: nothing fires at x = 0.5.
    gap = FuzzyGain(
        [var("x", (0, 1), [("A", "triangle", (0, 0, 0.5)), ("B", "triangle", (0.5, 1, 1))])],
        var("y", (0, 1), [("U", "triangle", (0, 0.5, 1))]),
        [FuzzyRule(("A",), "U"), FuzzyRule(("B",), "U")],
    )
    assert gap.evaluate(0.5) is None
    out = gap.evaluate_many([[0.5], [0.25]])
    assert np.isnan(out[0]) and out[1] == pytest.approx(0.5)


def test_pickle_round_trip():
    rng = np.random.default_rng(11)
    pts = rng.random((400, 2))
    for p in [f.PAPER_REFERENCE_PARAMS, *ref.random_params(rng, BOUNDS, 3)]:
        g = FuzzyGain.paper(p)
        h = pickle.loads(pickle.dumps(g))
        assert isinstance(h, FuzzyGain) and h is not g
        np.testing.assert_array_equal(h.params, g.params)
        assert h.evaluate_many(pts).tobytes() == g.evaluate_many(pts).tobytes()
        assert repr(h) == repr(g)
    g = small_system(and_op="product", defuzzifier="bisector")
    h = pickle.loads(pickle.dumps(g))
    assert h.operators == g.operators
    assert h.evaluate_many(pts).tobytes() == g.evaluate_many(pts).tobytes()


# --------------------------------------------------------------------- operators


# Inputs a = 0.25, b = 0.5: N(a) = .75, P(a) = .25, N(b) = P(b) = .5.
# min AND: (N,N) .5 -> L, (P,N) .25 -> M, (N,P) .5 -> M, (P,P) .25 -> H.
@pytest.mark.parametrize(
    ("ops", "want"),
    [
        # levels L .5, M .5, H .25; areas .75, .75, .4375.
        ({}, (0.75 * 1 + 0.75 * 5 + 0.4375 * 9) / 1.9375),
        # half area .96875: L .75, M's ramp [4, 4.5] .125, then .09375 at height .5.
        ({"defuzzifier": "bisector"}, 4.6875),
        # maximum .5 on the plateaus [.5, 1.5] and [4.5, 5.5].
        ({"defuzzifier": "mom"}, 3.0),
        # sum of strengths per consequent: L .5, M .75, H .25; peaks 1, 5, 9.
        ({"defuzzifier": "weighted_average"}, (0.5 * 1 + 0.75 * 5 + 0.25 * 9) / 1.5),
        # scaled terms: areas .5, .5, .25.
        ({"implication": "product"}, (0.5 * 1 + 0.5 * 5 + 0.25 * 9) / 1.25),
        # half area .625 = L .5 + .25 u^2 on M's scaled ramp: u = sqrt(.5).
        ({"implication": "product", "defuzzifier": "bisector"}, 4 + math.sqrt(0.5)),
        ({"implication": "product", "defuzzifier": "mom"}, 3.0),
        # product AND: levels .375, .375, .125; areas .609375, .609375, .234375.
        ({"and_op": "product"}, (0.609375 * 6 + 0.234375 * 9) / 1.453125),
        # half .7265625: L .609375, ramp .0703125, then .046875 at height .375.
        ({"and_op": "product", "defuzzifier": "bisector"}, 4.5),
        # bounded sum of strengths: M = min(1, .5 + .25) = .75, area .9375.
        ({"aggregation": "bounded_sum"}, (0.75 * 1 + 0.9375 * 5 + 0.4375 * 9) / 2.125),
        ({"aggregation": "sum"}, (0.75 * 1 + 0.9375 * 5 + 0.4375 * 9) / 2.125),
    ],
)
def test_operators_by_hand(ops, want):
    assert small_system(**ops).evaluate(0.25, 0.5) == pytest.approx(want, rel=1e-13, abs=1e-13)


def test_pointwise_bounded_sum_by_hand():
    """Overlapping A = [0, 1, 2] at strength 1 and B = [1, 2, 3] at .5 (rule weight):
    max gives centroid 17/12, the pointwise bounded sum (which is 1 on [1, 1.5]) 10/7."""
    everywhere = var("x", (0, 1), [("all", "trapezoid", (0, 0, 1, 1))])
    out = var("y", (0, 3), [("A", "triangle", (0, 1, 2)), ("B", "triangle", (1, 2, 3))])
    rules = [FuzzyRule(("all",), "A", 1.0), FuzzyRule(("all",), "B", 0.5)]
    assert FuzzyGain([everywhere], out, rules).evaluate(0.3) == pytest.approx(17 / 12, rel=1e-13)
    bsum = FuzzyGain([everywhere], out, rules, aggregation="bounded_sum")
    assert bsum.evaluate(0.3) == pytest.approx(10 / 7, rel=1e-13)


@pytest.mark.parametrize(
    ("ops", "mode"),
    [
        ({"defuzzifier": "bisector"}, "bisector"),
        ({"defuzzifier": "mom"}, "mom"),
        ({"defuzzifier": "centroid"}, "centroid"),
        ({"implication": "product", "defuzzifier": "bisector"}, "bisector"),
        ({"implication": "product", "defuzzifier": "mom"}, "mom"),
        ({"and_op": "product", "defuzzifier": "bisector"}, "bisector"),
    ],
)
def test_operators_vs_skfuzzy_defuzz(ops, mode):
    """The same small system built from skfuzzy pieces on a 10 001-point universe."""
    skfuzzy = pytest.importorskip("skfuzzy")
    y = np.linspace(0.0, 10.0, 10_001)
    terms = [skfuzzy.trimf(y, abc) for abc in [(0, 1, 2), (4, 5, 6), (8, 9, 10)]]
    rng = np.random.default_rng(5)
    g = small_system(**ops)
    for a, b in [(0.25, 0.5), *rng.random((15, 2))]:
        na, pa = (
            skfuzzy.trimf(np.array([a]), (0, 0, 1))[0],
            skfuzzy.trimf(np.array([a]), (0, 1, 1))[0],
        )
        nb, pb = (
            skfuzzy.trimf(np.array([b]), (0, 0, 1))[0],
            skfuzzy.trimf(np.array([b]), (0, 1, 1))[0],
        )
        conj = np.fmin if ops.get("and_op", "min") == "min" else np.multiply
        lv = [conj(na, nb), max(conj(pa, nb), conj(na, pb)), conj(pa, pb)]
        if ops.get("implication", "min") == "min":
            implied = [np.fmin(w, t) for w, t in zip(lv, terms, strict=True)]
        else:
            implied = [w * t for w, t in zip(lv, terms, strict=True)]
        agg = np.fmax.reduce(implied)
        # No vertical edges here, so a 0.001 grid errs at O(h^2) (observed <= 1e-6).
        assert g.evaluate(a, b) == pytest.approx(skfuzzy.defuzz(y, agg, mode), abs=1e-5)


def test_weighted_average_ignores_implication_and_aggregation():
    base = small_system(defuzzifier="weighted_average")
    other = small_system(
        defuzzifier="weighted_average", implication="product", aggregation="bounded_sum"
    )
    pts = np.random.default_rng(2).random((50, 2))
    np.testing.assert_allclose(base.evaluate_many(pts), other.evaluate_many(pts), rtol=1e-15)


# ---------------------------------------------------------------------- properties


@settings(max_examples=200, deadline=None)
@given(params_st, anywhere, anywhere)
def test_output_in_universe_and_span_of_fired_terms(p, e, de):
    assume(valid_params(p))
    g = FuzzyGain.paper(p)
    k = g.evaluate(e, de)
    assert k is not None
    assert 0.0 <= k <= 12.0
    ce, cde = min(max(e, 0.0), 1.0), min(max(de, 0.0), 1.0)
    assert k == g.evaluate(ce, cde)  # inputs are clamped to the universe
    mfs = ref.output_mfs(p)
    fired = ref.clip_levels(np.array([ce]), np.array([cde]))[0] > 0
    lo, hi = mfs[fired, 0].min(), mfs[fired, 2].max()
    # The aggregate lives on the union of the fired terms' supports.
    assert lo - 1e-12 <= k <= hi + 1e-12


@settings(max_examples=150, deadline=None)
@given(params_st, unit, unit)
def test_rule_table_symmetry(p, e, de):
    """Table 1 is symmetric in (e, Δe) and both inputs share their terms."""
    assume(valid_params(p))
    g = FuzzyGain.paper(p)
    assert g.evaluate(e, de) == g.evaluate(de, e)


@settings(max_examples=60, deadline=None)
@given(params_st, unit, unit)
def test_matches_quad_property(p, e, de):
    assume(valid_params(p))
    lv = ref.clip_levels(np.array([e]), np.array([de]))[0]
    c, _, _ = ref.quad_centroid(lv, ref.output_mfs(p))
    assert FuzzyGain.paper(p).evaluate(e, de) == pytest.approx(c, rel=1e-9, abs=0)


def _term_centroids(p) -> dict:
    return {lab: float(np.sum(m)) / 3 for lab, m in zip(ref.LABELS, ref.output_mfs(p), strict=True)}


@settings(max_examples=100, deadline=None)
@given(params_st)
def test_peak_grid_single_rule_and_monotone(p):
    """At the 5 × 5 grid of input term peaks exactly one rule fires, fully, so the output
    is the centroid (l + c + h) / 3 of that rule's consequent (VL included: its
    vertical edge changes nothing). The table is monotone along rows and columns, so
    the grid is monotone whenever the term centroids are in term order — which the box
    does not guarantee (S's centroid can exceed L's: S_c, VL_l high, L_l, L_c, L_h low)."""
    assume(valid_params(p))
    g = FuzzyGain.paper(p)
    peaks = np.array(ref.INPUT_PEAKS)
    cent = _term_centroids(p)
    grid = np.empty((5, 5))
    for i, de in enumerate(peaks):
        for j, e in enumerate(peaks):
            lv = ref.clip_levels(np.array([e]), np.array([de]))[0]
            assert sorted(lv.tolist())[-2:] == [0.0, 1.0]  # one consequent, level 1
            grid[i, j] = g.evaluate(e, de)
            want = cent[ref.RULES[(ref.LABELS[j], ref.LABELS[i])]]
            assert grid[i, j] == pytest.approx(want, rel=1e-12)
    values = [cent[lab] for lab in ref.LABELS]
    if all(a <= b for a, b in zip(values, values[1:], strict=False)):
        assert np.all(np.diff(grid, axis=0) >= -1e-12)
        assert np.all(np.diff(grid, axis=1) >= -1e-12)


def test_peak_grid_monotone_for_hand_picked_and_not_in_between():
    g = FuzzyGain.paper()
    peaks = np.array(ref.INPUT_PEAKS)
    e, de = np.meshgrid(peaks, peaks)
    grid = g.evaluate_many(np.column_stack([e.ravel(), de.ravel()])).reshape(5, 5)
    assert np.all(np.diff(grid, axis=0) >= 0)
    assert np.all(np.diff(grid, axis=1) >= 0)
    # The engine author's note: between the peaks the min–max surface is not monotone;
    # at e = 0.875 the output dips as de crosses the VS/S crossover.
    de_line = np.linspace(0.08, 0.25, 401)
    k = g.evaluate_many(np.column_stack([np.full_like(de_line, 0.875), de_line]))
    assert np.min(np.diff(k)) < 0


def test_box_allows_non_monotone_peak_grid():
    """A box point whose S centroid exceeds L's: the peak grid then decreases where the
    table steps from S to L (documents why the property above is conditional)."""
    p = np.array([10.0, 8.0, 1.5, 3.0, 6.0, 1.5, 4.0, 0.0, 1.0])
    cent = _term_centroids(p)
    assert cent["S"] > cent["L"]
    g = FuzzyGain.paper(p)
    assert g.evaluate(0.25, 0.0) == pytest.approx(cent["VS"])  # S x Z -> VS
    assert g.evaluate(0.5, 0.0) == pytest.approx(cent["S"])  # L x Z -> S
    assert g.evaluate(1.0, 0.0) == pytest.approx(cent["L"])  # VL x Z -> L
    assert g.evaluate(1.0, 0.0) < g.evaluate(0.5, 0.0)


def test_monotone_everywhere_small_system():
    """One input with two shoulders mapped to output shoulders at the low and high end:
    strictly increasing over a fine grid, with the end values of the full shoulders."""
    x = var("x", (0, 1), [("low", "triangle", (0, 0, 1)), ("high", "triangle", (0, 1, 1))])
    y = var("y", (0, 10), [("low", "triangle", (0, 0, 10)), ("high", "triangle", (0, 10, 10))])
    g = FuzzyGain([x], y, [FuzzyRule(("low",), "low"), FuzzyRule(("high",), "high")])
    grid = np.linspace(0, 1, 4001)
    k = g.evaluate_many(grid[:, None])
    assert np.all(np.diff(k) > 0)
    assert k[0] == pytest.approx(10 / 3) and k[-1] == pytest.approx(20 / 3)
    assert k[2000] == pytest.approx(5.0)  # symmetric at x = 1/2


# --------------------------------------------------------------------------- errors


def test_invalid_membership_functions():
    out = var("y", (0, 10), [("L", "triangle", (0, 2, 4))])

    def build(kind, params, where="input"):
        bad = var("x", (0, 1), [("bad", kind, params)])
        if where == "input":
            return FuzzyGain([bad], out, [FuzzyRule(("bad",), "L")])
        ybad = var("y", (0, 10), [("L", kind, params)])
        return FuzzyGain([shoulders()], ybad, [FuzzyRule(("N",), "L")])

    for where, prefix in [("input", "fuzzy.inputs[0].bad"), ("output", "fuzzy.output.L")]:
        raises_config(lambda w=where: build("triangle", (0.5, 0.2, 1), w), prefix)  # c < l
        raises_config(lambda w=where: build("triangle", (0, 0.8, 0.6), w), prefix)  # h < c
        raises_config(lambda w=where: build("triangle", (0.5, 0.5, 0.5), w), prefix)  # l == h
        raises_config(lambda w=where: build("trapezoid", (0, 0.5, 0.4, 1), w), prefix)
        raises_config(lambda w=where: build("trapezoid", (0.3, 0.3, 0.3, 0.3), w), prefix)
        err = raises_config(lambda w=where: build("gaussian", (0.5, 0.0), w), prefix)
        assert isinstance(err, OutOfRangeError)
        for i, bad in enumerate([(math.nan, 0.5, 1), (0, math.inf, 1), (0, 0.5, -math.inf)]):
            err = raises_config(lambda b=bad, w=where: build("triangle", b, w), f"{prefix}[{i}]")
            assert isinstance(err, NonFiniteError)


def test_invalid_universes_and_terms():
    rules = [FuzzyRule(("N",), "L")]
    out = var("y", (0, 10), [("L", "triangle", (0, 2, 4))])
    for uni in [(1.0, 1.0), (1.0, 0.0)]:
        bad = var("x", uni, [("N", "triangle", (0, 0, 1))])
        raises_config(lambda b=bad: FuzzyGain([b], out, rules), "fuzzy.inputs[0].universe")
        badout = var("y", uni, [("L", "triangle", (0, 2, 4))])
        raises_config(lambda b=badout: FuzzyGain([shoulders()], b, rules), "fuzzy.output.universe")
    nan_uni = var("x", (0.0, math.nan), [("N", "triangle", (0, 0, 1))])
    err = raises_config(lambda: FuzzyGain([nan_uni], out, rules), "fuzzy.inputs[0].universe")
    assert isinstance(err, NonFiniteError)
    three = var("x", (0, 1, 2), [("N", "triangle", (0, 0, 1))])
    raises_config(lambda: FuzzyGain([three], out, rules), "fuzzy.inputs[0].universe")
    empty = var("x", (0, 1), [])
    raises_config(lambda: FuzzyGain([empty], out, [FuzzyRule((None,), "L")]), "terms")
    dup = var("x", (0, 1), [("N", "triangle", (0, 0, 1)), ("N", "triangle", (0, 1, 1))])
    raises_config(lambda: FuzzyGain([dup], out, rules), "fuzzy.inputs[0].N")
    # Term-level checks happen in Term itself.
    raises_config(lambda: Term("t", "bell", (1, 2, 3)), "fuzzy.t", msg_part="kind 'bell'")
    raises_config(
        lambda: Term("t", "triangle", (1, 2)), "fuzzy.t", exc=ShapeError, msg_part="term 't'"
    )
    raises_config(
        lambda: Term("t", "gaussian", (1, 2, 3)), "fuzzy.t", exc=ShapeError, msg_part="term 't'"
    )


def test_invalid_rules():
    out = var("y", (0, 10), [("L", "triangle", (0, 2, 4)), ("H", "triangle", (6, 8, 10))])
    x = shoulders()
    err = raises_config(lambda: FuzzyGain([x], out, [FuzzyRule(("Q",), "L")]), "fuzzy.rules[0]")
    assert "'Q'" in str(err)
    err = raises_config(
        lambda: FuzzyGain([x], out, [FuzzyRule(("N",), "L"), FuzzyRule(("P",), "Z")]),
        "fuzzy.rules[1]",
    )
    assert "'Z'" in str(err)
    raises_config(
        lambda: FuzzyGain([x], out, [FuzzyRule(("N", "P"), "L")]),
        "fuzzy.rules[0]",
        exc=ShapeError,
    )
    err = raises_config(
        lambda: FuzzyGain([x], out, [FuzzyRule(("N",), "L", 1.5)]), "fuzzy.rules[0].weight"
    )
    assert isinstance(err, OutOfRangeError)
    raises_config(lambda: FuzzyGain([x], out, [["L", "H"]]), "fuzzy.rules")  # table, 1 input
    # Tables for two inputs (rows: inputs[1] terms N, P, Q; columns: inputs[0] terms N, P).
    b3 = var(
        "b",
        (0, 1),
        [("N", "triangle", (0, 0, 1)), ("P", "triangle", (0, 1, 1)), ("Q", "triangle", (0, 1, 1))],
    )
    ok = FuzzyGain([x, b3], out, [["L", "H"], ["L", "H"], ["H", "H"]])
    assert ok.rules[4] == FuzzyRule(("N", "Q"), "H") and len(ok.rules) == 6
    for table in (
        [["L", "H"], ["L", "H"]],  # 2 rows, want 3
        [["L", "H", "L"]] * 3,  # 3 columns, want 2
        [["L", "H"], ["L"], ["H", "H"]],  # ragged
        [],  # empty
    ):
        err = raises_config(
            lambda t=table: FuzzyGain([x, b3], out, t), "fuzzy.rules", exc=ShapeError
        )
        assert "3 x 2" in str(err)
    err = raises_config(
        lambda: FuzzyGain([x, b3], out, [["L", "H"], ["L", "X"], ["H", "H"]]), "fuzzy.rules[3]"
    )
    assert "'X'" in str(err)


@pytest.mark.parametrize("op", ["and_op", "implication", "aggregation", "defuzzifier"])
def test_unknown_operator_names(op):
    err = raises_config(lambda: small_system(**{op: "bogus"}), f"fuzzy.{op}")
    assert "bogus" in str(err)


def test_resolution_too_small():
    err = raises_config(lambda: small_system(resolution=2), "fuzzy.resolution")
    assert isinstance(err, OutOfRangeError)


@pytest.mark.parametrize("i", range(9))
@pytest.mark.parametrize("side", [0, 1])
def test_params_just_outside_the_box(i, side):
    lo, hi = BOUNDS[i]
    p = np.array(f.PAPER_REFERENCE_PARAMS, dtype=float)
    p[i] = np.nextafter(lo, -np.inf) if side == 0 else np.nextafter(hi, np.inf)
    field = f"params[{i}]"
    for fn in (FuzzyGain.paper, f.paper_output_mfs):
        err = raises_config(lambda fn=fn: fn(p), field, exc=OutOfRangeError)
        assert NAMES[i] in err.field and NAMES[i] in str(err)
    # The bound itself is inside.
    p[i] = lo if side == 0 else hi
    if valid_params(p):
        FuzzyGain.paper(p)


def test_params_shape_and_finiteness():
    ref_p = np.asarray(f.PAPER_REFERENCE_PARAMS)
    for bad in (ref_p[:8], np.r_[ref_p, 1.0], ref_p.reshape(3, 3), []):
        raises_config(lambda b=bad: FuzzyGain.paper(b), "params", exc=ShapeError)
    raises_config(lambda: f.paper_output_mfs(ref_p[:8]), "params", exc=ShapeError)
    for i in (0, 4, 8):
        for v in (math.nan, math.inf):
            p = ref_p.copy()
            p[i] = v
            err = raises_config(lambda p=p: FuzzyGain.paper(p), f"params[{i}]", exc=NonFiniteError)
            assert NAMES[i] in str(err)


def test_evaluate_shape_errors():
    g = FuzzyGain.paper()
    raises_config(lambda: g.evaluate(0.5), "inputs", exc=ShapeError)
    raises_config(lambda: g.evaluate(0.5, 0.5, 0.5), "inputs", exc=ShapeError)
    raises_config(lambda: g.evaluate_many(np.zeros((3, 3))), "points", exc=ShapeError)
    raises_config(lambda: g.surface(1), "n", msg_part="n must be >= 2")
    one = FuzzyGain(
        [shoulders()], var("y", (0, 1), [("U", "triangle", (0, 0.5, 1))]), [FuzzyRule(("N",), "U")]
    )
    raises_config(lambda: one.surface(5), "inputs", msg_part="two-input")


def test_every_box_point_is_accepted():
    # VL_l's upper bound meets VL_c's lower one: VL = [8, 8, 8] has zero width. It adds no
    # area; where it alone fires the answer is its peak (the limit of the centroid).
    p = np.array(f.PAPER_REFERENCE_PARAMS, dtype=float)
    p[0], p[1] = BOUNDS[0, 0], BOUNDS[1, 1]
    g = FuzzyGain.paper(p)
    assert g.evaluate(1.0, 1.0) == 8.0
    sc = f.paper_scenario(1, t_end=0.05)
    assert np.isfinite(f.cost_batch(sc, p[None, :])).all()


def test_one_ulp_wide_vl_still_answers():
    p = np.array(f.PAPER_REFERENCE_PARAMS, dtype=float)
    p[0], p[1] = 8.0, np.nextafter(8.0, 0.0)
    assert FuzzyGain.paper(p).evaluate(1.0, 1.0) == pytest.approx(8.0, abs=1e-12)


def test_two_ulp_wide_vl_answers():
    p = np.array(f.PAPER_REFERENCE_PARAMS, dtype=float)
    p[0], p[1] = 8.0, np.nextafter(np.nextafter(8.0, 0.0), 0.0)
    assert FuzzyGain.paper(p).evaluate(1.0, 1.0) == pytest.approx(8.0, abs=1e-12)
