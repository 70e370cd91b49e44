"""``fuzzy-l1 deploy``: prints check()'s verdict and writes an export whose C replays its
vectors bit for bit; a folder holding someone else's files is refused untouched."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from fuzzy_l1.cli import main


def test_deploy_prints_the_verdict_and_writes_c_that_replays(tmp_path, capsys):
    out = tmp_path / "flc_c"
    argv = ["deploy", "--case", "1", "--gain", "fuzzy", "--ts", "1e-3", "--dtype", "f32"]
    assert main([*argv, "--lang", "c", "--out", str(out), "--vector-steps", "300"]) == 0
    text = capsys.readouterr().out
    assert "DiscreteController('paper case 1', fuzzy, Ts = 0.001 s, f32)" in text
    assert "no delay: radius" in text and "(stable)" in text
    assert f"wrote {out}" in text
    names = {p.name for p in out.iterdir()}
    assert {"l1_ctrl.h", "l1_ctrl.c", "l1_ctrl_vectors.c", "fuzzy_l1_export.json"} <= names
    header = (out / "l1_ctrl.h").read_text()
    assert "scenario: paper case 1" in header and "dtype: f32 (float)" in header
    cc = shutil.which("cc")
    if cc is None:
        pytest.skip("no host cc to build the export with")
    exe = tmp_path / "replay"
    sources = [str(out / n) for n in ("l1_ctrl.c", "l1_ctrl_vectors.c", "l1_ctrl_test.c")]
    flags = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-ffp-contract=off"]
    subprocess.run([cc, *flags, "-DL1_CTRL_TEST_MAIN", *sources, "-o", str(exe)], check=True)
    proc = subprocess.run([str(exe)], capture_output=True, text=True, check=False)
    assert proc.stdout == "300 steps, 0 differ: bit-identical\n"


def test_deploy_writes_a_rust_crate(tmp_path, capsys):
    out = tmp_path / "flc_rs"
    argv = ["deploy", "--case", "2", "--ts", "1e-3", "--dtype", "f64", "--lang", "rust"]
    assert main([*argv, "--out", str(out), "--vector-steps", "50"]) == 0
    assert (out / "src" / "design.rs").is_file()
    assert (out / "fuzzy-l1-deploy" / "src" / "controller.rs").is_file()
    assert "Design<f64, 2>" in (out / "src" / "design.rs").read_text()


def test_deploy_refuses_a_folder_of_other_files_before_any_work(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "main.c").write_text("int main(void) { return 0; }\n")
    assert main(["deploy", "--case", "1", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fuzzy-l1: error: out: ") and "not written by fuzzy_l1" in err
    assert [p.name for p in out.iterdir()] == ["main.c"]


def test_deploy_names_a_bad_sample_time(tmp_path, capsys):
    assert main(["deploy", "--case", "1", "--ts=-1e-3", "--out", str(tmp_path / "x")]) == 2
    assert "sample_time" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
