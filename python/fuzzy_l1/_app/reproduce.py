"""Regenerate the paper's results: PSO tuning, the 40-s test cases, figures, table, report.

:func:`reproduce` runs (or loads) the paper's PSO on case 1, then simulates cases 1–3 for
40 s with the fixed gain ``k = 20``, the PSO-tuned fuzzy gain and the hand-picked fuzzy
gain, and writes into ``out_dir``:

=========================== ============================================================
``result.json``             the tuning result (reload with ``--from``)
``checkpoint.json``         the PSO checkpoint (a rerun resumes from it)
``fig_*.png``, ``fig_*.pdf`` one figure per paper figure, see :data:`FIGURES`
``metrics.csv``/``.md``     one row per scenario × gain (:mod:`fuzzy_l1.paper_report`)
``analysis_case{1,2,3}.png`` the design analysis of each case: λ and the delay margin
                            against the frozen filter gain, certified range shaded
``report.md``               settings, tuned parameters, verdicts on the paper's claims,
                            the table, the figures and the design analysis with its
                            verdict on the paper's stability remark
=========================== ============================================================

``quick=True`` is a tiny version for tests and CI (seconds): 6 particles × 3 generations
on a 1-s case-1 scenario, 2-s runs of cases 1 and 2 and a 0.5-s run of case 3.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import sys
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _plotting as plotting
from .._checks import is_real_number
from .._files import check_output_dir
from .._jsonable import to_jsonable
from .._model.scenario import Scenario
from .._native import _core
from .._presets import (
    PAPER_BOUNDS,
    PAPER_PARAM_NAMES,
    PAPER_REFERENCE_PARAMS,
    paper_output_mfs,
    paper_scenario,
)
from .._simulation import SimResult, simulate
from .._tune.optimize import optimize
from .._tune.result import OptimizeResult, check_result_path
from ..errors import InputFileError, OutputError
from . import paper_report as pr
from .design_analysis import analyse_cases

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["reproduce", "FIGURES", "DPI"]

#: Resolution of the PNGs (the PDFs are vector graphics).
DPI = 150

#: File stem -> caption of every figure :func:`reproduce` writes.
FIGURES = {
    "fig_input_mfs": "Membership functions of the normalised error and error rate.",
    "fig_output_mfs": "Output membership functions of k: hand-picked (before) and "
    "PSO-tuned (after).",
    "fig_pso_convergence": "PSO cost per generation (best so far and population mean).",
    "fig_tuned_response": "Case 1 after tuning, r = cos 0.5t: output and control signal.",
    "fig_case1_response": "Case 1: output y against r, and control u; fuzzy vs fixed gain.",
    "fig_case1_gain_error": "Case 1: filter gain k and tracking error e.",
    "fig_case2_response": "Case 2: output y against r, and control u; fuzzy vs fixed gain.",
    "fig_case2_gain_error": "Case 2: filter gain k and tracking error e.",
    "fig_case3_response": "Case 3 (poles −84 ± 0.743j): fuzzy response; the fixed gain "
    "diverges (its curve leaves the axes, dotted line = divergence time).",
    "fig_control_surface": "Control surface k_f(e_n, ė_n) of the PSO-tuned fuzzy system.",
}


@dataclasses.dataclass(frozen=True)
class _Plan:
    """Sizes of one reproduction (times in s)."""

    n_particles: int
    iters: int
    tune_t_end: float
    horizons: dict[int, float]
    zooms: dict[int, float]


_FULL = _Plan(150, 100, 8.0, {1: 40.0, 2: 40.0, 3: 40.0}, {1: 2.0, 2: 2.0, 3: 1.5})
_QUICK = _Plan(6, 3, 1.0, {1: 2.0, 2: 2.0, 3: 0.5}, {1: 0.5, 2: 0.5, 3: 0.25})


def t_after(t_end: float) -> float:
    """Start (s) of the window where tracking is judged: 5 s for the paper's horizons
    (8 and 40 s), half the horizon for shorter (quick) runs."""
    return 5.0 if t_end >= 8.0 else 0.5 * t_end


def _say(progress: bool, msg: str) -> None:
    if progress:
        print(f"[reproduce] {msg}", file=sys.stderr, flush=True)


def _output_error(message: str) -> OutputError:
    return OutputError(f"out_dir: {message}", "out_dir")


def _normalised(d: Any) -> Any:
    return json.loads(json.dumps(to_jsonable(d)))


def _tuning_scenario_of(res: OptimizeResult, default_t_end: float) -> tuple[Scenario, str | None]:
    """The paper scenario a loaded result was tuned on (case and horizon read from its
    stored scenario), and a warning if that scenario is not a paper preset."""
    stored = res.get("scenario")
    if not isinstance(stored, dict):
        return paper_scenario(1, t_end=default_t_end), "result has no scenario; assumed case 1"
    name = str(stored.get("name", ""))
    case = int(name[-1]) if name.startswith("paper case ") and name[-1] in "123" else 1
    integrator = stored.get("integrator", {})
    kind = integrator.get("kind", "rk4") if isinstance(integrator, dict) else "rk4"
    t_end = stored.get("t_end", default_t_end)
    if not is_real_number(t_end) or not isinstance(kind, str):
        raise InputFileError(
            f"result: the stored scenario's t_end {t_end!r} or integrator {kind!r} is malformed",
            "result",
        )
    sc = paper_scenario(case, t_end=float(t_end), integrator=kind)
    diffs = _differences(_normalised(stored), _normalised(sc.to_dict()))
    if diffs:
        return sc, (
            f"the result's scenario {name!r} differs from the preset in "
            f"{', '.join(diffs[:5])}; J compared on the preset"
        )
    return sc, None


def _differences(stored: Any, preset: Any, path: str = "") -> list[str]:
    """Keys where ``stored`` disagrees with ``preset``. Keys only the preset has are
    ignored: they are fields added to Scenario after the result was written."""
    if isinstance(stored, dict) and isinstance(preset, dict):
        out: list[str] = []
        for key, value in stored.items():
            sub = f"{path}.{key}" if path else key
            out += _differences(value, preset[key], sub) if key in preset else [sub]
        return out
    return [] if stored == preset else [path or "(root)"]


def _tune(
    out: Path,
    plan: _Plan,
    from_result: str | os.PathLike[str] | None,
    seed: int,
    workers: int | None,
    progress: bool,
) -> tuple[OptimizeResult, Scenario, str, str | None]:
    if from_result is not None:
        res = OptimizeResult.from_json(from_result)
        sc, warning = _tuning_scenario_of(res, plan.tune_t_end)
        _say(progress, f"loaded the tuning result {from_result} (J = {res.fun:.6g})")
        return res, sc, f"loaded from `{Path(from_result).name}`", warning
    # Tuned like optimize()'s default: the multirate integrator (J within ~1e-8 of RK4).
    sc = paper_scenario(1)
    if plan.tune_t_end != sc.t_end:
        sc = dataclasses.replace(sc, t_end=plan.tune_t_end)
    _say(progress, f"PSO: {plan.n_particles} particles x {plan.iters} generations on {sc.name}")
    res = optimize(
        sc,
        n_particles=plan.n_particles,
        iters=plan.iters,
        rng=seed,
        workers=workers,
        checkpoint=out / "checkpoint.json",
        resume=True,
        progress=progress,
    )
    return res, sc, "PSO run (resumed from checkpoint.json when present)", None


def _simulate_all(
    tasks: list[tuple[str, str, Scenario, Any]], workers: int | None, progress: bool
) -> dict[tuple[str, str], SimResult]:
    """Runs ``tasks`` = ``[(scenario_key, gain_key, scenario, params)]`` on threads (the
    core releases the interpreter lock), longest first so the pool finishes together."""
    from tqdm import tqdm

    order = sorted(tasks, key=lambda t: -t[2].t_end / t[2].dt)
    n = workers or os.cpu_count() or 1
    out: dict[tuple[str, str], SimResult] = {}
    with ThreadPoolExecutor(max_workers=n) as pool:
        futs = {pool.submit(simulate, sc, p): (s, g) for s, g, sc, p in order}
        bar = tqdm(
            total=len(futs), desc="simulations", unit="run", file=sys.stderr, disable=not progress
        )
        with bar:
            for fut in as_completed(futs):
                out[futs[fut]] = fut.result()
                bar.update()
    return out


def _make_figures(
    out: Path,
    plan: _Plan,
    res: OptimizeResult,
    sims: dict[tuple[str, str], SimResult],
    progress: bool,
) -> dict[str, dict[str, Any]]:
    import matplotlib.pyplot as plt

    labels = ["fixed k = 20", pr.LABELS["fuzzy-tuned"]]

    def pair(key: str) -> list[SimResult]:
        return [sims[(key, "fixed")], sims[(key, "fuzzy-tuned")]]

    def response(key: str, case: int, title: str, panels: tuple[str, ...]) -> Figure:
        zoom = plan.zooms[case]
        return plotting.plot_response(pair(key), panels, zoom=zoom, labels=labels, title=title)

    tuned = sims[("tuning", "fuzzy-tuned")]
    makers: dict[str, Callable[[], Figure]] = {
        "fig_input_mfs": lambda: plotting.plot_input_mfs(tuned.gain),
        "fig_output_mfs": lambda: plotting.plot_output_mfs(PAPER_REFERENCE_PARAMS, res["x"]),
        "fig_pso_convergence": lambda: plotting.plot_convergence(res),
        "fig_tuned_response": lambda: plotting.plot_response(
            [tuned],
            ("y", "u"),
            labels=[labels[1]],
            title=f"Case 1 after tuning ({tuned.scenario.t_end:g} s, r = cos 0.5t)",
        ),
        "fig_control_surface": lambda: plotting.plot_control_surface(tuned.gain, "both", n=61),
    }
    for case in (1, 2, 3):
        key = f"case{case}"
        what = {1: "", 2: " (time-varying f, unmodeled dynamics)", 3: " (poles −84 ± 0.743j)"}
        name = f"Case {case}{what[case]}, {plan.horizons[case]:g} s"
        # Case 3 also shows k: the burst in u when the schedule hands back to k = 20.
        panels = ("y", "u", "k") if case == 3 else ("y", "u")
        makers[f"fig_{key}_response"] = functools.partial(response, key, case, name, panels)
        if case < 3:
            makers[f"fig_{key}_gain_error"] = functools.partial(
                response, key, case, name, ("k", "e")
            )
    figures = {}
    _say(progress, f"writing {len(FIGURES)} figures (PNG at {DPI} dpi, and PDF)")
    for stem in FIGURES:
        fig = makers[stem]()
        paths = {ext: out / f"{stem}.{ext}" for ext in ("png", "pdf")}
        fig.savefig(paths["png"], dpi=DPI, format="png")
        # Keep the layout solved for the PNG: the PDF gets the same one, and faster.
        fig.set_layout_engine("none")
        fig.savefig(paths["pdf"], dpi=DPI, format="pdf")
        w, h = fig.get_size_inches()
        figures[stem] = {**paths, "size_px": (round(w * DPI), round(h * DPI))}
        plt.close(fig)  # pyplot keeps every open figure alive otherwise
    return figures


def _settings_md(
    plan: _Plan,
    res: OptimizeResult,
    tune_sc: Scenario,
    source: str,
    warning: str | None,
    quick: bool,
    seed: int,
    workers: int | None,
) -> str:
    s = res.get("settings", {}) or {}
    lines = [
        f"- fuzzy_l1 {_core.__version__}, {'**quick** (smoke-test sizes)' if quick else 'full'} run, "
        f"written {time.strftime('%Y-%m-%d %H:%M:%S')}",
        f"- tuning: {source}; {s.get('n_particles', '?')} particles × {res.get('nit', '?')} "
        f"generations (requested {s.get('iters', '?')}), seed {s.get('seed', seed)}, "
        f"w0 = {s.get('w0', '?')}, inertia decay α = {s.get('inertia_decay', '?')}, "
        f"c1 = {s.get('c1', '?')}, c2 = {s.get('c2', '?')}, v_max = range/"
        f"{s.get('vmax_divisor', '?')}; {res.get('nfev', '?')} evaluations in "
        f"{float(res.get('elapsed', 0.0)):.1f} s; workers = {workers or 'default'}",
        f"- tuning scenario: {tune_sc.name}, T = {tune_sc.t_end:g} s, dt = {tune_sc.dt:g} s, "
        f"J sampled every {tune_sc.sample_dt:g} s, γ1 = {tune_sc.gamma1:g}, "
        f"γ2 = {tune_sc.gamma2:g}",
        "- test runs: "
        + ", ".join(f"case {c}: {t:g} s" for c, t in plan.horizons.items())
        + " (guarded multirate default, macro step 1e-3 s, 2e-4 s for case 3); "
        "r = cos 0.5t; fixed gain k = 20",
        "- tracking windows: t ≥ t_after with t_after = 5 s for horizons ≥ 8 s, half the "
        "horizon for shorter (quick) runs",
    ]
    if warning:
        lines.append(f"- **warning**: {warning}")
    return "\n".join(lines)


def _triangle(v: Any) -> str:
    return "[" + ", ".join(f"{t:.4g}" for t in v) + "]"


def _params_md(res: OptimizeResult) -> str:
    x = np.asarray(res["x"], dtype=float)
    rows = ["| parameter | lower | upper | hand-picked | PSO-tuned |", "|---|---|---|---|---|"]
    for i, name in enumerate(PAPER_PARAM_NAMES):
        lo, hi = PAPER_BOUNDS[i]
        rows.append(f"| {name} | {lo:g} | {hi:g} | {PAPER_REFERENCE_PARAMS[i]:g} | {x[i]:.6g} |")
    before, after = paper_output_mfs(PAPER_REFERENCE_PARAMS), paper_output_mfs(x)
    rows += ["", "| output MF | hand-picked [l, c, h] | PSO-tuned [l, c, h] |", "|---|---|---|"]
    for lab, b, a in zip(("Z", "VS", "S", "L", "VL"), before, after, strict=True):
        rows.append(f"| {lab} | {_triangle(b)} | {_triangle(a)} |")
    return "\n".join(rows)


def _claims_md(verdicts: dict[str, dict[str, Any]]) -> str:
    def esc(text: str) -> str:
        return text.replace("|", "\\|")  # "max|u|" would end a Markdown table cell

    rows = [
        "| claim | paper's statement | criterion | numbers | verdict |",
        "|---|---|---|---|---|",
    ]
    for key, v in verdicts.items():
        cells = (esc(v["claim"]), esc(v["criterion"]), esc(v["numbers"]))
        rows.append(f"| ({key}) | " + " | ".join(cells) + f" | **{v['verdict']}** |")
    return "\n".join(rows)


def _report_md(
    out: Path,
    plan: _Plan,
    res: OptimizeResult,
    tune_sc: Scenario,
    source: str,
    warning: str | None,
    quick: bool,
    seed: int,
    workers: int | None,
    rows: list[pr.Row],
    verdicts: dict[str, dict[str, Any]],
    design: str,
) -> None:
    parts = [
        "# Reproduction of Hashim, El-Ferik & Abido (2015), fuzzy-gain L1 adaptive control",
        "",
        "Generated by `fuzzy_l1.reproduce` (`fuzzy-l1 reproduce`); every verdict below is "
        "computed from `metrics.csv` by `fuzzy_l1.paper_report.evaluate_claims`.",
        "",
        "## Settings",
        "",
        _settings_md(plan, res, tune_sc, source, warning, quick, seed, workers),
        "",
        "## Tuned parameters",
        "",
        f"Best J on the tuning scenario: **{float(res['fun']):.6g}**.",
        "",
        _params_md(res),
        "",
        "## The paper's claims",
        "",
        _claims_md(verdicts),
        "",
        "## Metrics",
        "",
        "One row per scenario × gain (`metrics.csv` has every digit). Error metrics from the "
        "sampled trajectory (Δt = 0.01 s): ISE = Σe²Δt, IAE = Σ|e|Δt; “t≥ta” columns cover "
        "t ≥ t_after (see settings). max abs u is over the samples, peak abs u over every "
        "integration step, TV(u) = Σ|Δu| over the samples. A diverged run's numbers cover "
        "the samples before divergence and its J is the penalty 1e12·(2 − t_div/T).",
        "",
        pr.markdown_table(rows),
        "## Figures",
        "",
    ]
    for stem, caption in FIGURES.items():
        parts += [f"### {stem}", "", caption, "", f"![{stem}]({stem}.png)", ""]
    parts += [design, ""]
    (out / "report.md").write_text("\n".join(parts), encoding="utf-8")


def reproduce(
    out_dir: str | os.PathLike[str],
    *,
    quick: bool = False,
    from_result: str | os.PathLike[str] | None = None,
    seed: int = 0,
    workers: int | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Regenerates the paper's figures, a metrics table and a report into ``out_dir``.

    Parameters
    ----------
    out_dir
        Output folder (created). A ``checkpoint.json`` there from an interrupted run with
        the same settings is resumed.
    quick
        Tiny sizes for tests and CI (see the module docstring); same files.
    from_result
        A ``result.json`` written by ``OptimizeResult.to_json`` (e.g. by
        ``fuzzy-l1 optimize``): skip the PSO and use its ``x``.
    seed
        PSO seed. ``workers``: threads for the PSO fitness and for the parallel
        simulations (default: all cores).
    progress
        Progress bars and step messages on stderr.

    Returns
    -------
    dict
        ``out_dir`` (Path), ``files`` (name -> Path of every file written), ``figures``
        (stem -> ``{"png", "pdf", "size_px": (width, height)}``), ``table`` (the rows of
        ``metrics.csv``), ``verdicts`` (see :func:`fuzzy_l1.paper_report.evaluate_claims`),
        ``result`` (the OptimizeResult), ``runs`` (``(scenario, gain)`` -> SimResult, e.g.
        ``runs["case3", "fixed"]``), ``analysis`` (case label -> :class:`L1Analysis` of the
        model form), ``elapsed`` (s).
    """
    start = time.perf_counter()
    out = check_output_dir(out_dir, _output_error)
    out.mkdir(parents=True, exist_ok=True)
    check_result_path(out / "result.json")  # before the PSO: never replace a stranger's file
    plan = _QUICK if quick else _FULL

    res, tune_sc, source, warning = _tune(out, plan, from_result, seed, workers, progress)
    res.to_json(out / "result.json")

    gains = {"fixed": None, "fuzzy-tuned": np.asarray(res["x"], dtype=float)}
    gains["fuzzy-hand-picked"] = np.asarray(PAPER_REFERENCE_PARAMS)
    scenarios = {"tuning": (1, tune_sc)}
    for case, t_end in plan.horizons.items():
        scenarios[f"case{case}"] = (case, paper_scenario(case, t_end=t_end))
    tasks = [(s, g, sc, p) for s, (_, sc) in scenarios.items() for g, p in gains.items()]
    _say(progress, f"simulating {len(tasks)} runs (3 gains x {len(scenarios)} scenarios)")
    sims = _simulate_all(tasks, workers, progress)

    rows = [
        pr.metrics_row(s, case, g, sims[(s, g)], t_after(sc.t_end))
        for s, (case, sc) in scenarios.items()
        for g in pr.GAINS
    ]
    pr.write_csv(rows, out / "metrics.csv")
    (out / "metrics.md").write_text(pr.markdown_table(rows), encoding="utf-8")
    verdicts = pr.evaluate_claims(rows)

    figures = _make_figures(out, plan, res, sims, progress)
    _say(progress, "analysing the L1 design of cases 1-3 at frozen gains")
    design, design_files, analyses = analyse_cases(out, quick=quick, workers=workers)
    _report_md(
        out, plan, res, tune_sc, source, warning, quick, seed, workers, rows, verdicts, design
    )

    files = {"result.json": out / "result.json", "metrics.csv": out / "metrics.csv"}
    files.update({"metrics.md": out / "metrics.md", "report.md": out / "report.md"})
    if (out / "checkpoint.json").exists():
        files["checkpoint.json"] = out / "checkpoint.json"
    for stem, f in figures.items():
        files[f"{stem}.png"], files[f"{stem}.pdf"] = f["png"], f["pdf"]
    files.update(design_files)
    _say(progress, f"wrote {len(files)} files to {out}")
    return {
        "out_dir": out,
        "files": files,
        "figures": figures,
        "table": rows,
        "verdicts": verdicts,
        "result": res,
        "runs": sims,
        "analysis": analyses,
        "elapsed": time.perf_counter() - start,
    }
