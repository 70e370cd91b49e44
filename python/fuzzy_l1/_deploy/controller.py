"""``DiscreteController``: one deployed controller, stepped sample by sample from Python
with the no_std crate's own ``step`` (docs/DEPLOY.md)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import real_array
from .._model.fuzzy_gain import FuzzyGain
from .._model.scenario import Scenario
from .._native import _core
from .check import DiscreteCheck, gain_grid, run_check
from .export import DEFAULT_VECTOR_STEPS, ExportSource, export_c, export_rust

__all__ = ["DiscreteController"]


class DiscreteController:
    """The discrete controller of ``scenario`` under ``gain`` at ``sample_time`` s in
    ``dtype``; build it with :func:`fuzzy_l1.deploy`.

    :meth:`step` maps the measured state ``x`` (n), ``r`` and ``ṙ`` to the plant input
    ``u`` to hold until the next sample; :attr:`telemetry` is the state after it.
    """

    def __init__(
        self,
        scenario: Scenario,
        gain: FuzzyGain | None,
        sample_time: float,
        dtype: str,
        core: Any,
    ) -> None:
        self.scenario = scenario
        self.gain = gain
        self.sample_time = sample_time
        self.dtype = dtype
        self._core = core

    def __repr__(self) -> str:
        label = "fixed" if self.gain is None else "fuzzy"
        return (
            f"DiscreteController({self.scenario.name!r}, {label}, "
            f"Ts = {self.sample_time:g} s, {self.dtype})"
        )

    @property
    def n(self) -> int:
        """Plant order."""
        return int(self.scenario.model.n)

    def step(self, x: ArrayLike, r: float, r_dot: float) -> float:
        """One sample: ``u`` for the measured state ``x`` (length n), the reference ``r``
        and its rate ``r_dot``. Values are rounded to ``dtype`` on the way in."""
        xs = real_array(x, "x", ndim=1)
        r_ = float(real_array(r, "r", ndim=0))
        dr = float(real_array(r_dot, "r_dot", ndim=0))
        return float(self._core.step([float(v) for v in xs], r_, dr))

    def reset(self) -> None:
        """Back to rest: ``x̂ = 0``, ``ξ = 0``, ``k = k_fixed``."""
        self._core.reset()

    @property
    def telemetry(self) -> dict[str, Any]:
        """``k``, ``sigma_m``, ``sigma_um`` (n − 1), ``xi`` (filter order), ``u_ad``,
        ``x_hat`` (n), ``steps``, ``no_rule`` after the last step."""
        t = dict(self._core.telemetry())
        sigma = np.asarray(t.pop("sigma"), dtype=float)
        t["sigma_m"] = float(sigma[0])
        t["sigma_um"] = sigma[1:]
        t["xi"] = np.asarray(t["xi"], dtype=float)
        t["x_hat"] = np.asarray(t["x_hat"], dtype=float)
        return t

    @property
    def design(self) -> dict[str, Any]:
        """The design in ``f64``: ``am, e, phi, bbar, h, g`` as ``(n, n)`` arrays, ``km,
        c, c_am, c_bbar`` as arrays, ``kg``, ``ts``, ``gain_every``, the ``filter`` and
        the ``schedule`` (with the fuzzy tables or ``None``)."""
        d = dict(self._core.design())
        for k in ("km", "c", "c_am", "c_bbar"):
            d[k] = np.asarray(d[k], dtype=float)
        return d

    def design_data(self) -> dict[str, Any]:
        """Everything an exporter needs to write the design as constants, as plain
        Python data (lists, floats, ints, strings; JSON-serialisable): the design, the
        float type, the scenario's name and the gain's label."""
        d = dict(self._core.design())
        for k in ("am", "e", "phi", "bbar", "h", "g"):
            d[k] = np.asarray(d[k]).tolist()
        d["dtype"] = self.dtype
        d["scenario"] = self.scenario.name
        d["gain"] = "fixed" if self.gain is None else "fuzzy"
        return d

    def filter_step(self, k: float) -> tuple[list[list[float]], list[float], list[float]]:
        """The filter's ZOH update ``(A, B, C)`` at gain ``k`` (in ``f64``)."""
        return self._core.filter_step(float(k))  # type: ignore[no-any-return]

    def check(self) -> DiscreteCheck:
        """Stability of the frozen-gain loop over the schedule's whole gain range, the
        largest stable ``Ts`` and the one-sample-delay verdict (see
        :class:`DiscreteCheck` for what it does not cover)."""
        ks = gain_grid(self.scenario.schedule.k_fixed, self.gain)
        return run_check(self.scenario.model, ks, self.sample_time, self.gain is not None)

    def _export_source(self) -> ExportSource:
        """A fresh controller of this design for the exports to record with (this one's
        state is left as it is)."""
        system = None if self.gain is None else self.gain.system
        core = _core.DiscreteController(self.scenario.model, system, self.sample_time, self.dtype)
        if self.gain is None:
            label = f"fixed, k = {self.scenario.schedule.k_fixed:g} 1/s"
        else:
            desc = self.gain.description()
            label = "fuzzy: " + ("; ".join(desc.get("notes", [])) or str(desc.get("name")))
        return ExportSource(self.scenario, system, label, self.sample_time, core)

    def export_c(
        self, dir: str | os.PathLike[str], *, vector_steps: int = DEFAULT_VECTOR_STEPS
    ) -> Path:
        """Write the controller as C99 into the folder ``dir``: ``l1_ctrl.h``,
        ``l1_ctrl.c``, and the first ``vector_steps`` samples of
        ``simulate(controller="discrete")`` as test vectors with their replay
        (``l1_ctrl_vectors.{h,c}``, ``l1_ctrl_test.c``). ``dir`` must be missing, empty or
        hold only an earlier export's unchanged files (an :class:`~fuzzy_l1.errors.
        OutputError` naming ``dir`` otherwise, nothing written). Returns the folder."""
        return export_c(self._export_source(), dir, vector_steps)

    def export_rust(
        self, dir: str | os.PathLike[str], *, vector_steps: int = DEFAULT_VECTOR_STEPS
    ) -> Path:
        """Write the controller as the Rust crate ``l1_ctrl`` into the folder ``dir``: the
        design as a ``const`` over the vendored controller crate, and a test replaying
        the first ``vector_steps`` samples of the simulation (``cargo test``). The folder
        rules are those of :meth:`export_c`. Returns the folder."""
        return export_rust(self._export_source(), dir, vector_steps)
