"""Numbers and comments as source text for the exported C and Rust: exact literals of
the controller's float type, and the header that names what a file was generated from.

A C literal is a C99 hexadecimal float (``0x1.999999999999ap-4``, with ``f`` for ``f32``),
which the compiler reads without rounding. A Rust literal is the shortest decimal that
reads back to the same value in that type (Rust rounds decimal literals correctly), with
its type suffix. Values are rounded to the type once, here, as the Rust crate's ``as f32``
does (round to nearest even); a value that is not finite is refused.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

__all__ = ["DTYPES", "c_literal", "comment_lines", "rounded", "rust_literal"]

#: The float types a controller can be exported in, with their C and Rust names.
DTYPES: Mapping[str, tuple[str, str]] = {"f32": ("float", "f32"), "f64": ("double", "f64")}


def rounded(value: float, dtype: str) -> float:
    """``value`` rounded to ``dtype`` (exact as a Python float); a non-finite value is a
    ``ValueError`` (the design is checked before it gets here)."""
    v = float(np.float32(value)) if dtype == "f32" else float(value)
    if not math.isfinite(v):
        raise ValueError(f"design constant {value!r} is not finite in {dtype}")
    return v


def c_literal(value: float, dtype: str) -> str:
    """The exact C99 literal of ``value`` rounded to ``dtype``."""
    v = rounded(value, dtype)
    text = v.hex()
    return text + "f" if dtype == "f32" else text


def rust_literal(value: float, dtype: str) -> str:
    """The exact Rust literal of ``value`` rounded to ``dtype`` (shortest round trip)."""
    v = rounded(value, dtype)
    if dtype == "f32":
        text = np.format_float_scientific(np.float32(v), unique=True, trim="-")
    else:
        text = repr(v)
    return f"{text}_{dtype}"


def comment_lines(about: Mapping[str, str]) -> list[str]:
    """``key: value`` lines for a file header, printable ASCII only and with no comment
    terminator (a scenario name cannot end the comment early or inject code)."""
    lines = []
    for key, value in about.items():
        text = "".join(ch if 32 <= ord(ch) < 127 else "?" for ch in str(value))
        text = text.replace("*/", "* /").replace("/*", "/ *")
        lines.append(f"{key}: {text}")
    return lines
