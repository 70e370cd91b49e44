"""Build the example gallery by running the examples, so every figure shown is current.

Each script in ``examples/`` listed in ``EXAMPLES`` is run in a subprocess with its quick
settings, writing into ``build/gallery/``; the page containing ``<!-- gallery -->`` then
shows, per example, its docstring, the figures it wrote and its source. A failing example
fails the build.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

from mkdocs.structure.files import File

MARKER = "<!-- gallery -->"
ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "build" / "gallery"

#: script → arguments after the script name; ``{out}`` is the example's output folder.
EXAMPLES: dict[str, list[str]] = {
    "compare_fixed_fuzzy.py": ["--quick", "--out", "{out}/compare.png"],
    "control_surface.py": ["--quick", "--out", "{out}/surface.png"],
    "third_order.py": ["--quick", "--plot", "--out", "{out}"],
    "tune_and_plot.py": ["{out}", "--quick"],
}

_figures: dict[str, list[Path]] = {}


def _run(script: str, args: list[str]) -> list[Path]:
    out = OUT / Path(script).stem
    out.mkdir(parents=True, exist_ok=True)
    argv = [a.format(out=out) for a in args]
    subprocess.run(
        [sys.executable, str(ROOT / "examples" / script), *argv],
        check=True,
        cwd=ROOT,
        capture_output=True,
        timeout=600,
    )
    return sorted(out.glob("*.png"))


def on_pre_build(config) -> None:
    _figures.clear()
    for script, args in EXAMPLES.items():
        _figures[script] = _run(script, args)


def on_files(files, config):
    for pngs in _figures.values():
        for png in pngs:
            uri = f"gallery/{png.parent.name}/{png.name}"
            files.append(File.generated(config, uri, abs_src_path=str(png)))
    return files


def _section(script: str) -> str:
    source = (ROOT / "examples" / script).read_text(encoding="utf-8")
    doc = ast.get_docstring(ast.parse(source)) or script
    title, _, body = doc.partition("\n")
    # Usage lines such as "[--quick]" would otherwise read as Markdown references.
    body = body.strip().replace("[", "\\[")
    lines = [f"## {title.strip()}", "", f"`examples/{script}`", "", body, ""]
    for png in _figures.get(script, []):
        lines += [f"![{png.stem}](gallery/{png.parent.name}/{png.name})", ""]
    lines += ['??? example "Source"', "", "    ```python"]
    lines += ["    " + line if line else "" for line in source.splitlines()]
    lines += ["    ```", ""]
    return "\n".join(lines)


def on_page_markdown(markdown: str, page, config, files) -> str:
    if MARKER in markdown:
        return markdown.replace(MARKER, "\n".join(_section(s) for s in EXAMPLES))
    return markdown
