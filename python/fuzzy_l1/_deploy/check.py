"""The frozen-gain stability check of a discrete design: :class:`DiscreteCheck`.

The loop checked is the nominal plant (``A``, ``b``, the input channel; no nonlinearity,
no unmodeled block) under the held input, closed by the discrete law at each gain ``k``
of the schedule's range held fixed, with 0 and 1 samples of computation delay. It is
stable when the spectral radius of its one-sample map is below 1 (docs/DEPLOY.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._analysis.grid import schedule_range
from .._checks import FloatArray
from .._model.fuzzy_gain import FuzzyGain
from .._native import _core

__all__ = ["DiscreteCheck", "gain_grid", "run_check", "TS_SEARCH"]

#: The sample-time range (s) searched for the largest stable ``Ts``.
TS_SEARCH = (1e-6, 1.0)

#: Gains on the schedule's range (plus ``k_fixed``).
N_GAINS = 60


@dataclass(frozen=True)
class DiscreteCheck:
    """The verdict on one discrete design.

    ``ks``: the frozen gains checked (1/s). ``radius`` / ``radius_delayed``: the worst
    spectral radius over ``ks`` at ``sample_time`` without / with one sample of delay.
    ``largest_stable_ts`` / ``largest_stable_ts_delayed``: the largest ``Ts`` (s) below
    which every frozen loop is stable (``None`` if not even ``1e-6`` s is; ``1.0`` if
    all of the searched range is). ``notes``: what the verdict does and does not say.
    """

    sample_time: float
    ks: FloatArray
    radius: float
    radius_delayed: float
    largest_stable_ts: float | None
    largest_stable_ts_delayed: float | None
    notes: list[str] = field(default_factory=list)

    @property
    def stable(self) -> bool:
        """Every frozen-gain loop is stable at ``sample_time``."""
        return self.radius < 1.0

    @property
    def stable_with_delay(self) -> bool:
        """Every frozen-gain loop stays stable with one sample of computation delay."""
        return self.radius_delayed < 1.0

    def summary(self) -> str:
        """A few lines for a terminal."""

        def ts(v: float | None) -> str:
            return "none" if v is None else f"{v:.4g} s"

        lines = [
            f"sample time {self.sample_time:.4g} s, {len(self.ks)} frozen gains "
            f"k in [{self.ks.min():.4g}, {self.ks.max():.4g}]",
            f"  no delay: radius {self.radius:.6f} ({'stable' if self.stable else 'UNSTABLE'}),"
            f" largest stable Ts {ts(self.largest_stable_ts)}",
            f"  one-sample delay: radius {self.radius_delayed:.6f} "
            f"({'stable' if self.stable_with_delay else 'UNSTABLE'}),"
            f" largest stable Ts {ts(self.largest_stable_ts_delayed)}",
        ]
        return "\n".join(lines + [f"  note: {n}" for n in self.notes])


def gain_grid(k_fixed: float, gain: FuzzyGain | None) -> FloatArray:
    """The frozen gains of a schedule: ``k_fixed`` alone for the fixed gain; else
    ``N_GAINS`` points over :func:`fuzzy_l1.schedule_range` (from just above 0) and
    ``k_fixed``."""
    if gain is None:
        return np.array([float(k_fixed)])
    lo, hi = schedule_range(gain)
    lo = max(lo, 1e-3 * hi)
    grid = np.append(np.linspace(lo, hi, N_GAINS), float(k_fixed))
    out: FloatArray = np.unique(grid)
    return out


def _notes(fuzzy: bool) -> list[str]:
    notes = [
        "the nominal plant only: the nonlinearity and unmodeled dynamics are not in the "
        "checked loop, so a stable verdict is necessary, not sufficient, for the real one",
        "each gain is frozen; switching between stable frozen loops can still be unstable",
    ]
    if fuzzy:
        notes.append(
            "the fuzzy schedule switches k every gain period; no theorem here covers that "
            "switching with sampled adaptation (docs/DEPLOY.md)"
        )
    return notes


def run_check(model: Any, ks: FloatArray, sample_time: float, fuzzy: bool) -> DiscreteCheck:
    """The check of ``model``'s discrete loop over the gains ``ks`` at ``sample_time``."""
    k_list = [float(k) for k in ks]
    lo, hi = TS_SEARCH
    return DiscreteCheck(
        sample_time=sample_time,
        ks=np.asarray(ks, dtype=float),
        radius=max(_core.discrete_radius(model, sample_time, k_list, 0)),
        radius_delayed=max(_core.discrete_radius(model, sample_time, k_list, 1)),
        largest_stable_ts=_core.largest_stable_ts(model, k_list, 0, lo, hi),
        largest_stable_ts_delayed=_core.largest_stable_ts(model, k_list, 1, lo, hi),
        notes=_notes(fuzzy),
    )
