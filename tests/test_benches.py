"""Smoke test of benches/compare.py (``--quick``) and correctness of its peers.

No timing is asserted: the quick run's numbers mean nothing. What is checked is that the
report has every section and row with finite numbers, and that every peer of
benches/peers/ integrates the same closed loop as fuzzy_l1's RK4 (J within 1e-6 relative
on a short horizon), which is what makes the benchmark's comparison fair.
"""

from __future__ import annotations

import dataclasses
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fuzzy_l1

BENCHES = Path(__file__).resolve().parents[1] / "benches"  # on pytest's pythonpath

from peers import numba_loop, numpy_loop, skfuzzy_loop  # noqa: E402

PARAMS = np.asarray(fuzzy_l1.PAPER_REFERENCE_PARAMS, dtype=float)
HORIZON = 0.02  # s of simulated time: 2000 RK4 steps, 20 gain updates, 3 samples


def _tables(md: str) -> dict[str, list[dict[str, str]]]:
    """``{section heading: rows}`` for every markdown table under a ``## `` heading."""
    out: dict[str, list[dict[str, str]]] = {}
    for block in re.split(r"^## ", md, flags=re.M)[1:]:
        title, _, body = block.partition("\n")
        lines = [ln for ln in body.splitlines() if ln.startswith("|")]
        if len(lines) < 3:
            continue
        head = [c.strip() for c in lines[0].strip("|").split("|")]
        rows = []
        for ln in lines[2:]:
            cells = [c.strip() for c in ln.strip("|").split("|")]
            if cells and set(cells[0]) <= {"-"}:  # a second table's separator
                continue
            if cells == head or len(cells) != len(head):
                continue
            rows.append(dict(zip(head, cells, strict=True)))
        out[title.strip()] = rows
    return out


def _num(cell: str) -> float:
    return float(cell.replace(",", ""))


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> dict[str, list[dict[str, str]]]:
    out = tmp_path_factory.mktemp("bench") / "RESULTS.md"
    proc = subprocess.run(
        [sys.executable, str(BENCHES / "compare.py"), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    md = out.read_text()
    assert md.strip() in proc.stdout  # printed too
    return _tables(md)


def _section(report, prefix: str) -> list[dict[str, str]]:
    hits = [rows for title, rows in report.items() if title.startswith(prefix)]
    assert hits, f"no section {prefix!r} in {list(report)}"
    return hits[0]


def _finite(rows, columns) -> None:
    for r in rows:
        for c in columns:
            assert math.isfinite(_num(r[c])), (c, r)


def test_machine_section(report):
    rows = _section(report, "Machine")
    # The machine table is key/value with an empty header; the parser drops nothing.
    assert rows is not None


def test_flc_rows(report):
    rows = _section(report, "1.")
    names = [r["implementation"] for r in rows]
    for want in (
        "fuzzy_l1",
        "skfuzzy.control, per point",
        "skfuzzy low-level, per point",
        "skfuzzy-style batch numpy",
        "pyfuzzylite, per point",
        "pyfuzzylite, vectorised",
    ):
        assert any(want in n for n in names), (want, names)
    _finite(rows, ["evaluations/s", "fuzzy_l1 speed-up", "max abs diff vs fuzzy_l1"])
    for r in rows:
        assert _num(r["evaluations/s"]) > 0


def test_fitness_rows(report):
    rows = _section(report, "2.")
    got = {(r["implementation"], r["gain"], r["integrator"]) for r in rows}
    for gain in ("fixed", "fuzzy"):
        for integ in ("rk4", "multirate"):
            assert ("**fuzzy_l1**", gain, integ) in got
    assert ("numpy loop", "fixed", "rk4") in got
    assert ("numpy loop + scikit-fuzzy FLC", "fuzzy", "rk4") in got
    if numba_loop.AVAILABLE:
        assert ("numba loop", "fixed", "rk4") in got
        assert ("numba loop", "fuzzy", "rk4") in got
    time_col = next(c for c in rows[0] if c.startswith("time per"))
    _finite(
        rows,
        [
            time_col,
            "fitnesses/s",
            "time ÷ fuzzy_l1 rk4",
            "time ÷ fuzzy_l1 multirate",
            "J (at horizon timed)",
            "rel. diff to fuzzy_l1 rk4 J",
        ],
    )
    for r in rows:
        # Extrapolated rows say so; the RK4 peers reproduce fuzzy_l1's RK4.
        assert r["extrapolated"] in ("yes", "no")
        if r["implementation"] != "**fuzzy_l1**":
            assert _num(r["rel. diff to fuzzy_l1 rk4 J"]) <= 1e-6, r


def test_agreement_rows(report):
    rows = _section(report, "3.")
    assert {r["case"] for r in rows} == {"1", "2"}
    assert len(rows) >= 6
    _finite(rows, ["J peer", "J fuzzy_l1 rk4", "rel. diff"])
    for r in rows:
        assert _num(r["rel. diff"]) <= 1e-6, r
        assert r["≤ 1e-6"] == "yes"


def test_parallel_and_pso_rows(report):
    par = _section(report, "4.")
    assert [r["workers"] for r in par] == ["1", "2"]
    _finite(par, ["wall (s)", "evaluations/s", "speed-up", "efficiency t1/(w·tw)"])
    assert all(r["costs bit-identical to workers=1"] == "yes" for r in par)
    pso = _section(report, "5.")
    assert pso[0]["run"].startswith("**fuzzy_l1.optimize**")
    _finite(pso[:1], ["wall (s)", "best J"])


# ------------------------------------------------------------------ peer correctness

PEERS = [
    ("numpy loop", None, lambda case: numpy_loop.run(case, HORIZON, None)),
    (
        "numpy loop, exact FLC",
        PARAMS,
        lambda case: numpy_loop.run(case, HORIZON, numpy_loop.exact_gain(PARAMS)),
    ),
    ("scikit-fuzzy loop", PARAMS, lambda case: skfuzzy_loop.run(case, HORIZON, PARAMS)),
    ("numba loop", None, lambda case: numba_loop.run(case, HORIZON, None)),
    ("numba loop, exact FLC", PARAMS, lambda case: numba_loop.run(case, HORIZON, PARAMS)),
]


@pytest.mark.parametrize("case", [1, 2])
@pytest.mark.parametrize(("name", "gain", "run"), PEERS, ids=[p[0] for p in PEERS])
def test_peer_matches_fuzzy_l1_rk4(name, gain, run, case):
    if name.startswith("numba") and not numba_loop.AVAILABLE:
        pytest.skip("numba not installed")
    sc = dataclasses.replace(fuzzy_l1.paper_scenario(case), t_end=HORIZON)
    want = fuzzy_l1.simulate(sc, gain)
    got = run(case)
    assert got.t_end == HORIZON
    assert math.isfinite(got.cost)
    assert got.cost == pytest.approx(want.cost, rel=1e-6, abs=0.0)
    if gain is not None:
        assert got.gain_updates == want.metrics["gain_updates"]


def test_numba_flc_matches_fuzzy_l1():
    """The numba peer's exact centroid is the engine's (random points and the grid)."""
    rng = np.random.default_rng(3)
    b = fuzzy_l1.PAPER_BOUNDS
    grid = np.stack(np.meshgrid(np.linspace(0, 1, 21), np.linspace(0, 1, 21)), -1).reshape(-1, 2)
    pts = np.concatenate([rng.random((300, 2)), grid])
    for p in [PARAMS, b[:, 0], b[:, 1], b[:, 0] + rng.random(9) * (b[:, 1] - b[:, 0])]:
        want = fuzzy_l1.FuzzyGain.paper(p).evaluate_many(pts)
        got = numba_loop.evaluate_many(pts, p)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_analysis_grid_bench_runs_and_saves_the_arrays(tmp_path):
    out = tmp_path / "grid.npz"
    proc = subprocess.run(
        [sys.executable, str(BENCHES / "analysis_grid.py"), "--n", "4", "--save", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "4 k x 3 omega" in proc.stdout and "load average" in proc.stdout
    saved = np.load(out)
    assert saved["l1"].shape == (4, 3) and np.all(saved["l1_lower"] <= saved["l1_upper"])
