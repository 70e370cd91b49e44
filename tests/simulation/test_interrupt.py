"""Ctrl-C reaches long core calls: they stop within a second with KeyboardInterrupt."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

SCRIPT = r"""
import sys, time, numpy as np, fuzzy_l1 as f
sc = f.paper_scenario(1, t_end=40.0, integrator="rk4")
params = np.tile(f.PAPER_REFERENCE_PARAMS, (64, 1))
print("ready", flush=True)
try:
    if sys.argv[1] == "batch":
        f.cost_batch(sc, params, workers=2)
    else:
        f.simulate(sc, f.PAPER_REFERENCE_PARAMS)
except KeyboardInterrupt:
    print("interrupted", time.monotonic(), flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


@pytest.mark.skipif(os.name != "posix", reason="needs POSIX signals")
@pytest.mark.parametrize("call", ["batch", "simulate"])
def test_sigint_stops_core_call_quickly(call):
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT, call], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(0.5)  # let the call get going inside the core
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=10)
    waited = time.monotonic() - sent
    assert proc.returncode == 3, out
    assert "interrupted" in out
    # Generous bound for a loaded 2-core machine; the core polls its flag every ~1 ms.
    assert waited < 2.0, waited
