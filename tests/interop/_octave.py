"""GNU Octave with its fuzzy-logic-toolkit, as the interop and tuning tests drive it: where
it is, the skip mark for machines without it, and one ``--eval`` run."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

OCTAVE = shutil.which("octave")
TOOLKIT = Path("/usr/share/octave/packages")


def toolkit_dir() -> Path | None:
    """The newest installed fuzzy-logic-toolkit folder, or ``None``."""
    hits = sorted(TOOLKIT.glob("fuzzy-logic-toolkit-*")) if TOOLKIT.exists() else []
    return hits[-1] if hits else None


#: Skips a module where Octave or the toolkit is missing (``.ci/run`` installs both).
needs_octave = pytest.mark.skipif(
    OCTAVE is None or toolkit_dir() is None,
    reason="GNU Octave with fuzzy-logic-toolkit is not installed "
    "(apt-get install octave octave-fuzzy-logic-toolkit)",
)


def run_octave(script: str, cwd: Path) -> str:
    """Runs ``script`` with ``octave --eval`` in ``cwd``; its stdout (fails on an error)."""
    assert OCTAVE is not None
    run = subprocess.run(
        [OCTAVE, "--no-gui", "--quiet", "--no-window-system", "--eval", script],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout
