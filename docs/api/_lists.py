"""MkDocs hook: a list may start right after a paragraph line, as on GitHub (CommonMark).

Python-Markdown needs a blank line before a list; without one, `Arguments` followed by
`- key: …` renders as one paragraph with literal dashes. The docs pages and many docstrings
are written the CommonMark way, so this hook adds a Markdown preprocessor (to the pages and,
through the same `markdown_extensions`, to the docstrings mkdocstrings renders) that puts a
blank line before a bullet or `1.` item that follows a paragraph line at the same indent.
Fenced code is already stashed when it runs (after superfences, before raw HTML).
Loaded by mkdocs.yml (`hooks`).
"""

from __future__ import annotations

import re

from markdown import Extension, Markdown
from markdown.preprocessors import Preprocessor
from mkdocs.plugins import event_priority

_ITEM = re.compile(r"^(?P<indent> *)(?:[-*+]|1[.)]) +\S")
_INDENT = re.compile(r"^ *")


class _ListAfterParagraph(Preprocessor):
    def run(self, lines: list[str]) -> list[str]:
        out: list[str] = []
        for line in lines:
            item = _ITEM.match(line)
            if item and out and out[-1].strip():
                prev = out[-1]
                same_indent = len(_INDENT.match(prev).group()) == len(item.group("indent"))
                if same_indent and not _ITEM.match(prev):
                    out.append("")
            out.append(line)
        return out


class ListsAfterParagraphs(Extension):
    def extendMarkdown(self, md: Markdown) -> None:  # noqa: N802 (Python-Markdown's name)
        # below superfences' fenced blocks (25), above the raw HTML stash (20)
        md.preprocessors.register(_ListAfterParagraph(md), "cwjax_lists_after_paragraphs", 22)


@event_priority(100)  # before mkdocstrings reads the extensions in its on_config
def on_config(config):
    config.markdown_extensions.append(ListsAfterParagraphs())
    return config
