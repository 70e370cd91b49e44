"""Cost per step and size of the exported C (docs/DEPLOY.md, "Cost per step and size").

Exports paper case 1 at Ts = 1 ms (fixed and fuzzy gain, f32 and f64), times
``l1_ctrl_step`` on the host with ``benches/c_step.c`` (cc -O2 -ffp-contract=off, the
recorded inputs, best of 30 passes) and measures ``arm-none-eabi-size`` of ``l1_ctrl.o``
for the Cortex-M4F at -O2 and -Os. Prints a markdown table.

    python benches/deploy_c.py
"""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

import fuzzy_l1 as fl

HERE = Path(__file__).resolve().parent
M4 = ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"]
FLAGS = ["-std=c99", "-ffp-contract=off"]


def _size(folder: Path, opt: str) -> list[int]:
    obj = folder / f"m4{opt}.o"
    src = str(folder / "l1_ctrl.c")
    subprocess.run(["arm-none-eabi-gcc", *FLAGS, opt, *M4, "-c", src, "-o", str(obj)], check=True)
    out = subprocess.run(["arm-none-eabi-size", str(obj)], capture_output=True, text=True)
    return [int(v) for v in out.stdout.splitlines()[1].split()[:3]]


def _ns(folder: Path) -> float:
    exe = folder / "bench"
    srcs = [str(folder / "l1_ctrl.c"), str(folder / "l1_ctrl_vectors.c"), str(HERE / "c_step.c")]
    subprocess.run(["cc", *FLAGS, "-O2", f"-I{folder}", *srcs, "-o", str(exe)], check=True)
    return float(subprocess.run([str(exe)], capture_output=True, text=True).stdout)


def main() -> None:
    print("| export | host ns/step | text -O2 | text -Os | data | bss |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for gain in (None, fl.FuzzyGain.paper()):
            for dtype in ("f32", "f64"):
                ctl = fl.deploy(fl.paper_scenario(1), gain, sample_time=1e-3, dtype=dtype)
                label = "fixed" if gain is None else "fuzzy"
                folder = ctl.export_c(Path(tmp) / f"{label}_{dtype}", vector_steps=4000)
                text, data, bss = _size(folder, "-O2")
                small = _size(folder, "-Os")[0]
                ns = _ns(folder)
                print(f"| {label} gain, `{dtype}` | {ns:.0f} | {text} | {small} | {data} | {bss} |")


if __name__ == "__main__":
    main()
