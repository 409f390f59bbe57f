"""The package's imports, read from its source without importing it: one resolver for the layer rule and the
circle tests of ``tests/test_layers.py``.

Every way a module of ``classifier`` reaches another is an edge:

- ``import classifier.a.b`` and ``from classifier.a import b`` (absolute), ``from classifier import model``;
- relative imports, each imported name on its own (``from .. import features, model`` gives two edges);
- ``importlib.import_module("classifier.x")`` and ``import_module(".x", __name__)``, and a module-name string
  that a module calling ``import_module`` holds (``LAWS = {"calibrated": "classifier.physics.clamp_law"}``);
- the lazy exports of a package (``lazy_exports(__name__, {"name": "module"})``, PEP 562).

An edge records whether it runs when the module is imported (``top``: a statement of the module's body, not
inside a function, ``if TYPE_CHECKING`` or ``if __name__ == "__main__"``) or later (inside a function,
lazy, or only when run as a script).
"""
from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

PACKAGE = "classifier"


@dataclass(frozen=True)
class Edge:
    source: str        # importing module, e.g. "classifier.model.baseline"
    target: str        # imported module (or package), e.g. "classifier.model.baseline_file"
    line: int
    top: bool          # runs when the source module is imported


def module_files(root: Path) -> dict[str, Path]:
    """Module name -> file for every module under ``root`` (the package folder); a package is its
    ``__init__``."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        if "_bundled" in path.parts:
            continue
        parts = (root.name,) + path.relative_to(root).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def part_of(module: str) -> str:
    """The part of the package a module belongs to: ``classifier.model.baseline`` -> ``model``,
    ``classifier.severity`` -> ``severity``, ``classifier`` -> ``__init__``."""
    pieces = module.split(".")
    return pieces[1] if len(pieces) > 1 else "__init__"


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _is_main_guard(node: ast.If) -> bool:
    """``if __name__ == "__main__":``, which runs only when the module is run as a script."""
    test = node.test
    return (isinstance(test, ast.Compare) and isinstance(test.left, ast.Name) and test.left.id == "__name__"
            and any(isinstance(c, ast.Constant) and c.value == "__main__" for c in test.comparators))


class _Collector(ast.NodeVisitor):
    def __init__(self, name: str, is_package: bool, files: dict[str, Path]):
        self.name, self.files = name, files
        self.package = name.split(".") if is_package else name.split(".")[:-1]
        self.depth = 0                     # > 0 inside a function or TYPE_CHECKING block
        self.edges: list[Edge] = []
        self.uses_import_module = False
        self.strings: list[tuple[str, int]] = []

    # -- helpers
    def _add(self, target: str, line: int, lazy: bool = False):
        while target and target not in self.files:      # a name inside a module: the module
            target = target.rpartition(".")[0]
        if target and target != self.name and target.split(".")[0] == PACKAGE:
            self.edges.append(Edge(self.name, target, line, top=self.depth == 0 and not lazy))

    def _relative(self, level: int, module: str | None) -> str:
        base = self.package[: len(self.package) - level + 1]
        return ".".join(base + ([module] if module else []))

    # -- scopes that do not run at import time
    def visit_FunctionDef(self, node):
        self.depth += 1
        self.generic_visit(node)
        self.depth -= 1

    visit_AsyncFunctionDef = visit_FunctionDef
    visit_Lambda = visit_FunctionDef

    def visit_If(self, node):
        if _is_type_checking(node) or _is_main_guard(node):
            self.depth += 1
            self.generic_visit(node)
            self.depth -= 1
        else:
            self.generic_visit(node)

    # -- import statements
    def visit_Import(self, node):
        for alias in node.names:
            self._add(alias.name, node.lineno)

    def visit_ImportFrom(self, node):
        prefix = self._relative(node.level, node.module) if node.level else (node.module or "")
        for alias in node.names:
            sub = f"{prefix}.{alias.name}"
            self._add(sub if sub in self.files else prefix, node.lineno)

    # -- dynamic imports
    def visit_Call(self, node):
        func = node.func
        fname = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
        if fname == "import_module":
            self.uses_import_module = True
            if node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
                target = node.args[0].value
                if target.startswith("."):
                    level = len(target) - len(target.lstrip("."))
                    target = self._relative(level, target.lstrip(".") or None)
                self._add(target, node.lineno, lazy=True)
        elif fname == "lazy_exports" and len(node.args) >= 2:
            mapping = node.args[1]
            if isinstance(mapping, ast.Name):
                mapping = self._module_dicts.get(mapping.id)
            if isinstance(mapping, ast.Dict):
                for value in mapping.values:
                    if isinstance(value, ast.Constant) and isinstance(value.value, str):
                        self._add(f"{self._relative(1, None)}.{value.value}", node.lineno, lazy=True)
        self.generic_visit(node)

    def visit_Constant(self, node):
        if isinstance(node.value, str) and node.value.startswith(PACKAGE + "."):
            self.strings.append((node.value, node.lineno))

    def collect(self, tree: ast.Module) -> list[Edge]:
        self._module_dicts = {t.id: stmt.value for stmt in tree.body if isinstance(stmt, ast.Assign)
                              for t in stmt.targets if isinstance(t, ast.Name) and isinstance(stmt.value, ast.Dict)}
        self.visit(tree)
        if self.uses_import_module:        # module names held as strings, imported by name later
            for text, line in self.strings:
                if text in self.files:
                    self._add(text, line, lazy=True)
        return self.edges


def edges_of(root: Path) -> list[Edge]:
    """Every import edge between the modules of the package at ``root``."""
    files = module_files(root)
    out = []
    for name, path in files.items():
        collector = _Collector(name, path.name == "__init__.py", files)
        out.extend(collector.collect(ast.parse(path.read_text(), filename=str(path))))
    return out


def graph(edges: list[Edge], top_only: bool) -> dict[str, set[str]]:
    """Module -> the modules it imports (at import time only, or at any time)."""
    out: dict[str, set[str]] = {}
    for e in edges:
        out.setdefault(e.source, set())
        out.setdefault(e.target, set())
        if e.top or not top_only:
            out[e.source].add(e.target)
    return out


def circles(g: dict[str, set[str]]) -> list[tuple[str, ...]]:
    """The strongly connected groups of more than one module (Tarjan), each sorted: every import circle,
    however many modules it passes through."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []

    def strongconnect(v: str):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(g.get(v, ())):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                found.append(tuple(sorted(group)))

    for v in sorted(g):
        if v not in index:
            strongconnect(v)
    return sorted(found)
