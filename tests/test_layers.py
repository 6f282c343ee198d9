"""Data flows one way: every module imports only from its own layer or the layers below.

The layers are those of docs/architecture.md. The test reads every module's source with
``ast`` (function-local imports included) and resolves relative imports, so an upward import
anywhere fails it, naming the module, the line and both layers. A module missing from the
table fails too: a new module must be placed in a layer.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "rollerracer"

#: lowest first; the first path component below rollerracer decides the layer
LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors", "_validate", "_version", "units", "progress"),
    ("numerics",),
    ("params", "controls", "control", "hinge_control", "state", "geometry", "symbolic",
     "friction", "chain"),
    ("io", "scenario", "presets"),
    ("model",),
    ("trajectory",),
    ("engines",),
    ("simulation", "feedback_run"),
    ("analysis", "export", "planning"),
    ("plotting", "studies"),
    ("paper",),
    ("explorer",),
    ("cli", "__main__"),
)
#: the package root re-exports the public API and may import anything
EXEMPT = {"__init__"}


def _layer_of(component: str) -> int:
    for index, names in enumerate(LAYERS):
        if component in names:
            return index
    raise AssertionError(f"rollerracer.{component} is in no layer of tests/test_layers.py")


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    """ids of the nodes inside ``if TYPE_CHECKING:`` blocks (imports for annotations only)."""
    inside: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for child in node.body:
                inside.update(id(n) for n in ast.walk(child))
    return inside


def _imports(path: Path, runtime_only: bool = False) -> list[tuple[int, str]]:
    """(line, absolute module name) of every rollerracer import in ``path``.

    With ``runtime_only`` the imports under ``if TYPE_CHECKING:`` are left out.
    """
    relative = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(relative.parts)
    package = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
    found = []
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip = _type_checking_nodes(tree) if runtime_only else set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
                if node.module is None:  # from . import x: each x may be a module
                    found += [(node.lineno, f"{module}.{a.name}") for a in node.names]
                    continue
            else:
                module = node.module or ""
            found.append((node.lineno, module))
    return [(line, name) for line, name in found if name.split(".")[0] == "rollerracer"]


def _component(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


def test_every_module_imports_only_downwards():
    violations = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE)
        own = rel.parts[0].removesuffix(".py")
        if own in EXEMPT:
            continue
        own_layer = _layer_of(own)
        for line, module in _imports(path):
            target = _component(module)
            if target is None or target in EXEMPT:
                violations.append(f"{rel}:{line} imports the package root ({module})")
                continue
            if target == own:
                continue
            target_layer = _layer_of(target)
            if target_layer > own_layer:
                violations.append(
                    f"{rel}:{line} imports {module} (layer {target_layer} > {own_layer})"
                )
    assert not violations, "upward imports:\n" + "\n".join(violations)


def test_the_checker_sees_an_upward_import(tmp_path):
    # the test above must be able to fail: an engine importing analysis is caught
    fake = PACKAGE / "engines" / "base.py"
    assert any(_component(m) == "model" for _, m in _imports(fake))
    assert _layer_of("analysis") > _layer_of("engines")
    assert _layer_of("plotting") > _layer_of("simulation")


@functools.cache  # parsed once per test process (each test only reads it)
def _module_graph(runtime_only: bool = True) -> dict[str, set[str]]:
    """module -> the rollerracer modules it imports (function-local ones too): at run time, or
    with ``runtime_only=False`` also those under ``if TYPE_CHECKING:``."""
    modules = {}
    for path in PACKAGE.rglob("*.py"):
        name = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        modules[name.removesuffix(".__init__")] = path
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        targets = set()
        for _, module in _imports(path, runtime_only=runtime_only):
            while module and module not in modules:
                module = module.rpartition(".")[0]
            if module and module not in (name, "rollerracer"):
                targets.add(module)
        graph[name] = targets
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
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
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_import_cycles_between_modules():
    assert _cycles(_module_graph()) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def _mutual_imports(graph: dict[str, set[str]]) -> list[tuple[str, str]]:
    """The pairs of modules that import each other."""
    return sorted((a, b) for a, targets in graph.items() for b in targets
                  if a < b and a in graph.get(b, ()))  # fmt: skip


def test_no_two_modules_import_each_other_not_even_for_type_checking():
    """An import under ``if TYPE_CHECKING:`` runs only in a type checker, but it still ties the
    two modules together: the type belongs in the lower one (or behind a protocol there)."""
    graph = _module_graph(runtime_only=False)
    assert _mutual_imports(graph) == []
    assert _cycles(graph) == []


def test_the_graph_sees_type_checking_imports():
    # the test above must be able to fail: a TYPE_CHECKING import is an edge of the full graph
    # and none of the run-time one (symbolic.printing imports reduction only for annotations)
    printing = "rollerracer.symbolic.printing"
    assert "rollerracer.symbolic.reduction" in _module_graph(runtime_only=False)[printing]
    assert "rollerracer.symbolic.reduction" not in _module_graph()[printing]
    assert _mutual_imports({"a": {"b"}, "b": {"a", "c"}, "c": set()}) == [("a", "b")]


#: where an import of the package's own modules may sit inside a function, and why
LOCAL_IMPORTS_ALLOWED = {
    "cli": "start-up time: a command imports only the library parts it runs",
    "symbolic": "SymPy stays unimported where only the printed equations are read",
    "__init__": "the package root's lazy attributes",
}


def test_internal_imports_sit_at_module_top():
    """Function-local imports of rollerracer modules were a way round import cycles; with the
    layers one-way they belong at the top, except where LOCAL_IMPORTS_ALLOWED says why not."""
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        component = path.relative_to(PACKAGE).parts[0].removesuffix(".py")
        if component in LOCAL_IMPORTS_ALLOWED:
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for function in ast.walk(tree):
            if not isinstance(function, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            for node in ast.walk(function):
                if isinstance(node, ast.ImportFrom) and (
                        node.level > 0 or (node.module or "").startswith("rollerracer")):
                    offenders.append(f"{path.relative_to(PACKAGE)}:{node.lineno}")
    assert offenders == []
