"""Tests of the optimize() driver, checkpoints and OptimizeResult.

They use ``objective=`` mode (analytic functions from ``_objectives``) so they run
without the compiled core; one test fakes the core-backed modules to check the
default-problem plumbing.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from _objectives import InterruptAfter, nan_objective, rastrigin, slow_sphere, sphere, wrong_length

from fuzzy_l1._tune import evaluate as evaluate_module
from fuzzy_l1._tune import optimize as optimize_module
from fuzzy_l1._tune import problem as problem_module
from fuzzy_l1._tune import result as result_module
from fuzzy_l1._tune.checkpoint import load_checkpoint, save_checkpoint
from fuzzy_l1._tune.optimize import optimize
from fuzzy_l1._tune.pso import ParticleSwarm
from fuzzy_l1._tune.result import OptimizeResult
from fuzzy_l1.errors import (
    CheckpointError,
    ConfigError,
    NonFiniteError,
    OutOfRangeError,
    ShapeError,
)

BOX = [[-5.12, 5.12]] * 9
BASE = {
    "objective": rastrigin,
    "bounds": BOX,
    "n_particles": 20,
    "iters": 12,
    "rng": 5,
    "progress": False,
}


def same_run(a: OptimizeResult, b: OptimizeResult) -> None:
    """Bit-identical outcome, ignoring wall-clock times."""
    assert a.x.tobytes() == b.x.tobytes()
    assert a.fun == b.fun and a.nit == b.nit and a.nfev == b.nfev
    assert a.population.tobytes() == b.population.tobytes()
    assert a.population_costs.tobytes() == b.population_costs.tobytes()
    strip = [{k: v for k, v in h.items() if k != "elapsed"} for h in a.history]
    assert strip == [{k: v for k, v in h.items() if k != "elapsed"} for h in b.history]


# --------------------------------------------------------------------- basics
def test_result_fields_and_driver_matches_swarm() -> None:
    res = optimize(**BASE)
    assert res.success and res.status == 0 and res.message == "maximum number of iterations reached"
    assert res.nit == 12 and res.nfev == 12 * 20 and len(res.history) == 12
    assert (
        res.x.shape == (9,)
        and res.population.shape == (20, 9)
        and res.population_costs.shape == (20,)
    )
    assert res.fun == rastrigin(res.x[None])[0]
    assert res.gain is None and res.output_mfs is None and res.scenario is None
    assert res.problem == "objective" and res.settings["seed"] == 5 and res.settings["c1"] == 2.0
    best = res.history_array("best")
    assert np.all(np.diff(best) <= 0) and best[-1] == res.fun
    assert [h["generation"] for h in res.history] == list(range(1, 13))
    assert res.history[0]["inertia"] == 1.0 and res.history[1]["inertia"] == 0.99
    assert all(h["worst"] >= h["mean"] >= h["best"] for h in res.history[:1])
    # optimize is a thin driver: the same seed by hand gives the same best.
    sw = ParticleSwarm(BOX, n_particles=20, rng=5)
    for _ in range(12):
        sw.tell(rastrigin(sw.ask()))
    assert sw.best_x.tobytes() == res.x.tobytes()
    text = repr(res)
    assert "message" in text and "fun" in text and "[12 generations]" in text
    with pytest.raises(AttributeError):
        res.no_such_key  # noqa: B018


def test_result_json_round_trip(tmp_path: Path) -> None:
    res = optimize(**BASE)
    path = tmp_path / "result.json"
    res.to_json(path)
    back = OptimizeResult.from_json(path)
    same_run(res, back)
    assert back.history == res.history and back.settings == res.settings
    assert back.gain is None and back.message == res.message
    json.loads(path.read_text())  # plain JSON


def test_progress_bar_goes_to_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    optimize(**{**BASE, "iters": 3, "progress": True})
    err = capsys.readouterr().err
    assert "3/3" in err and "best=" in err and "evals_s=" in err
    optimize(**{**BASE, "iters": 3})
    assert capsys.readouterr().err == ""


# --------------------------------------------------------------------- executors
def test_same_result_locally_chunked_and_on_threads() -> None:
    local = optimize(**BASE)
    same_run(local, optimize(**BASE, chunk_size=7))
    # Default chunks: ceil(20 / (2 * 4)) = 3 rows.
    with ThreadPoolExecutor(max_workers=4) as pool:
        same_run(local, optimize(**BASE, executor=pool))
    with ThreadPoolExecutor(max_workers=3) as pool:
        same_run(local, optimize(**BASE, executor=pool, chunk_size=1))


def test_same_result_on_processes() -> None:
    local = optimize(**BASE)
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
        same_run(local, optimize(**BASE, executor=pool))


def test_same_result_on_dask_local_cluster() -> None:
    distributed = pytest.importorskip("distributed")
    local = optimize(**BASE)
    with (
        distributed.LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        # Workers import _objectives by reference: make sure they can, so the test
        # exercises real pickling across processes.
        client.run(lambda: __import__("_objectives"))
        same_run(local, optimize(**BASE, executor=client))


# --------------------------------------------------------------------- checkpoints
def stop_after(n: int):
    def callback(r: OptimizeResult) -> None:
        if r.nit >= n:
            raise StopIteration

    return callback


def test_resume_after_stop_is_bit_identical(tmp_path: Path) -> None:
    ck = tmp_path / "run.ckpt"
    full = optimize(**{**BASE, "iters": 6})
    part = optimize(**{**BASE, "iters": 6}, checkpoint=ck, callback=stop_after(3))
    assert (
        part.nit == 3
        and part.status == 2
        and part.message == "stopped by callback"
        and part.success
    )
    assert load_checkpoint(ck)[1]["swarm"]["iteration"] == 3
    resumed = optimize(**{**BASE, "iters": 6}, checkpoint=ck, resume=True)
    same_run(full, resumed)
    assert resumed.elapsed >= resumed.history[2]["elapsed"]
    assert not list(tmp_path.glob(".*.tmp"))  # no temp files left behind


def test_resume_complete_run_does_no_work_and_can_extend(tmp_path: Path) -> None:
    ck = tmp_path / "run.ckpt"
    first = optimize(**{**BASE, "iters": 4}, checkpoint=ck)
    calls = []

    def counting(x):
        calls.append(len(x))
        return rastrigin(x)

    again = optimize(**{**BASE, "iters": 4}, checkpoint=ck, resume=True)
    same_run(first, again)
    longer = optimize(**{**BASE, "iters": 8}, checkpoint=ck, resume=True)
    same_run(optimize(**{**BASE, "iters": 8}), longer)
    # A different objective is a different run, even if it computes the same thing.
    with pytest.raises(CheckpointError, match="objective"):
        optimize(**{**BASE, "objective": counting}, checkpoint=ck, resume=True)
    assert calls == []


def test_resume_missing_file_starts_fresh(tmp_path: Path) -> None:
    res = optimize(**BASE, checkpoint=tmp_path / "nope.ckpt", resume=True)
    same_run(optimize(**BASE), res)
    assert (tmp_path / "nope.ckpt").exists()


@pytest.mark.parametrize(
    "change",
    [
        {"n_particles": 21},
        {"bounds": [[-5.0, 5.0]] * 9},
        {"bounds": [[-5.12, 5.12]] * 8},
        {"c1": 1.5},
        {"inertia_decay": 0.98},
        {"vmax_divisor": 5.0},
        {"rng": 6},
        {"objective": sphere},
    ],
)
def test_mismatched_checkpoint_raises(tmp_path: Path, change: dict) -> None:
    ck = tmp_path / "run.ckpt"
    optimize(**{**BASE, "iters": 2}, checkpoint=ck)
    with pytest.raises(CheckpointError) as info:
        optimize(**{**BASE, **change}, checkpoint=ck, resume=True)
    assert info.value.field == "checkpoint"


def test_unknown_seed_is_not_compared(tmp_path: Path) -> None:
    ck = tmp_path / "run.ckpt"
    optimize(**{**BASE, "iters": 2}, checkpoint=ck)
    res = optimize(
        **{**BASE, "rng": np.random.default_rng(0), "iters": 3},
        checkpoint=ck,
        resume=True,
    )
    assert res.nit == 3


@pytest.mark.parametrize(
    "content",
    [
        "",
        "not json",
        '{"format": "fuzzy_l1.checkpoint", "version": 1, "fingerpr',
        '{"format": "something else", "version": 1}',
        '{"format": "fuzzy_l1.checkpoint", "version": 99, "fingerprint": {}, "payload": {}}',
        "[1, 2, 3]",
    ],
)
def test_corrupt_checkpoint_raises(tmp_path: Path, content: str) -> None:
    ck = tmp_path / "run.ckpt"
    ck.write_text(content)
    with pytest.raises(CheckpointError):
        optimize(**BASE, checkpoint=ck, resume=True)


def test_corrupt_payload_raises(tmp_path: Path) -> None:
    ck = tmp_path / "run.ckpt"
    optimize(**{**BASE, "iters": 2}, checkpoint=ck)
    fingerprint, payload = load_checkpoint(ck)
    payload["history"] = payload["history"][:1]  # inconsistent with the swarm state
    save_checkpoint(ck, fingerprint, payload)
    with pytest.raises(CheckpointError, match="corrupt"):
        optimize(**BASE, checkpoint=ck, resume=True)
    del payload["swarm"]["velocities"]
    save_checkpoint(ck, fingerprint, payload)
    with pytest.raises(CheckpointError, match="corrupt"):
        optimize(**BASE, checkpoint=ck, resume=True)


def test_interrupted_write_keeps_previous_checkpoint(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    ck = tmp_path / "run.ckpt"
    save_checkpoint(ck, {"a": 1}, {"b": 2})

    def boom(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        save_checkpoint(ck, {"a": 1}, {"b": 3})
    assert load_checkpoint(ck) == ({"a": 1}, {"b": 2})
    assert [p.name for p in tmp_path.iterdir()] == ["run.ckpt"]


def test_keyboard_interrupt_keeps_last_generation_and_resumes(tmp_path: Path) -> None:
    ck = tmp_path / "run.ckpt"
    run = {**BASE, "iters": 6, "checkpoint": ck}
    with pytest.raises(KeyboardInterrupt):
        optimize(**{**run, "objective": InterruptAfter(3)})
    assert load_checkpoint(ck)[1]["swarm"]["iteration"] == 3
    resumed = optimize(**{**run, "objective": InterruptAfter(-1)}, resume=True)
    same_run(optimize(**{**BASE, "iters": 6}), resumed)


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_ctrl_c_leaves_a_valid_checkpoint(tmp_path: Path) -> None:
    ck = tmp_path / "run.ckpt"
    script = textwrap.dedent(
        f"""
        from _objectives import slow_sphere  # on PYTHONPATH, from this run's sys.path
        from fuzzy_l1._tune.optimize import optimize
        optimize(objective=slow_sphere, bounds=[[-1.0, 1.0]] * 3, n_particles=4, iters=1000,
                 rng=0, checkpoint={str(ck)!r}, progress=False,
                 callback=lambda r: print("gen", r.nit, flush=True))
        """
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen(
        [sys.executable, "-c", script],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    watchdog = threading.Timer(60.0, proc.kill)  # never hang the suite
    watchdog.start()
    try:
        for line in proc.stdout:
            if line.strip() == "gen 2":
                break
        proc.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        proc.wait(timeout=10)
        waited = time.monotonic() - t0
    finally:
        watchdog.cancel()
        proc.kill()
        _, err = proc.communicate()  # also closes the pipes
    assert waited < 2.0
    assert proc.returncode != 0 and "KeyboardInterrupt" in err
    _, payload = load_checkpoint(ck)
    done = payload["swarm"]["iteration"]
    assert done >= 2 and len(payload["history"]) == done
    # ... and it resumes.
    res = optimize(
        objective=slow_sphere,
        bounds=[[-1.0, 1.0]] * 3,
        n_particles=4,
        iters=done + 1,
        rng=0,
        checkpoint=ck,
        resume=True,
        progress=False,
    )
    assert res.nit == done + 1


# --------------------------------------------------------------------- early stops
def flat(x: np.ndarray) -> np.ndarray:
    return np.ones(len(x))


def test_max_stall_on_a_flat_objective() -> None:
    res = optimize(**{**BASE, "objective": flat, "iters": 50}, max_stall=4)
    # 1 improving generation, then 4 flat ones.
    assert res.status == 1 and res.success and res.nit == 5
    assert "stalled" in res.message


def test_ftol_counts_small_improvements_as_stall() -> None:
    loose = optimize(**{**BASE, "iters": 200}, max_stall=3, ftol=0.5)
    strict = optimize(**{**BASE, "iters": 200}, max_stall=3)
    assert loose.status == 1 and loose.nit < strict.nit


def test_max_time_stops_early() -> None:
    t0 = time.perf_counter()
    res = optimize(**{**BASE, "objective": slow_sphere, "iters": 100}, max_time=0.5)
    assert time.perf_counter() - t0 < 2.0
    assert res.status == 3 and res.success and res.message == "maximum time reached"
    assert 1 <= res.nit < 100


def test_callback_sees_progress_and_can_stop() -> None:
    seen = []

    def cb(r: OptimizeResult) -> None:
        seen.append((r.nit, r.nfev, r.fun, len(r.history)))
        assert r.population.shape == (20, 9) and r.x.shape == (9,)
        if r.nit == 4:
            raise StopIteration

    res = optimize(**BASE, callback=cb)
    assert res.nit == 4 and res.status == 2 and res.success
    assert [s[0] for s in seen] == [1, 2, 3, 4] and seen[-1][1] == 80 and seen[-1][2] == res.fun


# --------------------------------------------------------------------- validation
@pytest.mark.parametrize(
    ("change", "error", "field"),
    [
        ({"n_particles": 1}, OutOfRangeError, "n_particles"),
        ({"iters": 0}, OutOfRangeError, "iters"),
        ({"iters": 1.5}, ConfigError, "iters"),
        ({"workers": 0}, OutOfRangeError, "workers"),
        ({"chunk_size": 0}, OutOfRangeError, "chunk_size"),
        ({"max_stall": 0}, OutOfRangeError, "max_stall"),
        ({"ftol": -1.0}, OutOfRangeError, "ftol"),
        ({"ftol": np.nan}, NonFiniteError, "ftol"),
        ({"max_time": 0.0}, OutOfRangeError, "max_time"),
        ({"bounds": None}, ShapeError, "bounds"),
        ({"bounds": [[0.0, 1.0, 2.0]]}, ShapeError, "bounds"),
        ({"bounds": [[1.0, 0.0]]}, OutOfRangeError, "bounds"),
        ({"w0": np.inf}, NonFiniteError, "w0"),
        ({"c1": -2.0}, OutOfRangeError, "c1"),
        ({"inertia_decay": 1.5}, OutOfRangeError, "inertia_decay"),
        ({"vmax_divisor": -1.0}, OutOfRangeError, "vmax_divisor"),
        ({"rng": "x"}, ConfigError, "rng"),
        ({"callback": 3}, ConfigError, "callback"),
        ({"executor": object()}, ConfigError, "executor"),
        ({"objective": 3}, ConfigError, "objective"),
        ({"resume": True}, ConfigError, "resume"),
        ({"checkpoint": 3}, ConfigError, "checkpoint"),
        ({"objective": nan_objective}, NonFiniteError, "objective"),
        ({"objective": wrong_length}, ShapeError, "objective"),
    ],
)
def test_bad_arguments_raise_typed_errors(change: dict, error: type, field: str) -> None:
    with pytest.raises(error) as info:
        optimize(**{**BASE, **change})
    assert info.value.field == field


# --------------------------------------------------------------------- paper mode
def test_paper_mode_uses_the_core_modules(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """Default problem plumbing, with stand-ins for the core-backed modules."""
    calls: dict[str, list] = {"scenario": [], "cost": []}

    class FakeScenario:
        def to_dict(self) -> dict:
            return {"case": 1, "t_final": 8.0}

    def paper_scenario(case: int, integrator: str | None = None) -> FakeScenario:
        calls["scenario"].append((case, integrator))
        return FakeScenario()

    def cost_batch(scenario, params, workers=None):
        calls["cost"].append((type(scenario).__name__, params.shape, workers))
        return sphere(params)

    class FuzzyGain:
        @classmethod
        def paper(cls, x):
            return ("gain", tuple(x))

    # The driver and the evaluator take these names from the core-backed modules at
    # import; the stand-ins replace them where they are looked up.
    fakes = {
        problem_module: {
            "paper_scenario": paper_scenario,
            "PAPER_BOUNDS": np.array([[0.0, 1.0]] * 9),
        },
        optimize_module: {
            "paper_output_mfs": lambda x: np.reshape(np.concatenate([x, x[:6]]), (5, 3)),
            "FuzzyGain": FuzzyGain,
        },
        evaluate_module: {"cost_batch": cost_batch},
        result_module: {"FuzzyGain": FuzzyGain},  # rebuilds the gain after from_json
    }
    for mod, names in fakes.items():
        for name, value in names.items():
            monkeypatch.setattr(mod, name, value)

    res = optimize(n_particles=6, iters=3, rng=1, workers=2, progress=False)
    assert calls["scenario"] == [(1, None)]  # the shipped file's integrator: multirate
    assert calls["cost"] == [("FakeScenario", (6, 9), 2)] * 3
    assert res.problem == "paper" and res.gain == ("gain", tuple(res.x))
    assert res.output_mfs.shape == (5, 3) and isinstance(res.scenario, FakeScenario)
    assert res.to_dict()["scenario"] == {"case": 1, "t_final": 8.0}
    res.to_json(tmp_path / "r.json")
    back = OptimizeResult.from_json(tmp_path / "r.json")
    assert "gain" not in back and back.gain == res.gain  # rebuilt lazily from x
    assert back.output_mfs.tobytes() == res.output_mfs.tobytes()


def test_default_paper_problem_with_the_real_core(tmp_path: Path) -> None:
    """The main job with no arguments but sizes: case 1, 8 s, multirate, tuned FuzzyGain."""
    import fuzzy_l1

    res = optimize(n_particles=4, iters=2, rng=3, progress=False)
    assert res.problem == "paper" and res.nfev == 8 and res.nit == 2
    assert res.scenario.integrator.kind == "multirate" and res.scenario.t_end == 8.0
    assert isinstance(res.gain, fuzzy_l1.FuzzyGain)
    assert np.all(res.x >= fuzzy_l1.PAPER_BOUNDS[:, 0]) and np.all(
        res.x <= fuzzy_l1.PAPER_BOUNDS[:, 1]
    )
    again = fuzzy_l1.cost_batch(res.scenario, res.x[None, :])[0]
    assert again == res.fun
    np.testing.assert_array_equal(res.output_mfs, fuzzy_l1.paper_output_mfs(res.x))
    res.to_json(tmp_path / "r.json")
    back = OptimizeResult.from_json(tmp_path / "r.json")
    assert back.fun == res.fun and np.array_equal(back.x, res.x)
    assert fuzzy_l1.simulate(res.scenario, back.gain).cost == res.fun
