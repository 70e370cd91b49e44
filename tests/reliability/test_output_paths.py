"""Files the library writes: every path is checked before any work, and nothing that is
not the library's own file (a stranger's file, a folder, a link, a device, a FIFO) is
ever replaced; every refusal is typed and leaves the path as it was."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from _objectives import sphere
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray

import fuzzy_l1 as f
from fuzzy_l1._tune.checkpoint import load_checkpoint, save_checkpoint
from fuzzy_l1._tune.optimize import optimize
from fuzzy_l1.errors import CheckpointError, OutputError

RUN: dict[str, Any] = {
    "objective": sphere,
    "bounds": [[-1.0, 1.0]] * 3,
    "n_particles": 4,
    "iters": 2,
    "rng": 0,
    "progress": False,
}
POSIX = pytest.mark.skipif(sys.platform == "win32", reason="POSIX file kinds")


class Counting:
    """An objective that counts its calls (the refusals must come before any)."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        self.calls += 1
        out: NDArray[np.float64] = sphere(x)
        return out


def _snapshot(p: Path) -> tuple[str, bytes | None]:
    """What is at ``p`` (kind, and the bytes of a regular file)."""
    if p.is_symlink():
        return ("link:" + os.readlink(p), None)
    if p.is_dir():
        return ("dir", None)
    if p.is_file():
        return ("file", p.read_bytes())
    return ("other" if os.path.lexists(p) else "missing", None)


def _make(kind: str, p: Path, content: bytes) -> None:
    """Puts a thing of ``kind`` at ``p``."""
    if kind == "file":
        p.write_bytes(content)
    elif kind == "dir":
        p.mkdir()
    elif kind == "fifo":
        os.mkfifo(p)
    elif kind == "link-to-file":
        other = p.parent / "elsewhere.txt"
        other.write_bytes(content)
        p.symlink_to(other)
    elif kind == "link-to-checkpoint":
        other = p.parent / "real.ckpt"
        save_checkpoint(other, {"a": 1}, {"b": 2})
        p.symlink_to(other)
    elif kind == "dangling-link":
        p.symlink_to(p.parent / "nowhere")


KINDS = ["file", "dir", "fifo", "link-to-file", "link-to-checkpoint", "dangling-link"]


@POSIX
@settings(
    max_examples=40,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(
    kind=st.sampled_from(KINDS),
    content=st.binary(max_size=64),
    resume=st.booleans(),
)
def test_checkpoint_path_that_is_not_ours_is_refused_before_any_work(
    tmp_path_factory: pytest.TempPathFactory, kind: str, content: bytes, resume: bool
) -> None:
    if content.startswith(b'{"format":"fuzzy_l1.checkpoint"'):
        content = b"x" + content
    p = tmp_path_factory.mktemp("k") / "run.ckpt"
    _make(kind, p, content)
    before = _snapshot(p)
    counting = Counting()
    with pytest.raises(CheckpointError) as info:
        optimize(**{**RUN, "objective": counting}, checkpoint=p, resume=resume)
    assert info.value.field == "checkpoint" and counting.calls == 0
    assert _snapshot(p) == before


@POSIX
@pytest.mark.parametrize("device", ["/dev/null", "/dev/zero"])
def test_checkpoint_on_a_device_is_refused(device: str) -> None:
    if not os.path.exists(device):
        pytest.skip(f"no {device}")
    counting = Counting()
    with pytest.raises(CheckpointError, match="not a regular file"):
        optimize(**{**RUN, "objective": counting}, checkpoint=device)
    assert counting.calls == 0 and not Path(device).is_file()


@pytest.mark.parametrize(
    "where",
    [
        lambda t: t / "missing" / "run.ckpt",  # no such folder
        lambda t: t / "plain.txt" / "run.ckpt",  # the "folder" is a file
    ],
)
def test_bad_checkpoint_folder_is_refused_before_any_work(
    tmp_path: Path, where: Callable[[Path], Path]
) -> None:
    (tmp_path / "plain.txt").write_text("mine")
    counting = Counting()
    with pytest.raises(CheckpointError, match="folder"):
        optimize(**{**RUN, "objective": counting}, checkpoint=where(tmp_path))
    assert counting.calls == 0 and (tmp_path / "plain.txt").read_text() == "mine"


@POSIX
@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root writes anywhere")
def test_unwritable_checkpoint_folder_is_refused(tmp_path: Path) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        with pytest.raises(CheckpointError, match="not writable"):
            optimize(**RUN, checkpoint=ro / "run.ckpt")
    finally:
        ro.chmod(0o700)


def test_own_checkpoint_is_overwritten_without_resume(tmp_path: Path) -> None:
    p = tmp_path / "run.ckpt"
    optimize(**RUN, checkpoint=p)
    optimize(**{**RUN, "rng": 1}, checkpoint=p)  # ours: replaced
    assert load_checkpoint(p)[0]["seed"] == 1


def test_old_or_foreign_versions_are_refused(tmp_path: Path) -> None:
    p = tmp_path / "run.ckpt"
    optimize(**RUN, checkpoint=p)
    text = p.read_text().replace('"version":2', '"version":1', 1)
    p.write_text(text)
    with pytest.raises(CheckpointError, match="version"):
        optimize(**RUN, checkpoint=p, resume=True)
    assert p.read_text() == text


@POSIX
@settings(max_examples=12, derandomize=True, deadline=None)
@given(kind=st.sampled_from(KINDS), content=st.binary(max_size=32))
def test_result_and_experiment_files_never_replace_a_stranger(kind: str, content: bytes) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        res = optimize(**RUN)
        for name, write in (
            ("r.json", res.to_json),
            ("s.toml", lambda p: f.paper_scenario(1, t_end=0.1).to_toml(p)),
        ):
            p = Path(d) / name
            _make(kind, p, content)
            before = _snapshot(p)
            with pytest.raises(OutputError):
                write(p)
            assert _snapshot(p) == before
            for q in Path(d).iterdir():
                if q.is_symlink() or q.is_dir():
                    os.unlink(q) if q.is_symlink() else q.rmdir()
                else:
                    q.unlink()


def test_result_and_experiment_files_replace_their_own(tmp_path: Path) -> None:
    res = optimize(**RUN)
    res.to_json(tmp_path / "r.json")
    res.to_json(tmp_path / "r.json")
    assert f.OptimizeResult.from_json(tmp_path / "r.json").x.tobytes() == res.x.tobytes()
    sc = f.paper_scenario(1, t_end=0.1)
    sc.to_toml(tmp_path / "s.toml")
    sc.to_toml(tmp_path / "s.toml")
    assert f.Scenario.from_toml(tmp_path / "s.toml") == sc
