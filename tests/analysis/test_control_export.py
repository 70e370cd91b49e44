"""The reference loop written out as python-control systems: python-control's margins of
the exported open loop equal the analysis's to 1e-6, the closed loop and the reference
system are that loop closed, and python-control's plots and responses run on them."""

from __future__ import annotations

import cmath
import dataclasses
import math

import numpy as np
import pytest

import fuzzy_l1
from fuzzy_l1 import ConfigError, OutOfRangeError

control = pytest.importorskip("control")

# (case, k grid, omega grid): stable reference loops of the paper cases, model form.
GRIDS = [(1, [5.0, 20.0], [1.0]), (2, [5.0], [0.1, 1.0]), (3, [10.0, 18.0], [1.0])]
#: Above this python-control's polynomial method reports phase crossovers where |L| is at
#: rounding level (e.g. 9e14 at 3.5e9 rad/s for case 3); no margin of a real loop is there.
SPURIOUS_GAIN = 1e6


@pytest.fixture(scope="module", params=GRIDS, ids=lambda g: f"case{g[0]}")
def analysis(request):
    case, ks, ws = request.param
    return fuzzy_l1.analyze(fuzzy_l1.paper_scenario(case), k=ks, omega=ws, check_lipschitz=False)


def _close(a, b, tol=1e-6):
    return abs(a - b) <= tol * max(abs(a), abs(b))


def test_stability_margins_of_the_exported_loop_equal_the_analysis(analysis):
    for i, k in enumerate(analysis.k):
        for j, w in enumerate(analysis.omega):
            L = analysis.loop(k, w)
            gm, pm, _, wpc, wgc, _ = control.stability_margins(L, returnall=True)
            c = int(np.argmin(np.abs(pm)))  # the crossover of smallest |margin|, as analyze
            assert _close(math.radians(pm[c]), analysis.phase_margin[i, j]), (k, w)
            assert _close(wgc[c], analysis.crossover[i, j]), (k, w)
            real = np.asarray(gm)[np.asarray(gm) < SPURIOUS_GAIN]
            below, above = real[real < 1], real[real > 1]
            assert _close(below.max() if below.size else 0.0, analysis.gain_margin_lower[i, j])
            upper = above.min() if above.size else math.inf
            assert upper == analysis.gain_margin_upper[i, j] or _close(
                upper, analysis.gain_margin_upper[i, j]
            )
            # The delay margin from python-control's crossovers and its frequency response.
            tdm = min(((cmath.phase(L(1j * wc)) + math.pi) % (2 * math.pi)) / wc for wc in wgc)
            assert _close(tdm, analysis.tdm[i, j]), (k, w)


def test_loop_is_the_scenarios_linearisation_in_the_analysis_form():
    sc = fuzzy_l1.paper_scenario(1)
    for form in ("model", "standard"):
        res = fuzzy_l1.analyze(sc, k=[20.0], omega=[1.0], form=form, check_lipschitz=False)
        for which in ("open", "closed", "reference"):
            a, b = res.loop(20.0, 1.0, which), sc.linearised(20.0, 1.0, which=which, form=form)
            for m in ("A", "B", "C", "D"):
                assert np.array_equal(getattr(a, m), getattr(b, m)), (form, which, m)


def test_standard_form_open_loop_is_omega_k_over_s():
    # Standard form at θ = 0: L(s) = ω k D(s) = ω k / s (docs/ANALYSIS.md §3).
    L = fuzzy_l1.paper_scenario(1).linearised(20.0, 0.5, which="open", form="standard")
    for w in (0.3, 10.0, 400.0):
        assert abs(L(1j * w) - 10.0 / (1j * w)) <= 1e-12 * abs(10.0 / w)
    gm, pm, _, _, wgc, _ = control.stability_margins(L)
    assert pm == pytest.approx(90.0, rel=1e-9) and wgc == pytest.approx(10.0, rel=1e-9)


def test_closed_and_reference_are_the_loop_closed():
    sc = fuzzy_l1.paper_scenario(2)
    L, T = sc.linearised(5.0, which="open"), sc.linearised(5.0, which="closed")
    ref = sc.linearised(5.0)
    fb = control.feedback(L, 1)
    for w in (0.01, 1.0, 30.0, 1e3):
        assert abs(T(1j * w) - fb(1j * w)) <= 1e-9 * abs(fb(1j * w))
    assert np.allclose(np.sort_complex(ref.poles()), np.sort_complex(fb.poles()), rtol=1e-9)
    assert ref.input_labels == ["r", "f"] and ref.output_labels == ["y", "u", "x1", "x2"]
    assert ref.state_labels == ["x1", "x2", "ua", "xi1"]
    # kg gives unit DC gain r → y; D = 1/s rejects a constant f at y and cancels it in u.
    dc = control.dcgain(ref)
    assert dc[0, 0] == pytest.approx(1.0, rel=1e-9) and abs(dc[0, 1]) < 1e-9
    assert dc[1, 1] == pytest.approx(-1.0, rel=1e-9)


def test_reference_system_f_to_x_has_the_analysed_l1_norm():
    sc = fuzzy_l1.paper_scenario(3)
    res = fuzzy_l1.analyze(sc, k=[10.0], omega=[1.0], check_lipschitz=False)
    ref = res.loop(10.0, 1.0, "reference")
    f_to_x = ref[["x1", "x2"], "f"]
    value, lower, upper = fuzzy_l1.l1_norm(f_to_x.A, f_to_x.B, f_to_x.C)
    assert lower <= res.l1[0, 0] <= upper and _close(value, res.l1[0, 0])


def test_python_control_plots_and_responses_run():
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    sc = fuzzy_l1.paper_scenario(1)
    L, ref = sc.linearised(20.0, which="open"), sc.linearised(20.0)
    control.bode_plot(L, omega=np.logspace(-1, 3, 50))
    plt.close("all")
    # Three open-loop poles at s = 0 (plant and filter), indented around by python-control.
    response = control.nyquist_response(L)
    assert response.count == 0  # stable closed loop, no open-loop pole in the RHP
    control.nyquist_plot(response)
    plt.close("all")
    step = control.step_response(ref[["y"], "r"], T=np.linspace(0.0, 2.0, 401))
    assert step.outputs[-1] == pytest.approx(1.0, abs=1e-3)


def test_bad_arguments_are_typed_errors():
    sc = fuzzy_l1.paper_scenario(1)
    for kwargs, exc, field in [
        ({"k": 0.0}, OutOfRangeError, "k"),
        ({"k": "20"}, ConfigError, "k"),
        ({"k": 20.0, "omega": -1.0}, OutOfRangeError, "omega"),
        ({"k": 20.0, "which": "loop"}, ConfigError, "which"),
        ({"k": 20.0, "form": "textbook"}, ConfigError, "form"),
    ]:
        with pytest.raises(exc) as info:
            sc.linearised(**kwargs)
        assert info.value.field == field
    res = fuzzy_l1.analyze(sc, k=[20.0], omega=[1.0], check_lipschitz=False)
    with pytest.raises(ConfigError, match="linearised"):
        dataclasses.replace(res).loop(20.0)


def test_reference_system_is_the_large_gamma_limit_of_the_simulated_loop():
    # The simulator's adaptive loop (predictor, projection laws, filter) against the
    # exported reference system, driven by the same r = cos 0.5t with f = 2 x1 − x2 closed
    # around its f input: two independent computations of the same limit. The L1 bound
    # ‖x − x_ref‖ ≤ γ/√Γ predicts at least a factor √100 = 10 over two decades of Γ
    # (measured: 1.0e-4, 2.9e-5, 6.8e-6 at Γ = 1e5, 1e6, 1e7).
    base = fuzzy_l1.paper_scenario(1, t_end=2.0)
    plant = dataclasses.replace(base.plant, nonlinearity="linear", nonlinearity_weights=(2.0, -1.0))
    ref = base.linearised(20.0)
    K = np.zeros((2, 4))  # f = 2 x1 − x2 from the outputs x1, x2 into the input f
    K[1, 2], K[1, 3] = 2.0, -1.0
    closed = control.ss(ref.A + ref.B @ K @ ref.C, ref.B, ref.C, ref.D)
    errors = {}
    for gamma in (1e5, 1e6, 1e7):
        sc = dataclasses.replace(base, plant=plant, l1=dataclasses.replace(base.l1, gamma=gamma))
        run = fuzzy_l1.simulate(sc)
        out = control.forced_response(closed, T=run.t, U=np.vstack([run.r, 0 * run.t])).outputs
        errors[gamma] = (np.max(np.abs(run.y - out[0])), np.max(np.abs(run.u - out[1])))
    assert errors[1e6][0] <= 1e-4 and errors[1e6][1] <= 0.05  # max|u| ≈ 153
    assert errors[1e5][0] > errors[1e6][0] > errors[1e7][0]
    assert errors[1e5][0] >= 10 * errors[1e7][0] and errors[1e5][1] >= 10 * errors[1e7][1]
