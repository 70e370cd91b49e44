"""The PSO settings of an experiment (``[pso]``), as plain checked data."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._checks import FloatArray, check_bounds, check_int, check_real
from ..errors import ConfigError
from .paper import PAPER_BOUNDS

__all__ = ["PsoSettings"]


@dataclass(frozen=True)
class PsoSettings:
    """PSO settings of an experiment (``[pso]``), the keyword arguments of
    :func:`fuzzy_l1.optimize`. ``bounds``: ``(9, 2)`` box of the output-MF parameters
    (``None``: ``PAPER_BOUNDS``); ``seed``: int or ``None`` (fresh entropy; ``"random"``
    in a file)."""

    n_particles: int = 150
    iters: int = 100
    seed: int | None = 0
    bounds: tuple[tuple[float, float], ...] | None = None
    w0: float = 1.0
    inertia_decay: float = 0.99
    c1: float = 2.0
    c2: float = 2.0
    vmax_divisor: float = 10.0

    def __post_init__(self) -> None:
        check_int(self.n_particles, "pso.n_particles", 2)
        check_int(self.iters, "pso.iters", 1)
        if self.seed is not None:
            check_int(self.seed, "pso.seed", 0)
        if self.bounds is not None:
            arr = check_bounds(self.bounds, "pso.bounds")
            if arr.shape != (9, 2):
                raise ConfigError(
                    f"pso.bounds: the tuned output family has 9 parameters, got {arr.shape[0]} rows",
                    field="pso.bounds",
                )
            box = tuple((float(r[0]), float(r[1])) for r in arr)
            object.__setattr__(self, "bounds", box)
        for name, low, high, open_ in (
            ("w0", 0.0, None, False),
            ("inertia_decay", 0.0, 1.0, True),
            ("c1", 0.0, None, False),
            ("c2", 0.0, None, False),
            ("vmax_divisor", 0.0, None, True),
        ):
            v = check_real(getattr(self, name), f"pso.{name}", low=low, high=high, low_open=open_)
            object.__setattr__(self, name, v)

    def box(self) -> FloatArray:
        """The ``(9, 2)`` box of the tuned parameters (``PAPER_BOUNDS`` when unset)."""
        return np.array(self.bounds if self.bounds is not None else PAPER_BOUNDS, dtype=float)

    def kwargs(self) -> dict[str, Any]:
        """Keyword arguments for :func:`fuzzy_l1.optimize`."""
        return {
            "n_particles": self.n_particles,
            "iters": self.iters,
            "rng": self.seed,
            "bounds": self.box(),
            "w0": self.w0,
            "inertia_decay": self.inertia_decay,
            "c1": self.c1,
            "c2": self.c2,
            "vmax_divisor": self.vmax_divisor,
        }
