"""The notebook display of every result: well-formed HTML (every tag closed, checked with
the standard library's parser), naming the headline figures, escaping what it shows, an
inline figure only where matplotlib is installed, and a plain ``repr`` of one line."""

from __future__ import annotations

import base64
import dataclasses
import sys
from html.parser import HTMLParser

import numpy as np
import pytest

import fuzzy_l1

#: Elements without an end tag.
VOID = {"img", "br", "hr", "meta", "input", "link", "col", "wbr"}


class StrictParser(HTMLParser):
    """Records every end tag that does not close the innermost open element, every
    element left open, and the text (character references decoded)."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.open: list[str] = []
        self.errors: list[str] = []
        self.text: list[str] = []
        self.images: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs).get("src", ""))
        if tag not in VOID:
            self.open.append(tag)

    def handle_startendtag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs).get("src", ""))

    def handle_endtag(self, tag):
        if not self.open or self.open.pop() != tag:
            self.errors.append(f"unexpected </{tag}>")

    def handle_data(self, data):
        self.text.append(data)


def parse(html: str) -> StrictParser:
    p = StrictParser()
    p.feed(html)
    p.close()
    assert p.errors == [] and p.open == [], (p.errors, p.open)
    return p


def text_of(obj, html: str | None = None) -> tuple[str, StrictParser]:
    p = parse(obj._repr_html_() if html is None else html)
    return " ".join(p.text), p


@pytest.fixture(scope="module")
def scenario():
    return fuzzy_l1.paper_scenario(1, t_end=0.5)


@pytest.fixture(scope="module")
def results(scenario):
    sim = fuzzy_l1.simulate(scenario, fuzzy_l1.PAPER_REFERENCE_PARAMS)
    opt = fuzzy_l1.optimize(scenario, n_particles=4, iters=2, rng=3, progress=False)
    ana = fuzzy_l1.analyze(scenario, k=np.linspace(1.0, 40.0, 12), omega=[0.5, 1.0])
    unc = fuzzy_l1.Uncertainty({"plant.input_channel.omega_a": fuzzy_l1.Uniform(50.0, 100.0)})
    mc = fuzzy_l1.monte_carlo(scenario, None, unc, n=6, rng=1)
    return {"sim": sim, "opt": opt, "ana": ana, "mc": mc}


@pytest.fixture(scope="module")
def htmls(results):
    """Each result's display, drawn once (figures take most of the time); ``"left open"``:
    the figures it left open."""
    before = _open_figures()
    out = {key: obj._repr_html_() for key, obj in results.items()}
    out["left open"] = sorted(set(_open_figures()) - set(before))
    return out


def _open_figures() -> list[int]:
    plt = sys.modules.get("matplotlib.pyplot")
    return list(plt.get_fignums()) if plt is not None else []


def test_scenario_shows_the_designed_controller(scenario):
    text, _ = text_of(scenario)
    for figure in ("441.552", "-21 + 0.743j", "-21 − 0.743j", "k_fixed", "20", "lag 75/(s + 75)"):
        assert figure in text, figure
    assert "\n" not in repr(scenario)


def test_sim_result_names_its_headline_figures(results, htmls):
    sim = results["sim"]
    text, _ = text_of(sim, htmls["sim"])
    for figure in (f"{sim.cost:.6g}", f"{sim.metrics['max_abs_u']:.6g}", "fuzzy", "ok"):
        assert figure in text, figure
    assert "\n" not in repr(sim)


def test_optimize_result_names_its_headline_figures(results, htmls):
    opt = results["opt"]
    text, _ = text_of(opt, htmls["opt"])
    assert f"{opt.fun:.6g}" in text and "VL_c" in text and f"{opt.x[0]:.6g}" in text
    assert opt.message in text


def test_analysis_names_its_headline_figures(results, htmls):
    ana = results["ana"]
    text, _ = text_of(ana, htmls["ana"])
    (a, b), = ana.certified_k  # fmt: skip
    assert f"[{a:.4g}, {b:.4g}]" in text
    i = int(np.argmin(np.abs(ana.k - ana.k_fixed)))
    assert f"{ana.lam[i, 1]:.6g}" in text and f"{ana.tdm[i, 1]:.6g}" in text
    assert ana.notes[0] in text
    assert "\n" not in repr(ana) and "certified" in repr(ana)


def test_monte_carlo_names_its_headline_figures(results, htmls):
    mc = results["mc"]
    text, _ = text_of(mc, htmls["mc"])
    assert f"{mc.quantiles('cost', [0.5])[0]:.6g}" in text and "95 % interval" in text
    assert "plant.input_channel.omega_a" in text
    assert "\n" not in repr(mc)


def test_figures_are_inline_pngs_where_matplotlib_is_installed(results, htmls):
    pytest.importorskip("matplotlib")
    for key in ("sim", "opt", "ana", "mc"):
        _, p = text_of(results[key], htmls[key])
        assert len(p.images) == 1, key
        src = p.images[0]
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"
    assert htmls["left open"] == []  # each figure closed once drawn


def test_no_figure_without_matplotlib(results, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)  # import fails
    for key in ("sim", "opt", "ana", "mc"):
        text, p = text_of(results[key])
        assert p.images == [] and text, key


def test_text_is_escaped(scenario, results, monkeypatch):
    odd = dataclasses.replace(scenario, name="<script>alert('x')</script> & co")
    html = odd._repr_html_()
    assert "<script>" not in html and "&lt;script&gt;" in html
    text, _ = text_of(odd)
    assert "<script>alert('x')</script> & co" in text
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)  # the table is the point
    sim = dataclasses.replace(results["sim"], scenario=odd)
    assert "<script>" not in sim._repr_html_() and "&lt;script&gt;" in sim._repr_html_()
