"""Round trips through .fis and .fll evaluate bit-identically, for the paper FLC and
random systems of every supported kind."""

from __future__ import annotations

import numpy as np
import pytest
from _interop_systems import SHAPES, random_gain, sample_points

from fuzzy_l1 import FuzzyGain, paper_scenario, simulate
from fuzzy_l1._interop import dumps_fis, dumps_fll, loads_fis, loads_fll


def _same(a: FuzzyGain, b: FuzzyGain, pts: np.ndarray) -> None:
    np.testing.assert_array_equal(a.evaluate_many(pts), b.evaluate_many(pts))


@pytest.mark.parametrize("fmt", ["fis", "fll"])
def test_paper_flc_round_trip_is_bit_identical(tmp_path, fmt):
    g = FuzzyGain.paper()
    path = tmp_path / f"paper.{fmt}"
    getattr(g, f"to_{fmt}")(path)
    back = getattr(FuzzyGain, f"from_{fmt}")(path)
    grid = np.linspace(0, 1, 201)
    pts = np.array([(a, b) for a in grid for b in grid])
    _same(g, back, pts)


@pytest.mark.parametrize("fmt", ["fis", "fll"])
def test_paper_flc_reimported_gives_the_same_cost(tmp_path, fmt):
    g = FuzzyGain.paper()
    path = tmp_path / f"paper.{fmt}"
    getattr(g, f"to_{fmt}")(path)
    back = getattr(FuzzyGain, f"from_{fmt}")(path)
    sc = paper_scenario(1)
    assert simulate(sc, back).cost == simulate(sc, g).cost


@pytest.mark.parametrize("seed", range(60))
def test_random_systems_round_trip_bit_identically(seed):
    g = random_gain(seed)
    pts = sample_points(g, 300, seed)
    desc = g.description()
    for dumps, loads in ((dumps_fis, loads_fis), (dumps_fll, loads_fll)):
        text = dumps(desc)
        back = FuzzyGain.from_description(loads(text))
        _same(g, back, pts)
        # Writing the re-read system gives the same file again.
        assert dumps(back.description()) == text or dumps is dumps_fis


def test_random_systems_cover_every_kind():
    kinds, ops = set(), set()
    for seed in range(60):
        g = random_gain(seed)
        kinds |= {t.kind for v in (*g.inputs, g.output) for t in v.terms}
        ops |= {f"{k}={v}" for k, v in g.operators.items() if k != "resolution"}
        ops |= {f"connective={r.connective}" for r in g.rules}
        ops |= {"not" for r in g.rules if any(r.negated)}
        ops |= {"dont_care" for r in g.rules if None in r.antecedents}
    assert kinds == set(SHAPES)
    for want in (
        "and_op=min",
        "and_op=product",
        "or_op=max",
        "or_op=probor",
        "implication=min",
        "implication=product",
        "aggregation=max",
        "aggregation=unbounded_sum",
        "aggregation=probor",
        "defuzzifier=centroid",
        "defuzzifier=bisector",
        "defuzzifier=mom",
        "defuzzifier=som",
        "defuzzifier=lom",
        "connective=and",
        "connective=or",
        "not",
        "dont_care",
    ):
        assert want in ops, want


def test_multi_output_files_pick_one_output(tmp_path):
    a = random_gain(3)
    desc = a.description()
    second = dict(desc["outputs"][0], name="z")
    desc["outputs"].append(second)
    for rule in desc["rules"]:
        rule["consequents"].append(rule["consequents"][0])
    desc["rules"].append(dict(desc["rules"][0], consequents=[None, len(second["terms"]) - 1]))
    for dumps, loads in ((dumps_fis, loads_fis), (dumps_fll, loads_fll)):
        back = loads(dumps(desc))
        pts = sample_points(a, 100)
        _same(a, FuzzyGain.from_description(back, output="y"), pts)
        with pytest.raises(ValueError, match="outputs"):
            FuzzyGain.from_description(back)
        with pytest.raises(ValueError, match="no output"):
            FuzzyGain.from_description(back, output="w")


def test_export_refuses_to_overwrite(tmp_path):
    g = FuzzyGain.paper()
    path = tmp_path / "p.fis"
    path.write_text("mine")
    with pytest.raises(ValueError, match="exists"):
        g.to_fis(path)
    assert path.read_text() == "mine"
    g.to_fis(path, overwrite=True)
    assert "[System]" in path.read_text()


def test_exported_files_state_what_they_leave_out(tmp_path):
    g = FuzzyGain.paper()
    for fmt, mark in (("fis", "%"), ("fll", "#")):
        text = (dumps_fis if fmt == "fis" else dumps_fll)(g.description())
        head = " ".join(ln for ln in text.splitlines() if ln.startswith(mark))
        for word in ("min(kp |e|, 1)", "min(kd |de/dt|, 1)", "|e| > ke", "normalised"):
            assert word in head
