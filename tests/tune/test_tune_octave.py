"""A gain schedule written by GNU Octave's ``writefis`` is tuned on a short case-1 horizon
(the CLI's whole loop: ``fuzzy-l1 tune``) and its J improves; the tuned file loads in
Octave (``readfis``) and ``evalfis`` agrees with ``evaluate`` within its sampling error, as
the interop tests check for every exported file. Skipped where Octave or the
fuzzy-logic-toolkit is not installed."""

from __future__ import annotations

import dataclasses

import numpy as np
from _octave import needs_octave, run_octave

import fuzzy_l1 as fl
from fuzzy_l1 import FuzzyGain
from fuzzy_l1.cli import main

pytestmark = needs_octave

#: A two-input schedule on the normalised (e_n, ė_n), output the gain k in [0, 12], built
#: and written by Octave (triangles in, trapezoids and triangles out, nine rules).
BUILD = """pkg load fuzzy-logic-toolkit;
fis = newfis('sched', 'mamdani', 'min', 'max', 'min', 'max', 'centroid');
fis = addvar(fis, 'input', 'x1', [0 1]);
fis = addmf(fis, 'input', 1, 'lo', 'trimf', [-0.3 0 0.3]);
fis = addmf(fis, 'input', 1, 'mid', 'trimf', [0.1 0.4 0.8]);
fis = addmf(fis, 'input', 1, 'hi', 'trimf', [0.5 1 1.5]);
fis = addvar(fis, 'input', 'x2', [0 1]);
fis = addmf(fis, 'input', 2, 'lo', 'trimf', [-0.3 0 0.3]);
fis = addmf(fis, 'input', 2, 'mid', 'trimf', [0.1 0.4 0.8]);
fis = addmf(fis, 'input', 2, 'hi', 'trimf', [0.5 1 1.5]);
fis = addvar(fis, 'output', 'k', [0 12]);
fis = addmf(fis, 'output', 1, 'small', 'trapmf', [-1 0 1 3]);
fis = addmf(fis, 'output', 1, 'medium', 'trimf', [2 5 8]);
fis = addmf(fis, 'output', 1, 'large', 'trimf', [6 10 14]);
rules = [1 1 3 1 1; 1 2 3 1 1; 1 3 2 1 1; 2 1 3 1 1; 2 2 2 1 1; 2 3 1 1 1; 3 1 2 1 1; 3 2 1 1 1; 3 3 1 1 1];
fis = addrule(fis, rules);
writefis(fis, 'sched');
"""


def test_octave_written_fis_tuned_by_the_cli_improves_and_loads_in_octave(tmp_path, capsys):
    run_octave(BUILD, tmp_path)
    src = tmp_path / "sched.fis"
    sc = fl.paper_scenario(1)
    scenario_file = tmp_path / "case1.toml"
    sc.to_toml(scenario_file)
    short = dataclasses.replace(fl.Scenario.from_toml(scenario_file), t_end=1.0)
    before = fl.simulate(short, FuzzyGain.from_fis(src)).cost
    out = tmp_path / "tuned.fis"
    argv = [
        str(src),
        "--scenario",
        str(scenario_file),
        "--t-end",
        "1.0",
        "--tune",
        "outputs,inputs",
        "--method",
        "cmaes",
        "--particles",
        "8",
        "--iters",
        "6",
        "--seed",
        "3",
        "--out",
        str(out),
        "--no-progress",
    ]
    assert main(["tune", *argv]) == 0
    text = capsys.readouterr().out
    assert "tuned J" in text
    tuned = FuzzyGain.from_fis(out)
    after = fl.simulate(short, tuned).cost
    print(f"Octave-written schedule on 1 s of case 1: J {before:.6g} -> {after:.6g}")
    assert after < before
    # Octave reads the tuned file and evaluates it as we do (evalfis samples the output
    # range on N points: its centroid error is O(h²) on these piecewise-linear sets).
    rng = np.random.default_rng(4)
    pts = rng.uniform(0.0, 1.0, (12, 2))
    ours = tuned.evaluate_many(pts)
    keep = np.isfinite(ours)
    np.savetxt(tmp_path / "pts.txt", pts[keep], fmt="%.17g")
    got = run_octave(
        "pkg load fuzzy-logic-toolkit; fis = readfis('tuned.fis'); x = load('pts.txt');"
        " y = evalfis(x, fis, 10001); printf('%.17g ', y);",
        tmp_path,
    )
    theirs = np.array([float(v) for v in got.split()])
    assert np.max(np.abs(theirs - ours[keep])) / 12.0 < 1e-4
