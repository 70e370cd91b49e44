"""The multirate integrator as the default: shown accurate on every shape it is the
default for, and replaced by RK4 at ``dt`` (and saying so) everywhere else.

Accuracy criterion: on the paper cases (fixed and hand-picked fuzzy gain), the
third-order example and seeded random scenarios of the covered shapes, J from the
multirate scheme agrees with RK4 at a quarter of the scenario's stable RK4 step within
1e-6 relative; a run that diverges under RK4 diverges under the multirate scheme too,
within 1 % of RK4's divergence time. Short horizons keep the run time low.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest

import fuzzy_l1 as f

REL = 1e-6


def _rk4(sc: f.Scenario, dt: float) -> f.Scenario:
    return dataclasses.replace(sc, integrator=f.Integrator(kind="rk4"), dt=dt)


def _check_against_fine_rk4(sc: f.Scenario, gain=None, stable_dt: float | None = None):
    """Multirate J (as ``sc`` is set up) against RK4 at a quarter of ``stable_dt``."""
    stable_dt = stable_dt or sc.dt
    ref = f.simulate(_rk4(sc, stable_dt / 4), gain)
    got = f.simulate(sc, gain)
    assert got.integrator == "multirate" and got.integrator_note is None
    if ref.diverged:
        assert got.diverged, f"{sc.name}: RK4 diverges at {ref.t_diverged}, multirate does not"
        assert got.t_diverged == pytest.approx(ref.t_diverged, rel=1e-2)
        return None
    assert not got.diverged, f"{sc.name}: multirate diverges at {got.t_diverged}"
    err = abs(got.cost - ref.cost) / abs(ref.cost)
    assert err < REL, f"{sc.name}: relative error {err:.3e}"
    return err


# ----------------------------------------------------------------------------- paper cases
@pytest.mark.parametrize("case", [1, 2])
@pytest.mark.parametrize("fuzzy", [False, True])
def test_paper_cases_default_to_multirate_and_match_fine_rk4(case, fuzzy):
    sc = f.paper_scenario(case, t_end=1.0)
    assert sc.integrator.kind == "multirate" and sc.model.integrator == "multirate"
    gain = f.PAPER_REFERENCE_PARAMS if fuzzy else None
    _check_against_fine_rk4(sc, gain)


def test_case3_multirate_fuzzy_gain_matches_fine_rk4():
    sc = f.paper_scenario(3, t_end=1.0)
    assert sc == f.paper_scenario(3, t_end=1.0, integrator="multirate")
    assert sc.integrator.macro_step == 2e-4 and sc.dt == 2e-6
    _check_against_fine_rk4(sc, f.PAPER_REFERENCE_PARAMS)


def test_case3_defaults_to_multirate_and_confirms_its_divergence():
    """docs/MODEL.md §6.4: case 3 runs the guarded multirate default. The fixed-gain run
    fails its step check at the end of start-up and goes to RK4 (at the step the
    stiffness watch allows); the divergence is confirmed on a grid twice as fine, and the
    time reported lies inside the spread of the reference integrators, [0.105, 0.125] s."""
    sc = f.paper_scenario(3, t_end=0.12)
    assert sc.integrator.kind == "multirate" and sc.integrator.macro_step == 2e-4
    assert sc.dt == 2e-6
    got = f.simulate(sc)
    assert got.diverged and 0.105 <= got.t_diverged <= 0.125
    assert got.integrator == "rk4"
    note = got.integrator_note
    assert note.startswith("the multirate check failed at t = 0.0716")
    assert "divergence confirmed by RK4 at dt = " in note
    # The reference integrator, asked for explicitly, is unchanged.
    ref = f.simulate(_rk4(sc, sc.dt))
    assert ref.diverged and ref.t_diverged == pytest.approx(0.118998, abs=1e-6)
    assert ref.integrator_note is None
    fine = f.simulate(_rk4(sc, sc.dt / 4))
    assert fine.diverged and fine.t_diverged == pytest.approx(0.109416, abs=1e-5)


def test_third_order_example_is_accurate_but_not_the_default():
    # Shown accurate here (4.8e-10 measured), but plant order 3 is outside the covered
    # shapes (random third-order plants are not), so the default falls back to RK4.
    sc = dataclasses.replace(f.Scenario.from_toml("examples/third_order.toml"), t_end=2.0)
    forced = dataclasses.replace(sc, integrator=f.Integrator(fallback=False))
    _check_against_fine_rk4(forced)
    auto = dataclasses.replace(sc, integrator=f.Integrator())
    r = f.simulate(auto)
    assert r.integrator == "rk4" and "plant order 3" in r.integrator_note
    assert r.cost == f.simulate(_rk4(sc, sc.dt)).cost


# ----------------------------------------------------------------------------- random
def random_scenario(rng: np.random.Generator, i: int, t_end: float = 1.0) -> f.Scenario:
    """A valid scenario of the shapes the multirate scheme is the default for: plant
    order 1 or 2 in companion form, stable poles with |p| ≤ 24.7 (|p|·H ≤ 0.025 at the
    1 ms macro step), a lag input channel with 45 ≤ ω_a ≤ 90 (ω_a·H ≤ 0.09), filters ``c/s``, built-in and expression
    nonlinearities, references without jumps after t = 0 and with |r(0)| ≤ 1.5, with or
    without an unmodeled block, k_fixed in [10, 30]."""
    n = int(rng.integers(1, 3))
    a = np.zeros((n, n))
    a[:-1, 1:] = np.eye(n - 1)
    a[-1, :] = rng.uniform(-2, 2, n)
    b, c = np.eye(n)[-1], np.eye(n)[0]
    re = float(rng.uniform(-24.5, -12))
    if n == 1:
        poles: tuple = (complex(re, 0),)
    else:
        im = float(rng.uniform(0, 3))
        poles = (complex(re, im), complex(re, -im))
    x1, xn = "x1", f"x{n}"
    nl_kind = str(rng.choice(["zero", "linear", "square", "sine", "paper1"][: 4 + (n == 2)]))
    weights = tuple(rng.uniform(-1, 1, n)) if nl_kind == "linear" else None
    nonlinearity = {
        "square": f"0.5*{x1}^2 + {xn}*cos({x1})",
        "sine": f"sin({x1}) + 0.3*sin(2*t)",
    }.get(nl_kind, nl_kind)
    unmodeled = None
    if rng.random() < 0.4:
        unmodeled = f.Unmodeled(drive="linear", drive_weights=tuple(rng.uniform(-1, 1, n)))
        if nonlinearity == "zero":
            nonlinearity = "z"
        elif nl_kind == "square":
            nonlinearity += " + 0.5*z"
    omega_a = float(rng.uniform(45, 90))
    chan = f.InputChannel(kind="lag", omega_a=omega_a)
    num, den = (float(rng.uniform(0.5, 2.0)),), (1.0, 0.0)
    ref_kind = str(rng.choice(["cosine", "sine", "step", "sum"]))
    amp, om = float(rng.uniform(0.5, 1.5)), float(rng.uniform(0.3, 2.0))
    ref = {
        "cosine": f.Reference(kind="cosine", amplitude=amp, omega=om),
        "sine": f.Reference(kind="sine", amplitude=amp, omega=om, offset=0.2),
        "step": f.Reference(kind="step", value=amp),
        "sum": f.Reference(
            kind="sum",
            terms=(
                f.Reference(kind="cosine", amplitude=amp / 2, omega=om),
                f.Reference(kind="step", value=0.5),
            ),
        ),
    }[ref_kind]
    plant = f.Plant(
        A=a,
        b=b,
        c=c,
        poles=poles,
        input_channel=chan,
        unmodeled=unmodeled,
        nonlinearity=nonlinearity,
        nonlinearity_weights=weights,
    )
    return f.Scenario(
        name=f"random {i}: n={n} {nl_kind} lag {omega_a:.0f} filter {num[0]:.2f}/s ref={ref_kind} "
        f"unmodeled={unmodeled is not None}",
        plant=plant,
        l1=f.L1Settings(filter_num=num, filter_den=den),
        schedule=f.GainScheduleSettings(k_fixed=float(rng.uniform(10, 30))),
        reference=ref,
        t_end=t_end,
        dt=1e-5,
    )


RANDOM_SEED, RANDOM_COUNT = 20261215, 24


@pytest.mark.parametrize("i", range(RANDOM_COUNT))
def test_random_scenarios_match_fine_rk4(i):
    rng = np.random.default_rng([RANDOM_SEED, i])
    sc = random_scenario(rng, i)
    assert sc.model.integrator == "multirate", sc.model.integrator_note
    # dt = 1e-5 is a stable RK4 step for these shapes: it agrees with dt/4 closely.
    coarse = f.simulate(_rk4(sc, sc.dt))
    fine = f.simulate(_rk4(sc, sc.dt / 4))
    assert coarse.diverged == fine.diverged
    _check_against_fine_rk4(sc)


# ----------------------------------------------------------------------------- fallback
def _fallback_cases():
    base = f.paper_scenario(1, t_end=0.5)
    third = dataclasses.replace(
        f.Scenario.from_toml("examples/third_order.toml"), t_end=0.5, integrator=f.Integrator()
    )
    yield "plant order 3", third
    for kind in ("gain", "identity"):
        chan = f.InputChannel(kind, gain=0.9)
        yield (
            "not a lag",
            dataclasses.replace(base, plant=dataclasses.replace(base.plant, input_channel=chan)),
        )
    yield "t = 0.25 s", dataclasses.replace(base, reference=f.Reference(kind="step", start=0.25))
    big = f.Reference(kind="cosine", amplitude=2.0, omega=0.5)
    yield "|r(0)| = 2.000", dataclasses.replace(base, reference=big)
    slow = f.InputChannel(kind="lag", omega_a=40.0)
    yield (
        "ω_a = 40.0 rad/s",
        dataclasses.replace(base, plant=dataclasses.replace(base.plant, input_channel=slow)),
    )
    quick = f.InputChannel(kind="lag", omega_a=150.0)
    yield (
        "ω_a·macro_step",
        dataclasses.replace(base, plant=dataclasses.replace(base.plant, input_channel=quick)),
    )
    fast = dataclasses.replace(f.paper_scenario(3, t_end=0.05), integrator=f.Integrator())
    assert fast.integrator.macro_step == 1e-3
    yield "macro_step", fast
    l1 = dataclasses.replace(base.l1, filter_num=(100.0,), filter_den=(1.0, 100.0, 0.0))
    yield "filter order 2", dataclasses.replace(base, l1=l1)
    l1 = dataclasses.replace(base.l1, filter_num=(5.0,), filter_den=(1.0, 5.0))
    yield "c/s", dataclasses.replace(base, l1=l1)


@pytest.mark.parametrize(("why", "sc"), list(_fallback_cases()), ids=lambda v: str(v)[:20])
def test_uncovered_shapes_fall_back_to_rk4_and_say_why(why, sc):
    assert sc.integrator.kind == "multirate" and sc.integrator.fallback
    assert sc.model.integrator == "rk4"
    note = sc.model.integrator_note
    assert note.startswith("multirate not used: ") and why in note and "RK4 at dt" in note
    r = f.simulate(sc)
    assert r.integrator == "rk4" and r.integrator_note.startswith(note)
    # Exactly the RK4 run at dt, or at the finest step the note names: the one the
    # stiffness watch restarted on (the paper-like shapes sit at dt·ω_f ≈ 0.6 at
    # dt = 1e-5 s) or the one that confirmed a divergence (docs/MODEL.md §6.4).
    named = [float(v) for v in re.findall(r"dt = ([0-9.e+-]+) s", r.integrator_note)]
    dt = sc.dt / round(sc.dt / min([sc.dt, *named]))
    assert r.cost == f.simulate(_rk4(sc, dt)).cost
    # fallback=False runs the multirate scheme regardless.
    forced = dataclasses.replace(sc, integrator=dataclasses.replace(sc.integrator, fallback=False))
    assert forced.model.integrator == "multirate" and forced.model.integrator_note is None


def test_explicit_rk4_never_switches_and_rk4_values_are_unchanged():
    sc = f.paper_scenario(1, integrator="rk4")
    assert sc.model.integrator == "rk4" and sc.model.integrator_note is None
    r = f.simulate(sc)
    assert (r.integrator, r.integrator_note) == ("rk4", None)
    assert r.cost == 339.84396596253566


def test_defaults_everywhere_are_multirate(tmp_path):
    assert f.Integrator().kind == "multirate" and f.Integrator().fallback
    assert f.Scenario().model.integrator == "multirate"
    # A scenario file without [integrator] reads the default; the key round-trips.
    sc = f.paper_scenario(2, t_end=1.0)
    text = sc.to_toml()
    assert 'kind = "multirate"' in text and "fallback = true" in text
    start = text.index("[integrator]")
    end = text.index("\n[", start + 1) if "\n[" in text[start + 1 :] else len(text)
    bare = tmp_path / "bare.toml"
    bare.write_text(text[:start] + text[end:], encoding="utf-8")
    assert f.Scenario.from_toml(bare).integrator == f.Integrator()
    off = tmp_path / "off.toml"
    off.write_text(text.replace("fallback = true", "fallback = false"), encoding="utf-8")
    assert f.Scenario.from_toml(off).integrator.fallback is False
    rk = tmp_path / "rk4.toml"
    f.paper_scenario(1, integrator="rk4").to_toml(rk)
    assert f.Scenario.from_toml(rk).integrator.kind == "rk4"
    with pytest.raises(f.ConfigError) as info:
        f.Integrator(fallback="yes")
    assert info.value.field == "integrator.fallback"


def test_cost_batch_and_optimize_report_the_integrator():
    sc = f.paper_scenario(1, t_end=0.2)
    params = np.tile(f.PAPER_REFERENCE_PARAMS, (2, 1))
    costs = f.cost_batch(sc, params, workers=1)
    assert costs[0] == f.simulate(sc, f.PAPER_REFERENCE_PARAMS).cost
    res = f.optimize(sc, n_particles=2, iters=1, rng=0, workers=1, progress=False)
    assert (res.integrator, res.integrator_note) == ("multirate", None)
    gain = dataclasses.replace(
        sc, plant=dataclasses.replace(sc.plant, input_channel=f.InputChannel("gain", gain=0.9))
    )
    res = f.optimize(gain, n_particles=2, iters=1, rng=0, workers=1, progress=False)
    assert res.integrator == "rk4" and "not a lag" in res.integrator_note
