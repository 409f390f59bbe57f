"""The package's layer rule (docs/architecture.md), checked on the source: every import between the
package's parts points down the layers, except the debts listed here, which may only shrink."""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "classifier"

BASE = {"lazy", "errors", "limits", "locks", "severity", "units", "curves", "resources", "paper_data", "__version__"}
#: part -> the parts it may import (besides itself and BASE)
ALLOWED = {
    "physics": set(),
    "features": set(),
    "fmu": set(),
    "rig": {"features", "fmu"},
    "generate": {"physics", "features", "fmu"},
    "identify": {"physics", "features", "fmu", "rig"},
    "model": {"physics", "features", "fmu", "rig", "generate", "identify", "protocol"},
    "protocol": {"generate", "model", "rig"},
    "cosim": {"physics", "fmu"},
    "paper": {"physics"},
    "calibration": {"physics", "fmu"},
    "default_model": {"model", "generate"},
    "predict": {"physics", "features", "fmu", "rig", "generate", "identify", "model", "protocol", "default_model"},
    "predict_baseline": {"physics", "features", "fmu", "rig", "generate", "identify", "model", "protocol",
                         "default_model", "predict"},
}
#: (file, imported part) pairs that break the rule today (issue 15 lists them); fix one, delete its line.
KNOWN_DEBT: set[tuple[str, str]] = set()


def _part(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    return rel.parts[0]


def _imports(path: Path):
    mod = list(path.relative_to(ROOT).with_suffix("").parts)
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level == 0:
                if node.module and node.module.startswith("classifier."):
                    yield node.module.split(".")[1]
                continue
            base = mod[:-1][: len(mod) - node.level] if node.level > 1 else mod[:-1]
            full = base + (node.module.split(".") if node.module else [n.name for n in node.names][:1])
            if full:
                yield full[0]
        elif isinstance(node, ast.Import):
            for n in node.names:
                if n.name.startswith("classifier."):
                    yield n.name.split(".")[1]


def _edges():
    out = set()
    for f in ROOT.rglob("*.py"):
        src = _part(f)
        if src in ("cli", "__init__"):
            continue
        for tgt in _imports(f):
            if tgt != src:
                out.add((f.relative_to(ROOT).as_posix(), src, tgt))
    return out


def test_imports_point_down_the_layers():
    broken = {(f, t) for f, s, t in _edges() if t not in BASE and t not in ALLOWED.get(s, set())}
    new = sorted(broken - KNOWN_DEBT)
    assert not new, f"imports against the layer rule (docs/architecture.md): {new}"
    gone = sorted(KNOWN_DEBT - broken)
    assert not gone, f"fixed debts still listed in KNOWN_DEBT (delete them): {gone}"


def test_nothing_below_the_command_line_imports_it():
    assert not [(f, s) for f, s, t in _edges() if t == "cli"]


def test_every_part_has_a_layer():
    parts = {_part(f) for f in ROOT.rglob("*.py")} - {"cli", "__init__", "shipped", "_bundled"}
    assert parts <= set(ALLOWED) | BASE, sorted(parts - set(ALLOWED) - BASE)


def _absolute_imports(path: Path):
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module
        elif isinstance(node, ast.Import):
            yield from (n.name for n in node.names)


def test_only_the_fmu_part_calls_fmpy():
    """fmpy is the fmu part's business (docs/architecture.md): every other part runs FMUs through it."""
    users = sorted(f.relative_to(ROOT).as_posix() for f in ROOT.rglob("*.py") if _part(f) != "fmu"
                   and any(m.split(".")[0] == "fmpy" for m in _absolute_imports(f)))
    assert not users, f"fmpy imported outside classifier/fmu/: {users}"
    assert any(m.split(".")[0] == "fmpy" for m in _absolute_imports(ROOT / "fmu" / "session.py"))


def _module_name(path: Path) -> str:
    rel = ("classifier",) + path.relative_to(ROOT).with_suffix("").parts
    return ".".join(rel[:-1] if rel[-1] == "__init__" else rel)


def _top_level_graph() -> dict[str, set[str]]:
    """Module -> the package modules it imports when it is imported (module-level imports; a package's
    ``__init__`` counts as a module, ``from . import x`` of a submodule as that submodule)."""
    files = {_module_name(f): f for f in ROOT.rglob("*.py") if "_bundled" not in f.parts}
    graph = {}
    for name, path in files.items():
        here = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
        deps = set()
        for node in ast.parse(path.read_text()).body:
            if isinstance(node, ast.ImportFrom):
                base = here[:len(here) - node.level + 1] if node.level else []
                prefix = ".".join(base + ([node.module] if node.module else []))
                for alias in node.names:
                    sub = f"{prefix}.{alias.name}"
                    deps.add(sub if sub in files else prefix)
            elif isinstance(node, ast.Import):
                deps.update(a.name for a in node.names)
        graph[name] = {d for d in deps if d in files and d != name}
    return graph


def test_no_import_circle():
    """No module imports, at its top, a module that imports it back (directly or through others)."""
    graph = _top_level_graph()
    state: dict[str, int] = {}          # 1 on the current path, 2 done

    def visit(node, path):
        state[node] = 1
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                raise AssertionError("import circle: " + " -> ".join(path[path.index(nxt):] + [nxt]))
            if nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = 2

    for start in sorted(graph):
        if start not in state:
            visit(start, [start])
    assert len(graph) > 100 and graph["classifier.predict"]       # the graph was read
