"""``MonteCarloResult``: the drawn parameters and the outcome of every draw, with the
statistics, comparisons on common draws, tables, figures and files built from them."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._checks import FloatArray
from .._html import grid, inline_figure, section, table
from .._jsonable import to_jsonable
from .._model.scenario import Scenario
from ..errors import ConfigError
from .plot import plot_monte_carlo
from .stats import wilson_interval

__all__ = ["MonteCarloResult"]

_ARRAYS = ("cost", "diverged", "t_diverged")
_TRAJECTORIES = ("t", "y", "u")


def _param_array(values: list[Any]) -> NDArray[Any]:
    """Numbers as a float array, anything else as an array of texts: a scenario's name,
    or the ``repr`` of a list or a plant."""
    if all(isinstance(v, (int, float, np.integer, np.floating)) for v in values):
        return np.asarray(values, dtype=np.float64)
    out = np.empty(len(values), dtype=object)
    for i, v in enumerate(values):
        out[i] = v if isinstance(v, str) else v.name if isinstance(v, Scenario) else repr(v)
    return out


@dataclass(frozen=True, eq=False)
class MonteCarloResult:
    """The outcome of :func:`~fuzzy_l1.monte_carlo`, one entry per draw (``n`` of them).

    ``params[path]``: the drawn values (a float array for numbers; otherwise their
    ``repr``). ``cost``: J (the finite divergence penalty for diverged draws), ``metrics``:
    the :func:`~fuzzy_l1.simulate` metrics as arrays, ``diverged`` (bool) and
    ``t_diverged`` (s, NaN where the run did not diverge). With ``keep="trajectories"``:
    ``t``, ``y``, ``u`` of shape ``(n, m)`` on a coarse grid (NaN after a divergence).
    ``resampled``: invalid draws replaced; ``label``: the gain ("fixed k = 20", "fuzzy");
    ``seed``: the int seed, if one was given.
    """

    params: dict[str, NDArray[Any]]
    cost: FloatArray
    metrics: dict[str, FloatArray]
    diverged: NDArray[np.bool_]
    t_diverged: FloatArray
    label: str = ""
    scenario_name: str = ""
    seed: int | None = None
    resampled: int = 0
    t: FloatArray | None = None
    y: FloatArray | None = None
    u: FloatArray | None = None
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def n(self) -> int:
        """Number of draws."""
        return int(self.cost.shape[0])

    def __repr__(self) -> str:
        rate, lo, hi = self.divergence_rate()
        return (
            f"MonteCarloResult({self.scenario_name!r}, {self.label}, n = {self.n}, diverged "
            f"{rate:.3g} [{lo:.3g}, {hi:.3g}], median J = {self.quantiles('cost', [0.5])[0]:.6g})"
        )

    def divergence_rate(self, confidence: float = 0.95) -> tuple[float, float, float]:
        """``(rate, low, high)``: the fraction of draws that diverged and its Wilson
        interval at ``confidence``."""
        k = int(np.count_nonzero(self.diverged))
        lo, hi = wilson_interval(k, self.n, confidence)
        return k / self.n, lo, hi

    def values(self, metric: str = "cost", *, include_diverged: bool = False) -> FloatArray:
        """The values of ``metric`` (``"cost"`` or a metric name), of the draws that did
        not diverge unless ``include_diverged``."""
        if metric == "cost":
            v = self.cost
        elif metric in self.metrics:
            v = self.metrics[metric]
        else:
            raise ConfigError(
                f"metric: {metric!r} is not 'cost' or one of {', '.join(self.metrics)}", "metric"
            )
        return v if include_diverged else v[~self.diverged]

    def quantiles(
        self, metric: str = "cost", q: Any = (0.05, 0.5, 0.95), *, include_diverged: bool = False
    ) -> FloatArray:
        """Quantiles ``q`` of ``metric`` over the draws (NaN if none is left)."""
        v = self.values(metric, include_diverged=include_diverged)
        qs = np.asarray(q, dtype=np.float64)
        if v.size == 0:
            return np.full(qs.shape, np.nan)
        return np.asarray(np.quantile(v, qs), dtype=np.float64)

    def summary(self) -> dict[str, Any]:
        """Divergence rate with its interval and the 5/50/95 % quantiles of J, max|u|,
        max|e| over the draws that did not diverge."""
        rate, lo, hi = self.divergence_rate()
        out: dict[str, Any] = {"n": self.n, "label": self.label, "diverged": rate}
        out.update(diverged_low=lo, diverged_high=hi)
        for m in ("cost", "max_abs_u", "max_abs_e"):
            out[m] = self.quantiles(m).tolist()
        return out

    def compare(self, other: MonteCarloResult, metric: str = "cost") -> dict[str, Any]:
        """Paired comparison with ``other`` on the same draws (common random numbers):
        the mean and standard error of ``other − self`` in ``metric`` over the draws where
        neither diverged, the fraction where ``other`` is better, and divergence counts."""
        _check_same_draws(self, other)
        both = ~self.diverged & ~other.diverged
        d = (
            other.values(metric, include_diverged=True)[both]
            - self.values(metric, include_diverged=True)[both]
        )
        m = d.size
        return {
            "metric": metric,
            "n_paired": m,
            "mean_diff": float(np.mean(d)) if m else float("nan"),
            "std_err": float(np.std(d, ddof=1) / np.sqrt(m)) if m > 1 else float("nan"),
            "other_better": float(np.mean(d < 0)) if m else float("nan"),
            "diverged_self": int(np.count_nonzero(self.diverged)),
            "diverged_other": int(np.count_nonzero(other.diverged)),
            "diverged_only_self": int(np.count_nonzero(self.diverged & ~other.diverged)),
            "diverged_only_other": int(np.count_nonzero(other.diverged & ~self.diverged)),
        }

    def to_dataframe(self) -> Any:
        """One row per draw: the parameters, J, diverged, t_diverged and every metric
        (needs pandas)."""
        try:
            import pandas as pd  # type: ignore[import-untyped]
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("to_dataframe() needs pandas: pip install pandas") from exc
        cols: dict[str, Any] = {p: v for p, v in self.params.items()}
        cols.update(cost=self.cost, diverged=self.diverged, t_diverged=self.t_diverged)
        cols.update({k: v for k, v in self.metrics.items() if k != "cost"})
        return pd.DataFrame(cols)

    def plot(self, **kwargs: Any) -> Any:
        """Histograms of J and max|u|, the envelope of y and u (with trajectories) and the
        divergence against the most influential parameter; see
        :func:`fuzzy_l1.robust.plot_monte_carlo`."""
        return plot_monte_carlo(self, **kwargs)

    def _repr_html_(self) -> str:
        """The headline figures as notebook tables (draws, divergence rate with its 95 %
        Wilson interval, 5/50/95 % quantiles of J, max|u|, max|e|) beside the figure of
        :meth:`plot` where matplotlib is installed."""
        rate, lo, hi = self.divergence_rate()
        rows = [
            ("gain", self.label),
            ("draws", self.n),
            ("diverged", f"{rate:.3g} (95 % interval [{lo:.3g}, {hi:.3g}])"),
            ("seed", "none" if self.seed is None else self.seed),
            ("resampled draws", self.resampled),
        ]
        quantiles = [
            (name, *self.quantiles(metric))
            for name, metric in (("J", "cost"), ("max|u|", "max_abs_u"), ("max|e|", "max_abs_e"))
            if metric == "cost" or metric in self.metrics
        ]
        return section(
            f"MonteCarloResult of {self.scenario_name!r}",
            table("Monte Carlo", rows),
            grid("over the draws that did not diverge", ["", "5 %", "50 %", "95 %"], quantiles),
            inline_figure(self.plot),
            notes=[f"uncertain: {', '.join(self.params)}"] if self.params else [],
        )

    def _fields(self) -> dict[str, Any]:
        d: dict[str, Any] = {k: getattr(self, k) for k in _ARRAYS}
        d["metrics"], d["params"] = self.metrics, self.params
        for k in ("label", "scenario_name", "seed", "resampled", "info"):
            d[k] = getattr(self, k)
        for k in _TRAJECTORIES:
            if getattr(self, k) is not None:
                d[k] = getattr(self, k)
        return d

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Writes the result to ``path``: ``.json`` (floats round-trip exactly, NaN as
        ``NaN``) or ``.npz``. Non-numeric parameters are kept as their text."""
        p = Path(path)
        if p.suffix == ".npz":
            flat: dict[str, Any] = {f"a:{k}": getattr(self, k) for k in _ARRAYS}
            flat.update({f"m:{k}": v for k, v in self.metrics.items()})
            flat.update({f"p:{k}": v for k, v in self.params.items()})
            flat.update(
                {f"t:{k}": getattr(self, k) for k in _TRAJECTORIES if getattr(self, k) is not None}
            )
            meta = {
                k: self._fields()[k]
                for k in ("label", "scenario_name", "seed", "resampled", "info")
            }
            flat["meta"] = np.asarray(json.dumps(to_jsonable(meta)))
            np.savez(p, **flat)
        elif p.suffix == ".json":
            p.write_text(json.dumps(to_jsonable(self._fields())), encoding="utf-8")
        else:
            raise ConfigError(f"path: {str(p)!r} must end in .json or .npz", "path")
        return p

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> MonteCarloResult:
        """Reads a file written by :meth:`save`."""
        p = Path(path)
        if p.suffix == ".npz":
            with np.load(p, allow_pickle=True) as z:
                d: dict[str, Any] = json.loads(str(z["meta"]))
                d["metrics"], d["params"] = {}, {}
                for key in z.files:
                    kind, _, name = key.partition(":")
                    target = {"a": d, "t": d, "m": d["metrics"], "p": d["params"]}.get(kind)
                    if target is not None:
                        target[name] = z[key]
        else:
            d = json.loads(p.read_text(encoding="utf-8"))
        return _from_dict(d)


def _arr(v: Any) -> FloatArray | None:
    return None if v is None else np.asarray(v, dtype=np.float64)


def _from_dict(d: dict[str, Any]) -> MonteCarloResult:
    return MonteCarloResult(
        params={k: _param_array(list(v)) for k, v in d["params"].items()},
        cost=np.asarray(d["cost"], dtype=np.float64),
        metrics={k: np.asarray(v, dtype=np.float64) for k, v in d["metrics"].items()},
        diverged=np.asarray(d["diverged"], dtype=bool),
        t_diverged=np.asarray(d["t_diverged"], dtype=np.float64),
        label=str(d.get("label", "")),
        scenario_name=str(d.get("scenario_name", "")),
        seed=d.get("seed"),
        resampled=int(d.get("resampled", 0)),
        t=_arr(d.get("t")),
        y=_arr(d.get("y")),
        u=_arr(d.get("u")),
        info=dict(d.get("info", {})),
    )


def _check_same_draws(a: MonteCarloResult, b: MonteCarloResult) -> None:
    """Comparisons pair draw ``i`` with draw ``i``: the draws must be the same."""
    if a.n != b.n or list(a.params) != list(b.params):
        raise ConfigError("other: not drawn from the same uncertainty (paths or n differ)", "other")
    for p, v in a.params.items():
        w = b.params[p]
        same = np.array_equal(v, w, equal_nan=True) if v.dtype.kind == "f" else bool(np.all(v == w))
        if not same:
            raise ConfigError(f"other: the draws of {p} differ (use the same rng seed)", p)
