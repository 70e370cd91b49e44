"""The result of a design analysis, :class:`L1Analysis`: arrays over the ``k × ω`` grid,
the certified ranges, and its figure (matplotlib is imported only when plotting)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from .._html import grid, inline_figure, section, table
from ..errors import ConfigError, OutOfRangeError
from .boundaries import refine_changes

if TYPE_CHECKING:
    from .._model.scenario import Scenario

__all__ = ["L1Analysis", "interval_text", "fmt"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
Interval = tuple[float, float]


def interval_text(runs: tuple[Interval, ...]) -> str:
    """``[a, b], [c, d]`` or ``none of the grid``."""
    if not runs:
        return "none of the grid"
    return ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in runs)


def fmt(v: float) -> str:
    """A number in 4 significant digits, ``∞`` for infinity."""
    return "∞" if math.isinf(v) else f"{v:.4g}"


@dataclass(frozen=True)
class L1Analysis:
    """The analysis over the grid ``k × omega``; every 2-D array has shape
    ``(len(k), len(omega))``.

    ``l1`` and its bracket ``[l1_lower, l1_upper]`` are ``‖T_f‖_L1`` of the reference loop
    (∞ where it is not Hurwitz); ``lam = lipschitz · l1``; ``certified`` uses the upper
    bound, ``lipschitz · l1_upper < 1``. Margins are of the loop opened at the plant input:
    ``tdm`` (s), ``phase_margin`` (rad), ``crossover`` (rad/s), gain margins as factors.
    ``certified_k``: the k intervals certified for every ω of the grid (each written as a
    closed interval of grid values); ``certified_omega[i]``: the ω interval certified at
    ``k[i]`` (or ``None``). ``k_fixed``: the scenario's fixed gain. ``lipschitz_check``:
    the premise sampled along a simulated trajectory (or ``None``). ``notes``: one
    sentence per guarantee or non-guarantee.
    """

    k: FloatArray
    omega: FloatArray
    form: str
    lipschitz: float
    hurwitz: BoolArray
    abscissa: FloatArray
    l1: FloatArray
    l1_lower: FloatArray
    l1_upper: FloatArray
    lam: FloatArray
    lam_upper: FloatArray
    certified: BoolArray
    tdm: FloatArray
    tdm_crossover: FloatArray
    phase_margin: FloatArray
    crossover: FloatArray
    gain_margin_upper: FloatArray
    gain_margin_lower: FloatArray
    k_fixed: float = float("nan")
    certified_k: tuple[Interval, ...] = ()
    certified_omega: tuple[Interval | None, ...] = ()
    lipschitz_check: dict[str, Any] | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)
    #: ``k ↦ (certified at every ω, tdm per ω)`` at one frozen gain, set by ``analyze``.
    _point: Callable[[float], tuple[bool, FloatArray]] | None = field(
        default=None, repr=False, compare=False
    )

    def k_range(self) -> Interval | None:
        """The certified k interval that holds ``k_fixed``, else the widest one, else None."""
        if not self.certified_k:
            return None
        for a, b in self.certified_k:
            if a <= self.k_fixed <= b:
                return (a, b)
        return max(self.certified_k, key=lambda r: r[1] - r[0])

    def k_boundaries(self, tol: float = 1e-6) -> dict[str, Any]:
        """The boundaries of the grid's results refined between grid values by bisection
        to ``tol`` in k (1/s), each within ``tol / 2`` of a change (docs/ANALYSIS.md §5):
        ``"certified_k"``, the intervals of :attr:`certified_k` with each end that lies
        inside the grid moved to where the certificate (every ω) changes (an end at the
        first or last grid value stays there); ``"tdm_zero"``, per ω, the gains where the
        delay margin reaches zero (the loop gains or loses stability), increasing.
        Needs a result of :func:`analyze` (which records how to evaluate one gain)."""
        if self._point is None:
            raise ConfigError("k_boundaries: this result does not come from analyze()", "self")
        if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
            raise OutOfRangeError(f"tol: {tol!r} is out of range, allowed > 0", "tol")
        point = self._point
        ok = self.certified.all(axis=1)
        flips = iter(refine_changes(self.k, ok, lambda k: point(k)[0], tol))
        runs = []
        for a, b in self.certified_k:
            lo = a if a == self.k[0] else next(flips)
            hi = b if b == self.k[-1] else next(flips)
            runs.append((lo, hi))

        def stable(j: int) -> Callable[[float], bool]:
            return lambda k: bool(point(k)[1][j] > 0)

        zeros = tuple(
            refine_changes(self.k, self.tdm[:, j] > 0, stable(j), tol)
            for j in range(self.omega.size)
        )
        return {"certified_k": tuple(runs), "tdm_zero": zeros, "tol": float(tol)}

    def plot(self, ax: Any = None) -> Any:
        """λ and the time-delay margin against k (one line per ω), the certified k range
        shaded; ``ax``: a pair of axes or None. Needs matplotlib; returns the figure."""
        import matplotlib.pyplot as plt

        if ax is None:
            fig, (ax_l, ax_t) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 5.6))
        else:
            ax_l, ax_t = ax
            fig = ax_l.figure
        for j, w in enumerate(self.omega):
            lam = np.where(np.isfinite(self.lam[:, j]), self.lam[:, j], np.nan)
            tdm = np.where(self.tdm[:, j] > 0, self.tdm[:, j], np.nan)
            ax_l.plot(self.k, lam, label=f"ω = {w:g}")
            ax_t.semilogy(self.k, tdm, label=f"ω = {w:g}")
        ax_l.axhline(1.0, color="k", lw=0.8, ls="--")
        for a, b in self.certified_k:
            for axis in (ax_l, ax_t):
                axis.axvspan(a, b, color="tab:green", alpha=0.15, lw=0)
        ax_l.set_ylabel("λ = L ‖T_f‖_L1")
        ax_t.set_ylabel("time-delay margin (s)")
        ax_t.set_xlabel("filter gain k (frozen)")
        ax_l.legend(loc="best", fontsize="small")
        ax_l.set_title(f"{self.form} form; shaded: certified at each fixed k")
        fig.tight_layout()
        return fig

    def summary(self) -> str:
        """A few lines of plain text: the certified ranges and the smallest margins."""
        lines = [
            f"form: {self.form}; L = {self.lipschitz:g}; k in [{self.k[0]:.4g}, "
            f"{self.k[-1]:.4g}] ({self.k.size} values); "
            f"ω = {np.array2string(self.omega, precision=4)}",
            f"certified at each fixed k in {interval_text(self.certified_k)}",
        ]
        for j, w in enumerate(self.omega):
            i = int(np.argmin(self.tdm[:, j]))
            lines.append(
                f"ω = {w:.4g}: λ from {fmt(self.lam[0, j])} to {fmt(self.lam[-1, j])}; "
                f"smallest delay margin {fmt(self.tdm[i, j])} s at k = {self.k[i]:.4g}"
            )
        return "\n".join(lines)

    #: The scenario analysed, set on the instance by :func:`~fuzzy_l1.analyze`. A
    #: ``ClassVar`` so that it is not a field (it stays out of ``==``, ``repr`` and
    #: ``asdict``); ``dataclasses.replace`` does not carry it over.
    _scenario: ClassVar[Scenario | None] = None

    def loop(self, k: float, omega: float = 1.0, which: str = "open") -> Any:
        """The reference loop of the analysed scenario, in this analysis's ``form``, at the
        frozen filter gain ``k`` (1/s) and input gain ``omega``, as a ``control.StateSpace``
        (needs python-control): ``which="open"`` the loop opened at the plant input
        (negative-feedback convention: ``control.stability_margins`` of it gives this
        analysis's margins), ``"closed"`` that loop closed, ``"reference"`` the reference
        system (inputs ``r``, ``f``; outputs ``y``, ``u``, ``x1 … xn``). See
        :meth:`fuzzy_l1.Scenario.linearised` and docs/CONTROL.md."""
        if self._scenario is None:
            raise ConfigError(
                "k: this L1Analysis holds no scenario (it was not made by analyze()); "
                "use Scenario.linearised",
                "k",
            )
        return self._scenario.linearised(k, omega, which=which, form=self.form)

    def __repr__(self) -> str:
        return (
            f"L1Analysis({self.form} form, {self.k.size} k in [{self.k[0]:.4g}, "
            f"{self.k[-1]:.4g}] x {self.omega.size} omega, certified at each fixed k in "
            f"{interval_text(self.certified_k)})"
        )

    def _repr_html_(self) -> str:
        """The headline figures as notebook tables (certified k range; λ, delay and phase
        margin at the k nearest ``k_fixed``, per ω; the notes) and the figure of
        :meth:`plot` where matplotlib is installed."""
        i = int(np.argmin(np.abs(self.k - self.k_fixed))) if math.isfinite(self.k_fixed) else 0
        head = [
            ("form", self.form),
            ("Lipschitz bound L", self.lipschitz),
            ("k grid (1/s)", f"[{self.k[0]:.4g}, {self.k[-1]:.4g}], {self.k.size} values"),
            ("ω grid", list(self.omega)),
            ("certified at each fixed k in", interval_text(self.certified_k)),
            ("k_fixed (1/s)", self.k_fixed),
        ]
        per_omega = [
            (
                w,
                self.lam[i, j],
                self.tdm[i, j],
                math.degrees(self.phase_margin[i, j]),
                self.gain_margin_upper[i, j],
                float(self.tdm[:, j].min()),
            )
            for j, w in enumerate(self.omega)
        ]
        header = [
            "ω",
            "λ",
            "delay margin (s)",
            "phase margin (°)",
            "gain margin",
            "min delay margin (s)",
        ]
        return section(
            "L1Analysis",
            table("design analysis", head),
            grid(f"at k = {self.k[i]:.4g} (the grid value nearest k_fixed)", header, per_omega),
            inline_figure(self.plot),
            notes=self.notes,
        )
