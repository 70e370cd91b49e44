"""python-control systems in and out: a plant, a filter ``D(s)`` or an unmodeled block read
from a ``control.StateSpace`` / ``control.TransferFunction``, and the reference loop of a
designed scenario written as ``control.StateSpace`` objects (docs/CONTROL.md).

Reading is duck-typed: a state-space system is anything with ``A``, ``B``, ``C``, ``D``
(python-control's and scipy's systems both), a transfer function anything with ``num`` and
``den`` (python-control's nested lists of one SISO entry, or scipy's 1-D arrays), and a
``dt`` other than 0 or ``None`` marks a discrete-time system, which is refused. So the
package never imports python-control to read one. Writing builds python-control objects,
so python-control (the ``fuzzy_l1[control]`` extra) is imported there, on first use.

A transfer function ``N(s)/D(s)`` of a plant is realised in the controllable canonical
(phase-variable) form the core uses for its own blocks (``rust/control/lti.rs``): with
``D`` monic of degree ``n`` and ``D(s) w = u``, the states are ``x1 = w``, ``x2 = ẇ``, …,
``xn = w⁽ⁿ⁻¹⁾``; ``A`` is the companion matrix (ones above the diagonal, last row
``−a₀ … −a_{n−1}``), ``b = e_n`` and ``c`` the numerator coefficients, lowest power first.
For ``1/s²`` that is the paper's double integrator, ``x1`` the position, ``x2`` the rate.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .._checks import FloatArray, real_array
from ..errors import ConfigError, NonFiniteError, ShapeError

__all__ = [
    "LOOP_KINDS",
    "companion",
    "loop_system",
    "plant_matrices",
    "siso_polynomials",
]

#: The systems :func:`loop_system` writes.
LOOP_KINDS = ("open", "closed", "reference")

Matrices = tuple[tuple[tuple[float, ...], ...], tuple[float, ...], tuple[float, ...]]


def _continuous(sys: Any, field: str) -> None:
    # python-control: dt = 0 continuous, None unspecified, True or a period discrete;
    # scipy's continuous systems have dt = None.
    dt = getattr(sys, "dt", None)
    if dt is not None and (isinstance(dt, bool) or dt != 0):
        raise ConfigError(
            f"{field}.dt: the system must be continuous-time (dt = 0), got dt = {dt!r}",
            f"{field}.dt",
        )


def _siso(sys: Any, field: str) -> None:
    ins, outs = getattr(sys, "ninputs", 1), getattr(sys, "noutputs", 1)
    if (ins, outs) != (1, 1):
        raise ShapeError(
            f"{field}: expected a system with one input and one output, got {ins} inputs "
            f"and {outs} outputs",
            field,
        )


def _finite(arr: FloatArray, field: str) -> FloatArray:
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{field}: must be finite", field)
    return arr


def _poly(value: Any, field: str) -> tuple[float, ...]:
    """One SISO coefficient list, highest power first, leading zeros dropped."""
    # python-control keeps a list (outputs) of lists (inputs) of coefficient arrays.
    while isinstance(value, (list, tuple)) and len(value) == 1 and np.ndim(value[0]) >= 1:
        value = value[0]
    arr = _finite(real_array(value, field), field)
    if arr.ndim != 1:
        raise ShapeError(f"{field}: expected one coefficient list, got shape {arr.shape}", field)
    nz = np.flatnonzero(arr)
    return tuple(float(v) for v in arr[nz[0] :]) if nz.size else ()


def siso_polynomials(sys: Any, field: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``(num, den)`` of a continuous-time SISO transfer function, highest power first,
    leading zeros dropped (``num`` empty for a zero transfer function). A state-space
    system, a discrete one, or a system with more inputs or outputs is refused, naming
    ``field``."""
    if not (hasattr(sys, "num") and hasattr(sys, "den")):
        hint = " (convert it with control.ss2tf)" if hasattr(sys, "A") else ""
        raise ConfigError(
            f"{field}: expected a transfer function (control.TransferFunction){hint}, "
            f"got {type(sys).__name__}",
            field,
        )
    _continuous(sys, field)
    _siso(sys, field)
    num, den = _poly(sys.num, f"{field}.num"), _poly(sys.den, f"{field}.den")
    if not den:
        raise ConfigError(f"{field}.den: the denominator must not be zero", f"{field}.den")
    return num, den


def companion(num: Sequence[float], den: Sequence[float], field: str) -> Matrices:
    """``(A, b, c)`` of the strictly proper ``num/den`` (highest power first) in the
    controllable canonical form of the module docstring."""
    n = len(den) - 1
    if n < 1:
        raise ConfigError(f"{field}.den: the plant must have at least one state", f"{field}.den")
    if len(num) > n:
        raise ConfigError(
            f"{field}.num: the plant must be strictly proper (deg num < deg den; y = c x has "
            f"no direct feedthrough), got degrees {len(num) - 1} and {n}",
            f"{field}.num",
        )
    lead = den[0]
    # 0.0 - a rather than -a: a zero coefficient gives +0.0, exactly the matrix a file
    # or a hand-written Plant holds (the simulations are then bit-identical).
    last = tuple(0.0 - den[n - j] / lead for j in range(n))
    rows = [tuple(1.0 if j == i + 1 else 0.0 for j in range(n)) for i in range(n - 1)]
    b = tuple(1.0 if i == n - 1 else 0.0 for i in range(n))
    low_first = [v / lead for v in reversed(num)]
    c = tuple(low_first[i] if i < len(low_first) else 0.0 for i in range(n))
    return (*rows, last), b, c


def _state_space(sys: Any, field: str) -> Matrices:
    _continuous(sys, field)
    a = _finite(real_array(np.atleast_2d(sys.A), f"{field}.A", 2), f"{field}.A")
    n = a.shape[0]
    b = _finite(real_array(np.atleast_2d(sys.B), f"{field}.B", 2), f"{field}.B")
    c = _finite(real_array(np.atleast_2d(sys.C), f"{field}.C", 2), f"{field}.C")
    d = _finite(real_array(np.atleast_2d(sys.D), f"{field}.D", 2), f"{field}.D")
    if a.shape != (n, n) or n < 1:
        raise ShapeError(f"{field}.A: expected a square matrix, got shape {a.shape}", f"{field}.A")
    for name, arr, shape in (("B", b, (n, 1)), ("C", c, (1, n)), ("D", d, (1, 1))):
        if arr.shape != shape:
            raise ShapeError(
                f"{field}.{name}: expected shape {shape} (one input, one output), got {arr.shape}",
                f"{field}.{name}",
            )
    if d[0, 0] != 0.0:
        raise ConfigError(
            f"{field}.D: the plant has no direct feedthrough (y = c x), got D = {d[0, 0]:g}",
            f"{field}.D",
        )
    return (
        tuple(tuple(float(v) for v in row) for row in a),
        tuple(float(v) for v in b[:, 0]),
        tuple(float(v) for v in c[0]),
    )


def plant_matrices(sys: Any, field: str = "sys") -> Matrices:
    """``(A, b, c)`` of a continuous-time SISO plant: a state-space system as it is (``D``
    must be zero), a transfer function in the controllable canonical form of the module
    docstring (it must be strictly proper)."""
    if all(hasattr(sys, name) for name in ("A", "B", "C", "D")):
        return _state_space(sys, field)
    if hasattr(sys, "num") and hasattr(sys, "den"):
        num, den = siso_polynomials(sys, field)
        return companion(num, den, field)
    raise ConfigError(
        f"{field}: expected a control.StateSpace or control.TransferFunction, got "
        f"{type(sys).__name__}",
        field,
    )


def _state_names(n: int, lag: bool, dim: int) -> list[str]:
    names = [f"x{i + 1}" for i in range(n)] + (["ua"] if lag else [])
    return names + [f"xi{j + 1}" for j in range(dim - len(names))]


def loop_system(
    raw: dict[str, Any], which: str, *, c: Sequence[float], lag: bool, name: str
) -> Any:
    """The reference loop ``raw`` (``_core.reference_loop``) as a ``control.StateSpace``.

    ``which="open"``: the loop opened at the plant input, ``L(s) = −C_o(sI − A_o)⁻¹B_o``,
    input ``u_in``, output ``neg_u_out`` (``−u_out``), so that negative unit feedback
    closes it (python-control's convention: ``stability_margins``, ``nyquist_plot``);
    ``"closed"``: that loop closed, ``L/(1 + L)`` (``control.feedback(open)``), input
    ``v`` added at the plant input; ``"reference"``: the reference system, inputs ``r``
    (the reference) and ``f`` (the uncertainty), outputs ``y = c x``, ``u`` (the total
    plant input) and ``x1 … xn``. ``c``: the plant's output row; ``lag``: whether the
    state holds the input lag ``ua``. States ``x1 … xn``, ``ua`` (lag only), ``xi1 …``
    (the filter). Needs python-control.
    """
    if which not in LOOP_KINDS:
        raise ConfigError(
            f"which: {which!r} is not one of {', '.join(map(repr, LOOP_KINDS))}", "which"
        )
    try:
        import control  # the optional extra fuzzy_l1[control], needed only here
    except ImportError as exc:
        raise ImportError(
            "writing a python-control system needs python-control: pip install 'fuzzy_l1[control]'"
        ) from exc

    a_open, a_closed = np.asarray(raw["a_open"], float), np.asarray(raw["a_closed"], float)
    b_open = np.asarray(raw["b_open"], float).reshape(-1, 1)
    c_open = np.asarray(raw["c_open"], float).reshape(1, -1)
    dim, n = a_open.shape[0], len(c)
    states = _state_names(n, lag, dim)
    name = name.replace(".", "_")  # python-control reserves '.' for signal paths
    if which == "open":
        return control.ss(
            a_open, b_open, -c_open, 0.0, inputs=["u_in"], outputs=["neg_u_out"],
            states=states, name=f"{name}: open loop",
        )  # fmt: skip
    if which == "closed":
        return control.ss(
            a_closed, b_open, -c_open, 0.0, inputs=["v"], outputs=["neg_u_out"],
            states=states, name=f"{name}: closed loop",
        )  # fmt: skip
    b = np.column_stack([raw["b_r"], raw["b_f"]])
    c_x = np.asarray(raw["c_x"], float)
    c_y = np.asarray(c, float) @ c_x
    outputs = np.vstack([c_y, c_open, c_x])
    return control.ss(
        a_closed, b, outputs, np.zeros((outputs.shape[0], 2)), inputs=["r", "f"],
        outputs=["y", "u", *states[:n]], states=states, name=f"{name}: reference system",
    )  # fmt: skip
