"""Build and run C for the deploy tests: the host ``cc``, and ``arm-none-eabi-gcc`` with
QEMU's ``mps2-an386`` board (Cortex-M4F) through the startup code, linker script and
semihosting calls in ``m4/``.

A missing tool skips the test that needs it and says which; in CI (``CI`` set) it is a
failure, so a CI machine without the packages ``.ci/run`` installs cannot pass silently.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

M4 = Path(__file__).resolve().parent / "m4"
#: The warning set the exported C must pass (the task's contract for the generated code).
STRICT = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-ffp-contract=off")
#: The Cortex-M4F with its single-precision FPU; double precision runs in software.
M4_FLAGS = (
    "-mcpu=cortex-m4",
    "-mthumb",
    "-mfpu=fpv4-sp-d16",
    "-mfloat-abi=hard",
    "-ffreestanding",
)
QEMU = (
    "qemu-system-arm",
    "-M",
    "mps2-an386",
    "-nographic",
    "-monitor",
    "none",
    "-serial",
    "none",
    # Semihosting text on a stdio character device: QEMU's default sends it to stderr.
    "-chardev",
    "stdio,id=semihost",
    "-semihosting-config",
    "enable=on,target=native,chardev=semihost",
)


def need(tool: str) -> str:
    """The path of ``tool`` on PATH; skips (fails in CI) when it is missing."""
    path = shutil.which(tool)
    if path is not None:
        return path
    why = f"{tool} not on PATH (Debian: see .ci/run for the package)"
    if os.environ.get("CI"):
        pytest.fail(why)
    pytest.skip(why)


def _compile(cmd: list[str]) -> None:
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, f"{' '.join(cmd)}\n{proc.stdout}{proc.stderr}"
    assert proc.stderr == "", f"compiler said something:\n{proc.stderr}"


def build_host(out: Path, sources: list[Path], extra: list[str] | None = None) -> Path:
    """Compile ``sources`` with the host ``cc`` under :data:`STRICT` (plus ``extra``
    flags); the executable."""
    cc = need("cc")
    exe = out / "host.exe"
    _compile([cc, *STRICT, *(extra or []), *map(str, sources), "-o", str(exe)])
    return exe


def build_m4(out: Path, sources: list[Path], include: Path | None = None) -> Path:
    """Cross-compile ``sources`` with the harness for the Cortex-M4F; the ELF image."""
    gcc = need("arm-none-eabi-gcc")
    elf = out / "m4.elf"
    inc = [f"-I{include}"] if include else []
    harness = [M4 / "startup.c", M4 / "semihost.c"]
    cmd = [gcc, *STRICT, *M4_FLAGS, f"-I{M4}", *inc, "-nostdlib", "-T", str(M4 / "mps2_an386.ld")]
    _compile([*cmd, *map(str, harness + sources), "-lc", "-lgcc", "-o", str(elf)])
    return elf


def run_qemu(elf: Path, timeout: float = 60.0) -> subprocess.CompletedProcess[str]:
    """Run ``elf`` on the emulated board; its semihosting output is the process's stdout
    and the status it passed to ``semihost_exit`` the return code."""
    need("qemu-system-arm")
    cmd = [*QEMU, "-kernel", str(elf)]
    return subprocess.run(
        cmd, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL
    )
