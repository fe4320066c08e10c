"""A clean machine passes: what tests import is declared; a missing optional package is one line.

* Every third-party module imported by ``tests/``, ``wbmp/`` and the notebooks
  is provided by a distribution that ``pip install -e ".[dev]"`` installs (the
  core dependencies, the ``dev`` extra and what they require in turn). A
  package installed by hand on this machine does not count.
* Every other extra is a subset of ``dev`` (the test command installs them all).
* ``.ci/run`` runs exactly the README's test command.
* With each optional package hidden from the import system, the CLI command
  that needs it prints one line naming the extra and exits with code 2.
"""

from __future__ import annotations

import ast
import importlib.metadata as md
import json
import re
import sys
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from wbmp.cli import main
from wbmp.errors import OPTIONAL, MissingDependency

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = pytest.importorskip("tomllib").loads(  # Python >= 3.11
    (ROOT / "pyproject.toml").read_text()
)
TINY = Path(__file__).parent / "data" / "problems" / "minimal.yaml"


def _closure(requirements) -> set:
    """Canonical names of the distributions installed by ``requirements``, recursively."""
    seen, todo = set(), [Requirement(r) for r in requirements]
    while todo:
        req = todo.pop()
        key = (canonicalize_name(req.name), frozenset(req.extras))
        if key in seen:
            continue
        seen.add(key)
        try:
            subs = [Requirement(s) for s in md.requires(req.name) or []]
        except md.PackageNotFoundError:
            continue  # not installed here: the import check below reports what it provides
        for sub in subs:
            active = [{"extra": e} for e in (*req.extras, "")]
            if sub.marker is None or any(sub.marker.evaluate(env) for env in active):
                todo.append(sub)
    return {name for name, _ in seen}


def _nested_providers() -> dict:
    """module -> distributions, for packages installed under a nested prefix.

    cmeel wheels (pin, coal) put their modules in
    ``cmeel.prefix/lib/pythonX.Y/site-packages/``, which
    :func:`importlib.metadata.packages_distributions` does not look into.
    """
    out: dict = {}
    for dist in md.distributions():
        for f in dist.files or []:
            parts = f.parts
            if "cmeel.prefix" in parts and "site-packages" in parts:
                i = parts.index("site-packages")
                if i + 1 < len(parts):
                    top = parts[i + 1].split(".")[0]
                    out.setdefault(top, set()).add(dist.metadata["Name"])
    return out


def _imports(path: Path) -> set:
    """Top-level modules imported (absolute imports) by a .py file or a notebook's code cells."""
    if path.suffix == ".ipynb":
        cells = json.loads(path.read_text())["cells"]
        code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
        src = "\n".join(ln for ln in code.splitlines() if ln.lstrip()[:1] not in ("%", "!"))
    else:
        src = path.read_text()
    out = set()
    for node in ast.walk(ast.parse(src)):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module.split(".")[0])
    return out


def _sources():
    yield from sorted((ROOT / "tests").rglob("*.py"))
    yield from sorted((ROOT / "wbmp").rglob("*.py"))
    yield from sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_every_import_is_installed_by_the_readme_test_command():
    proj = PYPROJECT["project"]
    declared = _closure(proj["dependencies"] + proj["optional-dependencies"]["dev"])
    providers = md.packages_distributions()
    for mod, dists in _nested_providers().items():
        providers.setdefault(mod, list(dists))
    missing = {}
    needed = [(p, _imports(p)) for p in _sources()]
    needed.append((ROOT / "wbmp" / "errors.py", set(OPTIONAL)))  # imported via require()
    for path, mods in needed:
        for mod in mods:
            if mod in sys.stdlib_module_names or mod in ("wbmp", "__future__", "conftest"):
                continue
            if (ROOT / "tests" / f"{mod}.py").is_file():  # a helper module of the tests
                continue
            dists = {canonicalize_name(d) for d in providers.get(mod, [])}
            if not dists & declared:
                missing.setdefault(mod, []).append(str(path.relative_to(ROOT)))
    assert not missing, f"imported but not installed by pip install -e '.[dev]': {missing}"


def test_every_extra_is_part_of_dev():
    extras = PYPROJECT["project"]["optional-dependencies"]
    dev = {canonicalize_name(Requirement(r).name) for r in extras["dev"]}
    for name, reqs in extras.items():
        for r in reqs:
            assert canonicalize_name(Requirement(r).name) in dev, f"[{name}] {r} is not in [dev]"
    for extra, _ in OPTIONAL.values():
        assert extra in extras, f"wbmp.errors.OPTIONAL names an extra [{extra}] that is not defined"


def test_ci_runs_the_readme_commands():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    m = re.search(r'^pip install -e "\.\[(\w+)\]" && pytest$', readme, re.M)
    assert m, "the README's test command is missing"
    installs = re.findall(r"pip install(?: -q)? (.+)$", ci, re.M)
    assert installs == [f'-e ".[{m.group(1)}]"'], installs
    assert re.search(r"^python3 -m pytest( -q)?$", ci, re.M)


def _hide(monkeypatch, top: str) -> None:
    """Make ``import top`` (and its submodules) fail as if it were not installed."""
    for name in [n for n in sys.modules if n == top or n.startswith(top + ".")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, top, None)


def _one_line(capsys, extra: str) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err and f"wbmp[{extra}]" in err, err
    return err


#: optional module -> CLI arguments that need it
CLI_NEEDS = {
    "ompl": [
        ["bench", str(TINY), "--planners", "ompl", "--no-progress"],
        ["bench", str(TINY), "--planners", "wbmp,sequential", "--no-progress"],
    ],
    "distributed": [
        ["bench", str(TINY), "--planners", "wbmp", "--executor", "dask", "--no-progress"],
        ["solve", str(TINY), "-o", "{tmp}/", "--executor", "dask"],
    ],
}
CLI_NEEDS["dask"] = CLI_NEEDS["distributed"]


@pytest.mark.parametrize("module", sorted(CLI_NEEDS))
def test_cli_names_the_extra_of_a_missing_package(module, monkeypatch, capsys, tmp_path):
    _hide(monkeypatch, module)
    extra = OPTIONAL[module][0]
    for argv in CLI_NEEDS[module]:
        argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
        assert main(argv) == 2, argv
        err = _one_line(capsys, extra)
        assert "is not installed" in err
    assert not list(tmp_path.iterdir())  # nothing planned, nothing written


def test_every_optional_package_has_a_test():
    covered = set(CLI_NEEDS) | {"IPython"}
    assert set(OPTIONAL) <= covered, set(OPTIONAL) - covered


def test_viz_show_names_the_extra(monkeypatch):
    import wbmp.viz

    _hide(monkeypatch, "IPython")
    with pytest.raises(MissingDependency, match=r"wbmp\[dev\]"):
        wbmp.viz.show()
