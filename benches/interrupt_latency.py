"""Ctrl-C latency of a long `cost_batch` of many short rows (the worst case for a cancel
flag read only inside long runs).

Each round starts a batch of 20 000 rows of 0.01 s (paper case 1), sends SIGINT to this
process from a timer thread after a random 50–150 ms, and measures the time from the
signal to the `KeyboardInterrupt`. Prints the median and the maximum.

    python benches/interrupt_latency.py [rounds=40] [workers=2]
"""

from __future__ import annotations

import os
import random
import signal
import statistics
import sys
import threading
import time

import numpy as np

import fuzzy_l1 as fl


def one_round(sc, params, workers, delay):
    sent = []

    def fire():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(delay, fire)
    timer.start()
    try:
        fl.cost_batch(sc, params, workers=workers)
    except KeyboardInterrupt:
        caught = time.monotonic()
        timer.join()
        return caught - sent[0]
    timer.join()
    raise RuntimeError("the batch finished before the signal: use more rows")


def main() -> None:
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 40
    workers = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    sc = fl.paper_scenario(1, t_end=0.01)
    params = np.tile(fl.PAPER_REFERENCE_PARAMS, (20_000, 1))
    start = time.monotonic()
    fl.cost_batch(sc, params[:2000], workers=workers)
    per_row = (time.monotonic() - start) / 2000
    rng = random.Random(1)
    lat = [one_round(sc, params, workers, rng.uniform(0.05, 0.15)) for _ in range(rounds)]
    ms = [1e3 * v for v in lat]
    print(f"rows of 0.01 s: {per_row * 1e6:.1f} µs each; batch of 20000 ≈ {per_row * 2e4:.2f} s")
    print(
        f"Ctrl-C latency over {rounds} interrupts ({workers} workers): "
        f"median {statistics.median(ms):.1f} ms, max {max(ms):.1f} ms"
    )


if __name__ == "__main__":
    main()
