"""Files checked in GNU Octave's fuzzy-logic-toolkit: ``readfis`` + ``evalfis`` on
exported files agree with ``evaluate`` within the sampling error of ``evalfis`` at N
output points, and that error shrinks as N grows; files written by Octave's
``writefis`` import here and evaluate the same.

``evalfis`` samples the output range on N points (``linspace``) and takes ``trapz``
ratios: its centroid error is O(h^2), h = range / (N - 1), where the set is continuous,
O(h) at a jump. Skipped, with the reason shown, only where Octave or the toolkit is not
installed (``.ci/run`` installs both).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _interop_systems import random_gain, sample_points
from _octave import needs_octave, run_octave, toolkit_dir

from fuzzy_l1 import FuzzyGain
from fuzzy_l1._interop import dumps_fis

pytestmark = needs_octave

NS = (101, 1001, 10001)


def _evalfis(fis: Path, pts: np.ndarray, ns=NS, output: int = 1) -> np.ndarray:
    """Octave's ``evalfis`` at ``pts`` for each N: shape ``(len(ns), len(pts))``."""
    np.savetxt(fis.parent / "pts.txt", pts, fmt="%.17g")
    script = (
        "pkg load fuzzy-logic-toolkit; "
        f"fis = readfis('{fis.name}'); x = load('pts.txt'); "
        f"if columns(x) != {pts.shape[1]}, x = x'; end; "
        f"for N = [{' '.join(map(str, ns))}], y = evalfis(x, fis, N); "
        f"printf('%.17g ', y(:, {output})); printf('\\n'); end"
    )
    out = run_octave(script, fis.parent)
    return np.array([[float(v) for v in line.split()] for line in out.strip().splitlines()])


def _errors(gain: FuzzyGain, fis: Path, pts: np.ndarray, scale: float) -> np.ndarray:
    ours = gain.evaluate_many(pts)
    keep = np.isfinite(ours)
    theirs = _evalfis(fis, pts[keep])
    return np.max(np.abs(theirs - ours[keep]), axis=1) / scale


def _octave_paper() -> FuzzyGain:
    """The paper FLC with VL's vertical side (at 10, inside [0, 12]) given a width of
    1e-9: the toolkit rejects zero-width sides it cannot move outside the range."""
    desc = FuzzyGain.paper().description()
    terms = desc["outputs"][0]["terms"]
    label, kind, (left, c, h) = terms[-1]
    terms[-1] = (label, kind, [left, c, h + 1e-9])
    return FuzzyGain.from_description(desc)


def test_paper_flc_in_octave(tmp_path):
    g = _octave_paper()
    ref = FuzzyGain.paper()
    fis = tmp_path / "paper.fis"
    g.to_fis(fis)
    pts = sample_points(g, 15, seed=1)
    # The widened side moves the output by about its width only.
    assert np.nanmax(np.abs(g.evaluate_many(pts) - ref.evaluate_many(pts))) < 1e-8
    err = _errors(g, fis, pts, 12.0)
    print("paper FLC, max |evalfis - evaluate| / range for N =", NS, ":", err)
    h = 1.0 / (np.array(NS) - 1)
    assert np.all(err <= 2.0 * h), err
    assert err[-1] < err[0] / 20


def test_octave_dialect_of_the_paper_flc_loads_in_octave(tmp_path):
    ref = FuzzyGain.paper()
    fis = tmp_path / "paper_octave.fis"
    ref.to_fis(fis, dialect="octave")
    assert "written for GNU Octave" in fis.read_text()
    pts = sample_points(ref, 15, seed=1)
    # Against the paper's own system: the side of width 1.2e-8 adds at most about that.
    err = _errors(ref, fis, pts, 12.0)
    print("paper FLC (octave dialect), max |evalfis - evaluate| / range, N =", NS, ":", err)
    h = 1.0 / (np.array(NS) - 1)
    assert np.all(err <= 2.0 * h + 1e-8), err
    assert err[-1] < err[0] / 20


@pytest.mark.parametrize(
    "seed", [*range(3), *(pytest.param(s, marks=pytest.mark.slow) for s in range(3, 8))]
)
def test_random_exports_in_octave(tmp_path, seed):
    # Our own sampling (for shapes that are not piecewise linear) made fine enough
    # that the comparison measures Octave's error.
    desc = random_gain(1000 + seed, octave=True).description()
    desc["resolution"] = 200_001
    if desc["defuzzifier"] == "bisector":
        # The toolkit's bisector (0.4.6) returns a sample index, not a point.
        desc["defuzzifier"] = "centroid"
    g = FuzzyGain.from_description(desc)
    # The toolkit calls probor algebraic_sum; the file says probor, as MATLAB does.
    text = dumps_fis(desc).replace("'probor'", "'algebraic_sum'")
    fis = tmp_path / "r.fis"
    fis.write_text(text)
    pts = sample_points(g, 10, seed=seed)
    ours = g.evaluate_many(pts)
    if not np.any(np.isfinite(ours)):
        pytest.skip("no rule fires at the sampled points")
    lo, hi = g.output.universe
    err = _errors(g, fis, pts, hi - lo)
    print(f"seed {seed} {g.operators}: relative errors for N = {NS}: {err}")
    h = 1.0 / (np.array(NS) - 1)
    if g.operators["defuzzifier"] == "centroid":
        assert np.all(err <= 4.0 * h), err
        assert err[-1] <= max(err[0] / 20, 1e-9), err
    else:
        # Maximum-based methods pick a sample: off by at most one step of either grid.
        assert np.all(err <= h + 1e-5), err


def test_files_written_by_octave_import(tmp_path):
    src = toolkit_dir() / "mamdani_tip_calculator.fis"
    run_octave(f"pkg load fuzzy-logic-toolkit; writefis(readfis('{src}'), 'tip');", tmp_path)
    written = tmp_path / "tip.fis"
    rng = np.random.default_rng(5)
    pts = rng.uniform(1, 10, (10, 2))
    for k, name in ((1, "Tip"), (2, "Check-Plus-Tip")):
        g = FuzzyGain.from_fis(written, output=name)
        # Gaussian output terms: sampled here too, finely enough to see Octave's error.
        desc = g.description()
        desc["resolution"] = 200_001
        fine = FuzzyGain.from_description(desc)
        lo, hi = g.output.universe
        theirs = _evalfis(written, pts, ns=(101, 1001, 10001), output=k)
        err = np.max(np.abs(theirs - fine.evaluate_many(pts)), axis=1) / (hi - lo)
        print(f"Octave-written {name}: relative errors at N = 101, 1001, 10001: {err}")
        assert err[0] < 1e-3 and err[2] < err[0] / 50, err
        # At the default resolution the difference is our own sampling error.
        assert np.max(np.abs(g.evaluate_many(pts) - fine.evaluate_many(pts))) / (hi - lo) < 1e-5


def test_sugeno_files_from_octave_are_refused(tmp_path):
    src = toolkit_dir() / "heart_disease_risk.fis"
    run_octave(f"pkg load fuzzy-logic-toolkit; writefis(readfis('{src}'), 'h');", tmp_path)
    with pytest.raises(ValueError, match=r"h\.fis:\d+: System\.Type: 'sugeno'"):
        FuzzyGain.from_fis(tmp_path / "h.fis")


def test_octave_built_system_with_or_not_and_smooth_shapes(tmp_path):
    """A system built and written in Octave (newfis/addvar/addmf/addrule/writefis) with
    OR and NOT rules, a don't-care input, weights and smooth shapes reads here and
    evaluates as Octave does."""
    script = """pkg load fuzzy-logic-toolkit;
fis = newfis('o', 'mamdani', 'prod', 'algebraic_sum', 'min', 'sum', 'centroid');
fis = addvar(fis, 'input', 'a', [0 1]);
fis = addmf(fis, 'input', 1, 'lo', 'zmf', [0.1 0.7]);
fis = addmf(fis, 'input', 1, 'hi', 'gbellmf', [0.3 2 1]);
fis = addvar(fis, 'input', 'b', [-1 1]);
fis = addmf(fis, 'input', 2, 'n', 'sigmf', [-6 0]);
fis = addmf(fis, 'input', 2, 'p', 'pimf', [-0.2 0.3 0.6 1.2]);
fis = addvar(fis, 'output', 'y', [0 10]);
fis = addmf(fis, 'output', 1, 's', 'gauss2mf', [1 2 1.5 3]);
fis = addmf(fis, 'output', 1, 'm', 'trapmf', [2 4 6 8]);
fis = addmf(fis, 'output', 1, 'l', 'psigmf', [3 6 -3 9.5]);
fis = addrule(fis, [1 1 1 1 1; 2 -2 3 0.5 2; 0 2 2 0.8 1; -1 0 3 1 1]);
writefis(fis, 'built');"""
    run_octave(script.replace("\n", " "), tmp_path)
    written = tmp_path / "built.fis"
    g = FuzzyGain.from_fis(written)
    assert [r.connective for r in g.rules] == ["and", "or", "and", "and"]
    assert g.rules[1].negated == (False, True) and g.rules[3].negated == (True, False)
    assert g.rules[2].antecedents[0] is None and g.rules[1].weight == 0.5
    desc = g.description()
    desc["resolution"] = 200_001
    fine = FuzzyGain.from_description(desc)
    pts = np.column_stack([np.linspace(0.05, 0.95, 8), np.linspace(-0.9, 0.9, 8)])
    theirs = _evalfis(written, pts, ns=(101, 1001, 10001))
    err = np.max(np.abs(theirs - fine.evaluate_many(pts)), axis=1) / 10.0
    print("Octave-built system: relative errors at N = 101, 1001, 10001:", err)
    assert err[0] < 1e-3 and err[2] < err[0] / 50, err
