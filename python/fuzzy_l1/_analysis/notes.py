"""The sentences that go with an :class:`L1Analysis`: what its numbers prove and what they
do not (docs/ANALYSIS.md §4)."""

from __future__ import annotations

import numpy as np

from .result import L1Analysis, interval_text

__all__ = ["notes_for"]


def _premise_note(res: L1Analysis) -> list[str]:
    chk = res.lipschitz_check
    if chk is None:
        return []
    verdict = "within" if chk["holds_on_samples"] else "ABOVE"
    extra = (
        " (the simulation diverged; slopes are from before it stopped)" if chk["diverged"] else ""
    )
    return [
        f"Sampled premise: the largest local slope ‖∇ₓf‖₁ along the fixed-gain simulation "
        f"(k = {chk['k']:g}) is {chk['max_slope']:.4g} at t = {chk['t_max_slope']:.3g} s, "
        f"{verdict} L = {chk['lipschitz']:g}{extra}; samples can refute the premise, "
        "never prove it, and z is held at its sampled value."
    ]


def notes_for(res: L1Analysis) -> tuple[str, ...]:
    """One sentence per guarantee or non-guarantee of ``res``."""
    form = (
        "the plant's own form (A, km, input channel inside the reference loop)"
        if res.form == "model"
        else "the standard form ẋ = Am x + b(ω u + f)"
    )
    notes = [
        f"The reference loop is built in {form}, with the adaptive estimate replaced by the "
        "true uncertainty (the limit Γ → ∞).",
        f"Certified at each fixed k in {interval_text(res.certified_k)} for every ω in "
        f"{np.array2string(res.omega, precision=4)}: the loop is Hurwitz and L·‖T_f‖_L1 < 1 "
        f"with L = {res.lipschitz:g}, using the upper end of a rigorous bracket.",
        "A frozen-gain certificate says nothing about a gain that switches with the state "
        "(the fuzzy schedule); it is not a proof that the scheduled loop is stable.",
        "Only the ω values of the grid are checked; λ need not be monotone in ω between them.",
        f"The certificate assumes |f(x) − f(y)| ≤ L‖x − y‖∞ with L = {res.lipschitz:g} on the "
        "region the trajectory visits; it is not checked by the analysis itself.",
        "The margins are of the reference loop opened at the plant input (linear, Γ → ∞); the "
        "delay margin is the smallest input delay at which that loop loses stability.",
    ]
    notes += _premise_note(res)
    if not res.hurwitz.all():
        notes.append(
            "Where the reference loop is not Hurwitz its L1 norm is infinite and "
            "nothing is certified there."
        )
    return tuple(notes)
