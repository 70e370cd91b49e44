"""Metrics table, claim verdicts and the Markdown/CSV writers of :mod:`fuzzy_l1.reproduce`.

Everything here is a pure function of :class:`~fuzzy_l1.SimResult` objects or of table
rows, so the verdicts can be recomputed from ``metrics.csv`` alone (the tests do).

A table row is a dict with the keys :data:`CSV_COLUMNS`. ``scenario`` is ``"tuning"`` (the
PSO's own scenario: case 1, 8 s in the full run) or ``"case1"``, ``"case2"``, ``"case3"``
(40 s); ``gain`` is one of :data:`GAINS`. Error metrics use the sampled trajectory
(every ``sample_dt`` = 0.01 s): ``ISE = Σ e² Δt``, ``IAE = Σ |e| Δt``, ``RMS e``,
``max|e|``, each over the whole run and over ``t ≥ t_after`` (5 s in the full run), the
latter to judge tracking once the start-up transient (``e(0) = r(0) − y(0) = 1``) is over.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeAlias

import numpy as np

from .._checks import FloatArray
from .._files import read_limited
from .._limits import MAX_DATA_FILE_BYTES
from ..errors import InputFileError

if TYPE_CHECKING:
    from .._simulation import SimResult

__all__ = [
    "GAINS",
    "LABELS",
    "CSV_COLUMNS",
    "TRACKING_RMS_FACTOR",
    "TRACKING_MAX_E",
    "metrics_row",
    "evaluate_claims",
    "write_csv",
    "read_csv",
    "markdown_table",
]

#: Gain keys of the table rows: fixed ``k = 20``, PSO-tuned output MFs, hand-picked MFs.
GAINS = ("fixed", "fuzzy-tuned", "fuzzy-hand-picked")

#: Legend/table names of the fuzzy gains (the fixed one uses ``SimResult.label``).
LABELS = {"fuzzy-tuned": "fuzzy (PSO-tuned)", "fuzzy-hand-picked": "fuzzy (hand-picked)"}

#: Claim (c): the fuzzy run's RMS e over ``t ≥ t_after`` may exceed the fixed run's by at
#: most this factor (20 %: "keeps tracking" = no material loss against the L1 baseline) ...
TRACKING_RMS_FACTOR = 1.2
#: ... and its max|e| over ``t ≥ t_after`` must stay within this band, which is the
#: schedule's own switching threshold ke = 0.1 (10 % of the reference amplitude 1).
TRACKING_MAX_E = 0.1

CSV_COLUMNS = (
    "scenario",
    "case",
    "t_end",
    "gain",
    "label",
    "J",
    "ise",
    "iae",
    "rms_e",
    "max_abs_e",
    "t_after",
    "ise_after",
    "iae_after",
    "rms_e_after",
    "max_abs_e_after",
    "max_abs_u",
    "peak_abs_u",
    "tv_u",
    "k_min",
    "k_max",
    "diverged",
    "t_diverged",
    "clamp_count",
    "no_rule_count",
)
_INT_COLUMNS = ("case", "clamp_count", "no_rule_count")

#: One table row: the keys of :data:`CSV_COLUMNS`.
Row: TypeAlias = dict[str, Any]
_STR_COLUMNS = ("scenario", "gain", "label")


def _error_stats(e: FloatArray, dt: float) -> tuple[float | None, ...]:
    """``(ISE, IAE, RMS, max|e|)`` of sampled errors; ``None`` for an empty window (a run
    that diverged before it), which the CSV writes as an empty cell."""
    if e.size == 0:
        return None, None, None, None
    return (
        float(np.sum(e**2) * dt),
        float(np.sum(np.abs(e)) * dt),
        float(np.sqrt(np.mean(e**2))),
        float(np.max(np.abs(e))),
    )


def metrics_row(scenario: str, case: int, gain: str, res: SimResult, t_after: float) -> Row:
    """One table row for the run ``res``; error metrics from its arrays, ``t_after`` in s.

    For a diverged run every number covers the samples before divergence (finite), the
    ``*_after`` ones are ``None`` when it diverged before ``t_after``, and ``J`` is the
    divergence penalty; ``t_diverged`` is ``None`` for a run that did not diverge.
    """
    dt = float(res.scenario.sample_dt)
    e = np.asarray(res.e, dtype=np.float64)
    whole = _error_stats(e, dt)
    after = _error_stats(e[np.asarray(res.t) >= t_after - 1e-9], dt)
    m = res.metrics
    return {
        "scenario": scenario,
        "case": int(case),
        "t_end": float(res.scenario.t_end),
        "gain": gain,
        "label": res.label if gain == "fixed" else LABELS[gain],
        "J": float(res.cost),
        "ise": whole[0],
        "iae": whole[1],
        "rms_e": whole[2],
        "max_abs_e": whole[3],
        "t_after": float(t_after),
        "ise_after": after[0],
        "iae_after": after[1],
        "rms_e_after": after[2],
        "max_abs_e_after": after[3],
        "max_abs_u": float(m["max_abs_u"]),
        "peak_abs_u": float(m["peak_abs_u"]),
        "tv_u": float(m["tv_u"]),
        "k_min": float(m["k_min"]),
        "k_max": float(m["k_max"]),
        "diverged": bool(res.diverged),
        "t_diverged": None if res.t_diverged is None else float(res.t_diverged),
        "clamp_count": int(m.get("clamp_count", 0)),
        "no_rule_count": int(m.get("no_rule_count", 0)),
    }


# --------------------------------------------------------------------- claims
def _row(rows: Sequence[Row], scenario: str, gain: str) -> Row | None:
    for r in rows:
        if r["scenario"] == scenario and r["gain"] == gain:
            return r
    return None


def _g(x: float) -> str:
    return f"{x:.4g}"


def _verdict(claim: str, criterion: str, holds: bool, numbers: str) -> dict[str, Any]:
    return {
        "claim": claim,
        "criterion": criterion,
        "numbers": numbers,
        "holds": bool(holds),
        "verdict": "holds" if holds else "does not hold",
    }


def _claim_a(rows: Sequence[Row]) -> dict[str, Any]:
    """(a) tuning lowers J on the tuning scenario itself."""
    tu, hp, fx = (_row(rows, "tuning", g) for g in ("fuzzy-tuned", "fuzzy-hand-picked", "fixed"))
    if tu and hp and fx:
        holds = tu["J"] < hp["J"] < fx["J"]
        num = f"J tuned = {_g(tu['J'])}, hand-picked = {_g(hp['J'])}, fixed = {_g(fx['J'])}"
        crit = (
            f"on the tuning scenario (case 1, {tu['t_end']:g} s, r = cos 0.5t): "
            "J(fuzzy, PSO-tuned) < J(fuzzy, hand-picked) < J(fixed k = 20)"
        )
    else:
        holds, num, crit = False, "tuning rows missing", "J tuned < hand-picked < fixed"
    return _verdict("PSO tuning of the output MFs lowers the objective J", crit, holds, num)


def _claims_b_c(rows: Sequence[Row]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(b) and (c): cases 1 and 2, tuned fuzzy against fixed."""
    b_ok, c_ok = True, True
    b_num: list[str] = []
    c_num: list[str] = []
    t_after = None
    for case in ("case1", "case2"):
        fz, fx = _row(rows, case, "fuzzy-tuned"), _row(rows, case, "fixed")
        if not (fz and fx):
            b_ok = c_ok = False
            b_num.append(f"{case}: rows missing")
            c_num.append(f"{case}: rows missing")
            continue
        t_after = fz["t_after"]
        b_ok &= fz["max_abs_u"] < fx["max_abs_u"] and not fz["diverged"]
        b_num.append(f"{case}: {_g(fz['max_abs_u'])} vs {_g(fx['max_abs_u'])}")
        if fz["diverged"] or fx["diverged"]:
            # No common window to compare tracking in; a diverged fuzzy run fails anyway.
            c_ok = False
            c_num.append(f"{case}: a run diverged")
            continue
        ratio = fz["rms_e_after"] / fx["rms_e_after"] if fx["rms_e_after"] > 0 else math.inf
        c_ok &= ratio <= TRACKING_RMS_FACTOR and fz["max_abs_e_after"] <= TRACKING_MAX_E
        c_num.append(
            f"{case}: RMS e {_g(fz['rms_e_after'])} vs {_g(fx['rms_e_after'])} "
            f"(ratio {ratio:.3f}), max|e| {_g(fz['max_abs_e_after'])}; "
            f"for information, ISE of the whole run {_g(fz['ise'])} vs {_g(fx['ise'])}"
        )
    b = _verdict(
        "the fuzzy gain lowers the control-signal range",
        "cases 1 and 2: max|u| over the samples of the PSO-tuned fuzzy run < that of the "
        "fixed-gain run (fuzzy run not diverged)",
        b_ok,
        "; ".join(b_num),
    )
    ta = "t_after" if t_after is None else f"{t_after:g} s"
    c = _verdict(
        "the fuzzy gain keeps the tracking performance",
        f"cases 1 and 2, over t ≥ {ta}: RMS e(fuzzy, PSO-tuned) ≤ {TRACKING_RMS_FACTOR:g} × "
        f"RMS e(fixed) and max|e|(fuzzy, PSO-tuned) ≤ {TRACKING_MAX_E:g} (= ke, 10 % of the "
        "reference amplitude)",
        c_ok,
        "; ".join(c_num),
    )
    return b, c


def _claim_d(rows: Sequence[Row]) -> dict[str, Any]:
    """(d) case 3: fixed gain diverges, fuzzy stays bounded over the whole horizon."""
    fz, fx = _row(rows, "case3", "fuzzy-tuned"), _row(rows, "case3", "fixed")
    if fz and fx:
        holds = fx["diverged"] and not fz["diverged"]
        td = "—" if fx["t_diverged"] is None else f"{fx['t_diverged']:.3g} s"
        num = (
            f"fixed diverged: {fx['diverged']} (t = {td}); fuzzy diverged: {fz['diverged']}, "
            f"max|u| = {_g(fz['max_abs_u'])} over {fz['t_end']:g} s"
        )
    else:
        holds, num = False, "case-3 rows missing"
    return _verdict(
        "with poles −84 ± 0.743j (case 3) the fixed-gain L1 loses stability, the fuzzy one not",
        "case 3: the fixed-gain run diverges (|x|∞ > 1e6, |u| > 1e12 or non-finite) and "
        "the PSO-tuned fuzzy run does not, over the whole horizon",
        holds,
        num,
    )


def evaluate_claims(rows: Sequence[Row]) -> dict[str, dict[str, Any]]:
    """Verdicts on the paper's four claims, computed from table rows only.

    Returns ``{"a": {...}, "b": ..., "c": ..., "d": ...}``, each with ``claim`` (the
    paper's statement), ``criterion`` (what is compared), ``numbers`` (the values used),
    ``holds`` (bool) and ``verdict`` (``"holds"`` / ``"does not hold"``). A claim whose
    rows are missing does not hold.
    """
    b, c = _claims_b_c(rows)
    return {"a": _claim_a(rows), "b": b, "c": c, "d": _claim_d(rows)}


# --------------------------------------------------------------------- CSV / Markdown
def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)  # round-trips exactly
    return str(v)


def write_csv(rows: Sequence[Row], path: str | Path) -> None:
    """Writes ``rows`` with the header :data:`CSV_COLUMNS` (``t_diverged`` empty when the run
    did not diverge; booleans as ``true``/``false``)."""
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_COLUMNS)
        for r in rows:
            w.writerow([_cell(r[c]) for c in CSV_COLUMNS])


def read_csv(path: str | Path) -> list[Row]:
    """Reads a file written by :func:`write_csv` back into typed rows (a regular file of
    at most ``MAX_DATA_FILE_BYTES`` bytes; anything else an ``InputFileError``)."""

    def error(message: str) -> InputFileError:
        return InputFileError(f"metrics csv: {message}", field="path")

    data = read_limited(path, MAX_DATA_FILE_BYTES, error)
    rows: list[Row] = []
    try:
        for n, raw in enumerate(csv.DictReader(io.StringIO(data.decode("utf-8"), newline=""))):
            row: Row = {}
            for key, text in raw.items():
                if not isinstance(key, str) or not isinstance(text, str):
                    raise ValueError(f"row {n + 1} does not match the header")
                if key in _STR_COLUMNS:
                    row[key] = text
                elif key == "diverged":
                    row[key] = text == "true"
                elif key in _INT_COLUMNS:
                    row[key] = int(text)
                else:
                    row[key] = None if text == "" else float(text)
            rows.append(row)
    except (ValueError, csv.Error) as exc:  # UnicodeDecodeError is a ValueError
        raise error(f"{str(path)!r}: {exc}") from None
    return rows


_MD_COLUMNS = (
    ("scenario", "scenario"),
    ("t_end", "T (s)"),
    ("label", "gain"),
    ("J", "J"),
    ("ise", "ISE"),
    ("iae", "IAE"),
    ("rms_e", "RMS e"),
    ("max_abs_e", "max abs e"),
    ("rms_e_after", "RMS e (t≥ta)"),
    ("max_abs_e_after", "max abs e (t≥ta)"),
    ("max_abs_u", "max abs u"),
    ("peak_abs_u", "peak abs u"),
    ("tv_u", "TV(u)"),
    ("k_min", "k min"),
    ("k_max", "k max"),
    ("diverged", "diverged"),
)


def markdown_table(rows: Sequence[Row]) -> str:
    """The table as GitHub Markdown (4 significant digits; "ta" is the row's ``t_after``;
    a diverged run's ``t_diverged`` is appended to its ``diverged`` cell)."""

    def cell(r: Row, key: str) -> str:
        v = r[key]
        if key == "diverged":
            return f"yes, t = {r['t_diverged']:.3g} s" if v else "no"
        if v is None:
            return "—"
        if isinstance(v, float):
            return f"{v:.4g}"
        return str(v)

    head = "| " + " | ".join(h for _, h in _MD_COLUMNS) + " |"
    sep = "|" + "|".join("---" for _ in _MD_COLUMNS) + "|"
    body = ["| " + " | ".join(cell(r, k) for k, _ in _MD_COLUMNS) + " |" for r in rows]
    return "\n".join([head, sep, *body]) + "\n"
