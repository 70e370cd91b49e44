"""Expressions from Python: evaluate one the way the simulator does, or get the exact
rate of a reference expression (docs/EXPRESSIONS.md has the language)."""

from ._model.expressions import evaluate, rate

__all__ = ["evaluate", "rate"]
