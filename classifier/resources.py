"""Where the package finds its non-Python files, in a source checkout or installed from a wheel.

A source checkout (``pip install -e .``) uses the checkout's ``fmu_src/`` and ``datasets/``. A wheel
carries copies of them under ``classifier/_bundled/`` (put there by ``setup.py`` at build time):
``fmu_src/`` (the C sources; the FMUs are built from them on first use), ``datasets/specs/*.toml``,
``datasets/paper/*.csv`` and ``datasets/rig_samples/`` (the sample rig files).

Files the package writes (the built FMUs, logs, a default model made on first use) go to the user cache
``$CLAMP_CACHE`` (default ``~/.cache/clamp``), except the FMUs of a writable checkout, which go to
``build/fmus/`` beside its sources.

Example
-------
>>> data_file("specs/demo.toml").name
'demo.toml'
>>> (fmu_sources() / "CMakeLists.txt").is_file()
True
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
#: The folder above the package: the repository root when running from a source checkout.
CHECKOUT = PACKAGE.parent
#: What a wheel carries (absent in a checkout that was never built as a wheel).
BUNDLED = PACKAGE / "_bundled"


def in_checkout() -> bool:
    """True when the package runs from a source checkout (``fmu_src/`` and ``pyproject.toml`` beside it)."""
    return (CHECKOUT / "fmu_src" / "CMakeLists.txt").is_file() and (CHECKOUT / "pyproject.toml").is_file()


def fmu_sources() -> Path:
    """The ``fmu_src/`` folder: the checkout's, else the copy a wheel carries. Raises FileNotFoundError."""
    for root in ((CHECKOUT / "fmu_src") if in_checkout() else None, BUNDLED / "fmu_src"):
        if root is not None and (root / "CMakeLists.txt").is_file():
            return root
    raise FileNotFoundError(f"the FMU sources (fmu_src/) are neither in {CHECKOUT} nor in {BUNDLED}: "
                            "reinstall clamp-classifier")


def data_file(relative: str | os.PathLike) -> Path:
    """A file under ``datasets/`` (e.g. ``"specs/demo.toml"``): the checkout's, else the wheel's copy.

    Returns the checkout's path when neither exists, so that an error message names the usual place.
    """
    for root in (CHECKOUT / "datasets", BUNDLED / "datasets"):
        path = root / relative
        if path.exists():
            return path
    return CHECKOUT / "datasets" / relative


def user_cache() -> Path:
    """The user cache folder: ``$CLAMP_CACHE``, else ``~/.cache/clamp`` (not created here)."""
    env = os.environ.get("CLAMP_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "clamp"


def file_sha256(path: str | os.PathLike) -> str:
    """SHA-256 (hex) of a file's bytes, read in 1 MiB blocks: the identity recorded for data, FMU and model
    files."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


#: the model files that ship with the package: the single-session model and the baseline model
SHIPPED_MODEL = PACKAGE / "shipped" / "default.clamp-model"
SHIPPED_BASELINE = PACKAGE / "shipped" / "baseline.clamp-baseline"


def installed_model() -> Path:
    """The default model file as installed: the shipped one, else the one cached by ``clamp predict
    --build-model`` in the user cache (which may not exist; nothing is built here)."""
    return SHIPPED_MODEL if SHIPPED_MODEL.is_file() else user_cache() / "default.clamp-model"


def fmu_cache() -> Path:
    """Where the package's own FMUs are built: ``$CLAMP_FMU_DIR``; else ``build/fmus`` of a writable
    checkout; else ``<user cache>/fmus``."""
    env = os.environ.get("CLAMP_FMU_DIR")
    if env:
        return Path(env)
    if in_checkout() and os.access(CHECKOUT, os.W_OK):
        return CHECKOUT / "build" / "fmus"
    return user_cache() / "fmus"
