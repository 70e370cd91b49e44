"""Sizes from a number or a file are bounded by the stated limits (fuzzy_l1._limits,
docs/RELIABILITY.md): beyond them a typed error names the limit, before any memory is
taken or any byte is read. File reads take regular files only (a FIFO does not block,
``/dev/zero`` is not read), and nesting in TOML and JSON is bounded."""

from __future__ import annotations

import json
import os
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from _objectives import sphere

import fuzzy_l1 as f
from fuzzy_l1 import _limits as L
from fuzzy_l1 import expressions
from fuzzy_l1.errors import (
    CheckpointError,
    ConfigError,
    InputFileError,
    OutOfRangeError,
    ScenarioFileError,
)

POSIX = pytest.mark.skipif(sys.platform == "win32", reason="POSIX file kinds")


def test_surface_size_is_bounded() -> None:
    g = f.FuzzyGain.paper()
    with pytest.raises(OutOfRangeError, match=str(L.MAX_SURFACE_N)):
        g.surface(10**5)
    with pytest.raises(ConfigError):
        g.surface(True)


def test_evaluate_many_size_is_bounded_before_allocation() -> None:
    # A zero-stride view: 2 * 10**8 numbers that take no memory; converting them would.
    huge = np.broadcast_to(np.zeros(2), (L.MAX_EVAL_POINTS + 1, 2))
    with pytest.raises(OutOfRangeError, match="limit"):
        f.FuzzyGain.paper().evaluate_many(huge)


@pytest.mark.parametrize(
    ("kwargs", "limit"),
    [
        ({"n_particles": 10**12}, L.MAX_PARTICLES),
        ({"iters": 10**9}, L.MAX_ITERS),
        ({"n_particles": 50_000, "bounds": [[0.0, 1.0]] * 1000}, L.MAX_SWARM_SIZE),
    ],
)
def test_swarm_sizes_are_bounded(kwargs: dict[str, Any], limit: int) -> None:
    args = {"objective": sphere, "bounds": [[0.0, 1.0]], "progress": False, **kwargs}
    with pytest.raises(OutOfRangeError, match=str(limit)):
        f.optimize(**args)


def test_particle_swarm_size_is_bounded() -> None:
    with pytest.raises(OutOfRangeError, match=str(L.MAX_PARTICLES)):
        f.ParticleSwarm([[0.0, 1.0]], n_particles=10**12)


def test_expression_evaluation_size_is_bounded() -> None:
    t = np.broadcast_to(0.0, (L.MAX_EVAL_POINTS + 1,))
    with pytest.raises(OutOfRangeError, match="limit"):
        expressions.evaluate("sin(t)", t=t, context="reference")


def _big_sparse(p: Path, size: int, head: bytes = b"") -> Path:
    with open(p, "wb") as fh:
        fh.write(head)
        fh.truncate(size)  # sparse: no disk used
    return p


def test_oversized_files_are_refused_before_reading(tmp_path: Path) -> None:
    toml = _big_sparse(tmp_path / "big.toml", L.MAX_TEXT_FILE_BYTES + 1)
    with pytest.raises(ScenarioFileError, match="limit"):
        f.load_experiment(toml)
    js = _big_sparse(tmp_path / "big.json", L.MAX_DATA_FILE_BYTES + 1)
    with pytest.raises(InputFileError, match="limit"):
        f.OptimizeResult.from_json(js)
    ck = _big_sparse(
        tmp_path / "big.ckpt", L.MAX_DATA_FILE_BYTES + 1, b'{"format":"fuzzy_l1.checkpoint"'
    )
    with pytest.raises(CheckpointError, match="limit"):
        f.optimize(objective=sphere, bounds=[[0, 1]], progress=False, checkpoint=ck, resume=True)
    csv = _big_sparse(tmp_path / "big.csv", L.MAX_DATA_FILE_BYTES + 1)
    with pytest.raises(InputFileError, match="limit"):
        f.Reference.from_csv(csv)


@POSIX
def test_devices_and_fifos_are_not_read(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    readers = [
        (f.load_experiment, ScenarioFileError),
        (f.OptimizeResult.from_json, InputFileError),
        (f.Reference.from_csv, InputFileError),
    ]
    for path in ([Path("/dev/zero")] if os.path.exists("/dev/zero") else []) + [fifo]:
        for read, err in readers:
            done = threading.Event()
            caught: list[BaseException] = []

            def run(
                read: Callable[[Path], object] = read,
                path: Path = path,
                caught: list[BaseException] = caught,
                done: threading.Event = done,
            ) -> None:
                try:
                    read(path)
                except BaseException as exc:  # noqa: BLE001 - recorded, checked below
                    caught.append(exc)
                done.set()

            threading.Thread(target=run, daemon=True).start()
            assert done.wait(10.0), f"{read.__qualname__}({path}) blocked"
            assert caught and isinstance(caught[0], err), caught
            assert "not a regular file" in str(caught[0])


def test_toml_nesting_is_bounded(tmp_path: Path) -> None:
    deep = "x = " + "[" * 200 + "]" * 200 + "\n"
    with pytest.raises(ScenarioFileError, match="nested"):
        f.Experiment.from_toml_text(deep)
    very = "x = " + "[" * 100_000 + "]" * 100_000 + "\n"
    p = tmp_path / "deep.toml"
    p.write_text(very)
    with pytest.raises(ScenarioFileError, match="nested"):
        f.load_experiment(p)
    tables = "[" + ".".join(["a"] * 200) + "]\nx = 1\n"
    with pytest.raises(ScenarioFileError, match="nested"):
        f.Experiment.from_toml_text(tables)


def test_json_nesting_is_bounded(tmp_path: Path) -> None:
    for depth in (100, 100_000):
        p = tmp_path / f"deep{depth}.json"
        p.write_text('{"x": ' + "[" * depth + "]" * depth + ', "fun": 0, "nit": 1, "nfev": 1}')
        with pytest.raises(InputFileError, match="nested"):
            f.OptimizeResult.from_json(p)
    ok = tmp_path / "ok.json"
    ok.write_text(json.dumps({"x": [1.0], "fun": 0.0, "nit": 1, "nfev": 2}))
    assert f.OptimizeResult.from_json(ok).x.tolist() == [1.0]


def test_sum_references_nest_boundedly() -> None:
    ref = f.Reference()
    for _ in range(L.MAX_NESTING - 1):
        ref = f.Reference(kind="sum", terms=(ref,))
    with pytest.raises(OutOfRangeError, match="nested"):
        f.Reference(kind="sum", terms=(ref,))


@pytest.mark.parametrize("workers", [1025, 2**63, 2**64, 10**30])
def test_workers_beyond_the_core_limit_are_one_typed_error(workers):
    sc = f.paper_scenario(1, t_end=0.05)
    with pytest.raises(f.errors.OutOfRangeError, match="1 to 1024") as e:
        f.cost_batch(sc, f.PAPER_REFERENCE_PARAMS[None, :], workers=workers)
    assert e.value.field == "workers"
