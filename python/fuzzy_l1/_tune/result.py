"""The result of :func:`fuzzy_l1.optimize`, in the style of scipy's ``OptimizeResult``.

:class:`OptimizeResult` is a ``dict`` with attribute access. Keys set by ``optimize``:

=================== ====================================================================
``x``               ``(D,)`` best parameters found
``fun``             cost at ``x`` (float)
``nit``             generations completed (``tell`` calls, counting resumed ones)
``nfev``            cost evaluations (``nit * n_particles``)
``success``         ``True`` for every normal termination (see ``message``)
``status``          0 iterations reached, 1 stalled, 2 stopped by callback, 3 time limit
``message``         why the run ended
``history``         list of per-generation dicts ``generation, best, mean, worst,
                    inertia, elapsed`` (``elapsed`` in seconds since the run started)
``population``      ``(N, D)`` positions evaluated in the last generation
``population_costs`` ``(N,)`` their costs
``problem``         ``"paper"`` (scenario costs), ``"robust"``, ``"paths"`` (named paths)
                    or ``"objective"`` (user objective)
``gain``            ``FuzzyGain.paper(x)`` in paper mode, the tuned system over paths,
                    ``None`` with ``objective=``
``output_mfs``      ``(5, 3)`` ``paper_output_mfs(x)`` in paper mode, else ``None``
``scenario``        the scenario optimised, with any tuned numbers set (``None`` with
                    ``objective=``)
``settings``        the PSO constants, ``n_particles``, ``iters``, ``seed`` (int or ``None``)
``elapsed``         wall-clock seconds, counting resumed segments
=================== ====================================================================
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .._checks import real_array
from .._files import atomic_write, check_output_file, read_json
from .._html import grid, inline_figure, section, table
from .._jsonable import to_jsonable
from .._limits import MAX_DATA_FILE_BYTES
from .._model.fuzzy_gain import FuzzyGain
from .._model.paper import PAPER_PARAM_NAMES
from .._plotting import plot_convergence
from ..errors import ConfigError, InputFileError, OutputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["OptimizeResult", "check_result_path", "is_result_file"]

_ARRAY_KEYS = ("x", "population", "population_costs", "output_mfs")


def _input_error(message: str) -> InputFileError:
    return InputFileError(f"result: {message}", "result")


def _looks_like_result(data: Any) -> bool:
    return isinstance(data, dict) and {"x", "fun", "nit", "nfev"} <= set(data)


def is_result_file(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` holds a result written by :meth:`OptimizeResult.to_json`."""
    try:
        return _looks_like_result(read_json(path, MAX_DATA_FILE_BYTES, _input_error))
    except InputFileError:
        return False


def check_result_path(path: str | os.PathLike[str]) -> Path:
    """Refuse, before any work, a result path that cannot be written, or that holds
    anything but a fuzzy_l1 result (:class:`~fuzzy_l1.errors.OutputError`)."""

    def error(message: str) -> OutputError:
        return OutputError(f"result: {message}", "result")

    return check_output_file(path, error, is_result_file, "fuzzy_l1 result")


class OptimizeResult(dict[str, Any]):
    """Outcome of an optimisation: a ``dict`` whose keys are also attributes.

    In paper mode (no ``objective``), ``gain`` is rebuilt from ``x`` on first access after
    :meth:`from_json`.
    """

    def __getattr__(self, name: str) -> Any:
        if name == "gain" and "gain" not in self and self.get("problem") == "paper":
            self["gain"] = self._rebuild_gain()
        try:
            return self[name]
        except KeyError as exc:
            raise AttributeError(name) from exc

    def __setattr__(self, name: str, value: Any) -> None:
        self[name] = value

    def __delattr__(self, name: str) -> None:
        try:
            del self[name]
        except KeyError as exc:
            raise AttributeError(name) from exc

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self.keys()))

    # ------------------------------------------------------------------ views
    def plot(self, **kwargs: Any) -> Figure:
        """PSO convergence figure; see :func:`fuzzy_l1.plotting.plot_convergence`."""
        return plot_convergence(self, **kwargs)

    def history_array(self, key: str = "best") -> NDArray[np.float64]:
        """``(nit,)`` array of one history column (``"best"``, ``"mean"``, ``"worst"``,
        ``"inertia"``, ``"elapsed"`` or ``"generation"``)."""
        hist = self.get("history") or []
        if hist and key not in hist[0]:
            raise ConfigError(f"history has no column {key!r}; have {sorted(hist[0])}", "key")
        return np.array([h[key] for h in hist], dtype=np.float64)

    def _rebuild_gain(self) -> FuzzyGain:
        return FuzzyGain.paper(np.asarray(self["x"], dtype=np.float64))

    # ------------------------------------------------------------------ files
    def write_gain(self, path: str | os.PathLike[str], overwrite: bool = False) -> None:
        """Writes the tuned gain schedule as a MATLAB/Octave ``.fis`` or fuzzylite ``.fll``
        file (by the suffix; refuses to replace a file unless ``overwrite``)."""
        gain = self.get("gain") if self.get("problem") != "paper" else self.gain
        if gain is None:
            raise ConfigError("gain: this result has no tuned fuzzy system", "gain")
        suffix = Path(path).suffix.lower()
        if suffix not in (".fis", ".fll"):
            raise ConfigError(f"{os.fspath(path)!r}: expected a .fis or .fll file", "out")
        getattr(gain, f"to_{suffix[1:]}")(path, overwrite)

    def write_scenario(self, path: str | os.PathLike[str]) -> str:
        """Writes the tuned scenario (with any tuned scenario numbers set) as TOML; returns
        the text (``Scenario.from_toml`` of it gives an equal scenario)."""
        scenario = self.get("scenario")
        if scenario is None or not hasattr(scenario, "to_toml"):
            raise ConfigError("scenario: this result has no scenario", "scenario")
        text: str = scenario.to_toml(path)
        return text

    # ------------------------------------------------------------------ JSON
    def to_dict(self) -> dict[str, Any]:
        """A JSON-friendly plain dict (arrays as lists; ``gain`` dropped, it is rebuilt
        from ``x``; ``scenario`` via its ``to_dict()`` when it has one)."""
        out = {k: to_jsonable(v) for k, v in self.items() if k != "gain"}
        # JSON has no inf/nan; they only appear for runs that evaluated nothing.
        if isinstance(out.get("fun"), float) and not math.isfinite(out["fun"]):
            out["fun"] = None
        return out

    def to_json(self, path: str | os.PathLike[str]) -> None:
        """Write :meth:`to_dict` to ``path`` as JSON (floats round-trip exactly), atomically.

        An existing file is replaced only if it is a result written by this method;
        anything else there (another file, a folder, a link, a device) is an
        :class:`~fuzzy_l1.errors.OutputError` and is left untouched."""
        target = check_result_path(path)
        try:
            text = json.dumps(self.to_dict(), indent=1)
        except (TypeError, ValueError) as exc:
            raise OutputError(f"result: not JSON-serialisable: {exc}", "result") from None
        atomic_write(target, text.encode("utf-8"))

    @classmethod
    def from_json(cls, path: str | os.PathLike[str]) -> OptimizeResult:
        """Read a result written by :meth:`to_json`; arrays come back as float64 ndarrays.

        The file must be a regular file of at most ``MAX_DATA_FILE_BYTES`` bytes holding a
        result (``x``, ``fun``, ``nit``, ``nfev``); otherwise an
        :class:`~fuzzy_l1.errors.InputFileError` (field ``"result"``)."""
        data = read_json(path, MAX_DATA_FILE_BYTES, _input_error)
        if not _looks_like_result(data):
            raise _input_error(f"{str(path)!r} is not a fuzzy_l1 result (x, fun, nit, nfev)")
        res = cls(data)
        for key in _ARRAY_KEYS:
            if res.get(key) is not None:
                res[key] = real_array(res[key], f"result.{key}")
        if res.get("fun", 0.0) is None:
            res["fun"] = math.inf
        if res.get("problem") != "paper":
            res["gain"] = None  # paper mode rebuilds it lazily from x, see __getattr__
        return res

    # ------------------------------------------------------------------ display
    def __repr__(self) -> str:
        if not self:
            return f"{type(self).__name__}()"
        order = ["message", "success", "status", "fun", "x", "nit", "nfev", "elapsed"]
        keys = [k for k in order if k in self] + sorted(k for k in self if k not in order)
        width = max(map(len, keys)) + 1
        lines = []
        for k in keys:
            v = self[k]
            if k == "history" and isinstance(v, list):
                text = f"[{len(v)} generations]"
            elif isinstance(v, np.ndarray) and v.ndim > 1 and v.size > 20:
                text = f"<{v.dtype} array of shape {v.shape}>"
            elif isinstance(v, np.ndarray):
                text = np.array2string(v, precision=6, threshold=20, separator=", ")
                text = text.replace("\n", "\n" + " " * (width + 2))
            else:
                text = repr(v)
                if isinstance(v, dict):
                    text = "{" + ", ".join(f"{a}: {b!r}" for a, b in v.items()) + "}"
                if len(text) > 200:
                    text = text[:197] + "..."
            lines.append(f"{k.rjust(width)}: {text}")
        return "\n".join(lines)

    __str__ = __repr__

    def _repr_html_(self) -> str:
        """The headline figures as a notebook table (best cost, why the run ended,
        generations, evaluations, time), the best parameters (named in paper mode) and
        the convergence figure where matplotlib is installed and there is a history."""
        rows = [
            (key, self[key])
            for key in ("fun", "message", "success", "nit", "nfev", "elapsed", "problem")
            if key in self
        ]
        x = np.ravel(np.asarray(self.get("x", []), dtype=np.float64))
        paper = self.get("problem") == "paper" and x.size == len(PAPER_PARAM_NAMES)
        names = PAPER_PARAM_NAMES if paper else tuple(f"x[{i}]" for i in range(x.size))
        best = grid("best parameters x", ["parameter", "value"], zip(names, x, strict=True))
        figure = inline_figure(self.plot) if self.get("history") else ""
        return section("OptimizeResult", table("optimisation", rows), best, figure)
