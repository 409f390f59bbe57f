"""No part of the package imports another part's private names (``_name``): what one part uses of another
is that part's public interface."""
import ast
from pathlib import Path

from .import_graph import module_files, part_of

ROOT = Path(__file__).resolve().parents[1] / "classifier"


def _target(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def private_imports(root: Path) -> list[str]:
    """``file: from target import _name`` for each private name one part imports from another."""
    out = []
    for module, path in module_files(root).items():
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.ImportFrom):
                continue
            target = _target(module, path.name == "__init__.py", node)
            if not target.startswith(root.name) or part_of(target) == part_of(module):
                continue
            out += [f"{path.relative_to(root)}: from {target} import {a.name}" for a in node.names
                    if a.name.startswith("_") and not a.name.startswith("__")]
    return out


def test_no_part_imports_anothers_private_names():
    assert private_imports(ROOT) == []


def test_the_check_sees_a_private_import_across_parts(tmp_path):
    root = tmp_path / "classifier"
    for rel, text in {"__init__.py": "", "fmu/__init__.py": "", "fmu/build.py": "def _cmake(): pass\n",
                      "identify/__init__.py": "", "identify/rebuild.py": "from ..fmu.build import _cmake\n",
                      "fmu/other.py": "from .build import _cmake\n"}.items():   # inside one part: allowed
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    assert private_imports(root) == ["identify/rebuild.py: from classifier.fmu.build import _cmake"]
