"""The scripts in examples/ run with their quick options and write what they promise."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("matplotlib")

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
ENV = {**os.environ, "MPLBACKEND": "Agg"}


def _run(script: str, *args: str, cwd: Path) -> str:
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        capture_output=True,
        text=True,
        env=ENV,
        cwd=cwd,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def _is_png(path: Path) -> bool:
    return path.is_file() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_tune_and_plot(tmp_path):
    out = tmp_path / "tuned"
    stdout = _run("tune_and_plot.py", str(out), "--quick", cwd=tmp_path)
    assert "tuned fuzzy = " in stdout and "VL_c" in stdout
    for name in ("output_mfs", "convergence", "response"):
        assert _is_png(out / f"{name}.png"), name
    assert (out / "result.json").is_file()
    # Its result feeds the other two examples.
    stdout = _run(
        "compare_fixed_fuzzy.py", "--quick", "--params", str(out / "result.json"),
        "--out", str(tmp_path / "cmp.png"), cwd=tmp_path,
    )  # fmt: skip
    assert "max_abs_u" in stdout and _is_png(tmp_path / "cmp.png")
    stdout = _run(
        "control_surface.py", "--quick", "--params", str(out / "result.json"),
        "--kind", "heatmap", "--out", str(tmp_path / "s.png"), cwd=tmp_path,
    )  # fmt: skip
    assert _is_png(tmp_path / "s.png")


def test_compare_fixed_fuzzy_case3_shows_divergence(tmp_path):
    stdout = _run("compare_fixed_fuzzy.py", "--case", "3", "--quick", cwd=tmp_path)
    assert "fixed k = 20 diverged at t = " in stdout
    assert "fuzzy diverged" not in stdout
    assert _is_png(tmp_path / "compare.png")


def test_control_surface_default_output(tmp_path):
    stdout = _run("control_surface.py", "--quick", cwd=tmp_path)
    assert "15 x 15 grid" in stdout and _is_png(tmp_path / "surface.png")


def test_robustness_study(tmp_path):
    stdout = _run("robustness_study.py", "--quick", "--out", str(tmp_path), cwd=tmp_path)
    assert "PSO robust" in stdout and "fixed k = 20" in stdout
    assert (tmp_path / "ROBUSTNESS_table.md").is_file()
    assert _is_png(tmp_path / "figures" / "robustness_distributions.png")


def test_signals_study(tmp_path):
    stdout = _run("signals_study.py", "--quick", "--out", str(tmp_path), cwd=tmp_path)
    assert "PSO robust" in stdout and "fixed k = 20" in stdout and "noise rms" in stdout
    assert (tmp_path / "SIGNALS_table.md").is_file()
    assert _is_png(tmp_path / "figures" / "signals_distributions.png")


def test_deploy_convergence_quick(tmp_path):
    stdout = _run("deploy_convergence.py", "--quick", "--out", str(tmp_path / "t.md"), cwd=tmp_path)
    assert "| 1, fuzzy |" in stdout and "| 3, fixed k = 20 | — (continuous diverges)" in stdout
    assert (tmp_path / "t.md").read_text(encoding="utf-8").startswith("| case, gain |")
