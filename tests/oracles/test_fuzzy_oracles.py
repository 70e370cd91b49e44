"""The exact Mamdani engine against independent oracles (docs/MODEL.md §3–§4).

* scikit-fuzzy (low-level ``trimf`` + sampled aggregate + its trapezoid-rule centroid, and
  the full ``skfuzzy.control`` pipeline on a few points) and pyfuzzylite (``Engine`` with
  Minimum / Minimum / Maximum and ``Centroid(resolution)``, midpoint rule) both *sample*
  the aggregated set, so they agree with the exact centroid only up to their sampling
  error. The output term VL = [VL_l, VL_c, VL_c] has a vertical right edge, which a
  sampled set smears over one cell, so that error is first order in the spacing
  ``h = 12 / cells``: the tests bound it by ``h`` at 1200, 12 000 and 24 000 cells and
  check that it falls roughly linearly (log-log slope ≈ 1).
* ``scipy.integrate.quad`` of the exact aggregate, given every breakpoint: agreement to
  1e-9 *relative* (it is at the rounding level, ~1e-15, in practice).

Both sampling tools treat vertical sides as MATLAB's ``trimf`` does (``x == peak`` is 1),
checked below, so there is no shoulder disagreement to allow for.

Workload: the hand-picked set plus 20 seeded random 9-vectors uniform in
``PAPER_BOUNDS``, 500 random input points each. scikit-fuzzy runs all 21 × 500 at every
resolution; pyfuzzylite (vectorised, but ~2 s per 500 points at 24 000 cells) runs all
21 × 500 at 1200 cells and a fixed 100-point subset of each set at all three
resolutions. ``skfuzzy.control`` (a Python loop per point) runs 30 points on 3 sets, then 20 at
12 001 points.
"""

from __future__ import annotations

import _fuzzy_reference as ref
import numpy as np
import pytest

import fuzzy_l1 as f

skfuzzy = pytest.importorskip("skfuzzy")
fl = pytest.importorskip("fuzzylite")

N_RANDOM_SETS = 20
N_POINTS = 500
FL_SUBSET = 100
SKF_SIZES = (1201, 12001, 24001)  # universe points -> h = 0.01, 0.001, 0.0005
FL_CELLS = (1200, 12000, 24000)  # midpoint cells  -> same spacings


def spacing(cells: int) -> float:
    return (ref.Y_HI - ref.Y_LO) / cells


@pytest.fixture(scope="module")
def workload():
    """Parameter sets (row 0: hand-picked), their input points and our exact outputs."""
    rng = np.random.default_rng(20_240_501)
    params = np.vstack(
        [f.PAPER_REFERENCE_PARAMS, ref.random_params(rng, f.PAPER_BOUNDS, N_RANDOM_SETS)]
    )
    points = rng.random((len(params), N_POINTS, 2))
    ours = np.stack(
        [f.FuzzyGain.paper(p).evaluate_many(x) for p, x in zip(params, points, strict=True)]
    )
    assert np.all(np.isfinite(ours)), "every point of [0, 1]^2 fires a paper rule"
    return params, points, ours


def loglog_slope(h, err) -> float:
    return float(np.polyfit(np.log(h), np.log(err), 1)[0])


# ----------------------------------------------------------------- the tools themselves


def test_shoulder_semantics_of_the_oracles():
    """skfuzzy.trimf and fl.Triangle agree with MATLAB trimf at vertical sides (l == c,
    c == h): 1 exactly at the vertical edge, 0 just outside."""
    x = np.array([-1e-12, 0.0, 1e-12, 0.04, 0.08, 0.5, 0.75, 1.0 - 1e-12, 1.0, 1.0 + 1e-12])
    for abc in [(0.0, 0.0, 0.08), (0.5, 1.0, 1.0), (6.0, 10.0, 10.0)]:
        xs = x if abc[2] <= 1 else x * 10
        want = ref.tri(xs, abc)
        np.testing.assert_array_equal(skfuzzy.trimf(xs, abc), want)
        got = np.asarray(fl.Triangle("t", *abc).membership(xs), dtype=float)
        np.testing.assert_array_equal(got, want)
    assert ref.tri(np.array([0.0]), (0.0, 0.0, 0.08))[0] == 1.0
    assert ref.tri(np.array([1.0]), (0.5, 1.0, 1.0))[0] == 1.0


def test_reference_transcription_matches_the_package(workload):
    """The docs/MODEL.md re-transcription in _fuzzy_reference matches the package's view."""
    params, _, _ = workload
    for p in params:
        np.testing.assert_array_equal(ref.output_mfs(p), f.paper_output_mfs(p))
        np.testing.assert_array_equal(ref.output_mfs(p), f.FuzzyGain.paper(p).output_mfs)
    g = f.FuzzyGain.paper()
    got = {r.antecedents: r.consequent for r in g.rules}
    assert got == ref.RULES and len(g.rules) == 25
    for var in g.inputs:
        assert {t.label: t.params for t in var.terms} == ref.INPUT_TERMS


def test_vectorised_skfuzzy_centroid_is_skfuzzy_defuzz(workload):
    """The vectorised trapezoid centroid used below is skfuzzy.defuzz(..., 'centroid')."""
    params, points, _ = workload
    for p, x in zip(params[:3], points[:3], strict=True):
        y, table = ref.skfuzzy_term_table(ref.output_mfs(p), 1201)
        levels = ref.clip_levels(x[:8, 0], x[:8, 1], mf=skfuzzy.trimf)
        agg = np.max(np.minimum(levels[:, :, None], table[None]), axis=1)
        mine = ref.trapezoid_centroid(y, agg)
        theirs = [skfuzzy.defuzz(y, a, "centroid") for a in agg]
        np.testing.assert_allclose(mine, theirs, rtol=1e-13, atol=0)


# ------------------------------------------------------------------------ scikit-fuzzy


def test_skfuzzy_agrees_within_sampling_error_and_converges(workload):
    params, points, ours = workload
    errs, hs = [], []
    for n in SKF_SIZES:
        h = spacing(n - 1)
        worst = 0.0
        for p, x, o in zip(params, points, ours, strict=True):
            theirs = ref.skfuzzy_centroids(p, x, n)
            worst = max(worst, float(np.max(np.abs(theirs - o))))
        print(f"skfuzzy n={n}: h={h:g} max|ours - skfuzzy| = {worst:.3e}")
        assert worst <= h, (n, worst)
        errs.append(worst)
        hs.append(h)
    assert errs[0] > errs[1] > errs[2]
    assert errs[1] / errs[0] < 0.2  # h shrinks 10x
    assert 0.35 < errs[2] / errs[1] < 0.65  # h halves
    assert 0.8 < loglog_slope(hs, errs) < 1.2


def test_skfuzzy_reference_set_error_is_the_smeared_edge(workload):
    """Hand-picked set: VL_c = 10 is a grid point, so skfuzzy's only first-order error is
    the triangle [10, 10 + h] the linear interpolant adds after VL's vertical edge; the
    error is then exactly linear in h (ratio 10 and 2 between the three resolutions)."""
    params, points, ours = workload
    errs = [
        float(np.max(np.abs(ref.skfuzzy_centroids(params[0], points[0], n) - ours[0])))
        for n in SKF_SIZES
    ]
    assert errs[0] / errs[1] == pytest.approx(10.0, rel=0.02)
    assert errs[1] / errs[2] == pytest.approx(2.0, rel=0.02)


def test_skfuzzy_control_pipeline(workload):
    """The full skfuzzy.control system (its own fuzzification, rule firing, upsampled
    consequent universe, defuzz): 30 points of three parameter sets at 1201 universe
    points, 20 points of one set at 12 001 (a Python loop per point, so few points)."""
    params, points, ours = workload
    for n, sets, m in ((1201, (0, 1, 2), 30), (12001, (1,), 20)):
        h = spacing(n - 1)
        worst = 0.0
        for k in sets:
            sim = ref.skfuzzy_control_system(params[k], n)
            for (e, de), o in zip(points[k, :m], ours[k, :m], strict=True):
                sim.input["e"] = e
                sim.input["de"] = de
                sim.compute()
                worst = max(worst, abs(sim.output["k"] - o))
        print(f"skfuzzy.control n={n}: max err {worst:.3e}")
        assert worst <= h, (n, worst)


# -------------------------------------------------------------------------- pyfuzzylite


def test_fuzzylite_agrees_within_sampling_error_and_converges(workload):
    params, points, ours = workload
    # All 500 points per set at the coarsest resolution.
    h = spacing(FL_CELLS[0])
    worst = 0.0
    for p, x, o in zip(params, points, ours, strict=True):
        theirs = ref.fuzzylite_evaluate(ref.fuzzylite_engine(p, FL_CELLS[0]), x)
        worst = max(worst, float(np.max(np.abs(theirs - o))))
    print(f"fuzzylite cells={FL_CELLS[0]} (all points): max err {worst:.3e}")
    assert worst <= h
    # A fixed subset at all three resolutions, for the convergence check.
    errs, hs = [], []
    for cells in FL_CELLS:
        h = spacing(cells)
        worst = 0.0
        for p, x, o in zip(params, points, ours, strict=True):
            eng = ref.fuzzylite_engine(p, cells)
            theirs = ref.fuzzylite_evaluate(eng, x[:FL_SUBSET])
            worst = max(worst, float(np.max(np.abs(theirs - o[:FL_SUBSET]))))
        print(f"fuzzylite cells={cells} ({FL_SUBSET} points/set): max err {worst:.3e}")
        assert worst <= h, (cells, worst)
        errs.append(worst)
        hs.append(h)
    assert errs[0] > errs[1] > errs[2]
    assert errs[1] / errs[0] < 0.2
    assert 0.35 < errs[2] / errs[1] < 0.65
    assert 0.8 < loglog_slope(hs, errs) < 1.2


def test_fuzzylite_second_order_when_the_edge_is_on_a_cell_boundary(workload):
    """Hand-picked set: VL_c = 10 falls on a midpoint-cell boundary at every resolution,
    so the vertical edge costs the midpoint rule nothing and only the kinks remain:
    second-order agreement, |err| <= h^2 / 2."""
    params, points, ours = workload
    errs = []
    for cells in FL_CELLS:
        h = spacing(cells)
        theirs = ref.fuzzylite_evaluate(ref.fuzzylite_engine(params[0], cells), points[0])
        err = float(np.max(np.abs(theirs - ours[0])))
        print(f"fuzzylite hand-picked cells={cells}: {err:.3e} (h^2 = {h * h:.1e})")
        assert err <= 0.5 * h * h, (cells, err)
        errs.append(err)
    assert errs[0] > errs[1] > errs[2]


# ------------------------------------------------------------------------ scipy quad


def test_exact_centroid_matches_quad(workload):
    """quad of mu(y) and y mu(y) over [0, 12], with every corner, clip crossing and
    pairwise side crossing passed as ``points``: 1e-9 relative (observed ~1e-15)."""
    params, points, ours = workload
    worst_rel = 0.0
    for p, x, o in zip(params, points, ours, strict=True):
        mfs = ref.output_mfs(p)
        levels = ref.clip_levels(x[:20, 0], x[:20, 1])
        for lv, want in zip(levels, o[:20], strict=True):
            c, area, err_area = ref.quad_centroid(lv, mfs)
            assert area > 0 and err_area < 1e-10 * area
            rel = abs(want - c) / abs(c)
            worst_rel = max(worst_rel, rel)
            assert rel <= 1e-9, (p, lv, want, c)
    print(f"quad: worst relative difference {worst_rel:.2e}")


@pytest.mark.parametrize(
    "point",
    # Term peaks, crossovers (e.g. VS/S at 0.165), the VL shoulder, and interior points.
    [
        (0.0, 0.0),
        (1.0, 0.0),
        (0.0, 1.0),
        (1.0, 1.0),
        (0.08, 0.25),
        (0.165, 0.875),
        (0.875, 0.165),
        (0.375, 0.04),
        (0.5, 0.5),
        (0.3, 0.7),
        (0.999, 0.001),
    ],
)
def test_quad_at_special_points_of_the_hand_picked_set(point):
    g = f.FuzzyGain.paper()
    lv = ref.clip_levels(np.array([point[0]]), np.array([point[1]]))[0]
    c, _, _ = ref.quad_centroid(lv, ref.output_mfs(f.PAPER_REFERENCE_PARAMS))
    assert g.evaluate(*point) == pytest.approx(c, rel=1e-9, abs=0)
