"""Reference signals: every kind's exact rate against central differences, sampled data
against SciPy's interpolators, CSV loading, and coverage of the horizon."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

import fuzzy_l1 as f
from fuzzy_l1 import errors as E

R = f.Reference
KINDS = [
    R(kind="cosine", amplitude=2.0, omega=0.7, phase=0.3, offset=1.0),
    R(kind="sine", amplitude=1.5, omega=2.0, phase=-0.2, offset=0.1),
    R(kind="step", value=2.0, start=1.0),
    R(kind="square", amplitude=0.5, period=4.0, rise=0.5, offset=0.2),
    R(kind="expr", expr="0.5*sin(0.8*t) + 0.2*cos(2*t)^2 + exp(-t)"),
    R(kind="expr", expr="t^2", rate_expr="2*t"),
    R(kind="sum", terms=(R(kind="sine", omega=1.0), R(kind="square", period=6.0, rise=1.0))),
    R(kind="sampled", times=(0.0, 1.0, 2.5, 3.0, 5.0, 8.0), values=(0, 1, 1, 0.5, 2, -1)),
    R(
        kind="sampled",
        times=(0.0, 2.0, 5.0, 8.0),
        values=(0.0, 1.0, -1.0, 0.0),
        interpolation="linear",
    ),
]


@pytest.mark.parametrize("ref", KINDS, ids=lambda r: r.kind)
def test_rate_is_the_derivative(ref):
    # Points away from the kinks (samples, step, ramp ends) where the rate is defined.
    t = np.array([0.37, 1.23, 2.11, 3.63, 4.31, 6.07, 7.41])
    h = 1e-6
    fd = (ref(t + h) - ref(t - h)) / (2 * h)
    np.testing.assert_allclose(ref.rate(t), fd, rtol=1e-6, atol=1e-6)


def test_square_wave_levels_and_rise():
    sq = R(kind="square", amplitude=2.0, period=4.0, rise=0.5, offset=1.0)
    r, dr = sq.evaluate([0.0, 1.9, 2.25, 2.5, 3.0, 4.0, 4.6])
    np.testing.assert_allclose(r, [3.0, 3.0, 1.0, -1.0, -1.0, -1.0, 3.0], atol=1e-12)
    assert dr[2] < 0 and dr[0] == 0 and dr[-1] == 0
    # The 10-90 % time of the raised-cosine ramp is 0.59 rise.
    t = np.linspace(2.0, 2.5, 200_001)
    w = (3.0 - sq(t)) / 4.0
    t10, t90 = t[np.argmax(w >= 0.1)], t[np.argmax(w >= 0.9)]
    assert (t90 - t10) / 0.5 == pytest.approx(0.5903, abs=1e-3)


def test_sampled_matches_scipy():
    rng = np.random.default_rng(4)
    times = np.cumsum(rng.uniform(0.1, 1.0, 25))
    times -= times[0]
    values = np.cumsum(rng.normal(size=25))
    values[10:13] = values[10]  # a flat stretch: PCHIP must stay flat
    t = np.linspace(times[0], times[-1], 997)
    p = R(kind="sampled", times=times, values=values)
    ref = PchipInterpolator(times, values)
    r, dr = p.evaluate(t)
    np.testing.assert_allclose(r, ref(t), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(dr, ref.derivative()(t), rtol=1e-10, atol=1e-10)
    lin = dataclasses.replace(p, interpolation="linear")
    np.testing.assert_allclose(lin(t), np.interp(t, times, values), rtol=1e-13, atol=1e-13)


def test_csv_reference_and_horizon(tmp_path):
    csv = tmp_path / "ref.csv"
    csv.write_text("t,r\n0,0\n1,0.5\n2,1.0\n3,1.0\n", encoding="utf-8")
    ref = R.from_csv(csv)
    assert ref.times == (0.0, 1.0, 2.0, 3.0) and ref.values == (0.0, 0.5, 1.0, 1.0)
    by_name = R.from_csv(csv, time_column="t", value_column="r", interpolation="linear")
    assert by_name.times == ref.times
    (tmp_path / "bare.csv").write_text("0, 1\n1, 2\n", encoding="utf-8")
    assert R.from_csv(tmp_path / "bare.csv").values == (1.0, 2.0)
    base = f.paper_scenario(1, t_end=1.0)
    sc = dataclasses.replace(base, reference=ref, t_end=3.0)
    res = f.simulate(dataclasses.replace(sc, t_end=0.5))
    np.testing.assert_allclose(res.r, ref(res.t), rtol=0, atol=1e-15)
    with pytest.raises(E.ConfigError, match=r"cover \[0, 3\] s but the run needs \[0, 4\] s"):
        dataclasses.replace(sc, t_end=4.0)
    (tmp_path / "bad.csv").write_text("t,r\n0,0\n1,oops\n", encoding="utf-8")
    with pytest.raises(E.ConfigError, match="row 3"):
        R.from_csv(tmp_path / "bad.csv")


@pytest.mark.parametrize(
    ("ref", "field"),
    [
        (R(kind="square", period=2.0, rise=1.5), "reference.rise"),
        (R(kind="square", period=-1.0), "reference.period"),
        (R(kind="sum", terms=(R(kind="step", value=float("nan")),)), "reference.terms[0].value"),
        (R(kind="sampled", times=(0.0, 1.0, 1.0), values=(0, 1, 2)), "reference.times[2]"),
        (R(kind="sampled", times=(0.0, 9.0), values=(0, 1, 2)), "reference.values"),
        (R(kind="expr", expr="cos(t"), "reference.expr"),
        (R(kind="expr", expr="t", rate_expr="x1"), "reference.rate_expr"),
    ],
)
def test_bad_references_name_their_field(ref, field):
    with pytest.raises(E.ConfigError) as info:
        dataclasses.replace(f.paper_scenario(1, t_end=1.0), reference=ref)
    assert info.value.field == field


def test_python_side_checks():
    for kw, field in (
        ({"kind": "ramp"}, "reference.kind"),
        ({"kind": "sum"}, "reference.terms"),
        ({"kind": "expr"}, "reference.expr"),
        ({"kind": "sampled"}, "reference.times"),
        ({"interpolation": "cubic"}, "reference.interpolation"),
        ({"terms": (1.0,)}, "reference.terms"),
    ):
        with pytest.raises(E.ConfigError) as info:
            R(**kw)
        assert info.value.field == field
