"""Ctrl-C stops a Monte Carlo study and a robust fitness within a second."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

SCRIPT = r"""
import sys, time, numpy as np, fuzzy_l1 as f
from fuzzy_l1._native import _core
# 64 draws of 40 s: several seconds of work on 2 cores, so the signal lands mid-batch.
sc = f.paper_scenario(1, t_end=40.0)
unc = f.Uncertainty({"reference.amplitude": f.Uniform(0.5, 1.5)})
draws = unc.sample(sc, 64, np.random.default_rng(0))
print("ready", flush=True)
try:
    if sys.argv[1] == "montecarlo":
        f.monte_carlo(sc, f.PAPER_REFERENCE_PARAMS, unc, n=64, draws=draws, workers=2)
    else:
        params = np.tile(f.PAPER_REFERENCE_PARAMS, (4, 1))
        _core.cost_matrix([s.model for s in draws.scenarios], params, 2)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


@pytest.mark.skipif(os.name != "posix", reason="needs POSIX signals")
@pytest.mark.parametrize("call", ["montecarlo", "cost_matrix"])
def test_sigint_stops_the_many_model_batch_quickly(call):
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT, call], stdout=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=10)
    waited = time.monotonic() - sent
    assert proc.returncode == 3, out
    # Generous bound for a loaded 2-core machine; the core polls its flag every ~1 ms.
    assert waited < 2.0, waited
