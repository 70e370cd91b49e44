"""The exported C on the target: cross-compiled for the Cortex-M4F (single precision on
its FPU, double precision in software floating point) and run under QEMU's mps2-an386,
it reproduces the recorded vectors of the Rust controller bit for bit."""

from __future__ import annotations

import subprocess

import pytest
from _exports import STEPS, write
from _toolchain import M4, build_m4, need, run_qemu

SOURCES = ("l1_ctrl.c", "l1_ctrl_vectors.c", "l1_ctrl_test.c")


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    return tmp_path_factory.mktemp("m4_exports")


@pytest.mark.parametrize(
    ("case", "gain", "dtype"),
    [(1, "fuzzy", "f32"), (3, "fuzzy", "f32"), (2, "fixed", "f32"), (1, "fuzzy", "f64")],
)
def test_cortex_m4f_reproduces_the_vectors_bit_for_bit(root, tmp_path, case, gain, dtype):
    need("qemu-system-arm")
    folder = write(root, case, gain, dtype)
    main = M4 / "run_vectors.c"
    elf = build_m4(tmp_path, [*(folder / s for s in SOURCES), main], include=folder)
    proc = run_qemu(elf, timeout=60)
    assert proc.stdout == f"{STEPS} steps, 0 differ: bit-identical\n", proc.stdout
    assert proc.returncode == 0


def _step_code(elf):
    dump = subprocess.run(
        [need("arm-none-eabi-objdump"), "-d", str(elf)], capture_output=True, text=True, check=True
    ).stdout
    return dump.split("<l1_ctrl_step>:", 1)[1].split("\n\n", 1)[0]


def test_the_f32_step_runs_on_the_fpu_and_the_f64_step_in_software(root, tmp_path):
    """What 'on the target' means here: the f32 step is FPU code; the f64 step calls
    libgcc's soft-float routines (fpv4-sp-d16 has no double-precision unit)."""
    for dtype in ("f32", "f64"):
        folder = write(root, 2, "fixed", dtype)
        out = tmp_path / dtype
        out.mkdir()
        elf = build_m4(out, [*(folder / s for s in SOURCES), M4 / "run_vectors.c"], include=folder)
        step = _step_code(elf)
        if dtype == "f32":
            assert "vmul.f32" in step and "__aeabi_" not in step
        else:
            assert "__aeabi_dmul" in step and "vmul" not in step
