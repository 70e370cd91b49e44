"""The command line on scenario files: init, show, simulate (--gain, --plot), optimize;
the paper --case behaviour is unchanged."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import fuzzy_l1 as f
from fuzzy_l1.cli import main

THIRD = Path(__file__).resolve().parents[2] / "examples" / "third_order.toml"


def _short(tmp_path: Path, case: int = 1, t_end: float = 0.3) -> Path:
    import dataclasses

    exp = f.load_experiment(f.paper_case_path(case))
    exp = dataclasses.replace(exp, scenario=dataclasses.replace(exp.scenario, t_end=t_end))
    path = tmp_path / f"short{case}.toml"
    exp.to_toml(path)
    return path


def test_init_writes_the_paper_files(tmp_path, capsys):
    assert main(["init", str(tmp_path / "cases")]) == 0
    for c in (1, 2, 3):
        p = tmp_path / "cases" / f"paper_case{c}.toml"
        assert p.read_text() == f.paper_case_path(c).read_text()
    assert main(["init", str(tmp_path / "cases")]) == 2  # no silent overwrite
    assert "--force" in capsys.readouterr().err
    assert main(["init", str(tmp_path / "cases"), "--force"]) == 0


def test_show_prints_the_resolved_model(capsys):
    assert main(["show", str(THIRD)]) == 0
    out = capsys.readouterr().out
    for word in ("km =", "Am =", "P =", "kg =", "poles of Am", "-3+2j", "f = -2*x1^3", "square"):
        assert word in out, word
    assert "pso: 12 particles x 6 iterations" in out


def test_simulate_file_with_each_gain(tmp_path, capsys):
    path = _short(tmp_path)
    sc = f.Scenario.from_toml(path)
    assert main(["simulate", str(path), "--json"]) == 0
    fixed = json.loads(capsys.readouterr().out)
    assert fixed["cost"] == f.simulate(sc).cost and fixed["gain"].startswith("fixed")
    assert main(["simulate", str(path), "--gain", "fuzzy", "--json"]) == 0
    fuzzy = json.loads(capsys.readouterr().out)
    assert fuzzy["cost"] == f.simulate(sc, f.PAPER_REFERENCE_PARAMS).cost
    result = tmp_path / "result.json"
    result.write_text(json.dumps({"x": list(f.PAPER_BOUNDS.mean(axis=1))}))
    assert main(["simulate", str(path), "--gain", str(result), "--json"]) == 0
    tuned = json.loads(capsys.readouterr().out)
    assert tuned["cost"] == f.simulate(sc, f.PAPER_BOUNDS.mean(axis=1)).cost
    assert main(["simulate", str(path), "--t-end", "0.1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["n_samples"] == 11
    assert main(["simulate", str(path), "--gain", "nonsense"]) == 2
    assert "--gain" in capsys.readouterr().err


def test_simulate_plot(tmp_path):
    pytest.importorskip("matplotlib")
    path = _short(tmp_path)
    png = tmp_path / "r.png"
    code = f"from fuzzy_l1.cli import main; raise SystemExit(main(['simulate', {str(path)!r}, '--plot', {str(png)!r}]))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={"MPLBACKEND": "Agg", "PATH": ""}, timeout=120)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_optimize_file_uses_its_pso_and_writes_tuned_file(tmp_path, capsys):
    out = tmp_path / "run"
    args = ["optimize", str(THIRD), "--particles", "4", "--iters", "2", "--no-progress"]
    assert main([*args, "--out", str(out)]) == 0
    res = json.loads((out / "result.json").read_text())
    assert res["nit"] == 2 and res["nfev"] == 8
    tuned = f.load_experiment(out / "tuned.toml")
    assert list(tuned.fuzzy.output.params) == res["x"]
    assert tuned.pso == f.load_experiment(THIRD).pso
    printed = capsys.readouterr().out
    assert "tuned fuzzy J" in printed and "tuned.toml" in printed


def test_bad_file_is_a_clean_error(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(f.paper_case_path(1).read_text().replace("t_end = 8.0", "tend = 8.0"))
    assert main(["show", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fuzzy-l1: error: ") and "bad.toml: tend: unknown key" in err


def test_case_behaviour_is_unchanged(capsys):
    assert main(["simulate", "--case", "1", "--t-end", "0.3", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["cost"] == f.simulate(f.paper_scenario(1, t_end=0.3)).cost
    assert main(["show", "--case", "3"]) == 0
    assert "7056.55" in capsys.readouterr().out


def test_help_texts_have_examples():
    out = subprocess.run([sys.executable, "-m", "fuzzy_l1", "--help"], capture_output=True,
                         text=True, timeout=60).stdout  # fmt: skip
    assert "fuzzy-l1 init my_plant" in out and "fuzzy-l1 simulate my_plant/paper_case1.toml" in out
    for cmd in ("simulate", "optimize", "show", "init"):
        sub = subprocess.run([sys.executable, "-m", "fuzzy_l1", cmd, "--help"],
                             capture_output=True, text=True, timeout=60).stdout  # fmt: skip
        assert "usage: fuzzy-l1 " + cmd in sub and "examples:" in sub
    sim = subprocess.run([sys.executable, "-m", "fuzzy_l1", "simulate", "--help"],
                         capture_output=True, text=True, timeout=60).stdout  # fmt: skip
    assert "scenario file" in sim and "--plot" in sim
