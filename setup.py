"""Build hook: a wheel carries the FMU sources and the data files the package reads.

``fmu_src/`` (the C sources the FMUs are built from on first use), ``datasets/specs/*.toml``,
``datasets/paper/*.csv`` and ``datasets/rig_samples/`` are copied into ``classifier/_bundled/`` of the
build, so that an installed wheel works outside the checkout (``classifier.resources`` finds them).
An editable install (``pip install -e .``) reads them from the checkout instead. Everything else is in
``pyproject.toml``.
"""
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
BUNDLE = {  # source in the checkout -> glob patterns of files to carry
    "fmu_src": ["**/*"],
    "datasets/specs": ["*.toml", "README.md"],
    "datasets/paper": ["*.csv"],
    "datasets/rig_samples": ["*"],
}


class BuildPyWithBundle(build_py):
    """build_py, then copy :data:`BUNDLE` into ``<build_lib>/classifier/_bundled/``."""

    def run(self):
        editable = getattr(self, "editable_mode", False)
        if not editable:   # a file removed or moved since the last build must not linger in the wheel
            shutil.rmtree(Path(self.build_lib) / "classifier", ignore_errors=True)
        super().run()
        if editable:
            return
        target = Path(self.build_lib) / "classifier" / "_bundled"
        shutil.rmtree(target, ignore_errors=True)
        for folder, patterns in BUNDLE.items():
            src = ROOT / folder
            if not src.is_dir():
                continue
            for pattern in patterns:
                for f in src.glob(pattern):
                    if f.is_file() and "__pycache__" not in f.parts:
                        dest = target / folder / f.relative_to(src)
                        dest.parent.mkdir(parents=True, exist_ok=True)
                        shutil.copy2(f, dest)


setup(cmdclass={"build_py": BuildPyWithBundle})
