"""Files checked in fuzzylite (pyfuzzylite): every ``.fll`` written here imports, and
``process()`` agrees with ``evaluate`` within the error of fuzzylite's defuzzifier at
its resolution R, which shrinks as R grows.

fuzzylite integrates with the midpoint rule on R points (centroid error O(h^2) where
the set is continuous, O(h) at a jump, h = range / R) and locates maxima and the
bisector on the same samples (error up to h).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from _interop_systems import random_gain, sample_points

from fuzzy_l1 import FuzzyGain
from fuzzy_l1._interop import dumps_fll

fl = pytest.importorskip("fuzzylite", reason="pyfuzzylite is in the test extra")

RES = (100, 1000, 10000)

# fuzzylite evaluates every branch of its vectorised shapes, dividing by zero-width
# sides it then discards.
pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")


def _process(text: str, names: list[str], out: str, pts: np.ndarray) -> np.ndarray:
    engine = fl.FllImporter().from_string(text)
    ys = []
    for p in pts:
        for name, v in zip(names, p, strict=True):
            engine.input_variable(name).value = float(v)
        engine.process()
        ys.append(float(engine.output_variable(out).value))
    return np.array(ys)


def _errors(g: FuzzyGain, pts: np.ndarray) -> np.ndarray:
    """Max |process - evaluate| / range for each resolution in ``RES``."""
    desc = g.description()
    text = dumps_fll(desc)
    ours = g.evaluate_many(pts)
    lo, hi = g.output.universe
    names = [v.name for v in g.inputs]
    errs = []
    for r in RES:
        t = re.sub(r"(defuzzifier: \w+) \d+", rf"\1 {r}", text)
        theirs = _process(t, names, g.output.name, pts)
        assert np.array_equal(np.isnan(theirs), np.isnan(ours)), (theirs, ours)
        keep = np.isfinite(ours)
        errs.append(np.max(np.abs(theirs[keep] - ours[keep]), initial=0.0) / (hi - lo))
    return np.array(errs)


def _fine(g: FuzzyGain) -> FuzzyGain:
    """The same system sampled finely here (for shapes that are not piecewise linear)."""
    desc = g.description()
    desc["resolution"] = 200_001
    return FuzzyGain.from_description(desc)


def test_paper_flc_in_fuzzylite():
    g = FuzzyGain.paper()
    pts = sample_points(g, 30, seed=2)
    err = _errors(g, pts)
    print("paper FLC, max |process - evaluate| / range for R =", RES, ":", err)
    assert np.all(err <= 1.0 / np.array(RES)), err
    assert err[-1] < err[0] / 50


@pytest.mark.parametrize("seed", range(50))
def test_random_systems_in_fuzzylite(seed):
    g = _fine(random_gain(2000 + seed))
    pts = sample_points(g, 12, seed=seed)
    err = _errors(g, pts)
    print(f"seed {seed} {g.operators['defuzzifier']}: {err}")
    h = 1.0 / np.array(RES)
    if g.operators["defuzzifier"] == "centroid":
        assert np.all(err <= 4.0 * h), err
        assert err[-1] <= max(err[0] / 20, 1e-9), err
    else:
        # Sample-based maxima: within a step or so, once the samples resolve near-ties
        # between separate maxima (at the coarsest R they may pick another peak).
        assert np.all(err[1:] <= 1.5 * h[1:] + 1e-5), err


def test_every_written_file_imports():
    for seed in range(60):
        text = dumps_fll(random_gain(seed).description())
        engine = fl.FllImporter().from_string(text)
        assert len(engine.rule_blocks[0].rules) == text.count("rule:")
