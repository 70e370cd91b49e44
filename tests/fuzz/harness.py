"""Runs fuzz cases in a separate worker process (``_worker.py``) and checks each ends in
success or a ``FuzzyL1Error``: never another exception, a crash or a hang.

The worker is started once and reused; if a case kills it (a crash) or makes it
unresponsive for ``HANG_S`` seconds (a hang), that case fails with its payload and a
fresh worker takes the next one.
"""

from __future__ import annotations

import json
import selectors
import subprocess
import sys
from pathlib import Path

#: A case that takes longer than this is a hang.
HANG_S = 30.0


class Worker:
    def __init__(self) -> None:
        self.proc: subprocess.Popen | None = None
        self.cases = 0

    def _start(self) -> subprocess.Popen:
        script = Path(__file__).with_name("_worker.py")
        return subprocess.Popen(
            [sys.executable, str(script)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )

    def run(self, case: dict) -> dict:
        if self.proc is None or self.proc.poll() is not None:
            self.proc = self._start()
        self.cases += 1
        proc = self.proc
        proc.stdin.write(json.dumps(case) + "\n")
        proc.stdin.flush()
        sel = selectors.DefaultSelector()
        sel.register(proc.stdout, selectors.EVENT_READ)
        ready = sel.select(HANG_S)
        sel.close()
        if not ready:
            proc.kill()
            proc.wait()
            self.proc = None
            return {"hang": HANG_S}
        line = proc.stdout.readline()
        if not line:
            code = proc.wait()
            self.proc = None
            return {"crash": code}
        return json.loads(line)

    def close(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.stdin.close()
            self.proc.wait(timeout=30)
        self.proc = None


def check(worker: Worker, case: dict) -> str:
    """Runs `case`; fails unless it succeeded or raised a FuzzyL1Error. Returns
    ``"ok"`` or the error class name."""
    reply = worker.run(case)
    if "ok" in reply:
        return "ok"
    if "typed" in reply:
        return reply["typed"]
    shown = json.dumps(case)[:2000]
    raise AssertionError(f"{reply} for case {shown}")
