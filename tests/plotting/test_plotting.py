"""fuzzy_l1.plotting: every function returns a Figure, alone, with the documented layout."""

from __future__ import annotations

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg", force=True)  # no display in tests

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import QuadMesh  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import fuzzy_l1  # noqa: E402
from fuzzy_l1 import plotting  # noqa: E402
from fuzzy_l1.errors import ConfigError, ShapeError  # noqa: E402

REF = fuzzy_l1.PAPER_REFERENCE_PARAMS
# Another point of the box (its upper corner), to tell "before" from "after".
TUNED = fuzzy_l1.PAPER_BOUNDS[:, 1].copy()


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def case1():
    sc = fuzzy_l1.paper_scenario(1, t_end=0.6)
    return fuzzy_l1.simulate(sc), fuzzy_l1.simulate(sc, REF)


@pytest.fixture(scope="module")
def case3():
    # The fixed gain diverges at ~0.12 s; the fuzzy gain stays bounded.
    sc = fuzzy_l1.paper_scenario(3, t_end=0.3)
    fixed, fuzzy = fuzzy_l1.simulate(sc), fuzzy_l1.simulate(sc, REF)
    assert fixed.diverged and not fuzzy.diverged
    return fixed, fuzzy


def _main_axes(fig):
    """Axes that are not colour bars."""
    return [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]


def _legend_clear_of_axes(fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for leg in fig.legends:
        box = leg.get_window_extent(renderer)
        for ax in fig.axes:
            assert not box.overlaps(ax.get_window_extent(renderer)), "legend covers an axes"


def test_input_mfs_default_and_from_params():
    for gain in (None, REF, fuzzy_l1.FuzzyGain.paper(TUNED)):
        fig = plotting.plot_input_mfs(gain)
        assert isinstance(fig, Figure)
        axes = _main_axes(fig)
        assert len(axes) == 2
        for ax in axes:
            assert len(ax.lines) == 5
            assert ax.get_xlim() == (0.0, 1.0)
            assert "(–)" in ax.get_xlabel()
    # Term VS of the paper inputs peaks at 0.08.
    x, mu = axes[0].lines[1].get_data()
    assert mu[np.argmax(mu)] == 1.0 and x[np.argmax(mu)] == pytest.approx(0.08)


def test_output_mfs_before_after_and_shapes():
    fig = plotting.plot_output_mfs(REF, TUNED)
    top, bottom = _main_axes(fig)
    assert len(top.lines) == 5 and len(bottom.lines) == 10  # after + dashed "before"
    assert bottom.get_xlabel() == "filter gain k (1/s)"
    # The VL triangle of the tuned set ends in a vertical edge at VL_c = 12.
    x, mu = bottom.lines[-1].get_data()
    assert x[2] == pytest.approx(12.0) and mu[2] == 1.0
    _legend_clear_of_axes(fig)

    mfs = fuzzy_l1.paper_output_mfs(TUNED)
    fig = plotting.plot_output_mfs(mfs)  # one panel from a (5, 3) array
    assert len(_main_axes(fig)) == 1
    res = fuzzy_l1.OptimizeResult(x=TUNED, output_mfs=mfs)
    fig = plotting.plot_output_mfs(fuzzy_l1.FuzzyGain.paper(REF), res)
    assert len(_main_axes(fig)) == 2
    with pytest.raises(ShapeError):
        plotting.plot_output_mfs(np.zeros(4))


@pytest.mark.parametrize("kind", ["3d", "heatmap", "both"])
def test_control_surface_kinds(kind):
    fig = plotting.plot_control_surface(TUNED, kind=kind, n=11)
    axes = _main_axes(fig)
    names = sorted(ax.name for ax in axes)
    expected = {"3d": ["3d"], "heatmap": ["rectilinear"], "both": ["3d", "rectilinear"]}
    assert names == expected[kind]
    for ax in axes:
        assert "e_n" in ax.get_xlabel() and "ė_n" in ax.get_ylabel()
        if ax.name == "rectilinear":
            mesh = [c for c in ax.collections if isinstance(c, QuadMesh)]
            assert mesh and mesh[0].get_array().size == 11 * 11


def test_control_surface_rejects_unknown_kind():
    with pytest.raises(ConfigError):
        plotting.plot_control_surface(None, kind="contour")


def test_convergence_log_scale_and_data():
    hist = [
        {"generation": g, "best": 100.0 / g, "mean": 1e12 / g, "worst": 2e12} for g in range(1, 6)
    ]
    res = fuzzy_l1.OptimizeResult(history=hist, settings={"n_particles": 7})
    fig = plotting.plot_convergence(res, worst=True)
    (ax,) = fig.axes
    assert ax.get_yscale() == "log"
    assert len(ax.lines) == 3
    np.testing.assert_allclose(ax.lines[0].get_ydata(), [h["best"] for h in hist])
    np.testing.assert_allclose(ax.lines[1].get_ydata(), [h["mean"] for h in hist])
    assert "7 particles" in ax.get_title()
    _legend_clear_of_axes(fig)
    # A plain history list, and an empty one, work too.
    assert plotting.plot_convergence(hist).axes[0].get_yscale() == "log"
    assert isinstance(plotting.plot_convergence([]), Figure)


def test_response_panels_units_and_overlay(case1):
    fixed, fuzzy = case1
    fig = plotting.plot_response([fixed, fuzzy])
    axes = _main_axes(fig)
    assert len(axes) == 4
    labels = [ax.get_ylabel() for ax in axes]
    assert labels == ["r, y (a.u.)", "u (a.u.)", "k (1/s)", "e = r − y (a.u.)"]
    assert axes[-1].get_xlabel() == "t (s)"
    assert len(axes[0].lines) == 3  # r, fixed, fuzzy
    assert len(axes[1].lines) == 2
    np.testing.assert_array_equal(axes[2].lines[1].get_ydata(), fuzzy.k)
    legend_texts = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend_texts == ["reference r", fixed.label, fuzzy.label]
    _legend_clear_of_axes(fig)


def test_response_estimates_zoom_and_labels(case1):
    fixed, fuzzy = case1
    fig = plotting.plot_response(
        [fixed, fuzzy], ("y", "u"), estimates=True, zoom=0.2, labels=["A", "B"], title="T"
    )
    axes = np.array(_main_axes(fig)).reshape(5, 2)
    assert [ax.get_ylabel() for ax in axes[:, 0]][2:] == ["ω̂ (–)", "θ̂ (–)", "σ̂ (a.u.)"]
    assert axes[0, 1].get_xlim() == (0.0, 0.2)
    assert axes[0, 0].get_xlim() == (0.0, 0.6)
    assert fig.get_suptitle() == "T"
    assert [t.get_text() for t in fig.legends[0].get_texts()][1:] == ["A", "B"]
    with pytest.raises(ConfigError):
        plotting.plot_response([fixed], ("y", "nope"))
    with pytest.raises(ConfigError):
        plotting.plot_response([])


def test_response_clips_a_diverging_run_and_marks_it(case3):
    fixed, fuzzy = case3
    fig = plotting.plot_response([fixed, fuzzy], ("y", "u", "e"))
    y_ax, u_ax, e_ax = _main_axes(fig)
    lo, hi = u_ax.get_ylim()
    # The scale is the fuzzy run's (with a small margin), far below the fixed run's blow-up.
    span = np.ptp(fuzzy.u)
    assert lo >= fuzzy.u.min() - 0.1 * span and hi <= fuzzy.u.max() + 0.1 * span
    assert np.abs(fixed.u).max() > 10 * max(abs(lo), abs(hi))
    # A vertical line at the divergence time in every panel, explained in the legend.
    for ax in (y_ax, u_ax, e_ax):
        xs = [ln.get_xdata() for ln in ax.lines if ln.get_linestyle() == ":"]
        assert any(np.allclose(x, fixed.t_diverged) for x in xs)
    notes = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("diverges" in n and f"{fixed.t_diverged:.3g}" in n for n in notes)
    _legend_clear_of_axes(fig)
    # The reference is drawn over the whole window although the fixed run stopped early.
    ref_line = y_ax.lines[0]
    assert ref_line.get_xdata()[-1] == pytest.approx(fuzzy.t[-1])

    # Without clipping the blow-up sets the scale.
    fig = plotting.plot_response([fixed, fuzzy], ("u",), clip=False)
    assert max(np.abs(_main_axes(fig)[0].get_ylim())) >= np.abs(fixed.u).max()


def test_simresult_plot_uses_plot_response(case1):
    fig = case1[1].plot(panels=("y", "k"))
    assert isinstance(fig, Figure) and len(_main_axes(fig)) == 2


def test_convergence_of_a_real_optimisation():
    sc = fuzzy_l1.paper_scenario(1, t_end=0.2)
    res = fuzzy_l1.optimize(sc, n_particles=3, iters=2, rng=1, progress=False)
    fig = plotting.plot_convergence(res)
    assert len(fig.axes[0].lines[0].get_xdata()) == 2
