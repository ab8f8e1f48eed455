"""Griffe extension for the API pages: `from ._mod import name as name` makes `name` public.

cwjax's package `__init__` files re-export with the redundant-alias convention (PEP 484,
"imported modules and names are re-exported only with `import x as x`") rather than an
`__all__`; griffe treats every imported name as private unless it is in `__all__`, so
without this the API pages of those packages would list no members. Loaded by mkdocstrings
(mkdocs.yml, `extensions`); the published extension for this (griffe-public-redundant-alias)
is not on PyPI.
"""

from __future__ import annotations

import ast
from typing import Any

import griffe


class PublicRedundantAliases(griffe.Extension):
    """Mark an alias public when its import statement spells it `name as name`."""

    def on_alias_instance(
        self, *, node: ast.AST | griffe.ObjectNode, alias: griffe.Alias, **kwargs: Any
    ) -> None:
        if isinstance(node, ast.ImportFrom | ast.Import):
            for imported in node.names:
                if imported.asname is not None and imported.asname == alias.name:
                    if imported.name.rsplit(".", 1)[-1] == imported.asname:
                        alias.public = True
                    return
