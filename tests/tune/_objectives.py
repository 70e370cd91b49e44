"""Analytic test objectives, ``f(X (n, D)) -> (n,)``, importable by executor workers.

Module level (not defined inside tests) so that process-based executors can pickle them
by reference; worker processes inherit ``sys.path``/``PYTHONPATH`` from the test run.
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def sphere(x: FloatArray) -> FloatArray:
    """``sum x_j^2``; minimum 0 at the origin."""
    return np.sum(x * x, axis=1)


def rosenbrock(x: FloatArray) -> FloatArray:
    """``sum 100 (x_{j+1} - x_j^2)^2 + (1 - x_j)^2``; minimum 0 at all ones."""
    return np.sum(100.0 * (x[:, 1:] - x[:, :-1] ** 2) ** 2 + (1.0 - x[:, :-1]) ** 2, axis=1)


def rastrigin_shift(d: int) -> FloatArray:
    """``(d,)`` optimum of :func:`rastrigin`: off-centre so a box-centred swarm gets no help."""
    return np.linspace(-1.0, 1.0, d)


def rastrigin(x: FloatArray) -> FloatArray:
    """Shifted Rastrigin ``10 D + sum z^2 - 10 cos(2 pi z)``, ``z = x - shift``; minimum 0."""
    z = x - rastrigin_shift(x.shape[1])
    return 10.0 * x.shape[1] + np.sum(z * z - 10.0 * np.cos(2.0 * np.pi * z), axis=1)


def slow_sphere(x: FloatArray) -> FloatArray:
    """:func:`sphere` after sleeping 0.2 s per call (for the Ctrl-C test)."""
    time.sleep(0.2)
    return sphere(x)


def nan_objective(x: FloatArray) -> FloatArray:
    """Returns NaN for the first row (the driver must reject it)."""
    out = sphere(x)
    out[0] = np.nan
    return out


def wrong_length(x: FloatArray) -> FloatArray:
    """Returns one cost too few."""
    return sphere(x)[:-1]


class InterruptAfter:
    """:func:`rastrigin` that raises ``KeyboardInterrupt`` on call number ``calls + 1``,
    as Ctrl-C during an evaluation would."""

    def __init__(self, calls: int) -> None:
        self.left = calls

    def __call__(self, x: FloatArray) -> FloatArray:
        if self.left == 0:
            raise KeyboardInterrupt
        self.left -= 1
        return rastrigin(x)
