"""Scenario files: the shipped paper cases, exact round trips TOML ⇄ Scenario (also for
hypothesis-generated scenarios), experiments with [fuzzy] and [pso], CSV references."""

from __future__ import annotations

import dataclasses
import json
import pickle

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import fuzzy_l1 as f
from fuzzy_l1 import _core
from fuzzy_l1 import errors as E


def paper_experiment_from_code(case: int) -> f.Experiment:
    """The paper case written out from docs/MODEL.md §1 with the paper's fuzzy controller
    and PSO settings: an independent copy on purpose (the package's one definition is the
    shipped file), so a change to either shows here."""
    re = -84.0 if case == 3 else -21.0
    plant = f.Plant(
        poles=(complex(re, 0.743), complex(re, -0.743)),
        unmodeled=None if case == 1 else f.Unmodeled(),
        nonlinearity="paper1" if case == 1 else "paper2",
    )
    sc = f.Scenario(
        name=f"paper case {case}",
        plant=plant,
        t_end=8.0,
        dt=2e-6 if case == 3 else 1e-5,
        # Case 3 (poles −84) on the guarded multirate default at a 0.2 ms macro step
        # (docs/MODEL.md §6.4).
        integrator=f.Integrator(macro_step=2e-4) if case == 3 else f.Integrator(),
    )
    return f.Experiment(sc, f.FuzzySpec.paper(), f.PsoSettings())


@pytest.mark.parametrize("case", [1, 2, 3])
def test_shipped_files_are_the_paper_cases(case):
    path = f.paper_case_path(case)
    text = path.read_text(encoding="utf-8")
    exp = f.load_experiment(path)
    assert exp == paper_experiment_from_code(case)  # the file says what docs/MODEL.md §1 says
    assert exp.to_toml() == text  # and is written canonically
    sc = f.Scenario.from_toml(path)
    assert sc == exp.scenario == f.paper_scenario(case)
    assert f.paper_scenario(case, integrator="multirate").integrator.kind == "multirate"
    scenario, gain, pso = exp
    assert gain.params is not None and np.array_equal(gain.params, f.PAPER_REFERENCE_PARAMS)
    assert (pso.n_particles, pso.iters) == (150, 100)


@pytest.mark.parametrize("case", [1, 2, 3])
def test_shipped_files_design_the_cores_paper_cases(case):
    """The core keeps its own definition of the cases (ModelSpec::paper, for the Rust tests
    and benches); the shipped file designs exactly the same model, and case 1 costs the
    same to the last bit."""
    mine, core = f.paper_scenario(case).model, _core.paper_model(case)
    for name in ("n", "km", "am", "p", "kg", "poles", "n_samples", "n_ticks"):
        assert getattr(mine, name) == getattr(core, name), name
    if case == 1:
        assert _core.cost(core, None) == f.simulate(f.paper_scenario(1)).cost


def test_paper_scenario_costs_are_unchanged():
    for case in (1, 2):
        built = dataclasses.replace(paper_experiment_from_code(case).scenario, t_end=0.3)
        loaded = f.paper_scenario(case, t_end=0.3)
        for gain in (None, f.PAPER_REFERENCE_PARAMS):
            assert f.simulate(built, gain).cost == f.simulate(loaded, gain).cost


def test_scenario_round_trip_pickle_replace_to_dict(tmp_path):
    sc = f.paper_scenario(2, t_end=1.0)
    path = tmp_path / "s.toml"
    text = sc.to_toml(path)
    back = f.Scenario.from_toml(path)
    assert back == sc and back.to_toml() == text
    assert json.dumps(back.to_dict()) == json.dumps(sc.to_dict())
    again = pickle.loads(pickle.dumps(back))
    assert again == sc and again.n_samples == sc.n_samples
    assert dataclasses.replace(back, t_end=0.5).n_samples == 51
    # A scenario file read as an experiment has neither [fuzzy] nor [pso].
    exp = f.load_experiment(path)
    assert exp.fuzzy is None and exp.pso is None and exp.gain is None


def test_general_fuzzy_system_and_pso_round_trip(tmp_path):
    tri = [("Z", (0.0, 0.0, 0.5)), ("S", (0.0, 0.5, 1.0)), ("L", (0.5, 1.0, 1.0))]
    terms = tuple(f.Term(lab, "triangle", p) for lab, p in tri)
    e = f.FuzzyVariable("e", (0.0, 1.0), terms)
    de = f.FuzzyVariable("de", (0.0, 1.0), (f.Term("lo", "trapezoid", (0, 0, 0.2, 0.6)),
                                              f.Term("hi", "gaussian", (1.0, 0.3))))  # fmt: skip
    out = f.FuzzyVariable("k", (0.0, 12.0), tuple(
        f.Term(lab, "triangle", p) for lab, p in (("lo", (0, 2, 6)), ("hi", (4, 9, 12)))
    ))  # fmt: skip
    rules = (
        f.FuzzyRule(("Z", None), "lo"),
        f.FuzzyRule(("S", "lo"), "lo", 0.5),
        f.FuzzyRule(("L", "hi"), "hi"),
        f.FuzzyRule((None, "hi"), "hi", 0.25),
    )
    spec = f.FuzzySpec(inputs=(e, de), output=out, rules=rules, and_op="product")
    pso = f.PsoSettings(n_particles=4, iters=2, seed=None, bounds=f.PAPER_BOUNDS.tolist())
    exp = f.Experiment(f.paper_scenario(1, t_end=0.3), spec, pso)
    path = tmp_path / "x.toml"
    text = exp.to_toml(path)
    assert '"*"' in text and "[[fuzzy.inputs]]" in text
    back = f.load_experiment(path)
    assert back == exp and back.to_toml() == text
    sc, gain, _ = back
    assert f.simulate(sc, gain).cost == f.simulate(sc, spec.gain()).cost
    with pytest.raises(E.ConfigError, match="explicit output terms"):
        back.optimize()
    # A paper-family output over changed input terms is tunable (row by row on threads).
    tunable = f.FuzzySpec(inputs=(e, e), output=f.PaperOutput(), rules=[["Z"] * 3] * 3)
    assert tunable.tunable and not tunable.is_paper
    res = f.Experiment(sc, tunable, f.PsoSettings(n_particles=3, iters=2)).optimize(progress=False)
    assert res.x.shape == (9,) and np.isfinite(res.fun)


def test_csv_reference_in_a_file(tmp_path):
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "r.csv").write_text("time,ref\n0,0\n0.5,1\n1,1\n", encoding="utf-8")
    text = f.paper_scenario(1, t_end=1.0).to_toml()
    start = text.index("[reference]")
    end = text.index("[integrator]")
    text = (
        text[:start] + '[reference]\nkind = "sampled"\nfile = "data/r.csv"\ntime_column = "time"\n'
        'value_column = "ref"\ninterpolation = "linear"\n\n' + text[end:]
    )
    path = tmp_path / "csv.toml"
    path.write_text(text, encoding="utf-8")
    sc = f.Scenario.from_toml(path)
    assert sc.reference.values == (0.0, 1.0, 1.0)
    # Written back, the data are inline: the file stands alone.
    again = f.Scenario.from_toml_text if hasattr(f.Scenario, "from_toml_text") else None
    assert again is None
    assert f.Experiment.from_toml_text(sc.to_toml()).scenario == sc


# ------------------------------------------------------------------- random scenarios
finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def scenarios(draw):
    n = draw(st.integers(1, 3))
    a = draw(st.lists(st.floats(-5, 5, **finite), min_size=n, max_size=n))
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = a
    b = np.zeros(n)
    b[-1] = draw(st.floats(0.5, 30, **finite))
    c = np.zeros(n)
    c[0] = 1.0
    res = draw(st.lists(st.floats(-30, -1, **finite), min_size=n, max_size=n))
    poles = [complex(r, 0.0) for r in res]
    if n >= 2 and draw(st.booleans()):
        im = draw(st.floats(0.1, 5, **finite))
        poles[0], poles[1] = complex(res[0], im), complex(res[0], -im)
    channel = draw(
        st.sampled_from(
            [
                f.InputChannel(kind="identity"),
                f.InputChannel(kind="lag", omega_a=draw(st.floats(10, 200, **finite))),
                f.InputChannel(kind="gain", gain=draw(st.floats(0.5, 2, **finite))),
            ]
        )
    )
    unmodeled = None
    if draw(st.booleans()):
        drive = draw(st.sampled_from(["linear", "x1*sin(0.2*t) - 0.5*x1"]))
        unmodeled = f.Unmodeled(
            num=(1.0, -1.0),
            den=(1.0, 3.0, draw(st.floats(0.5, 4, **finite))),
            drive=drive,
            drive_weights=tuple(np.linspace(0.5, 1.0, n)) if drive == "linear" else None,
        )
    nl = draw(st.sampled_from(["zero", "linear", "0.5*x1^2 - sin(t)*x1", "paper1"]))
    if nl == "paper1" and n < 2:
        nl = "zero"
    if unmodeled is not None and draw(st.booleans()):
        nl = "x1 + 0.1*z^2 - 0.05*u"
    plant = f.Plant(
        A=A,
        b=b,
        c=c,
        poles=tuple(poles),
        input_channel=channel,
        unmodeled=unmodeled,
        nonlinearity=nl,
        nonlinearity_weights=tuple(np.arange(1.0, n + 1)) if nl == "linear" else None,
    )
    q = (
        None
        if draw(st.booleans())
        else np.diag(draw(st.lists(st.floats(0.1, 5, **finite), min_size=n, max_size=n)))
    )
    l1 = f.L1Settings(
        gamma=draw(st.floats(1e2, 1e6, **finite)),
        Q=q,
        omega_bounds=(draw(st.floats(0.05, 0.9, **finite)), draw(st.floats(1.5, 20, **finite))),
        theta_bound=draw(st.floats(1, 50, **finite)),
        sigma_bound=draw(st.floats(1, 500, **finite)),
        eps=draw(st.floats(0.01, 1, **finite)),
        filter_num=(1.0,),
        filter_den=draw(st.sampled_from([(1.0, 0.0), (1.0, 2.0)])),
    )
    sched = f.GainScheduleSettings(
        k_fixed=draw(st.floats(1, 50, **finite)),
        kp=draw(st.floats(0.01, 5, **finite)),
        kd=draw(st.floats(0.01, 5, **finite)),
        ke=draw(st.floats(0, 1, **finite)),
        gain_period=1e-3,
    )
    t_end = draw(st.sampled_from([0.5, 1.0, 8.0]))
    sine = f.Reference(kind="sine", amplitude=draw(st.floats(-2, 2, **finite)), omega=1.5)
    ref = draw(
        st.sampled_from(
            [
                f.Reference(),
                sine,
                f.Reference(kind="step", value=draw(st.floats(-3, 3, **finite)), start=0.25),
                f.Reference(kind="square", amplitude=0.5, period=2.0, rise=draw(st.floats(0.01, 1, **finite))),
                f.Reference(kind="expr", expr="0.5*cos(t) + t/10"),
                f.Reference(kind="expr", expr="t^2", rate_expr="2*t"),
                f.Reference(kind="sum", terms=(sine, f.Reference(kind="step"))),
                f.Reference(kind="sampled", times=tuple(np.linspace(0, t_end, 7)),
                            values=tuple(draw(st.lists(st.floats(-1, 1, **finite), min_size=7, max_size=7)))),
            ]
        )
    )  # fmt: skip
    integrator = draw(
        st.sampled_from(
            [
                f.Integrator(kind="rk4"),
                f.Integrator(kind="multirate", ratio=draw(st.floats(0.5, 2.8, **finite)),
                             correctors=draw(st.integers(1, 3)), startup_time=draw(st.one_of(st.none(), st.floats(0, 0.5, **finite)))),
            ]
        )
    )  # fmt: skip
    try:
        return f.Scenario(
            name=draw(st.text(max_size=20)),
            plant=plant,
            l1=l1,
            schedule=sched,
            reference=ref,
            t_end=t_end,
            dt=draw(st.sampled_from([1e-4, 5e-5, 1e-5])),
            sample_dt=draw(st.sampled_from([0.01, 0.02])),
            gamma1=draw(st.floats(0, 10, **finite)),
            gamma2=draw(st.floats(0, 1, **finite)),
            integrator=integrator,
        )
    except E.FuzzyL1Error:
        assume(False)


@settings(
    max_examples=80,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(sc=scenarios())
def test_random_scenarios_round_trip(sc):
    text = sc.to_toml()
    back = f.Experiment.from_toml_text(text).scenario
    assert back == sc
    assert back.to_toml() == text
    assert back.to_dict() == sc.to_dict()
