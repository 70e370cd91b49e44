"""``fuzzy-l1 tune``: the whole loop from a .fis file to the tuned file and scenario, and
its bad inputs as one-line errors before any work."""

from __future__ import annotations

import pytest

import fuzzy_l1 as fl
from fuzzy_l1 import FuzzyGain
from fuzzy_l1.cli import main


@pytest.fixture()
def fis(tmp_path):
    path = tmp_path / "paper.fis"
    FuzzyGain.paper().to_fis(path)
    return path


def test_tune_writes_the_tuned_system_and_scenario(fis, tmp_path, capsys):
    out, sc_out = tmp_path / "tuned.fll", tmp_path / "tuned.toml"
    argv = [
        "tune",
        str(fis),
        "--t-end",
        "0.5",
        "--tune",
        "outputs",
        "--param",
        "schedule.k_fixed=10:30",
        "--method",
        "de",
        "--particles",
        "6",
        "--iters",
        "2",
        "--seed",
        "1",
        "--out",
        str(out),
        "--scenario-out",
        str(sc_out),
        "--no-progress",
    ]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "tuned J" in text and str(out) in text
    tuned, sc = FuzzyGain.from_fll(out), fl.Scenario.from_toml(sc_out)
    assert 10.0 <= sc.schedule.k_fixed <= 30.0 and sc.t_end == 0.5
    j = float(text.split("tuned J = ")[1].split()[0])
    assert fl.simulate(sc, tuned).cost == pytest.approx(j, rel=1e-5)
    # Deterministic: the same command gives the same file.
    first = out.read_text()
    assert main([*argv, "--force"]) == 0
    assert out.read_text() == first


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--tune", "outputs,wings"], "--tune"),
        (["--param", "schedule.k_fixed=ten"], "--param"),
        (["--param", "schedule.nope=1:2"], "schedule.nope"),
        (["--method", "cmaes", "--particles", "1"], "n_particles"),
    ],
)
def test_bad_inputs_are_one_line_errors(fis, tmp_path, capsys, extra, message):
    argv = [
        "tune",
        str(fis),
        "--t-end",
        "0.2",
        "--iters",
        "1",
        "--out",
        str(tmp_path / "t.fis"),
        "--no-progress",
        *extra,
    ]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("fuzzy-l1: error:") and message in err and err.count("\n") == 1


def test_outputs_are_checked_before_any_work(fis, tmp_path, capsys):
    assert main(["tune", str(fis), "--out", str(tmp_path / "t.txt")]) == 2
    assert ".fis or .fll" in capsys.readouterr().err
    existing = tmp_path / "t.fis"
    existing.write_text("mine")
    assert main(["tune", str(fis), "--out", str(existing)]) == 2
    assert "--force" in capsys.readouterr().err and existing.read_text() == "mine"
