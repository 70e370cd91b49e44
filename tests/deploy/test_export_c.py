"""The exported C against the Rust controller, bit for bit: the inputs recorded from
``simulate(controller="discrete")`` on the paper's cases 1–3 (fixed and fuzzy gain,
:data:`~_exports.STEPS` samples each) replayed into the C built with the host ``cc``
under ``-std=c99 -Wall -Wextra -Werror -pedantic -O2 -ffp-contract=off``; every ``u``,
``k``, ``u_ad``, ``σ̂``, ``ξ`` and ``x̂`` must have the Rust value's bits."""

from __future__ import annotations

import dataclasses
import re
import subprocess

import numpy as np
import pytest
from _exports import CASES, STEPS, TS, source, write
from _toolchain import STRICT, build_host, need

from fuzzy_l1 import deploy, paper_scenario
from fuzzy_l1._native import _core
from fuzzy_l1.errors import OutOfRangeError, OutputError

SOURCES = ("l1_ctrl.c", "l1_ctrl_vectors.c", "l1_ctrl_test.c")


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    return tmp_path_factory.mktemp("exports")


def _replay(folder, tmp_path):
    exe = build_host(tmp_path, [folder / s for s in SOURCES], extra=["-DL1_CTRL_TEST_MAIN"])
    return subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)


def _steps(folder):
    text = (folder / "l1_ctrl_vectors.h").read_text()
    return int(re.search(r"#define L1_CTRL_VEC_STEPS (\d+)", text).group(1))


@pytest.mark.parametrize(("case", "gain"), CASES)
def test_host_c_reproduces_the_rust_controller_bit_for_bit_f64(root, tmp_path, case, gain):
    folder = write(root, case, gain, "f64")
    steps = _steps(folder)
    if (case, gain) == (3, "fixed"):
        # Case 3 diverges under the fixed gain, sampled or not (the paper's point): the
        # vectors hold every sample up to the divergence, the states growing by 1e5.
        assert 100 < steps < STEPS
    else:
        assert steps == STEPS
    proc = _replay(folder, tmp_path)
    assert proc.stdout == f"{steps} steps, 0 differ: bit-identical\n", proc.stdout
    assert proc.returncode == 0


@pytest.mark.parametrize("gain", ["fixed", "fuzzy"])
def test_host_c_reproduces_the_rust_controller_bit_for_bit_f32(root, tmp_path, gain):
    proc = _replay(write(root, 1, gain, "f32"), tmp_path)
    assert proc.stdout == f"{STEPS} steps, 0 differ: bit-identical\n", proc.stdout


def test_the_vectors_are_the_simulation_s_own_steps(root):
    """The recorded outputs equal what the simulation's controller returned: u and k in
    its record, x̂ after each step (so the inputs are the ones the simulation used)."""
    src = source(3, "fuzzy", "f64")
    sc = dataclasses.replace(src.scenario, sample_dt=TS)
    raw = _core.simulate_discrete(sc.model, src.system, TS, "f64", 0, True)
    text = (write(root, 3, "fuzzy", "f64") / "l1_ctrl_vectors.c").read_text()
    body = text.split("l1_ctrl_vec_out[L1_CTRL_VEC_STEPS][L1_CTRL_VEC_OUT] = {", 1)[1]
    rows = re.findall(r"\{([^{}]*)\}", body)
    out = np.array([[float.fromhex(v.strip()) for v in r.split(",")] for r in rows])
    assert out.shape == (STEPS, 3 + 2 * 2 + 1)
    np.testing.assert_array_equal(out[:, 0], raw["u"][:STEPS])
    np.testing.assert_array_equal(out[:, 1], raw["k"][:STEPS])
    # The simulation records x̂ at t_j after stepping: the prediction for t_j+1.
    np.testing.assert_array_equal(out[:, 6:8], raw["x_hat"][:STEPS])
    assert len(np.unique(out[:, 1])) > 10, "the fuzzy gain must move during the run"


def test_a_changed_vector_is_reported(root, tmp_path):
    folder = write(root, 1, "fuzzy", "f64")
    bad = tmp_path / "bad"
    bad.mkdir()
    for name in (*SOURCES, "l1_ctrl.h", "l1_ctrl_vectors.h"):
        (bad / name).write_bytes((folder / name).read_bytes())
    text = (bad / "l1_ctrl_vectors.c").read_text()
    out_at = text.index("l1_ctrl_vec_out")
    row = text.index("{", text.index("{", out_at) + 1) + 1  # first value: u of step 0
    end = text.index(",", row)
    value = float.fromhex(text[row:end])
    changed = float(np.nextafter(value, np.inf)).hex()
    (bad / "l1_ctrl_vectors.c").write_text(text[:row] + changed + text[end:])
    proc = _replay(bad, tmp_path)
    assert proc.returncode == 1
    assert proc.stdout.startswith("mismatch at step 0, output 0: recorded ")
    assert proc.stdout.endswith(f"{STEPS} steps, 1 differ\n")


def test_the_controller_object_calls_nothing(root, tmp_path):
    """No heap, no libm, no library at all: compiled alone, the object has no undefined
    symbol (and no writable global: only .text and read-only data)."""
    cc = need("cc")
    for case, gain, dtype in [(3, "fuzzy", "f64"), (1, "fixed", "f32")]:
        folder = write(root, case, gain, dtype)
        obj = tmp_path / f"{case}{gain}{dtype}.o"
        subprocess.run([cc, *STRICT, "-c", str(folder / "l1_ctrl.c"), "-o", str(obj)], check=True)
        nm = subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True).stdout
        kinds = {line.split()[-2] for line in nm.splitlines() if line.strip()}
        assert "U" not in kinds, nm
        assert not kinds & {"D", "d", "B", "b", "C"}, nm


def test_the_header_names_the_design(root):
    text = (write(root, 2, "fuzzy", "f32") / "l1_ctrl.h").read_text()
    head = text.split("*/", 1)[0]
    assert "scenario: paper case 2" in head
    assert "gain: fuzzy" in head and "Ts: 0.001 s" in head and "dtype: f32 (float)" in head
    assert "typedef float l1_ctrl_real;" in text


def test_export_into_someone_elses_folder_is_a_typed_error(tmp_path):
    ctl = deploy(paper_scenario(1), None, sample_time=TS, dtype="f32")
    (tmp_path / "main.c").write_text("int main(void) { return 0; }\n")
    for export in (ctl.export_c, ctl.export_rust):
        with pytest.raises(OutputError) as info:
            export(tmp_path, vector_steps=10)
        assert info.value.field == "dir" and "main.c" in str(info.value)
    assert [p.name for p in tmp_path.iterdir()] == ["main.c"]
    with pytest.raises(OutOfRangeError) as bad:
        ctl.export_c(tmp_path / "new", vector_steps=0)
    assert bad.value.field == "vector_steps" and not (tmp_path / "new").exists()
