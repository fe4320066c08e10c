"""A griffe extension for the API pages: Sphinx roles in docstrings as inline code.

wbmp's docstrings are NumPy style with Sphinx cross-reference roles
(``:class:`wbmp.problem.Problem```, ``:func:`~wbmp.run.run```); mkdocstrings renders
Markdown, where those roles would show literally. This extension rewrites each role to
inline code before rendering: ``:class:`~a.b.C``` becomes ```C``` and
``:func:`a.b.f``` becomes ```a.b.f```. Loaded from ``mkdocs.yml``
(``plugins.mkdocstrings.handlers.python.options.extensions``).
"""

from __future__ import annotations

import re

import griffe

ROLE = re.compile(r":(?:py:)?(?:class|meth|func|mod|data|attr|obj|exc|const):`(~?)([^`]+)`")


def plain(text: str) -> str:
    """``text`` with every Sphinx role replaced by inline code (``~`` keeps the last name)."""
    return ROLE.sub(lambda m: f"`{m.group(2).split('.')[-1] if m.group(1) else m.group(2)}`", text)


class SphinxRoles(griffe.Extension):
    """Rewrite Sphinx roles in every docstring as soon as its object is created."""

    def on_instance(self, *, obj, **kwargs) -> None:  # noqa: D102
        if obj.docstring is not None:
            obj.docstring.value = plain(obj.docstring.value)
