"""Write the command-line reference from the argparse parser itself, so it cannot drift.

A page containing the marker ``<!-- cli-reference -->`` gets, in its place, the ``--help``
text of ``fuzzy-l1`` and of every sub-command.
"""

from __future__ import annotations

import argparse

MARKER = "<!-- cli-reference -->"


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:  # argparse has no public accessor for sub-parsers
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def reference_markdown() -> str:
    """The help of ``fuzzy-l1`` and each sub-command as Markdown sections."""
    from fuzzy_l1.cli import build_parser

    parser = build_parser()
    parser.prog = "fuzzy-l1"
    parts = ["## fuzzy-l1", "", "```text", parser.format_help().rstrip(), "```", ""]
    for name, sub in _subcommands(parser).items():
        sub.prog = f"fuzzy-l1 {name}"
        parts += [f"## fuzzy-l1 {name}", "", "```text", sub.format_help().rstrip(), "```", ""]
    return "\n".join(parts)


def on_page_markdown(markdown: str, page, config, files) -> str:
    if MARKER in markdown:
        return markdown.replace(MARKER, reference_markdown())
    return markdown
