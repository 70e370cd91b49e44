"""The built documentation site, opened in a real headless Chromium.

Needs the site built by ``docs/build.sh`` (into ``build/site``) and the Debian packages
``chromium`` and ``chromium-driver`` (``.ci/run`` installs them). Screenshots of every
page checked are written to ``build/screenshots/``. In CI a missing site or browser is a
failure; elsewhere the tests skip and say why.
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import shutil
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "build" / "site"
SHOTS = ROOT / "build" / "screenshots"
PAGES = ("index.html", "tutorial.html", "MODEL.html", "api.html", "gallery.html")


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 (the base class's name)
        pass


def _need(condition: bool, why: str) -> None:
    if condition:
        return
    if os.environ.get("CI"):
        pytest.fail(why)
    pytest.skip(why)


@pytest.fixture(scope="module")
def server():
    _need((SITE / "index.html").is_file(), f"no built site at {SITE} (run docs/build.sh)")
    handler = functools.partial(_QuietHandler, directory=str(SITE))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()


@pytest.fixture(scope="module")
def browser():
    webdriver = pytest.importorskip("selenium.webdriver")
    chromium = shutil.which("chromium")
    driver_path = shutil.which("chromedriver")
    _need(chromium is not None and driver_path is not None, "chromium/chromedriver not on PATH")
    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,1600"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = webdriver.ChromeService(executable_path=driver_path)
    drv = webdriver.Chrome(options=opts, service=service)
    yield drv
    drv.quit()


def _open(browser, server, page: str):
    browser.get(f"{server}/{page}")
    browser.execute_script(
        "return new Promise(r => document.readyState === 'complete' ? r() :"
        " window.addEventListener('load', () => r()))"
    )
    SHOTS.mkdir(parents=True, exist_ok=True)
    browser.save_screenshot(str(SHOTS / page.replace(".html", ".png")))
    return browser.get_log("browser")


@pytest.mark.parametrize("page", PAGES)
def test_page_loads_without_console_errors(browser, server, page):
    logs = _open(browser, server, page)
    errors = [e for e in logs if e["level"] == "SEVERE"]
    assert errors == [], errors
    text = browser.execute_script("return document.querySelector('article').innerText")
    assert len(text) > 200, f"{page}: article is (nearly) empty"


@pytest.mark.parametrize("page", PAGES)
def test_images_rendered(browser, server, page):
    _open(browser, server, page)
    broken = browser.execute_script(
        "return [...document.querySelectorAll('article img')]"
        ".filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src)"
    )
    assert broken == []


@pytest.mark.parametrize("page", ("MODEL.html", "tutorial.html"))
def test_math_rendered_not_raw(browser, server, page):
    _open(browser, server, page)
    n_math = browser.execute_script("return document.querySelectorAll('article math').length")
    assert n_math > 0, f"{page}: no MathML element"
    # Math boxes must have a laid-out size (MathML is rendered, not ignored).
    sizes = browser.execute_script(
        "return [...document.querySelectorAll('article math')].slice(0, 20)"
        ".map(m => m.getBoundingClientRect().width)"
    )
    assert min(sizes) > 0
    raw = browser.execute_script(
        "const w = document.createTreeWalker(document.querySelector('article'),"
        " NodeFilter.SHOW_TEXT); const out = []; let n;"
        " while ((n = w.nextNode())) { if (n.parentElement.closest('code, pre')) continue;"
        " if (/\\$[^$\\s][^$]*\\$/.test(n.textContent)) out.push(n.textContent); }"
        " return out"
    )
    assert raw == [], f"unrendered TeX left: {raw[:3]}"


def test_gallery_has_figures(browser, server):
    _open(browser, server, "gallery.html")
    n = browser.execute_script("return document.querySelectorAll('article img').length")
    assert n >= 4


def test_search_index_exists():
    _need((SITE / "index.html").is_file(), f"no built site at {SITE}")
    index = json.loads((SITE / "search" / "search_index.json").read_text(encoding="utf-8"))
    locations = {d["location"].split("#")[0] for d in index["docs"]}
    assert {"index.html", "tutorial.html", "api.html"} <= locations
