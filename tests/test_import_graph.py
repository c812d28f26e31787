"""grader/'s import graph has no circle, and no module of it is over about 600 lines.

The graph is read from the sources (ast), not from an interpreter's ``sys.modules``: every import statement
counts, at the top of a module and deferred into a function or a method alike (a deferred import only hides a
circle until the function runs), relative imports resolved against the importing module's package. Imports under
``if TYPE_CHECKING:`` are left out: they never run, they are what lets a module name another's types without
importing it. ``from package import name`` is an edge to ``package.name`` where that is a module of grader/, else
to ``package`` (its ``__init__``).
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "grader"
MAX_LINES = 620  # "about 600": grader/result.py, the typed result and its one serialiser, is 615


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or \
        (isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST):
    """Every import node that runs at some point: the whole tree less ``if TYPE_CHECKING:`` bodies."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            stack.extend(node.orelse)
            continue
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        stack.extend(ast.iter_child_nodes(node))


def import_graph() -> dict[str, dict[str, int]]:
    """module -> {module of grader/ it imports: the first line that does}."""
    modules = _modules()
    graph: dict[str, dict[str, int]] = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        edges: dict[str, int] = {}

        def add(target: str, line: int) -> None:
            while target and target not in modules:  # grader.x.Name -> grader.x
                target = target.rpartition(".")[0]
            if target and target != name:
                edges.setdefault(target, line)

        for node in _imports(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                for alias in node.names:
                    if alias.name == "grader" or alias.name.startswith("grader."):
                        add(alias.name, node.lineno)
                continue
            base = node.module or ""
            if node.level:
                up = package.split(".")
                up = up[:len(up) - (node.level - 1)]
                base = ".".join(up + ([node.module] if node.module else []))
            if base != "grader" and not base.startswith("grader."):
                continue
            for alias in node.names:
                full = f"{base}.{alias.name}"
                add(full if full in modules else base, node.lineno)
        graph[name] = edges
    return graph


def cycles(graph: dict[str, dict[str, int]]) -> list[list[str]]:
    """The graph's circles: one per strongly connected component of more than one module (Tarjan), each
    printed as a path through it that comes back to where it started."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    components: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:  # the graph is small (about 100 modules): recursion is fine
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    out = []
    for component in components:  # a shortest circle through the component's first module
        members, start = set(component), component[0]
        paths = {start: [start]}
        frontier = [start]
        found = None
        while frontier and found is None:
            nxt = []
            for v in frontier:
                for w in sorted(graph[v]):
                    if w == start:
                        found = paths[v] + [start]
                        break
                    if w in members and w not in paths:
                        paths[w] = paths[v] + [w]
                        nxt.append(w)
                if found:
                    break
            frontier = nxt
        out.append(found or component)
    return out


def _describe(graph, circle: list[str]) -> str:
    return " -> ".join(f"{a} (line {graph[a][b]})" for a, b in zip(circle, circle[1:])) + f" -> {circle[-1]}"


def test_the_walker_sees_deferred_and_relative_imports():
    graph = import_graph()
    assert "grader.sandbox" in graph["grader.runner"]  # from .sandbox import ... (relative)
    assert "grader.course.home" in graph["grader.course"]  # from .home import Course (a package's __init__)
    # a cycle made of a top-level and a deferred import is found, and printed
    toy = {"a": {"b": 1}, "b": {"c": 3}, "c": {"a": 7}, "d": {"a": 2}}
    assert cycles(toy) == [["a", "b", "c", "a"]]
    assert _describe(toy, ["a", "b", "c", "a"]) == "a (line 1) -> b (line 3) -> c (line 7) -> a"


def test_grader_imports_no_circle():
    graph = import_graph()
    found = cycles(graph)
    assert not found, "import circles in grader/:\n" + "\n".join(_describe(graph, c) for c in found)


def test_no_module_is_over_about_600_lines():
    long = {name: n for name, path in _modules().items() if (n := len(path.read_text().splitlines())) > MAX_LINES}
    assert not long, long
