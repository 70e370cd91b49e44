"""``deploy``: a scenario and its gain as the discrete controller (docs/DEPLOY.md)."""

from __future__ import annotations

from numpy.typing import ArrayLike

from .._checks import check_real
from .._model.fuzzy_gain import FuzzyGain
from .._model.scenario import Scenario
from .._native import _core
from .._simulation import check_dtype, resolve_gain
from ..errors import ConfigError, DesignError
from .controller import DiscreteController

__all__ = ["deploy"]


def deploy(
    scenario: Scenario,
    gain: FuzzyGain | ArrayLike | None = None,
    *,
    sample_time: float,
    dtype: str = "f64",
    allow_unstable: bool = False,
) -> DiscreteController:
    """The discrete controller of ``scenario`` under ``gain`` (``None`` for the fixed
    gain, 9 paper parameters or a :class:`FuzzyGain`), sampled every ``sample_time`` s,
    in ``dtype`` (``"f32"`` or ``"f64"``).

    Raises typed errors naming the field: ``sample_time`` (not a positive finite number,
    not dividing ``schedule.gain_period`` with a fuzzy gain, ``Φ`` singular, or the
    frozen-gain loop unstable at it unless ``allow_unstable``), ``dtype``, or the part of
    the fuzzy system the controller cannot hold (a non-piecewise-linear shape, OR rules,
    another defuzzifier)."""
    if not isinstance(scenario, Scenario):
        raise ConfigError(
            f"scenario: expected a Scenario, got {type(scenario).__name__}", field="scenario"
        )
    ts = check_real(sample_time, "sample_time", low=0.0, low_open=True)
    dtype = check_dtype(dtype)
    g = resolve_gain(gain)
    core = _core.DiscreteController(scenario.model, None if g is None else g.system, ts, dtype)
    ctl = DiscreteController(scenario, g, ts, dtype, core)
    if not allow_unstable:
        from_check = ctl.check()
        if not from_check.stable:
            raise DesignError(
                f"sample_time: the frozen-gain loop is unstable at {ts:g} s (spectral "
                f"radius {from_check.radius:.6g}); the largest stable Ts is "
                f"{from_check.largest_stable_ts} s (pass allow_unstable=True to build it "
                "anyway)",
                field="sample_time",
            )
    return ctl
