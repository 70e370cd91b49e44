"""Every failure the library can foresee is a FuzzyL1Error subclass naming the field: the
sites below used to let a bare ValueError, TypeError, OverflowError, RecursionError,
OSError or a json/csv error escape for a bad input."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, cast

import numpy as np
import pytest
from _objectives import sphere

import fuzzy_l1 as f
from fuzzy_l1 import expressions, paper_report
from fuzzy_l1.errors import FuzzyL1Error, ShapeError


def _one_input_gain() -> f.FuzzyGain:
    x = f.FuzzyVariable("e", (0.0, 1.0), (f.Term("Z", "triangle", (0.0, 0.0, 1.0)),))
    y = f.FuzzyVariable("k", (0.0, 10.0), (f.Term("L", "triangle", (0.0, 5.0, 10.0)),))
    return f.FuzzyGain([x], y, [f.FuzzyRule(("Z",), "L")])


SITES: dict[str, Callable[[Path], Any]] = {
    "universe of strings": lambda t: f.FuzzyVariable("e", ("a", "b"), ()),
    "term params of strings": lambda t: f.Term("Z", "triangle", ("0", "1", "2")),
    "resolution a string": lambda t: f.FuzzyGain.paper().__class__(
        [], f.FuzzyVariable("k", (0, 1), ()), [], resolution=cast(Any, "many")
    ),
    "gain inputs that are not variables": lambda t: f.FuzzyGain(
        cast(Any, ["e", "de"]), f.FuzzyVariable("k", (0, 1), ()), []
    ),
    "rule weight a string": lambda t: f.FuzzyRule(("Z",), "L", weight=cast(Any, "1")),
    "evaluate with a string": lambda t: f.FuzzyGain.paper().evaluate(cast(Any, "0.1"), 0.2),
    "evaluate with too few inputs": lambda t: f.FuzzyGain.paper().evaluate(0.1),
    "evaluate_many of the wrong width": lambda t: f.FuzzyGain.paper().evaluate_many(
        np.zeros((3, 3))
    ),
    "one-input gain to simulate": lambda t: f.simulate(
        f.paper_scenario(1, t_end=0.1), _one_input_gain()
    ),
    "csv that is missing": lambda t: f.Reference.from_csv(t / "missing.csv"),
    "csv that is a folder": lambda t: f.Reference.from_csv(t),
    "csv not UTF-8": lambda t: (
        t.joinpath("b.csv").write_bytes(b"\xff\xfe0,1\n"),
        f.Reference.from_csv(t / "b.csv"),
    ),
    "csv column index a bool": lambda t: (
        t.joinpath("c.csv").write_text("0,1\n1,2\n"),
        f.Reference.from_csv(t / "c.csv", time_column=True),
    ),
    "result json missing": lambda t: f.OptimizeResult.from_json(t / "nope.json"),
    "result json invalid": lambda t: (
        t.joinpath("r.json").write_text("{"),
        f.OptimizeResult.from_json(t / "r.json"),
    ),
    "result json not a result": lambda t: (
        t.joinpath("l.json").write_text("[1]"),
        f.OptimizeResult.from_json(t / "l.json"),
    ),
    "metrics csv garbage": lambda t: (
        t.joinpath("m.csv").write_text("clamp_count\nabc\n"),
        paper_report.read_csv(t / "m.csv"),
    ),
    "expression shapes do not broadcast": lambda t: expressions.evaluate(
        "t", t=np.zeros(3), u=np.zeros(4), context="plant", x=np.zeros((3, 2))
    ),
    "expression input strings": lambda t: expressions.evaluate("t", t=["a"], context="reference"),
    "reference evaluate strings": lambda t: f.Reference().evaluate(["0.5"]),
    "tell strings": lambda t: f.ParticleSwarm([[0, 1]], n_particles=2, rng=0).tell(["1", "2"]),
    "objective returns strings": lambda t: f.optimize(
        objective=lambda x: ["a"] * len(x), bounds=[[0, 1]], progress=False
    ),
    "bounds of the wrong width with an experiment": lambda t: cast(
        Any, f.Experiment(f.paper_scenario(1, t_end=0.1))
    ).optimize(bounds=[[0, 1]] * 3, iters=1, n_particles=2, progress=False),
    "toml text not a str": lambda t: f.Experiment.from_toml_text(cast(Any, b"x = 1")),
    "scenario file missing": lambda t: f.load_experiment(t / "none.toml"),
    "seed beyond range": lambda t: f.ParticleSwarm([[0, 1]], n_particles=2, rng=-1),
    "poles of strings": lambda t: f.Plant(poles=("1", "2")),
    "cost_batch of strings": lambda t: f.cost_batch(f.paper_scenario(1, t_end=0.1), [["a"] * 9]),
    "history column unknown": lambda t: f.optimize(
        objective=sphere, bounds=[[0, 1]], iters=1, n_particles=2, progress=False
    ).history_array("nope"),
}


@pytest.mark.parametrize("site", sorted(SITES))
def test_foreseeable_failures_are_typed(site: str, tmp_path: Path) -> None:
    with pytest.raises(FuzzyL1Error) as info:
        SITES[site](tmp_path)
    assert isinstance(info.value, ValueError)  # and still caught by `except ValueError`
    # A field, or for a whole file that cannot be read, the file.
    named = info.value.field or getattr(info.value, "path", None)
    assert named, f"{site}: neither field nor file named in {info.value!r}"


def test_one_input_gain_names_the_schedule() -> None:
    with pytest.raises(ShapeError, match="2 inputs"):
        f.simulate(f.paper_scenario(1, t_end=0.1), _one_input_gain())
