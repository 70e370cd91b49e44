"""``fuzzy-l1 reproduce --quick``: every file, decodable figures of the right size, a full
metrics table, and verdicts in report.md that follow from metrics.csv."""

from __future__ import annotations

import csv
import json
import math
import os
import re
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import fuzzy_l1  # noqa: E402
from fuzzy_l1 import paper_report  # noqa: E402
from fuzzy_l1.reproduce import DPI, FIGURES, reproduce  # noqa: E402

SCENARIOS = ("tuning", "case1", "case2", "case3")
GAINS = ("fixed", "fuzzy-tuned", "fuzzy-hand-picked")
ENV = {**os.environ, "MPLBACKEND": "Agg"}
# Columns that may be empty: t_diverged of a run that did not diverge, and the t >= t_after
# statistics of a run that diverged before t_after.
AFTER = ("ise_after", "iae_after", "rms_e_after", "max_abs_e_after")


def _run_cli(*args: str) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "fuzzy_l1", "reproduce", "--quick", "--no-progress", *args]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=ENV, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return proc


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory) -> tuple[Path, str]:
    out = tmp_path_factory.mktemp("reproduce") / "quick"
    proc = _run_cli("--out", str(out), "--seed", "3")
    return out, proc.stdout


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path.name}: not a PNG"
    length, tag, width, height = struct.unpack(">I4sII", data[8:24])
    assert tag == b"IHDR" and length == 13
    return width, height


def _pdf_page_px(path: Path) -> tuple[int, int]:
    """Page size of a one-page PDF in pixels at the PNG resolution (the PDF is in points)."""
    data = path.read_bytes()
    assert data[:5] == b"%PDF-", f"{path.name}: not a PDF"
    box = re.search(rb"/MediaBox \[ *0 0 ([\d.]+) ([\d.]+) *\]", data)
    assert box, f"{path.name}: no MediaBox"
    return tuple(round(float(v) * DPI / 72) for v in box.groups())


def test_every_file_is_written(quick_run):
    out, stdout = quick_run
    names = ["result.json", "checkpoint.json", "metrics.csv", "metrics.md", "report.md"]
    names += [f"{stem}.{ext}" for stem in FIGURES for ext in ("png", "pdf")]
    names += [f"analysis_case{case}.png" for case in (1, 2, 3)]
    for name in names:
        path = out / name
        assert path.is_file() and path.stat().st_size > 0, name
    assert len(FIGURES) == 10
    assert "wrote" in stdout and "report.md" in stdout
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "## Design analysis" in report and "Verdict on the paper's stability remark" in report
    assert "![analysis case3](analysis_case3.png)" in report


def test_figures_decode_with_the_expected_size(quick_run):
    import matplotlib.image as mpimg

    out, _ = quick_run
    for stem in FIGURES:
        png = out / f"{stem}.png"
        width, height = _png_size(png)
        # Same figure, same size: the PNG is the PDF page rendered at DPI.
        assert (width, height) == _pdf_page_px(out / f"{stem}.pdf"), stem
        assert 1000 <= width <= 2400 and 400 <= height <= 2000, (stem, width, height)
        img = mpimg.imread(png)
        assert img.shape[:2] == (height, width), stem
        # Not a blank canvas: a real plot has many distinct colours.
        assert np.unique(img.reshape(-1, img.shape[-1])[::97], axis=0).shape[0] > 20, stem


def _read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_metrics_csv_has_every_row_with_finite_numbers(quick_run):
    out, _ = quick_run
    raw = _read_csv(out / "metrics.csv")
    assert [(r["scenario"], r["gain"]) for r in raw] == [(s, g) for s in SCENARIOS for g in GAINS]
    assert tuple(raw[0]) == paper_report.CSV_COLUMNS
    for r in raw:
        diverged = r["diverged"] == "true"
        assert r["diverged"] in ("true", "false")
        for key, text in r.items():
            if key in ("scenario", "gain", "label", "diverged"):
                continue
            if text == "":
                assert key == "t_diverged" and not diverged or key in AFTER and diverged, key
                continue
            assert math.isfinite(float(text)), (r["scenario"], r["gain"], key, text)
        if diverged:
            assert 0 < float(r["t_diverged"]) <= float(r["t_end"])
    # Case 3 with the fixed gain diverges (at ~0.12 s, inside the 0.5-s quick horizon).
    c3 = {r["gain"]: r for r in raw if r["scenario"] == "case3"}
    assert c3["fixed"]["diverged"] == "true" and float(c3["fixed"]["J"]) >= 1e12
    # The typed reader gives the same table back.
    typed = paper_report.read_csv(out / "metrics.csv")
    assert len(typed) == 12 and typed[-3]["diverged"] is True


def _recompute_verdicts(raw: list[dict[str, str]]) -> dict[str, bool]:
    """The criteria as report.md states them, evaluated independently of paper_report."""
    row = {(r["scenario"], r["gain"]): r for r in raw}

    def f(s, g, key):
        return float(row[s, g][key])

    def div(s, g):
        return row[s, g]["diverged"] == "true"

    a = f("tuning", "fuzzy-tuned", "J") < f("tuning", "fuzzy-hand-picked", "J")
    a = a and f("tuning", "fuzzy-hand-picked", "J") < f("tuning", "fixed", "J")
    b = all(
        f(c, "fuzzy-tuned", "max_abs_u") < f(c, "fixed", "max_abs_u") and not div(c, "fuzzy-tuned")
        for c in ("case1", "case2")
    )
    c = all(
        not div(s, "fuzzy-tuned")
        and not div(s, "fixed")
        and f(s, "fuzzy-tuned", "rms_e_after") <= 1.2 * f(s, "fixed", "rms_e_after")
        and f(s, "fuzzy-tuned", "max_abs_e_after") <= 0.1
        for s in ("case1", "case2")
    )
    d = div("case3", "fixed") and not div("case3", "fuzzy-tuned")
    return {"a": a, "b": b, "c": c, "d": d}


def _report_verdicts(report: str) -> dict[str, str]:
    found = re.findall(r"^\| \(([abcd])\) \|.*\| \*\*(holds|does not hold)\*\* \|$", report, re.M)
    return dict(found)


def test_report_verdicts_follow_from_the_csv(quick_run):
    out, stdout = quick_run
    report = (out / "report.md").read_text(encoding="utf-8")
    stated = _report_verdicts(report)
    assert sorted(stated) == ["a", "b", "c", "d"]
    expected = _recompute_verdicts(_read_csv(out / "metrics.csv"))
    for key, holds in expected.items():
        assert stated[key] == ("holds" if holds else "does not hold"), key
        assert f"claim ({key}) {stated[key]}:" in stdout
    # The quick sizes already show the case-3 instability and the lower control range.
    assert expected["d"] and expected["b"]
    # The criteria the test recomputes are the ones the report states.
    assert "1.2 × RMS e(fixed)" in report and "≤ 0.1" in report
    assert str(paper_report.TRACKING_RMS_FACTOR) == "1.2" and paper_report.TRACKING_MAX_E == 0.1


def test_report_lists_settings_parameters_table_and_figures(quick_run):
    out, _ = quick_run
    report = (out / "report.md").read_text(encoding="utf-8")
    for heading in ("## Settings", "## Tuned parameters", "## The paper's claims", "## Metrics"):
        assert heading in report
    assert "6 particles × 3 generations" in report and "seed 3" in report
    res = fuzzy_l1.OptimizeResult.from_json(out / "result.json")
    for name, value in zip(fuzzy_l1.PAPER_PARAM_NAMES, res.x, strict=True):
        assert re.search(rf"^\| {name} \|.*\| {value:.6g} \|$", report, re.M), name
    for stem in FIGURES:
        assert f"]({stem}.png)" in report
    table = (out / "metrics.md").read_text(encoding="utf-8")
    assert table in report and table.count("\n") == 2 + 12


def test_from_result_skips_the_pso(quick_run, tmp_path):
    out, _ = quick_run
    src = out / "result.json"
    first = json.loads(src.read_text())
    res = reproduce(tmp_path / "again", quick=True, from_result=src, progress=False)
    assert not (tmp_path / "again" / "checkpoint.json").exists()  # no PSO ran
    np.testing.assert_array_equal(res["result"].x, first["x"])
    assert "loaded from `result.json`" in (tmp_path / "again" / "report.md").read_text()
    assert set(res["verdicts"]) == {"a", "b", "c", "d"}
    assert [(r["scenario"], r["gain"]) for r in res["table"]] == [
        (s, g) for s in SCENARIOS for g in GAINS
    ]
    for stem, info in res["figures"].items():
        assert _png_size(info["png"]) == info["size_px"] == _png_size(out / f"{stem}.png")
    tuned = next(r for r in res["table"] if r["scenario"] == "tuning" and r["gain"] == GAINS[1])
    assert tuned["J"] == pytest.approx(res["result"].fun, rel=1e-12)  # the PSO's own best
    # The returned runs are the ones tabulated; the trajectory metrics match the core's.
    for row in res["table"]:
        run = res["runs"][row["scenario"], row["gain"]]
        assert row["J"] == run.cost and row["max_abs_u"] == run.metrics["max_abs_u"]
        for key in ("ise", "iae", "rms_e", "max_abs_e"):
            assert row[key] == pytest.approx(run.metrics[key], rel=1e-9, abs=1e-12), key
