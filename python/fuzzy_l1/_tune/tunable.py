"""``tunable``: the free parameters of a gain schedule as ``{path: (low, high)}``, with
bounds from the universes, for :func:`~fuzzy_l1.optimize`'s ``params=`` (the user edits
the dict: drops paths, narrows bounds, adds scenario paths)."""

from __future__ import annotations

import os
from typing import Any

from .._checks import check_real
from .._model.fuzzy_gain import FuzzyGain, FuzzyVariable
from .._model.paper import PAPER_BOUNDS
from .._model.scenario import GainScheduleSettings, Scenario
from ..errors import ConfigError
from .paths import SCALINGS
from .repair import ROLES

__all__ = ["load_gain", "tunable"]

Bounds = tuple[float, float]


def load_gain(gain: Any) -> FuzzyGain:
    """A :class:`FuzzyGain`, or one read from a ``.fis`` / ``.fll`` path; ``None`` is the
    paper family at its reference parameters."""
    if gain is None:
        return FuzzyGain.paper()
    if isinstance(gain, FuzzyGain):
        return gain
    if isinstance(gain, (str, os.PathLike)):
        name = os.fspath(gain).lower()
        if name.endswith(".fis"):
            return FuzzyGain.from_fis(gain)
        if name.endswith(".fll"):
            return FuzzyGain.from_fll(gain)
        raise ConfigError(f"gain: {os.fspath(gain)!r} is not a .fis or .fll file", "gain")
    raise ConfigError(
        f"gain: expected a FuzzyGain, a .fis/.fll path or None, got {type(gain).__name__}", "gain"
    )


def _scaled(v: float, margin: float | None) -> Bounds:
    """Bounds of a positive scale: ``[v/2, 2v]``, or ``[v/(1+m), v(1+m)]`` with a margin."""
    f = 2.0 if margin is None else 1.0 + margin
    return (v / f, v * f)


def _slope(v: float, margin: float | None) -> Bounds:
    if v == 0.0:
        return (-1.0, 1.0)
    a, b = _scaled(abs(v), margin)
    return (a, b) if v > 0 else (-b, -a)


def _position(v: float, universe: tuple[float, float], margin: float | None) -> Bounds | None:
    lo, hi = universe
    if margin is None:
        return (lo, hi)
    c = min(max(v, lo), hi)
    w = (hi - lo) * margin
    low, high = max(lo, c - w), min(hi, c + w)
    return (low, high) if low < high else None


def _variable(where: str, var: FuzzyVariable, margin: float | None) -> dict[str, Bounds]:
    out: dict[str, Bounds] = {}
    for term in var.terms:
        for j, (role, v) in enumerate(zip(ROLES[term.kind].roles, term.params, strict=True)):
            path = f'{where}.terms["{term.label}"].params[{j}]'
            if role == "position":
                b = _position(v, var.universe, margin)
            elif role == "scale":
                b = _scaled(v, margin) if v > 0 else None
            elif role == "slope":
                b = _slope(v, margin)
            else:
                b = (0.0, 1.0)
            if b is not None:
                out[path] = b
    return out


def tunable(
    gain: Any = None,
    *,
    inputs: bool = True,
    outputs: bool = True,
    rules: bool = False,
    scalings: bool = False,
    margin: float | None = None,
    schedule: GainScheduleSettings | Scenario | None = None,
) -> dict[str, Bounds]:
    """The tunable parameters of ``gain`` (a :class:`FuzzyGain`, a ``.fis``/``.fll`` path, or
    ``None`` for the paper family) as ``{path: (low, high)}``, one entry per number.

    ``inputs`` / ``outputs``: every membership parameter of the input / output sets; a
    position (foot, peak, centre) ranges over its universe, or with ``margin`` (a fraction
    of the universe's width, > 0) over ``value ± margin·width`` clipped to the universe;
    a positive scale (a width, an exponent) over ``[v/2, 2v]`` (``[v/(1+m), v(1+m)]``), a
    sigmoid slope likewise with its sign, a constant's level over ``[0, 1]``. For the paper
    family ``outputs`` gives its 9 parameters over ``PAPER_BOUNDS`` (docs/MODEL.md §4), and
    ``inputs`` its input triangles. ``rules``: every rule weight over ``[0, 1]``.
    ``scalings``: ``gain.kp``, ``gain.kd``, ``gain.ke`` around the values of ``schedule``
    (a scenario or its schedule; default the package's defaults, the paper's), like a scale.
    """
    g = load_gain(gain)
    if margin is not None:
        margin = check_real(margin, "margin", low=0.0, low_open=True)
    out: dict[str, Bounds] = {}
    if inputs:
        for i, var in enumerate(g.inputs):
            out |= _variable(f"gain.inputs[{i}]", var, margin)
    if outputs and g.params is not None:
        out |= {
            f"gain.params[{j}]": (float(lo), float(hi)) for j, (lo, hi) in enumerate(PAPER_BOUNDS)
        }
    elif outputs:
        out |= _variable("gain.output", g.output, margin)
    if rules:
        out |= {f"gain.rules[{r}].weight": (0.0, 1.0) for r in range(len(g.rules))}
    if scalings:
        sched = schedule.schedule if isinstance(schedule, Scenario) else schedule
        sched = GainScheduleSettings() if sched is None else sched
        for name, field in SCALINGS.items():
            out[f"gain.{name}"] = _scaled(float(getattr(sched, field.split(".")[1])), margin)
    return out
