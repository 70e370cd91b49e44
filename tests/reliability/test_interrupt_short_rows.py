"""Ctrl-C stops a batch of many short rows promptly, not only after the whole batch."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

SCRIPT = r"""
import os, signal, threading, time, numpy as np, fuzzy_l1 as fl
sc = fl.paper_scenario(1, t_end=0.01)
params = np.tile(fl.PAPER_REFERENCE_PARAMS, (200_000, 1))
sent = []
def fire():
    sent.append(time.monotonic())
    os.kill(os.getpid(), signal.SIGINT)
timer = threading.Timer(0.3, fire)
timer.start()
try:
    fl.cost_batch(sc, params, workers=2)
except KeyboardInterrupt:
    print("latency", time.monotonic() - sent[0], flush=True)
    raise SystemExit(3)
print("finished", flush=True)
"""


@pytest.mark.skipif(os.name != "posix", reason="needs POSIX signals")
def test_sigint_during_batch_of_short_rows_arrives_within_a_second():
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 3, out.stdout + out.stderr
    latency = float(out.stdout.split()[-1])
    # Generous for a loaded CI machine; the core answers within a few ms (benches/).
    assert latency < 1.0, latency
