"""The design analysis wired into the rest of the package: the ``fuzzy-l1 analyze``
command, the report section and its verdict, and tuning inside the certified range."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

import fuzzy_l1
from fuzzy_l1._analysis import report_section, stability_verdict
from fuzzy_l1._tune.certify import (
    CERTIFY_PENALTY,
    certified_gain_range,
    certified_objective,
    output_feet,
)
from fuzzy_l1.cli import main


def test_cli_analyze_prints_the_certified_range(capsys):
    assert main(["analyze", "--case", "3", "--k", "10:25:16", "--omega", "1"]) == 0
    out = capsys.readouterr().out
    assert "certified at each fixed k in [10, 18]" in out
    assert "switches with the state" in out


def test_cli_analyze_json_and_plot(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "a.png"
    assert main(["analyze", "--case", "1", "--k", "20", "--json", "--plot", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["k"] == [20.0] and data["omega"] == [0.1, 10.0]
    assert len(data["lam"]) == 1 and len(data["lam"][0]) == 2 and data["notes"]
    assert png.stat().st_size > 0


@pytest.mark.parametrize("k", ["1:x:3", "1:2", "a"])
def test_cli_analyze_rejects_a_bad_grid(capsys, k):
    assert main(["analyze", "--k", k]) == 2
    assert "--k" in capsys.readouterr().err


def test_verdict_follows_the_analyses():
    ks = np.array([10.0, 20.0])
    res3 = fuzzy_l1.analyze(fuzzy_l1.paper_scenario(3), k=ks, omega=[1.0], check_lipschitz=False)
    res1 = fuzzy_l1.analyze(fuzzy_l1.paper_scenario(1), k=ks, omega=[1.0], check_lipschitz=False)
    # Case 3 at k_fixed = 20 has λ ≈ 1.08 (docs/ANALYSIS.md §6), case 1 λ ≈ 0.46.
    text = stability_verdict({"case1": res1, "case3": res3})
    assert "**fails** for case3" in text and "not supported" in text
    assert "holds at k_fixed for case1 and" in text
    assert "supported" in stability_verdict({"case1": res1})
    assert "not supported" not in stability_verdict({"case1": res1})
    section = report_section({"case1": res1, "case3": res3})
    assert "| case3 | model | 1 | [10, 10] | [10, 10] |" in section


def test_certified_range_and_warning_for_k_fixed():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert certified_gain_range(fuzzy_l1.paper_scenario(1)) == (0.0, 20.0)
    with pytest.warns(RuntimeWarning, match="k_fixed = 20 is outside"):
        a, b = certified_gain_range(fuzzy_l1.paper_scenario(3))
    assert a == 0.0 and 18.3 < b < 18.5


def test_output_feet_bound_the_fuzzy_output():
    """The sound bound: the crisp output never exceeds the largest right foot."""
    rng = np.random.default_rng(0)
    box = np.asarray(fuzzy_l1.PAPER_BOUNDS)
    for _ in range(5):
        p = box[:, 0] + rng.random(9) * (box[:, 1] - box[:, 0])
        lo, hi = output_feet(p)[0]
        res = fuzzy_l1.simulate(fuzzy_l1.paper_scenario(1, t_end=1.0), p)
        ke = fuzzy_l1.paper_scenario(1).schedule.k_fixed
        fuzzy_k = res.k[res.k != ke]
        assert (fuzzy_k <= hi + 1e-12).all() and (fuzzy_k >= lo - 1e-12).all()


def test_optimize_certify_cuts_rows_outside_the_range():
    sc = fuzzy_l1.paper_scenario(3, t_end=0.3, integrator="multirate")
    with pytest.warns(RuntimeWarning, match="outside the certified range"):
        res = fuzzy_l1.optimize(sc, n_particles=8, iters=2, rng=3, progress=False, certify=True)
    a, b = res["settings"]["certify"]
    assert 18.3 < b < 18.5
    feet = output_feet(res.population)
    out = feet[:, 1] > b
    assert (res.population_costs[out] >= CERTIFY_PENALTY).all()
    assert (res.population_costs[~out] < CERTIFY_PENALTY).all()
    with pytest.raises(fuzzy_l1.ConfigError, match="certify"):
        fuzzy_l1.optimize(
            objective=lambda x: x.sum(axis=1),
            bounds=[[0, 1]],
            iters=1,
            certify=True,
            progress=False,
        )


def test_certified_objective_penalises_by_excess():
    box = np.asarray(fuzzy_l1.PAPER_BOUNDS)
    x = np.vstack([box[:, 0], box[:, 1]])
    hi = output_feet(x)[:, 1]
    calls = []

    def costs(rows):
        calls.append(len(rows))
        return rows.sum(axis=1)

    got = certified_objective(costs, (0.0, float(hi.min())))(x)
    assert calls == [1] and got[0] == x[0].sum()
    assert got[1] == CERTIFY_PENALTY * (1.0 + hi.max() - hi.min())
