"""Show code fences that carry test options as plain highlighted code.

The test suite runs every ```` ```python ```` block of the docs (pytest-markdown-docs);
``continuation`` (share the previous block's names) and ``notest`` are options for that
runner which the Markdown renderer does not understand, so they are dropped before
rendering.
"""

from __future__ import annotations

import re

_FENCE = re.compile(r"^(\s*```+\s*python)(?:\s+(?:continuation|notest))+\s*$", re.M)


def on_page_markdown(markdown: str, page, config, files) -> str:
    return _FENCE.sub(r"\1", markdown)
