"""The HTML of the results' notebook display (``_repr_html_``): small tables of headline
figures, every text escaped, and an inline PNG figure where matplotlib is installed.

Jupyter shows the richest representation an object offers and HTML outranks PNG, so a
figure that belongs with a table is embedded in the same HTML (a base64 ``data:`` image)
rather than offered as ``_repr_png_``.
"""

from __future__ import annotations

import base64
import html
import io
import math
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np

__all__ = ["fmt", "grid", "inline_figure", "section", "table"]

#: Pixel density of inline figures: a notebook column, not a print.
_DPI = 80


def fmt(value: Any, digits: int = 6) -> str:
    """A number in ``digits`` significant digits (``%g`` style, ``∞`` for infinity), an
    array as its numbers, anything else as its ``str``."""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isinf(v):
            return "∞" if v > 0 else "-∞"
        return f"{v:.{digits}g}"
    if isinstance(value, (complex, np.complexfloating)):
        z = complex(value)
        sign = "−" if z.imag < 0 else "+"
        return f"{fmt(z.real, digits)} {sign} {fmt(abs(z.imag), digits)}j"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(fmt(v, digits) for v in np.ravel(np.asarray(value))) + "]"
    return str(value)


def table(caption: str, rows: Iterable[tuple[str, Any]]) -> str:
    """A two-column table (name, value) under ``caption``; values go through :func:`fmt`."""
    body = "".join(
        f"<tr><th style='text-align:left'>{html.escape(name)}</th>"
        f"<td style='text-align:left'>{html.escape(fmt(value))}</td></tr>"
        for name, value in rows
    )
    return f"<table><caption>{html.escape(caption)}</caption><tbody>{body}</tbody></table>"


def grid(caption: str, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """A table with a header row; cells go through :func:`fmt`."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(fmt(v))}</td>" for v in row) + "</tr>" for row in rows
    )
    return (
        f"<table><caption>{html.escape(caption)}</caption><thead><tr>{head}</tr></thead>"
        f"<tbody>{body}</tbody></table>"
    )


def inline_figure(draw: Callable[[], Any]) -> str:
    """``<img>`` of the figure ``draw()`` returns, as an inline PNG, or ``""`` when
    matplotlib is not installed. The figure is closed, so a notebook does not show it a
    second time."""
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        return ""
    fig = draw()
    try:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=_DPI)
    finally:
        plt.close(fig)
    data = base64.b64encode(buf.getvalue()).decode("ascii")
    return f"<img alt='figure' src='data:image/png;base64,{data}'/>"


def section(title: str, *parts: str, notes: Iterable[str] = ()) -> str:
    """The whole display: a bold title, the tables and figures side by side, and notes
    (escaped) as a list."""
    items = "".join(f"<li>{html.escape(n)}</li>" for n in notes)
    listing = f"<ul>{items}</ul>" if items else ""
    cells = "".join(
        f"<div style='display:inline-block;vertical-align:top;margin-right:1em'>{p}</div>"
        for p in parts
        if p
    )
    return f"<div><p><b>{html.escape(title)}</b></p>{cells}{listing}</div>"
