"""Test vectors for an exported controller: the inputs the sampled-data simulation fed its
controller, replayed into the core's controller (the Rust crate ``fuzzy-l1-deploy``) to
record what it returned and held after each step.

The simulation is run with its output sampled at every controller sample
(``sample_dt = Ts``), so its record holds ``x(t_j)`` exactly as the controller read it;
``r(t_j)`` and ``ṙ(t_j)`` are the reference's own values at the same ``t_j = j·dt·(Ts/dt)``
(the core's reference evaluation, the function the simulation calls).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._checks import FloatArray
from .._model.scenario import Scenario
from .._native import _core

__all__ = ["Vectors", "record_vectors", "recorded_inputs"]


@dataclass(frozen=True)
class Vectors:
    """Recorded steps of one controller.

    ``inputs``: ``(steps, n + 2)``, per step ``x`` (n), ``r``, ``ṙ`` rounded to the
    controller's float type. ``outputs``: ``(steps, 3 + 2n + m)``, per step ``u``, ``k``,
    ``u_ad``, ``σ̂`` (n), ``ξ`` (m, the filter order), ``x̂`` (n). ``no_rule``: gain updates
    at which no rule fired, over all steps. Values are exact in the float type.
    """

    inputs: FloatArray
    outputs: FloatArray
    no_rule: int


def recorded_inputs(
    scenario: Scenario, system: Any, ts: float, dtype: str, steps: int
) -> FloatArray:
    """``(min(steps, samples), n + 2)``: ``x``, ``r``, ``ṙ`` at the first controller samples
    of ``simulate(controller="discrete")`` (f64, as the simulation passed them)."""
    sc = dataclasses.replace(scenario, sample_dt=ts)
    raw = _core.simulate_discrete(sc.model, system, ts, dtype, 0, True)
    # The last record is the horizon itself, where no step is taken.
    count = min(int(steps), len(raw["t"]) - 1)
    t = np.asarray(raw["t"][:count], dtype=np.float64)
    r, r_dot = sc.reference.evaluate(t)
    x = np.asarray(raw["x"][:count], dtype=np.float64).reshape(count, -1)
    return np.column_stack([x, r, r_dot])


def _as_dtype(values: Any, dtype: str) -> FloatArray:
    arr = np.asarray(values, dtype=np.float64)
    if dtype == "f32":
        arr = arr.astype(np.float32).astype(np.float64)
    return arr


def record_vectors(core_ctl: Any, inputs: FloatArray, filter_order: int) -> Vectors:
    """Steps the core controller ``core_ctl`` (reset first and after) through
    ``inputs`` and records its outputs in the layout of :class:`Vectors`."""
    n = inputs.shape[1] - 2
    dtype = core_ctl.dtype
    ins = _as_dtype(inputs, dtype)
    outs = np.empty((len(ins), 3 + 2 * n + filter_order))
    core_ctl.reset()
    tel: dict[str, Any] = {"no_rule": 0}
    for j, row in enumerate(ins):
        u = core_ctl.step(list(row[:n]), float(row[n]), float(row[n + 1]))
        tel = core_ctl.telemetry()
        outs[j, :3] = (u, tel["k"], tel["u_ad"])
        outs[j, 3 : 3 + n] = tel["sigma"][:n]
        outs[j, 3 + n : 3 + n + filter_order] = tel["xi"][:filter_order]
        outs[j, 3 + n + filter_order :] = tel["x_hat"][:n]
    no_rule = int(tel["no_rule"])
    core_ctl.reset()
    return Vectors(inputs=ins, outputs=_as_dtype(outs, dtype), no_rule=no_rule)
