"""Checkpoints under fault injection: random single-byte corruptions are each refused
(the file left as it was) or resumed bit-identically; ``kill -9`` at random moments of a
run never leaves a checkpoint that does not load, and the chain of resumes ends where an
uninterrupted run ends, bit for bit."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from _workloads import ticking_sphere
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzy_l1._limits import MAX_ITERS
from fuzzy_l1._tune.checkpoint import load_checkpoint
from fuzzy_l1._tune.optimize import optimize
from fuzzy_l1._tune.result import OptimizeResult
from fuzzy_l1.errors import CheckpointError

BOX = [[-2.0, 2.0]] * 4
RUN: dict[str, Any] = {
    "objective": ticking_sphere,
    "bounds": BOX,
    "n_particles": 6,
    "rng": 11,
    "progress": False,
}


def same_run(a: OptimizeResult, b: OptimizeResult) -> None:
    """Bit-identical outcome, ignoring wall-clock times."""
    assert a.x.tobytes() == b.x.tobytes() and a.fun == b.fun
    assert (a.nit, a.nfev) == (b.nit, b.nfev)
    assert a.population.tobytes() == b.population.tobytes()
    assert a.population_costs.tobytes() == b.population_costs.tobytes()
    strip = [{k: v for k, v in h.items() if k != "elapsed"} for h in a.history]
    assert strip == [{k: v for k, v in h.items() if k != "elapsed"} for h in b.history]


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[bytes, OptimizeResult]:
    """A checkpoint after 3 of 5 generations, and the uninterrupted 5-generation run."""
    ck = tmp_path_factory.mktemp("ck") / "run.ckpt"

    def stop(r: OptimizeResult) -> None:
        if r.nit >= 3:
            raise StopIteration

    optimize(**RUN, iters=5, checkpoint=ck, callback=stop)
    return ck.read_bytes(), optimize(**RUN, iters=5)


#: Outcomes of the corruption cases, for the figures in docs/RELIABILITY.md.
OUTCOMES: dict[str, int] = {"refused": 0, "resumed": 0}


@settings(
    max_examples=100,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(where=st.floats(0.0, 1.0, exclude_max=True), byte=st.integers(0, 255))
def test_single_byte_corruption_is_refused_or_resumes_identically(
    written: tuple[bytes, OptimizeResult], tmp_path: Path, where: float, byte: int
) -> None:
    original, full = written
    i = int(where * len(original))
    if original[i] == byte:
        byte = (byte + 1) % 256
    corrupt = original[:i] + bytes([byte]) + original[i + 1 :]
    ck = tmp_path / f"c{i}_{byte}.ckpt"
    ck.write_bytes(corrupt)
    try:
        res = optimize(**RUN, iters=5, checkpoint=ck, resume=True)
    except CheckpointError as exc:
        assert exc.field == "checkpoint"
        assert ck.read_bytes() == corrupt  # refused: the file is untouched
        OUTCOMES["refused"] += 1
        return
    same_run(full, res)
    OUTCOMES["resumed"] += 1


_SCRIPT = textwrap.dedent(
    """
    import sys
    from _workloads import ticking_sphere
    from fuzzy_l1._tune.optimize import optimize
    print("ready", flush=True)
    optimize(objective=ticking_sphere, bounds={box!r}, n_particles=6, rng=11,
             progress=False, iters={iters}, checkpoint=sys.argv[1], resume=True)
    print("done", flush=True)
    """
)


def _kill_chain(tmp_path: Path, kills: int, iters: int, seed: int) -> tuple[int, int]:
    """Runs the optimisation in subprocesses, each resuming the last checkpoint and
    killed with SIGKILL a random time after it is ready, until ``kills`` kills have
    landed; checks the checkpoint after each. Returns ``(kills, restarts)``."""
    ck = tmp_path / "run.ckpt"
    script = _SCRIPT.format(box=BOX, iters=iters)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    rng = np.random.default_rng(seed)
    landed = restarts = 0
    while landed < kills:
        restarts += 1
        assert restarts < 2 * kills, "the processes end before they can be killed"
        proc = subprocess.Popen(
            [sys.executable, "-c", script, str(ck)],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
            env=env,
        )
        try:
            assert proc.stdout is not None
            assert proc.stdout.readline().strip() == "ready"
            time.sleep(float(rng.uniform(0.0, 0.25)))
            proc.send_signal(signal.SIGKILL)
            proc.wait(timeout=30)
        finally:
            proc.kill()
            proc.communicate()
        if proc.returncode == -signal.SIGKILL:
            landed += 1
        if ck.exists():
            _, payload = load_checkpoint(ck)  # never partial, never corrupt
            assert len(payload["history"]) == payload["swarm"]["iteration"]
        assert not [p for p in tmp_path.iterdir() if p.name != "run.ckpt" and "tmp" not in p.name]
    return landed, restarts


def _resume_matches(tmp_path: Path) -> int:
    """Resumes the chain's last checkpoint for 3 more generations and compares with an
    uninterrupted run of as many; returns the generations the chain had completed."""
    ck = tmp_path / "run.ckpt"
    done = int(load_checkpoint(ck)[1]["swarm"]["iteration"])
    res = optimize(**RUN, iters=done + 3, checkpoint=ck, resume=True)
    same_run(optimize(**RUN, iters=done + 3), res)
    return done


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_kill9_at_random_moments_resumes_bit_identically(tmp_path: Path) -> None:
    landed, _ = _kill_chain(tmp_path, kills=20, iters=MAX_ITERS, seed=20)
    assert landed == 20
    assert _resume_matches(tmp_path) > 0


@pytest.mark.slow
@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_kill9_many_times_resumes_bit_identically(tmp_path: Path) -> None:
    landed, _ = _kill_chain(tmp_path, kills=100, iters=MAX_ITERS, seed=100)
    assert landed == 100
    assert _resume_matches(tmp_path) > 0
