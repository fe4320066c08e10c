"""The package's structure, read from its source with ``ast`` (docs/architecture.md).

Layers, lowest first; a module may import its own layer and the layers below it, never
one above::

    base        wbmp.errors, wbmp.paths, wbmp.transforms, wbmp.cache, wbmp.version
    perception  wbmp.perception   (sensors, occupancy, SDF, costmap, map files; no robot model)
    robot       wbmp.robot        (the 9-DoF model; its Kinect uses perception's camera model)
    formats     wbmp.schemas, wbmp.problem, wbmp.solution   (the problem and solution documents)
    planning    wbmp.planning
    run         wbmp.run          (execution with a changing scene: senses, checks, asks planning)
    bench       wbmp.bench, wbmp.batch
    viz         wbmp.viz
    commands    wbmp.commands, wbmp.cli, wbmp (the package root: the one-call ``wbmp.plan``)

Checked on every module, for imports at module level and inside functions alike:

* no import cycle between modules, nor between packages at any depth (``wbmp.planning.seed``
  and ``wbmp.planning.goal`` are packages; so are ``wbmp.planning`` and ``wbmp.run``);
* no import of a higher layer;
* no private name (``_x``) of another module: neither ``from m import _x`` nor ``m._x`` on
  an imported module, nor ``obj._x`` on anything but ``self`` / ``cls``;
* no ``__dict__`` tricks and no ``setattr`` / ``object.__setattr__`` on another object;
* every file under 500 lines;
* imports at module level, except a lazy import whose line says why (``# lazy: ...``).
"""

from __future__ import annotations

import ast
import collections
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "wbmp"

LAYERS = (
    ("base", ("wbmp.errors", "wbmp.paths", "wbmp.transforms", "wbmp.cache", "wbmp.version")),
    ("perception", ("wbmp.perception",)),
    ("robot", ("wbmp.robot",)),
    ("formats", ("wbmp.schemas", "wbmp.problem", "wbmp.solution", "wbmp.plan_bag")),
    ("planning", ("wbmp.planning",)),
    ("run", ("wbmp.run",)),
    ("bench", ("wbmp.bench", "wbmp.batch", "wbmp.judge")),
    ("viz", ("wbmp.viz",)),
    ("commands", ("wbmp.commands", "wbmp.cli", "wbmp.serve", "wbmp.client", "wbmp")),
)

#: modules exempt from some checks while they are being rewritten (none now)
PENDING: dict = {}

MAX_LINES = 500

#: the one helper that sets a frozen dataclass's field, called by the object itself
#: (``setattr_frozen(self, ...)`` in its ``__post_init__``)
SETTERS = {("wbmp.schemas.checks", "obj")}


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PKG.rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


MODULES = _modules()
TREES = {name: ast.parse(path.read_text(), str(path)) for name, path in MODULES.items()}


def _function_nodes(tree) -> set[int]:
    """ids of the import nodes inside a function body."""
    inner = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for sub in ast.walk(node):
                if isinstance(sub, (ast.Import, ast.ImportFrom)):
                    inner.add(id(sub))
    return inner


def _resolve(module: str, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = module.split(".")
    if MODULES[module].name != "__init__.py":
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


Import = collections.namedtuple("Import", "source target names lineno in_function")


def _imports() -> list[Import]:
    out = []
    for mod, tree in TREES.items():
        inner = _function_nodes(tree)
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name == "wbmp" or a.name.startswith("wbmp."):
                        out.append(Import(mod, a.name, (), node.lineno, id(node) in inner))
            elif isinstance(node, ast.ImportFrom):
                target = _resolve(mod, node)
                if not (target == "wbmp" or target.startswith("wbmp.")):
                    continue
                for a in node.names:
                    full = f"{target}.{a.name}"
                    tgt = full if full in MODULES else target
                    out.append(Import(mod, tgt, (a.name,), node.lineno, id(node) in inner))
    return out


IMPORTS = _imports()


#: prefixes that name one module only, not its submodules (the package root holds the
#: top-level API; a module below it must be given a layer of its own)
EXACT = {"wbmp"}


def _layer_of(module: str) -> int | None:
    """Index in LAYERS of the longest prefix that holds ``module``; None when none does."""
    best, rank = -1, None
    for i, (_, prefixes) in enumerate(LAYERS):
        for p in prefixes:
            inside = module == p or (p not in EXACT and module.startswith(p + "."))
            if inside and len(p) > best:
                best, rank = len(p), i
    return rank


def _layer(module: str) -> int:
    rank = _layer_of(module)
    assert rank is not None, f"{module} is in no layer of LAYERS"
    return rank


def _cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one node (Tarjan)."""
    index, low, stack, on, comps, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(sorted(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return comps


def _is_within(a: str, b: str) -> bool:
    return a == b or a.startswith(b + ".") or b.startswith(a + ".")


def test_every_module_is_in_a_layer():
    missing = sorted(m for m in MODULES if _layer_of(m) is None)
    assert not missing, f"modules in no layer of LAYERS: {missing}"
    # the package root's prefix holds the root module only, not what sits below it
    assert _layer_of("wbmp.not_a_module_of_any_layer") is None


def test_no_import_cycle_between_modules():
    edges = collections.defaultdict(set)
    for imp in IMPORTS:
        # a package's __init__ counts as a module: a module importing its own package's
        # __init__ while that re-exports the module is a cycle
        if imp.source != imp.target:
            edges[imp.source].add(imp.target)
    cycles = _cycles(edges)
    assert not cycles, "\n".join(" <-> ".join(c) for c in cycles)


@pytest.mark.parametrize("depth", [2, 3])
def test_no_import_cycle_between_packages(depth):
    """Collapse every module to its package at ``depth`` (``wbmp.planning`` at 2,
    ``wbmp.planning.seed`` at 3): the package graph has no cycle either."""
    edges = collections.defaultdict(set)
    for imp in IMPORTS:
        a = ".".join(imp.source.split(".")[:depth])
        b = ".".join(imp.target.split(".")[:depth])
        if a == "wbmp" or b == "wbmp":  # the root package holds only the top-level API
            continue
        if not _is_within(a, b):
            edges[a].add(b)
    cycles = _cycles(edges)
    assert not cycles, "\n".join(" <-> ".join(c) for c in cycles)


def test_no_upward_import():
    bad = [
        f"{i.source}:{i.lineno} imports {i.target} ({LAYERS[_layer(i.target)][0]} is above "
        f"{LAYERS[_layer(i.source)][0]})"
        for i in IMPORTS
        if i.target != "wbmp" and _layer(i.target) > _layer(i.source)
    ]
    assert not bad, "\n".join(bad)


def test_no_private_name_across_modules():
    bad = []
    for mod, tree in TREES.items():
        imported_modules = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                target = _resolve(mod, node)
                for a in node.names:
                    if a.name.startswith("_") and not a.name.startswith("__"):
                        if target.startswith("wbmp"):
                            bad.append(f"{mod}:{node.lineno} from {target} import {a.name}")
                    if f"{target}.{a.name}" in MODULES:
                        imported_modules.add(a.asname or a.name)
            elif isinstance(node, ast.Import):
                for a in node.names:
                    imported_modules.add((a.asname or a.name).split(".")[0])
        for node in ast.walk(tree):
            if not isinstance(node, ast.Attribute):
                continue
            if not node.attr.startswith("_") or node.attr.startswith("__"):
                continue
            v = node.value
            if isinstance(v, ast.Name) and v.id in ("self", "cls"):
                continue
            if isinstance(v, ast.Name) and v.id in ("os", "sys"):
                continue  # the standard library's own underscore API (os._exit)
            cli = mod.startswith(("wbmp.cli", "wbmp.commands"))
            if isinstance(v, ast.Name) and v.id == "args" and cli:
                continue  # the argparse namespace the CLI itself fills (set_defaults)
            bad.append(f"{mod}:{node.lineno} {ast.unparse(node)}")
    assert not bad, "\n".join(bad)


def test_no_dict_tricks_or_attributes_set_from_outside():
    bad = []
    for mod, tree in TREES.items():
        allowed = PENDING.get(mod, ())
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and node.attr == "__dict__"
                and "dict" not in allowed
            ):
                bad.append(f"{mod}:{node.lineno} {ast.unparse(node)}")
            if isinstance(node, ast.Call):
                f = node.func
                name = ast.unparse(f)
                if name in ("setattr", "object.__setattr__", "setattr_frozen", "_set"):
                    target = ast.unparse(node.args[0]) if node.args else ""
                    if target != "self" and (mod, target) not in SETTERS:
                        bad.append(f"{mod}:{node.lineno} {name}({target}, ...)")
    assert not bad, "\n".join(bad)


def test_files_under_500_lines():
    long = {
        mod: n
        for mod, path in MODULES.items()
        if (n := len(path.read_text().splitlines())) >= MAX_LINES
    }
    assert not long, long


def test_imports_at_module_level_unless_lazy_for_a_reason():
    bad = []
    for mod, tree in TREES.items():
        if "lazy" in PENDING.get(mod, ()):
            continue
        lines = MODULES[mod].read_text().splitlines()
        inner = _function_nodes(tree)
        for node in ast.walk(tree):
            if isinstance(node, (ast.Import, ast.ImportFrom)) and id(node) in inner:
                text = " ".join(lines[node.lineno - 1 : node.end_lineno])
                before = lines[node.lineno - 2] if node.lineno >= 2 else ""
                if "# lazy" not in text and "# lazy" not in before:
                    bad.append(f"{mod}:{node.lineno} {ast.unparse(node)}")
    assert not bad, f"{len(bad)} imports inside functions without a '# lazy: why' comment:\n" + (
        "\n".join(bad)
    )
