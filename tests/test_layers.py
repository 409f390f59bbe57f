"""The package's layer rule (docs/architecture.md), checked on the source: every import between the
package's parts points down the layers, except the debts listed here, which may only shrink."""
import ast
from pathlib import Path

from .import_graph import circles, edges_of, graph, module_files, part_of

ROOT = Path(__file__).resolve().parents[1] / "classifier"

#: the package root (``classifier/__init__``: its version) belongs to the base too
BASE = {"lazy", "errors", "limits", "locks", "severity", "units", "curves", "protocol", "resources", "paper_data",
        "fmu_enums", "__init__"}
#: part -> the parts it may import (besides itself and BASE)
ALLOWED = {
    "physics": set(),
    "features": set(),
    "fmu": set(),
    "rig": {"features", "fmu"},
    "generate": {"physics", "features", "fmu"},
    "identify": {"physics", "features", "fmu", "rig"},
    "model": {"physics", "features", "fmu", "rig", "generate", "identify", "protocol"},
    "cosim": {"physics", "fmu"},
    "paper": {"physics"},
    "calibration": {"physics", "fmu"},
    "default_model": {"model", "generate"},
    "predict": {"physics", "features", "fmu", "rig", "generate", "identify", "model", "protocol", "default_model"},
    "training_report": {"physics", "features", "fmu", "rig", "generate", "identify", "model", "protocol"},
    "studies": {"physics", "features", "fmu", "rig", "generate", "identify", "model", "protocol"},
    "campaign": {"physics", "features", "fmu", "rig", "generate", "identify", "model", "protocol", "default_model",
                 "predict", "predict_baseline"},
    "predict_baseline": {"physics", "features", "fmu", "rig", "generate", "identify", "model", "protocol",
                         "default_model", "predict"},
    "demo": {"physics", "features", "fmu", "rig", "generate", "identify", "model", "protocol", "default_model",
             "predict", "predict_baseline", "training_report"},
}
#: (file, imported part) pairs that break the rule today (issue 15 lists them); fix one, delete its line.
KNOWN_DEBT: set[tuple[str, str]] = set()


#: circles that pass through an import inside a function or a lazy export (issue 24 item 2 removes them);
#: each entry is the sorted group of modules; may only shrink.
KNOWN_CIRCLES: set[tuple[str, ...]] = set()


def _violations(root: Path) -> set[tuple[str, str]]:
    """(file, imported part) for every import of ``root`` (top level, inside functions, dynamic or lazy)
    that points up the layers or sideways."""
    out = set()
    for e in edges_of(root):
        src, tgt = part_of(e.source), part_of(e.target)
        if src in ("cli", "__init__") or tgt == src or tgt in BASE or tgt in ALLOWED.get(src, set()):
            continue
        out.add((module_files(root)[e.source].relative_to(root).as_posix(), tgt))
    return out


def test_imports_point_down_the_layers():
    broken = _violations(ROOT)
    new = sorted(broken - KNOWN_DEBT)
    assert not new, f"imports against the layer rule (docs/architecture.md): {new}"
    gone = sorted(KNOWN_DEBT - broken)
    assert not gone, f"fixed debts still listed in KNOWN_DEBT (delete them): {gone}"


def test_nothing_below_the_command_line_imports_it():
    assert not [e for e in edges_of(ROOT) if part_of(e.target) == "cli" and part_of(e.source) != "cli"]


def test_every_part_has_a_layer():
    parts = {part_of(m) for m in module_files(ROOT)} - {"cli", "__init__", "shipped"}
    assert parts <= set(ALLOWED) | BASE, sorted(parts - set(ALLOWED) - BASE)


def _module_of(path: Path) -> str:
    return next(m for m, f in module_files(ROOT).items() if f == path)


def _absolute_imports(path: Path):
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module
        elif isinstance(node, ast.Import):
            yield from (n.name for n in node.names)


def test_only_the_fmu_part_calls_fmpy():
    """fmpy is the fmu part's business (docs/architecture.md): every other part runs FMUs through it."""
    users = sorted(f.relative_to(ROOT).as_posix() for f in ROOT.rglob("*.py") if part_of(_module_of(f)) != "fmu"
                   and any(m.split(".")[0] == "fmpy" for m in _absolute_imports(f)))
    assert not users, f"fmpy imported outside classifier/fmu/: {users}"
    assert any(m.split(".")[0] == "fmpy" for m in _absolute_imports(ROOT / "fmu" / "session.py"))


def test_no_import_circle():
    """No module imports, at its top, a module that imports it back, directly or through others."""
    found = circles(graph(edges_of(ROOT), top_only=True))
    assert not found, f"import circles at import time: {found}"
    assert len(module_files(ROOT)) > 100                  # the package was read


def test_no_circle_through_function_level_imports():
    """Nor through an import inside a function or a lazy export (a circle tied by a late import is still a
    circle: the two modules cannot be understood, tested or moved apart)."""
    found = set(circles(graph(edges_of(ROOT), top_only=False)))
    new = sorted(found - KNOWN_CIRCLES)
    assert not new, f"import circles through late imports: {new}"
    gone = sorted(KNOWN_CIRCLES - found)
    assert not gone, f"circles no longer there, still listed in KNOWN_CIRCLES (delete them): {gone}"


# -- the test of the test: a small package with one violation of each kind the reader must see

def _write_package(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "classifier"
    for rel, text in {"__init__.py": "", "physics/__init__.py": "", "fmu/__init__.py": "", "rig/__init__.py": "",
                      "model/__init__.py": "", "features.py": "", **files}.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    return root


import pytest  # noqa: E402  (the injected cases below)


@pytest.mark.parametrize("rel, text", [
    ("physics/law.py", "from classifier import model\n"),                       # package imported by name
    ("rig/read.py", "from .. import features, model\n"),                          # second name of a from-import
    ("fmu/run.py", "import importlib\nM = importlib.import_module('classifier.model')\n"),   # importlib
    ("fmu/lazy_run.py", "def f():\n    from ..model import x\n"),               # inside a function
    ("physics/named.py", "import importlib\nLAWS = {'a': 'classifier.model'}\n"
                         "def law(k):\n    return importlib.import_module(LAWS[k])\n"),  # a name held as text
])
def test_the_reader_sees_each_kind_of_import(tmp_path, rel, text):
    root = _write_package(tmp_path, {rel: text})
    assert _violations(root) == {(rel, "model")}


def test_the_reader_sees_a_clean_package_as_clean(tmp_path):
    root = _write_package(tmp_path, {"rig/read.py": "from .. import features\nfrom ..fmu import x\n"})
    assert _violations(root) == set()


def test_the_circle_tests_see_a_circle_tied_by_a_late_import(tmp_path):
    root = _write_package(tmp_path, {"model/a.py": "from . import b\n",
                                     "model/b.py": "def f():\n    from . import a\n"})
    edges = edges_of(root)
    assert circles(graph(edges, top_only=True)) == []
    assert circles(graph(edges, top_only=False)) == [("classifier.model.a", "classifier.model.b")]


def test_the_circle_tests_see_a_circle_through_a_lazy_export(tmp_path):
    root = _write_package(tmp_path, {
        "model/__init__.py": "from ..lazy import lazy_exports\n"
                             "__getattr__, __dir__ = lazy_exports(__name__, {'thing': 'a'})\n",
        "model/a.py": "from classifier.model import other\n"})
    edges = edges_of(root)
    assert circles(graph(edges, top_only=True)) == []
    assert circles(graph(edges, top_only=False)) == [("classifier.model", "classifier.model.a")]


def test_the_circle_tests_see_a_long_circle_at_import_time(tmp_path):
    root = _write_package(tmp_path, {"model/a.py": "from .b import x\n", "model/b.py": "from .c import y\n",
                                     "model/c.py": "import classifier.model.a\n"})
    assert circles(graph(edges_of(root), top_only=True)) == [
        ("classifier.model.a", "classifier.model.b", "classifier.model.c")]
