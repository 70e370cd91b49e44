"""`fuzzy-l1 export` and `fuzzy-l1 simulate --fis`."""

from __future__ import annotations

import json

from fuzzy_l1 import FuzzyGain
from fuzzy_l1.cli import main


def test_export_and_simulate_a_fis(tmp_path, capsys):
    result = tmp_path / "result.json"
    params = FuzzyGain.paper().params.tolist()
    result.write_text(json.dumps({"x": params}))
    out = tmp_path / "flc.fis"
    assert main(["export", "--gain", str(result), "--format", "fis", "-o", str(out)]) == 0
    assert "[System]" in out.read_text()
    # Refuses to overwrite without --force, and says so.
    assert main(["export", "--gain", "fuzzy", "--format", "fis", "-o", str(out)]) == 2
    assert "exists" in capsys.readouterr().err
    fll = tmp_path / "flc.fll"
    assert main(["export", "--gain", "fuzzy", "--format", "fll", "-o", str(fll)]) == 0
    assert main(["export", "--gain", "fuzzy", "--format", "fll", "-o", str(fll), "--force"]) == 0
    capsys.readouterr()
    args = ["simulate", "--case", "1", "--t-end", "2", "--json"]
    assert main([*args, "--fis", str(out)]) == 0
    from_file = json.loads(capsys.readouterr().out)
    assert main([*args, "--gain", "fuzzy"]) == 0
    built_in = json.loads(capsys.readouterr().out)
    assert from_file["cost"] == built_in["cost"]


def test_simulate_reports_a_bad_fis(tmp_path, capsys):
    bad = tmp_path / "bad.fis"
    bad.write_text("[System]\nName='x'\nType='sugeno'\n")
    assert main(["simulate", "--case", "1", "--fis", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:3: System.Type" in err
