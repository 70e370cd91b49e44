"""Render TeX math to MathML at build time, so pages need no script and no network.

``$…$`` becomes inline MathML and ``$$…$$`` display MathML (latex2mathml); browsers lay out
MathML natively. Code spans and fenced code are untouched because the pattern runs after
Python-Markdown's backtick handling.
"""

from __future__ import annotations

import latex2mathml.converter
from markdown import Extension
from markdown.inlinepatterns import InlineProcessor

_DISPLAY = r"\$\$(.+?)\$\$"
# A single dollar opens math only when followed by a non-space and closed after one, so
# prices ("5 $") and shell prompts stay text.
_INLINE = r"(?<![\\$\w])\$(?=\S)(.+?)(?<=\S)\$(?![\w$])"


class _Math(InlineProcessor):
    def __init__(self, pattern: str, md, display: bool) -> None:
        super().__init__(pattern, md)
        self.display = display

    def handleMatch(self, m, data):  # noqa: N802 (Markdown's API name)
        mathml = latex2mathml.converter.convert(
            m.group(1), display="block" if self.display else "inline"
        )
        return self.md.htmlStash.store(mathml), m.start(0), m.end(0)


class MathExtension(Extension):
    """Python-Markdown extension: ``$…$`` and ``$$…$$`` to MathML."""

    def extendMarkdown(self, md) -> None:  # noqa: N802
        # Backticks run at priority 190; below it code keeps its dollars.
        md.inlinePatterns.register(_Math(_DISPLAY, md, True), "mathml_display", 186)
        md.inlinePatterns.register(_Math(_INLINE, md, False), "mathml_inline", 185)


def on_config(config):
    config.markdown_extensions.append(MathExtension())
    return config
