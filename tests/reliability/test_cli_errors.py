"""The command line with bad inputs, each in a subprocess as a user runs it: one line on
stderr, ``fuzzy-l1: error: ...``, never a traceback; exit status 2 for a usage error (the
command line or an input it names is wrong), 1 for a failure of the run itself."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzy_l1._app import cli
from fuzzy_l1._tune.checkpoint import save_checkpoint

POSIX = sys.platform != "win32"


def _setup(t: Path) -> None:
    (t / "afile").write_text("mine\n")
    (t / "notes.json").write_text('{"hello": 1}')
    (t / "deep.toml").write_text("x = " + "[" * 5000 + "]" * 5000 + "\n")
    (t / "bad.toml").write_text("[plant]\nA = 'x'\n")
    (t / "out_stranger").mkdir()
    (t / "out_stranger" / "result.json").write_text("not mine")
    save_checkpoint(t / "theirs.ckpt", {"problem": "other"}, {})
    if POSIX:
        os.mkfifo(t / "pipe")


#: (arguments, exit status, a word the one line must contain); ``{t}`` is the folder.
CASES = [
    (["show", "--case", "7"], 2, "--case"),
    (["show", "{t}/missing.toml"], 2, "missing.toml"),
    (["show", "{t}"], 2, "not a regular file"),
    (["show", "{t}/deep.toml"], 2, "nested"),
    (["show", "{t}/bad.toml"], 2, "bad.toml"),
    (["simulate", "/dev/zero"], 2, "not a regular file"),
    (["simulate", "{t}/pipe"], 2, "not a regular file"),
    (["simulate", "--t-end", "abc"], 2, "--t-end"),
    (["simulate", "--dt", "-1"], 2, "dt"),
    (["simulate", "--gain", "{t}/missing.json"], 2, "--gain"),
    (["simulate", "--gain", "{t}/notes.json"], 2, "--gain"),
    (["simulate", "--gain", "/dev/zero"], 2, "not a regular file"),
    (["simulate", "--t-end", "0.05", "--plot", "{t}/nofolder/r.png"], 2, "--plot"),
    (["optimize", "--out", "{t}/afile"], 2, "not a folder"),
    (["optimize", "--out", "{t}/out_stranger"], 2, "result"),
    (["optimize", "--checkpoint", "/dev/null", "--out", "{t}/o1"], 2, "checkpoint"),
    (["optimize", "--checkpoint", "{t}", "--out", "{t}/o2"], 2, "folder"),
    (["optimize", "--checkpoint", "{t}/afile", "--out", "{t}/o3"], 2, "checkpoint"),
    (
        ["optimize", "--checkpoint", "{t}/theirs.ckpt", "--resume", "--out", "{t}/o4"],
        2,
        "different settings",
    ),
    (["optimize", "--particles", "1", "--out", "{t}/o5"], 2, "n_particles"),
    (["optimize", "--particles", str(10**12), "--out", "{t}/o6"], 2, "n_particles"),
    (["optimize", "--iters", str(10**9), "--out", "{t}/o7"], 2, "iters"),
    (["init", "{t}/afile"], 2, "not a folder"),
    (["reproduce", "--out", "{t}/afile", "--quick"], 2, "not a folder"),
    (["reproduce", "--out", "{t}/r1", "--quick", "--from", "{t}/missing.json"], 2, "result"),
    (["reproduce", "--out", "{t}/r2", "--quick", "--from", "{t}/notes.json"], 2, "result"),
]


@pytest.mark.parametrize(("args", "status", "word"), CASES, ids=[" ".join(c[0]) for c in CASES])
def test_bad_input_is_one_line_and_an_exit_status(
    tmp_path: Path, args: list[str], status: int, word: str
) -> None:
    if not POSIX and any("pipe" in a or "/dev/" in a for a in args):
        pytest.skip("POSIX file kinds")
    _setup(tmp_path)
    argv = [a.replace("{t}", str(tmp_path)) for a in args]
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "fuzzy_l1",
            *argv,
            *(["--no-progress"] if args[0] in ("optimize", "reproduce") else []),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == status, proc.stderr
    assert len(lines) == 1 and lines[0].startswith("fuzzy-l1: error: "), proc.stderr
    assert word in lines[0]
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    after = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    assert after == before  # nothing overwritten


def test_a_failing_run_exits_1_on_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def full_disk(args: object) -> int:
        raise OSError(28, "No space left on device", "result.json")

    monkeypatch.setattr(cli, "_cmd_show", full_disk)
    assert cli.main(["show"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["fuzzy-l1: error: 'result.json' No space left on device"]


def test_usage_errors_exit_2_in_process(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        cli.main(["simulate", "--case", "x"])
    assert info.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_result_json_of_ours_is_replaced(tmp_path: Path) -> None:
    out = tmp_path / "run"
    args = ["optimize", "--particles", "2", "--iters", "1", "--t-end", "0.05", "--no-progress"]
    assert cli.main([*args, "--out", str(out)]) == 0
    first = json.loads((out / "result.json").read_text())
    assert cli.main([*args, "--seed", "3", "--out", str(out)]) == 0
    assert (
        json.loads((out / "result.json").read_text())["settings"]["seed"]
        == 3
        != first["settings"]["seed"]
    )
