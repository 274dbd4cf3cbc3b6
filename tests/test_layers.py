"""The layer rule of ``docs/conventions.rst``, checked on the source (AST, no import).

Every module of ``src/floquet_breathers`` belongs to a layer (its first package below
``floquet_breathers``), and a module imports only from its own layer or from layers
below it, in this order (lowest first):

* the leaves ``_version`` and ``_repr`` (they import nothing of the package);
* ``io`` - result files, locks, atomic writes: a base utility with no physics; it imports
  nothing of the package but the leaf ``_version``, and every numerical layer writes its
  results with it, so it sits below ``model``;
* ``model``, ``integrators``, ``orbits``, ``stability``, ``continuation``, ``spectral``,
  ``thermal``, ``sweeps`` (the numerical library, DESIGN.md's order);
* ``plotting`` (matplotlib only there, no numerical layer imports it);
* ``figures`` / ``paper`` (the paper application);
* ``cli``;
* the package root ``floquet_breathers/__init__.py``, the facade that re-exports the
  entry points of every layer: no module of the package imports it.

Every import counts: at module level, inside functions and under ``TYPE_CHECKING``.  A
module-level circle between modules (``a`` imports ``b`` and ``b`` imports ``a``, directly
or through others, within one layer too) fails as well.  A late-bound call into a higher
layer (``importlib.import_module`` with a literal module name) is allowed only for the
named, documented conveniences of :data:`LATE_BOUND`.

Until the paper application moves out of ``figures/`` the circle between its
``claims``, ``report`` and ``reproduce`` is allowed explicitly (:data:`ALLOWED_EDGES`);
nothing else is.
"""

from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import pytest

PACKAGE = "floquet_breathers"
SOURCE = Path(__file__).resolve().parents[1] / "src" / PACKAGE

#: Layers from the lowest; one entry is one rank (names sharing a rank may import each
#: other).  The package root is above all of them (:data:`ROOT_RANK`).
LAYERS: tuple[tuple[str, ...], ...] = (
    ("_version", "_repr", "progress"),
    ("io",),
    ("model",),
    ("integrators",),
    ("orbits",),
    ("stability",),
    ("continuation",),
    ("spectral",),
    ("thermal",),
    ("sweeps",),
    ("plotting",),
    ("paper",),
    ("cli",),
)
ROOT_RANK = len(LAYERS)
RANK = {name: rank for rank, names in enumerate(LAYERS) for name in names}

#: Import edges allowed although they close a circle: none (the paper application's
#: claims / report / reproduce circle went with its move to ``paper/``).
ALLOWED_EDGES: frozenset[tuple[str, str]] = frozenset()

#: (module, target) of the only late-bound calls into a higher layer: the kept
#: convenience ``Breather.spectrum()`` (the spectrum belongs to the stability layer;
#: new code calls ``floquet_spectrum(breather)``).
LATE_BOUND: frozenset[tuple[str, str]] = frozenset({
    ("floquet_breathers.orbits.breather", "floquet_breathers.stability.floquet"),
})


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SOURCE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES: dict[str, Path] = {_module_name(p): p for p in sorted(SOURCE.rglob("*.py"))}


def _target(module: str) -> str:
    """The module of the package a dotted name resolves to (its longest known prefix)."""
    parts = module.split(".")
    while parts and ".".join(parts) not in MODULES:
        parts.pop()
    return ".".join(parts)


def imports_of(module: str) -> list[tuple[str, int]]:
    """(imported module of the package, line) for every import statement of ``module``."""
    path = MODULES[module]
    return imports_in(path.read_text(encoding="utf-8"), module, path.name == "__init__.py")


def imports_in(text: str, module: str, is_package: bool) -> list[tuple[str, int]]:
    """The imports of the package in the source ``text`` of ``module``, wherever they stand;
    ``from a import b`` names the submodule ``a.b`` when it is one."""
    tree = ast.parse(text)
    package = module.split(".") if is_package else module.split(".")[:-1]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(_target(a.name), node.lineno) for a in node.names
                      if a.name.split(".")[0] == PACKAGE]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            if source.split(".")[0] != PACKAGE:
                continue
            found += [(_target(f"{source}.{a.name}"), node.lineno) for a in node.names]
    return found


def late_bound_of(module: str) -> list[tuple[str, int]]:
    """(module, line) of every ``importlib.import_module("floquet_breathers....")`` with
    a literal name (a computed name, as in the package root's lazy exports, is not seen)."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute | ast.Name)
                and getattr(node.func, "attr", getattr(node.func, "id", "")) == "import_module"
                and node.args and isinstance(node.args[0], ast.Constant)
                and str(node.args[0].value).startswith(PACKAGE + ".")):
            found.append((_target(node.args[0].value), node.lineno))
    return found


def rank_of(module: str) -> int:
    """The layer rank of a module (the package root above every layer)."""
    if module == PACKAGE:
        return ROOT_RANK
    layer = module.split(".")[1]
    if layer not in RANK:
        raise AssertionError(f"{module}: layer {layer!r} is in no rank of LAYERS; place it "
                             "there and in docs/conventions.rst")
    return RANK[layer]


def import_graph() -> dict[str, set[str]]:
    """Module -> modules of the package it imports (self-imports left out)."""
    graph: dict[str, set[str]] = defaultdict(set)
    for module in MODULES:
        for target, _ in imports_of(module):
            if target != module:
                graph[module].add(target)
    return graph


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.get(start, ()))))]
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
                    work.append((child, iter(sorted(graph.get(child, ())))))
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


def test_the_source_tree_is_found():
    # a moved or renamed tree must not make every other check pass vacuously
    assert f"{PACKAGE}.model.params" in MODULES
    assert len(MODULES) > 50
    assert imports_of(f"{PACKAGE}.orbits.breather")


def test_no_import_from_a_higher_layer():
    upward = [f"{module}:{line} imports {target}"
              for module in MODULES for target, line in imports_of(module)
              if rank_of(target) > rank_of(module)]
    assert upward == [], "imports from a higher layer:\n" + "\n".join(upward)


def test_no_late_bound_call_into_a_higher_layer_but_the_documented_ones():
    calls = [(module, target, line) for module in MODULES
             for target, line in late_bound_of(module) if rank_of(target) > rank_of(module)]
    unlisted = [f"{m}:{line} -> {t}" for m, t, line in calls if (m, t) not in LATE_BOUND]
    assert unlisted == [], "late-bound upward calls:\n" + "\n".join(unlisted)


def test_the_allow_list_is_for_the_paper_application_only():
    outside = [edge for edge in ALLOWED_EDGES
               if not all(m.startswith(f"{PACKAGE}.figures.") for m in edge)]
    assert outside == []


def test_no_import_circle():
    graph = import_graph()
    for module, target in ALLOWED_EDGES:
        graph.get(module, set()).discard(target)
    found = circles(graph)
    described = ["\n".join(f"  {a} -> {b}" for a in c for b in sorted(graph[a]) if b in c)
                 for c in found]
    assert found == [], "import circles:\n" + "\n\n".join(described)


@pytest.mark.parametrize("graph, expected", [
    ({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}, [["a", "b", "c"]]),
    ({"a": {"b"}, "b": set(), "c": {"b"}}, []),
    ({"a": {"b"}, "b": {"a"}, "c": {"d"}, "d": {"c", "a"}}, [["a", "b"], ["c", "d"]]),
])
def test_the_circle_finder_finds_circles(graph, expected):
    assert sorted(circles(graph)) == expected


def test_imports_are_seen_everywhere_in_a_module():
    # function-level, TYPE_CHECKING and relative imports all count
    text = ("from typing import TYPE_CHECKING\n"
            "if TYPE_CHECKING:\n    from floquet_breathers.cli import main\n"
            "def f():\n    from ..stability import floquet\n    import floquet_breathers.io\n"
            "from . import params\n")
    seen = {target for target, _ in imports_in(text, f"{PACKAGE}.model.probe", False)}
    assert seen == {f"{PACKAGE}.cli.main", f"{PACKAGE}.stability.floquet", f"{PACKAGE}.io",
                    f"{PACKAGE}.model.params"}
