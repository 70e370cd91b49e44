"""The ``fuzzy-l1`` command (entry point ``fuzzy_l1.cli:main``); it lives in
:mod:`fuzzy_l1._app.cli`."""

from ._app.cli import build_parser, main

__all__ = ["main", "build_parser"]
