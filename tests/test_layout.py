"""The package's shape rules, checked on its source: small functions, and imports at the
top of modules except for the optional heavy dependencies (the layer rule itself is
checked by ``lint-imports``, see pyproject.toml)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "fuzzy_l1"
SOURCES = sorted(PACKAGE.rglob("*.py"))
#: Longest function body in lines, its docstring not counted.
MAX_BODY = 80
#: Imported on first use only, so that the package works without them. python-control (the
#: ``fuzzy_l1[control]`` extra) is one like matplotlib: systems are read from it by duck
#: typing, and only writing one (``Scenario.linearised``, ``L1Analysis.loop``) imports it.
#: cmaes and scipy are imported only when their tuning method is asked for.
LAZY = ("matplotlib", "dask", "tqdm", "pandas", "control", "cmaes", "scipy")


def _functions(tree: ast.AST):
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node


def _body_lines(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    first = fn.body[0]
    doc = isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
    start = fn.body[1].lineno if doc and len(fn.body) > 1 else first.lineno
    return fn.end_lineno - start + 1


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_functions_are_short_and_import_only_lazy_extras(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for fn in _functions(tree):
        assert _body_lines(fn) <= MAX_BODY, f"{fn.name}: {_body_lines(fn)} lines"
        for node in ast.walk(fn):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = [node.module or ""] if node.level == 0 else ["." * node.level]
            else:
                continue
            for name in names:
                assert name.split(".")[0] in LAZY, f"{fn.name} imports {name} inside"
