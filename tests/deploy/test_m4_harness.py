"""The Cortex-M4F harness itself: a trivial program boots on QEMU's mps2-an386, prints
through semihosting, computes in single precision on the FPU and in double precision in
software, finds .data copied and .bss cleared, and its exit status reaches the host."""

from __future__ import annotations

import subprocess

from _toolchain import M4, build_m4, need, run_qemu


def test_trivial_program_runs_on_the_emulated_cortex_m4f(tmp_path):
    elf = build_m4(tmp_path, [M4 / "hello.c"])
    proc = run_qemu(elf, timeout=20)
    assert proc.stdout == "hello from the Cortex-M4F\n"
    assert proc.returncode == 0


def test_single_precision_runs_on_the_fpu_double_in_software(tmp_path):
    elf = build_m4(tmp_path, [M4 / "hello.c"])
    dump = subprocess.run(
        [need("arm-none-eabi-objdump"), "-d", str(elf)], capture_output=True, text=True, check=True
    ).stdout
    assert "vmul.f32" in dump and "vadd.f32" in dump
    # fpv4-sp-d16 has no double-precision unit: f64 goes through libgcc's routines.
    assert "<__aeabi_dmul>:" in dump
    assert ".f64" not in dump


def test_a_failing_program_reports_its_status(tmp_path):
    src = tmp_path / "fail.c"
    src.write_text('#include "semihost.h"\nint main(void) { semihost_write("x\\n"); return 5; }\n')
    proc = run_qemu(build_m4(tmp_path, [src]), timeout=20)
    assert (proc.stdout, proc.returncode) == ("x\n", 5)
