"""The package's layers (docs/architecture.md §1): no import circle, no import upwards.

The graph is built from the source with :mod:`ast`, so it holds every import: at module level,
inside functions (the lazy ones), ``from . import x`` resolved against the package. A module
``a`` imports ``b`` when a statement names ``b`` or one of its attributes (``from b import
name``). Importing ``a.b`` also runs ``a/__init__.py``: that is an edge only when a statement
names the package ``a`` itself, which keeps a package's ``__init__`` (a list of re-exports) from
joining every submodule into one circle.

The layers are read from the table of docs/architecture.md §1, bottom first: that table is the
one place they are written down. Every module of ``locoframe/`` is in exactly one layer (its
longest-matching row entry), and a module imports only from its own layer or the ones below.
On top of the order, a few edges are named (:data:`FORBIDDEN`), so that they stay forbidden
whatever the table says: the core imports no experiment, no command, no CLI and no engine.
"""

from __future__ import annotations

import ast
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "locoframe"
ARCHITECTURE = ROOT / "docs" / "architecture.md"

#: Engines the core never imports (docs/architecture.md), nor their plugins: they live in
#: ``plugins/`` and are found through entry points.
ENGINES = frozenset({"mujoco", "pybullet", "pybullet_data", "pybullet_utils", "dartpy", "dart",
                     "locoframe_mujoco", "locoframe_pybullet", "locoframe_dart"})

#: (importing modules, imported modules, why): edges forbidden whatever the layer table says.
#: A pattern ending in ``.`` matches a package and everything in it.
FORBIDDEN = [
    ("locoframe.analysis.", "locoframe.experiments.", "analysis does not import experiments"),
    ("locoframe.execution.store", "locoframe.experiments.",
     "the store does not import experiments"),
    ("locoframe.model.", "locoframe.registry", "a model reader does not ask the registry"),
    ("locoframe.model.", "locoframe.session", "a model reader does not load backends"),
]

#: The layers below experiments and commands: none of them imports an experiment, a command
#: or the CLI (docs/architecture.md §1).
CORE_LAYERS = ("base", "models", "interfaces", "parts", "plugins")

MAX_LINES = 500


@dataclass
class Graph:
    """Modules (dotted names -> file), their imports inside the package and their other imports."""

    files: dict[str, Path]
    edges: dict[str, dict[str, int]] = field(default_factory=dict)  # module -> imported -> line
    outside: dict[str, dict[str, int]] = field(default_factory=dict)  # module -> top name -> line


def module_name(path: Path, root: Path) -> str:
    """``locoframe/a/b.py`` -> ``locoframe.a.b``; ``locoframe/a/__init__.py`` -> ``locoframe.a``."""
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _known(name: str, files: dict[str, Path]) -> str | None:
    """The longest module of the package that ``name`` is, or is inside (an attribute of)."""
    while name and name not in files:
        name = name.rpartition(".")[0]
    return name or None


def _absolute(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    """The absolute module a ``from ... import`` names (relative levels resolved)."""
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def build_graph(root: Path, package: str = PACKAGE) -> Graph:
    """The import graph of ``root/package`` from its source (every import statement)."""
    files = {module_name(p, root): p for p in sorted((root / package).rglob("*.py"))}
    graph = Graph(files)
    for module, path in files.items():
        inside: dict[str, int] = {}
        outside: dict[str, int] = {}
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _absolute(node, module, path.name == "__init__.py")
                targets = [f"{base}.{alias.name}" if f"{base}.{alias.name}" in files else base
                           for alias in node.names]
            else:
                continue
            for target in targets:
                if target == package or target.startswith(package + "."):
                    found = _known(target, files)
                    if found and found != module:
                        inside.setdefault(found, node.lineno)
                else:
                    outside.setdefault(target.split(".")[0], node.lineno)
        graph.edges[module] = inside
        graph.outside[module] = outside
    return graph


def circles(graph: Graph) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    for start in graph.edges:
        if start in index:
            continue
        work = [(start, iter(graph.edges[start]))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(graph.edges[child])))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def read_layers(text: str, package: str = PACKAGE) -> list[tuple[str, list[str]]]:
    """(layer, module patterns) of the §1 table, bottom first. ``x.py`` -> ``locoframe.x``;
    ``x/`` -> ``locoframe.x.`` (the package and everything in it)."""
    section = text.split("## 1. Layers", 1)[1].split("\n## ", 1)[0]
    layers = []
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 2 or cells[0] in ("layer", "") or set(cells[0]) <= set("-: "):
            continue
        patterns = []
        for entry in re.findall(r"`([^`]+)`", cells[1]):
            if entry == "__init__.py":
                patterns.append(package)
                continue
            dotted = f"{package}." + entry.rstrip("/").removesuffix(".py").replace("/", ".")
            patterns.append(dotted + "." if entry.endswith("/") else dotted)
        layers.append((cells[0], patterns))
    return layers


def _matches(module: str, pattern: str) -> bool:
    if pattern == "*":
        return True
    if pattern.endswith("."):
        return module == pattern[:-1] or module.startswith(pattern)
    return module == pattern


def layer_of(module: str, layers: list[tuple[str, list[str]]]) -> int | None:
    """The rank of the layer whose longest pattern matches ``module``."""
    best: tuple[int, int] | None = None
    for rank, (_, patterns) in enumerate(layers):
        for pattern in patterns:
            if _matches(module, pattern) and (best is None or len(pattern) > best[0]):
                best = (len(pattern), rank)
    return None if best is None else best[1]


def violations(graph: Graph, layers: list[tuple[str, list[str]]]) -> list[str]:
    """Every rule broken: modules in no layer, circles, imports upwards, forbidden edges,
    engine imports, modules over :data:`MAX_LINES` lines."""
    names = [name for name, _ in layers]
    core = {names.index(n) for n in CORE_LAYERS if n in names}
    problems = [f"the layer table has no layer {n!r}" for n in CORE_LAYERS if n not in names]
    problems += [f"{m} is in no layer of docs/architecture.md §1" for m in graph.files
                if layer_of(m, layers) is None]
    problems += [f"import circle of {len(c)} modules: {', '.join(c)}" for c in circles(graph)]
    for module, imported in sorted(graph.edges.items()):
        rank = layer_of(module, layers)
        for target, line in sorted(imported.items()):
            where = f"{graph.files[module].name}:{line}: {module} -> {target}"
            other = layer_of(target, layers)
            if rank is not None and other is not None and other > rank:
                problems.append(f"{where}: layer '{names[rank]}' imports '{names[other]}'")
            if rank in core and any(_matches(target, p) for p in (
                    "locoframe.experiments.", "locoframe.commands.", "locoframe.cli")):
                problems.append(f"{where}: the core imports an experiment, a command or the CLI")
            if target == f"{PACKAGE}.cli" and module != f"{PACKAGE}.__main__":
                problems.append(f"{where}: only {PACKAGE}.__main__ imports the CLI dispatcher")
            problems += [f"{where}: {why}" for src, dst, why in FORBIDDEN
                         if _matches(module, src) and _matches(target, dst)]
        problems += [f"{graph.files[module].name}:{line}: {module} imports the engine {name}"
                     for name, line in sorted(graph.outside[module].items()) if name in ENGINES]
    for module, path in graph.files.items():
        lines = len(path.read_text(encoding="utf-8").splitlines())
        if lines > MAX_LINES:
            problems.append(f"{module} has {lines} lines (at most {MAX_LINES})")
    return problems


def _package(tmp_path: Path, files: dict[str, str]) -> Graph:
    for name, text in files.items():
        path = tmp_path / "pkg" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return build_graph(tmp_path, "pkg")


# -- the graph builder finds every kind of import (so the checks below can fail) --------------

def test_function_level_and_relative_imports_make_a_circle(tmp_path: Path) -> None:
    graph = _package(tmp_path, {
        "__init__.py": "",
        "a.py": "from pkg import b\n",
        "b.py": "def f():\n    from . import c\n",
        "c.py": "def g():\n    from .sub.d import x\n",
        "sub/__init__.py": "",
        "sub/d.py": "import pkg.a\nx = 1\n",
        "e.py": "from .a import thing\n",  # an attribute of a: an edge to a, not a circle
    })
    assert graph.edges["pkg.b"] == {"pkg.c": 2}
    assert graph.edges["pkg.c"] == {"pkg.sub.d": 2}
    assert graph.edges["pkg.e"] == {"pkg.a": 1}
    assert circles(graph) == [["pkg.a", "pkg.b", "pkg.c", "pkg.sub.d"]]


def test_upward_and_engine_imports_are_reported(tmp_path: Path) -> None:
    graph = _package(tmp_path, {
        "__init__.py": "", "low.py": "def f():\n    import pkg.high\n    import pybullet\n",
        "high.py": "import pkg.low\n",
    })
    layers = [("base", ["pkg.low"]), ("top", ["pkg.high"])]
    problems = violations(graph, layers)
    assert any("layer 'base' imports 'top'" in p for p in problems), problems
    assert any("imports the engine pybullet" in p for p in problems), problems
    assert any("import circle of 2 modules" in p for p in problems), problems


def test_the_layer_table_is_read_bottom_first() -> None:
    text = ("## 1. Layers\n\n| layer | modules | holds |\n|---|---|---|\n"
            "| base | `errors.py`, `model/` | x |\n| top | `cli.py` | y |\n\n## 2. Next\n")
    assert read_layers(text) == [("base", ["locoframe.errors", "locoframe.model."]),
                                 ("top", ["locoframe.cli"])]


# -- the package itself ----------------------------------------------------------------------

def test_the_table_names_only_modules_that_exist() -> None:
    graph = build_graph(ROOT)
    for name, patterns in read_layers(ARCHITECTURE.read_text(encoding="utf-8")):
        for pattern in patterns:
            assert any(_matches(m, pattern) for m in graph.files), (name, pattern)


def test_the_package_keeps_its_layers() -> None:
    graph = build_graph(ROOT)
    problems = violations(graph, read_layers(ARCHITECTURE.read_text(encoding="utf-8")))
    assert not problems, "\n".join(problems)


if __name__ == "__main__":  # pragma: no cover - a report for docs/architecture.md
    found = build_graph(ROOT)
    print("\n".join(violations(found, read_layers(ARCHITECTURE.read_text(encoding="utf-8")))))
    sys.exit(0)

