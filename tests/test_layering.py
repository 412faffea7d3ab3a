"""The layering of the packages, read from the source (AST), function-level imports included.

The packages form layers, lowest first: ``geometry < polytopes < formulations < proofs <
tripoly``.  A module may import modules of its own layer and of lower layers only; nothing
below ``tripoly`` imports ``tripoly`` (not even lazily, inside a function, or for type
checking).  Within a package the import graph has no cycles (imports under
``if TYPE_CHECKING:`` are not executed and do not count for cycles) except the justified
ones of :data:`CYCLES_ALLOWED` (one: the orbit methods of ``Polytope``).

One exception to the layer order is explicit, with its reason, in :data:`UPWARD`: the
paper's polytopes (:mod:`polytopes.builders`, and the TI Prop. 2 checks of
:mod:`polytopes.compare`) are the LP relaxations of the formulations' linear systems, so
these two modules sit above :mod:`formulations` (which builds on the polytope core:
:class:`~polytopes.polytope.Polytope`, the cuts, the HiGHS helper).  The test also checks
that no module of :mod:`formulations` imports them back, so the exception makes no cycle.
"""

from __future__ import annotations

import ast
import importlib.util
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import networkx as nx
import pytest

LAYERS = ("geometry", "polytopes", "formulations", "proofs", "tripoly")
RANK = {name: k for k, name in enumerate(LAYERS)}

UPWARD: dict[str, str] = {
    "polytopes.builders": "P0, P1', P1, P2 are built from the formulations' linear systems (TI §2)",
    "polytopes.compare": "the TI Prop. 2 checks read the rows of Formulations 0 and 1",
    "polytopes.classify": "the cocircuit facet family is the rows of Formulation 2 (TI §2.3)",
}
"""Modules allowed to import a higher layer (:mod:`formulations` only), and why."""

CYCLES_ALLOWED: dict[frozenset[str], str] = {
    frozenset(
        {
            "polytopes.polytope",
            "polytopes.orbits",
            "polytopes.orbit_cones",
            "polytopes.orbit_facets",
            "polytopes.facet_orbits",
        }
    ): (
        "Polytope.vertex_orbits / facet_orbits are convenience methods that import polytopes.orbits "
        "lazily; orbits (with its parts orbit_cones, the integer plumbing, and orbit_facets, which "
        "calls vertex_orbits lazily) builds on Polytope and its private row helpers; "
        "Polytope.facet_orbits hands down-closed 0/1 point sets to polytopes.facet_orbits (the walk "
        "on the polar about 0), which reuses the orbit plumbing (lazy imports on both sides, so "
        "importing any of these modules alone works)"
    ),
}
"""Import cycles tolerated inside a package, with their justification."""


@dataclass(frozen=True)
class Import:
    source: str
    target: str
    line: int
    type_only: bool


def _package_dir(pkg: str) -> Path:
    """Where ``pkg`` is imported from: the source tree, or an installed (non-editable) copy."""
    spec = importlib.util.find_spec(pkg)
    assert spec is not None and spec.origin is not None, f"{pkg} is not importable"
    return Path(spec.origin).parent


def _modules() -> dict[str, tuple[Path, bool]]:
    out = {}
    for pkg in LAYERS:
        base = _package_dir(pkg).parent
        for f in sorted(_package_dir(pkg).rglob("*.py")):
            parts = list(f.relative_to(base).with_suffix("").parts)
            is_pkg = parts[-1] == "__init__"
            if is_pkg:
                parts = parts[:-1]
            out[".".join(parts)] = (f, is_pkg)
    return out


MODULES = _modules()


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _walk(node: ast.AST, type_only: bool = False) -> Iterator[tuple[ast.AST, bool]]:
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.If) and _is_type_checking(child.test):
            for stmt in child.body:
                yield stmt, True
                yield from _walk(stmt, True)
            for stmt in child.orelse:
                yield stmt, type_only
                yield from _walk(stmt, type_only)
            continue
        yield child, type_only
        yield from _walk(child, type_only)


def _known(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def imports(module: str) -> list[Import]:
    """Every import of ``module`` that names one of our modules (resolved to a module)."""
    path, is_pkg = MODULES[module]
    tree = ast.parse(path.read_text(), str(path))
    out = []
    for node, type_only in _walk(tree):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".") if is_pkg else module.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join([*base, *([node.module] if node.module else [])])
            else:
                mod = node.module or ""
            targets = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in MODULES else mod for a in node.names]
        for t in targets:
            k = _known(t)
            if k is not None and k != module:
                out.append(Import(module, k, node.lineno, type_only))  # type: ignore[attr-defined]
    return out


ALL = [i for m in MODULES for i in imports(m)]


def _layer(module: str) -> str:
    return module.split(".")[0]


def test_the_graph_is_read() -> None:
    # sanity: the scan sees real edges, lazy ones included
    edges = {(i.source, i.target) for i in ALL}
    assert ("polytopes.polytope", "polytopes.constraint") in edges
    assert ("polytopes.edge", "polytopes.cuts") in edges  # a top-level import
    assert ("formulations.solve", "formulations.bottleneck") in edges  # a lazy one
    assert len(MODULES) > 100 and len(ALL) > 300


@pytest.mark.parametrize("layer", LAYERS[:-1])
def test_the_core_never_imports_tripoly(layer: str) -> None:
    bad = [
        f"{i.source}:{i.line} imports {i.target}"
        for i in ALL
        if _layer(i.source) == layer and _layer(i.target) == "tripoly"
    ]
    assert not bad, bad


def test_layer_order() -> None:
    bad = []
    for i in ALL:
        a, b = _layer(i.source), _layer(i.target)
        if RANK[b] <= RANK[a]:
            continue
        if i.source in UPWARD and b == "formulations":
            continue
        bad.append(f"{i.source}:{i.line} imports {i.target} (a higher layer)")
    assert not bad, bad


def test_the_upward_exception_makes_no_cycle() -> None:
    back = [
        f"{i.source}:{i.line} imports {i.target}"
        for i in ALL
        if _layer(i.source) == "formulations" and i.target in UPWARD
    ]
    assert not back, back
    assert all(m in MODULES for m in UPWARD)


def _cycles(graph: nx.DiGraph) -> list[frozenset[str]]:
    return [frozenset(c) for c in nx.strongly_connected_components(graph) if len(c) > 1]


def test_no_import_cycles() -> None:
    g = nx.DiGraph()
    g.add_nodes_from(MODULES)
    g.add_edges_from((i.source, i.target) for i in ALL if not i.type_only)
    found = [c for c in _cycles(g) if c not in CYCLES_ALLOWED]
    assert not found, [sorted(c) for c in found]
    stale = [sorted(c) for c in CYCLES_ALLOWED if c not in _cycles(g)]
    assert not stale, f"allowed cycles that no longer exist: {stale}"


def test_the_cycle_check_can_fail() -> None:
    g = nx.DiGraph([("polytopes.edge", "polytopes.cuts"), ("polytopes.cuts", "polytopes.edge")])
    assert _cycles(g) == [frozenset({"polytopes.edge", "polytopes.cuts"})]
