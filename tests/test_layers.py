"""The package's import graph: no circle, and no layer imports a layer above it.

The layer order is written once, here (``LAYERS``), and drawn in docs/architecture.md.
Every import of our own package counts, at module level or inside a function: an import
hidden in a function is still a dependency.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = "ridecomfort_mj"
ROOT = Path(__file__).resolve().parents[1] / PACKAGE

#: Lowest first. A module belongs to the first entry that equals it or is its package
#: prefix; it may import its own layer and those before it, never one after it.
LAYERS: tuple[tuple[str, ...], ...] = (
    (
        "ridecomfort_mj",
        "ridecomfort_mj.errors",
        "ridecomfort_mj.results",
        "ridecomfort_mj.settings",
        "ridecomfort_mj.progress",
        "ridecomfort_mj.timing",
        "ridecomfort_mj.simcheck",
        "ridecomfort_mj.provenance",
        "ridecomfort_mj.native_build",
    ),
    ("ridecomfort_mj.io",),
    ("ridecomfort_mj.road", "ridecomfort_mj.linearize", "ridecomfort_mj.metrics"),
    ("ridecomfort_mj.passenger",),
    ("ridecomfort_mj.vehicle",),
    ("ridecomfort_mj.scene", "ridecomfort_mj.plausibility", "ridecomfort_mj.parameter_files"),
    ("ridecomfort_mj.control",),
    (
        "ridecomfort_mj.plotting",
        "ridecomfort_mj.render",
        "ridecomfort_mj.report",
        "ridecomfort_mj.output",
    ),
    ("ridecomfort_mj.studies",),
    ("ridecomfort_mj.cli",),
    # thin re-exports of modules that moved (named in README/docs), above everything else
    (
        "ridecomfort_mj.io.params",
        "ridecomfort_mj.parameters",
        "ridecomfort_mj.passenger_model",
        "ridecomfort_mj.plots",
        "ridecomfort_mj.tire",
    ),
)


def module_name(path: Path, root: Path = ROOT) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def own_imports(path: Path, modules: set[str], root: Path = ROOT) -> set[str]:
    """Modules of our package that `path` imports (``from pkg import sub`` resolves to sub)."""
    tree = ast.parse(path.read_text(), str(path))
    me = module_name(path, root)
    is_pkg = path.name == "__init__.py"
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = me.split(".") if is_pkg else me.split(".")[:-1]
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            names = [
                f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names
            ]
        else:
            continue
        for n in names:
            if n == PACKAGE or n.startswith(PACKAGE + "."):
                while n not in modules and "." in n:
                    n = n.rsplit(".", 1)[0]
                if n != me:
                    out.add(n)
    return out


def import_graph(root: Path = ROOT) -> dict[str, set[str]]:
    files = [p for p in root.rglob("*.py") if "__pycache__" not in p.parts]
    modules = {module_name(p, root) for p in files}
    return {module_name(p, root): own_imports(p, modules, root) for p in files}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import circle of `graph` as a closed path [a, b, ..., a], or None."""
    WHITE, GREY, BLACK = 0, 1, 2
    colour = dict.fromkeys(graph, WHITE)
    stack: list[str] = []

    def visit(n):
        colour[n] = GREY
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if colour.get(m, BLACK) == GREY:
                return [*stack[stack.index(m) :], m]
            if colour.get(m) == WHITE:
                found = visit(m)
                if found:
                    return found
        stack.pop()
        colour[n] = BLACK
        return None

    for n in sorted(graph):
        if colour[n] == WHITE:
            found = visit(n)
            if found:
                return found
    return None


def layer_of(module: str) -> int:
    best = None
    for i, layer in enumerate(LAYERS):
        for prefix in layer:
            inside = module == prefix or (prefix != PACKAGE and module.startswith(prefix + "."))
            if inside and (best is None or len(prefix) > best[1]):
                best = (i, len(prefix))
    if best is None:
        raise AssertionError(
            f"module {module} is in no layer: add it to LAYERS and docs/architecture.md"
        )
    return best[0]


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    return [
        f"{a} (layer {layer_of(a)}) imports {b} (layer {layer_of(b)})"
        for a, deps in sorted(graph.items())
        for b in sorted(deps)
        if layer_of(b) > layer_of(a)
    ]


def test_package_has_no_import_circle():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import circle: " + " -> ".join(cycle)


def test_no_layer_imports_a_higher_one():
    assert upward_imports(import_graph()) == []


def test_every_module_is_in_a_layer():
    for m in import_graph():
        layer_of(m)


def test_checks_fail_on_a_synthetic_circle_and_an_upward_import(tmp_path):
    """The two checks above can fail: a deliberate circle and a deliberate upward import."""
    pkg = tmp_path / PACKAGE
    (pkg / "passenger").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "passenger" / "__init__.py").write_text("from ridecomfort_mj.passenger import a\n")
    (pkg / "passenger" / "a.py").write_text("from ridecomfort_mj.passenger import b\n")
    (pkg / "passenger" / "b.py").write_text(
        "def f():\n    from ridecomfort_mj.passenger.a import x\n    from ridecomfort_mj import control\n"
    )
    (pkg / "control.py").write_text("")
    graph = import_graph(pkg)
    assert graph["ridecomfort_mj.passenger.b"] == {
        "ridecomfort_mj.passenger.a",
        "ridecomfort_mj.control",
    }
    cycle = find_cycle(graph)
    assert cycle is not None and cycle[0] == cycle[-1]
    assert set(cycle) == {"ridecomfort_mj.passenger.a", "ridecomfort_mj.passenger.b"}
    assert upward_imports(graph) == [
        f"ridecomfort_mj.passenger.b (layer {layer_of('ridecomfort_mj.passenger')}) imports "
        f"ridecomfort_mj.control (layer {layer_of('ridecomfort_mj.control')})"
    ]
    with pytest.raises(AssertionError, match="in no layer"):
        layer_of("ridecomfort_mj.nowhere")
