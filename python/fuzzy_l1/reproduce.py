"""Reproduce the paper's figures and table in one call (docs/REPRODUCTION.md).

The public home of :func:`reproduce`; it lives in :mod:`fuzzy_l1._app.reproduce`.
"""

from ._app.reproduce import DPI, FIGURES, reproduce

__all__ = ["reproduce", "FIGURES", "DPI"]
