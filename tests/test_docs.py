"""The documentation the code and the README point at exists.

The code cites the design contract as ``docs/design.md §n`` (or, in older comments,
``DESIGN.md §n``): every cited section must be a heading of ``docs/design.md``. The
README is a user's guide of at most 250 lines whose links into ``docs/`` resolve to a
page or to a page the site's navigation names (pages other branches add).
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
#: a citation and the rest of its clause: "docs/design.md §3.2 / §4.1)", "DESIGN.md §2."
CITE = re.compile(r"(?:docs/design\.md|DESIGN\.md)[^)\n;:]{0,40}")
SECTION = re.compile(r"§(\d+(?:\.\d+)?)")


def _design_sections() -> set:
    text = (ROOT / "docs" / "design.md").read_text()
    return set(re.findall(r"^#{2,3} (\d+(?:\.\d+)?)\.? ", text, re.M))


def _nav_pages(node) -> set:
    if isinstance(node, str):
        return {node}
    if isinstance(node, list):
        return set().union(*(_nav_pages(n) for n in node)) if node else set()
    if isinstance(node, dict):
        return set().union(*(_nav_pages(v) for v in node.values()))
    return set()


def test_every_cited_design_section_exists():
    sections = _design_sections()
    assert {"1", "2", "3", "3.1", "3.2", "3.3", "4", "4.1", "4.2", "4.3", "4.4", "5"} <= sections
    cited = {}
    for path in [*(ROOT / "wbmp").rglob("*.py"), *(ROOT / "tests").rglob("*.py")]:
        for clause in CITE.findall(path.read_text()):
            for sec in SECTION.findall(clause):
                cited.setdefault(sec.rstrip("."), []).append(str(path.relative_to(ROOT)))
    assert {"2", "3.2", "4.1"} <= set(cited), f"the citation pattern is wrong: {sorted(cited)}"
    missing = {s: f for s, f in cited.items() if s not in sections}
    assert not missing, f"cited sections missing from docs/design.md: {missing}"


def test_readme_is_a_short_guide_whose_doc_links_resolve():
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 250
    nav = _nav_pages(yaml.safe_load((ROOT / "mkdocs.yml").read_text())["nav"])
    links = re.findall(r"\]\((docs/[^)#]+)", readme)
    assert links, "the README links no documentation page"
    for link in links:
        page = link.removeprefix("docs/")
        assert (ROOT / link).is_file() or page in nav, f"README links {link}: no such page"
