"""``fuzzy-l1 montecarlo`` and ``fuzzy-l1 optimize --robust``."""

from __future__ import annotations

import json

import fuzzy_l1 as fl
from fuzzy_l1.cli import main


def test_montecarlo_case_json(capsys, tmp_path):
    out = tmp_path / "mc.npz"
    args = ["montecarlo", "--case", "1", "--t-end", "0.3", "--n", "6", "--gain", "fuzzy"]
    assert main([*args, "--json", "--no-progress", "--out", str(out)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["n"] == 6 and summary["label"] == "fuzzy"
    back = fl.MonteCarloResult.load(out)
    assert back.n == 6 and set(back.params) == {
        "plant.input_channel.omega_a",
        "reference.amplitude",
    }


def test_montecarlo_reads_the_files_uncertainty(capsys, tmp_path):
    text = fl.paper_case_path(1).read_text(encoding="utf-8")
    text += '\n[uncertainty]\n"reference.amplitude" = {uniform = [0.9, 1.1]}\n'
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    assert (
        main(["montecarlo", str(path), "--t-end", "0.2", "--n", "3", "--json", "--no-progress"])
        == 0
    )
    assert json.loads(capsys.readouterr().out)["n"] == 3
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("reference.amplitude", "reference.amplitud"), encoding="utf-8")
    assert main(["montecarlo", str(bad), "--t-end", "0.2", "--n", "3", "--no-progress"]) == 2
    assert "reference.amplitud" in capsys.readouterr().err


def test_optimize_robust(capsys, tmp_path):
    args = ["optimize", "--case", "1", "--t-end", "0.3", "--particles", "4", "--iters", "2"]
    args += ["--robust", "--n-draws", "2", "--aggregate", "max", "--no-progress"]
    assert main([*args, "--out", str(tmp_path)]) == 0
    res = fl.OptimizeResult.from_json(tmp_path / "result.json")
    assert res.problem == "robust" and res.nit == 2
