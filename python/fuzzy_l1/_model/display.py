"""The notebook display of a :class:`~fuzzy_l1.Scenario` (its ``_repr_html_``): the
designed controller and the schedule in two small tables. Duck-typed over the scenario,
so it sits below :mod:`.scenario`."""

from __future__ import annotations

from typing import Any

from .._html import fmt, section, table

__all__ = ["scenario_html"]


def _channel_text(ch: Any) -> str:
    if ch.kind == "lag":
        return f"lag {fmt(ch.omega_a)}/(s + {fmt(ch.omega_a)})"
    return f"gain {fmt(ch.gain)}" if ch.kind == "gain" else "identity"


def _tf_text(block: Any) -> str:
    """``num / den`` (highest power first) of an ``Unmodeled`` or the filter of
    ``L1Settings``."""
    num = getattr(block, "num", None) or getattr(block, "filter_num", ())
    den = getattr(block, "den", None) or getattr(block, "filter_den", ())
    return f"{fmt(list(num))} / {fmt(list(den))}"


def scenario_html(scenario: Any) -> str:
    """The designed controller of a :class:`Scenario` as HTML: poles, km, kg, schedule."""
    d, p, sch = scenario.describe(), scenario.plant, scenario.schedule
    design = [
        ("plant order n", p.n),
        ("poles of Am (rad/s)", list(d["poles"])),
        ("km", d["km"]),
        ("kg", d["kg"]),
        ("input channel", _channel_text(p.input_channel)),
        ("nonlinearity f", p.nonlinearity),
        ("unmodeled z", "none" if p.unmodeled is None else _tf_text(p.unmodeled)),
        ("filter D(s)", _tf_text(scenario.l1)),
        ("adaptation gain Γ", scenario.l1.gamma),
    ]
    schedule = [
        ("k_fixed (1/s)", sch.k_fixed),
        ("kp, kd", f"{fmt(sch.kp)}, {fmt(sch.kd)}"),
        ("ke", sch.ke),
        ("gain period (s)", sch.gain_period),
        ("horizon t_end (s)", scenario.t_end),
        ("integrator", f"{scenario.model.integrator} (dt = {fmt(scenario.dt)} s)"),
        ("J weights γ1, γ2", f"{fmt(scenario.gamma1)}, {fmt(scenario.gamma2)}"),
    ]
    note = scenario.model.integrator_note
    return section(
        f"Scenario {scenario.name!r}",
        table("design", design),
        table("schedule and run", schedule),
        notes=[note] if note else [],
    )
