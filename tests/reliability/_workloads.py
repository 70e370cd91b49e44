"""Objectives for the fault-injection tests, importable by name in a subprocess and in
the test process alike (so both see the same objective identity in a checkpoint)."""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def ticking_sphere(x: FloatArray) -> FloatArray:
    """``sum x_j^2`` after a 1 ms sleep, so that a kill lands in an evaluation about as
    often as in a checkpoint write."""
    time.sleep(0.001)
    out: FloatArray = np.sum(x * x, axis=1)
    return out
