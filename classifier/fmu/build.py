"""Build the FMUs from ``fmu_src/`` with CMake, and find them for the package's own use.

One CMake build makes four FMUs: ClampPipe (the clamp-pipe model, ``fmu_src/ClampPipe/``) and
EngineCasing (the engine-casing vibration source that drives it in co-simulations,
``fmu_src/EngineCasing/``), each as FMI 2.0 and FMI 3.0. They are built into a cache folder
(:func:`classifier.resources.fmu_cache`: ``$CLAMP_FMU_DIR``, else ``build/fmus`` of a writable source
checkout, else ``$CLAMP_CACHE/fmus`` or ``~/.cache/clamp/fmus``) and rebuilt whenever a source file changes
(a hash of everything under ``fmu_src/``, subfolders included, is kept beside them). An installed wheel
carries ``fmu_src/`` (:func:`classifier.resources.fmu_sources`) and builds from it on first use.
"""
from __future__ import annotations

import fcntl
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import fmpy

from ..errors import ClampError, InvalidArgumentError
from ..resources import fmu_cache, fmu_sources

FMI_VERSIONS = (2, 3)
#: The models one build produces; ``fmu_path(model=...)`` takes one of these.
MODELS = ("ClampPipe", "EngineCasing")


class FmuBuildError(ClampError, RuntimeError):
    """The FMU could not be built (no compiler, no CMake, a compile error). The first line of the
    message says what failed; the lines after it hold the compiler's output."""


def source_dir() -> Path:
    """The ``fmu_src/`` folder: the source checkout's, else the copy an installed wheel carries."""
    try:
        return fmu_sources()
    except FileNotFoundError as exc:
        raise FmuBuildError(str(exc)) from None


def _cache_dir() -> Path:
    return fmu_cache()


def _sources_hash() -> str:
    """SHA-256 over every file under ``fmu_src/`` (subfolders too), by relative path and content."""
    root = source_dir()
    h = hashlib.sha256()
    files = (f for f in root.rglob("*") if f.is_file() and "__pycache__" not in f.parts)
    for f in sorted(files, key=lambda f: f.relative_to(root).as_posix()):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(f.read_bytes())
    return h.hexdigest()


def cmake_executable() -> str:
    """The cmake program: on PATH, else the one the ``cmake`` PyPI package ships; FmuBuildError if neither."""
    exe = shutil.which("cmake")
    if exe is None:
        try:
            import cmake  # the PyPI package ships a binary

            exe = str(Path(cmake.CMAKE_BIN_DIR) / "cmake")
        except ImportError as exc:  # pragma: no cover - cmake is a dependency
            raise FmuBuildError("cmake not found: pip install cmake") from exc
    return exe


def fmi_headers() -> Path:
    """The folder of the FMI 2 and 3 C headers (the copy fmpy ships); FmuBuildError if missing."""
    path = Path(fmpy.__file__).parent / "c-code"
    if not (path / "fmi3Functions.h").is_file():
        raise FmuBuildError(f"FMI headers not found in {path}")
    return path


def run_cmake(build_dir: str | os.PathLike, fmu_out: str | os.PathLike, definitions: dict[str, str] | None = None,
              quiet: bool = True, what: str = "FMU build") -> None:
    """Configure ``fmu_src/`` with CMake into ``build_dir`` and build it (2 jobs): the FMUs land in ``fmu_out``.

    definitions : further cache entries, ``-DNAME=VALUE`` (e.g. ``{"CLAMP_DEFAULTS": "K=1.2e5"}``).
    quiet : capture the compiler's output (it goes into the error) rather than show it.
    what : the build's name in the error's first line.

    Raises :class:`FmuBuildError`: first line ``<what> failed: <command> ...``, then the last 4,000
    characters of the compiler's output.
    """
    cmake = cmake_executable()
    configure = [cmake, "-S", str(source_dir()), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                 f"-DFMI_HEADERS_DIR={fmi_headers()}", f"-DCLAMP_FMU_OUT={fmu_out}"]
    configure += [f"-D{name}={value}" for name, value in (definitions or {}).items()]
    configure.append(f"-DPython3_EXECUTABLE={sys.executable}")
    for command in (configure, [cmake, "--build", str(build_dir), "-j", "2"]):
        proc = subprocess.run(command, capture_output=quiet, text=True)
        if proc.returncode != 0:
            detail = (proc.stdout or "") + (proc.stderr or "")
            raise FmuBuildError(f"{what} failed: {' '.join(command[:3])} ...\n{detail[-4000:]}")


def build_fmus(out_dir: str | os.PathLike, build_dir: str | os.PathLike | None = None,
               quiet: bool = True, models: tuple[str, ...] = MODELS) -> dict[int, Path]:
    """Configure and build the FMUs with CMake; leave only the FMU files of ``models`` in ``out_dir``.

    Parameters
    ----------
    out_dir : folder that receives ``<model>-fmi2.fmu`` and ``<model>-fmi3.fmu`` for each model
        (``ClampPipe-fmi2.fmu``, ``ClampPipe-fmi3.fmu``, and by default ``EngineCasing-fmi2.fmu``,
        ``EngineCasing-fmi3.fmu``); nothing else is written there.
    build_dir : CMake build folder, kept for faster rebuilds (default: a temporary folder, removed).
    quiet : hide the compiler's output unless the build fails.
    models : the models to copy into ``out_dir`` (a subset of :data:`MODELS`, ClampPipe always).

    Returns
    -------
    dict mapping FMI major version (2, 3) to the path of the ClampPipe FMU (the EngineCasing
    FMUs lie beside them: :func:`casing_fmu_path`).

    Example
    -------
    >>> build_fmus("out")                                   # doctest: +SKIP
    {2: PosixPath('out/ClampPipe-fmi2.fmu'), 3: PosixPath('out/ClampPipe-fmi3.fmu')}
    """
    unknown = [m for m in models if m not in MODELS]
    if unknown:
        raise InvalidArgumentError(f"models: {', '.join(unknown)} not among {', '.join(MODELS)}")
    models = ("ClampPipe",) + tuple(m for m in models if m != "ClampPipe")
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="clamp-fmu-build-") as tmp:
        build = Path(build_dir).resolve() if build_dir else Path(tmp) / "cmake"
        staging = Path(tmp) / "fmus"
        run_cmake(build, staging, quiet=quiet)
        missing = [f"{m}-fmi{v}.fmu" for m in MODELS for v in FMI_VERSIONS
                   if not (staging / f"{m}-fmi{v}.fmu").is_file()]
        if missing:
            raise FmuBuildError(f"the build did not produce {', '.join(missing)}")
        for m in models:
            for v in FMI_VERSIONS:
                name = f"{m}-fmi{v}.fmu"
                shutil.copyfile(staging / name, out / (name + ".part"))
                (out / (name + ".part")).replace(out / name)
    return {v: out / f"ClampPipe-fmi{v}.fmu" for v in FMI_VERSIONS}


def _say_building(cache: Path) -> float:
    """Tell the user (stderr) why the command waits: the first use builds the FMUs. Returns the start time."""
    print(f"clamp: building the FMUs from their C sources into {cache} (first use, or the sources changed; "
          "about a minute, once) ...", file=sys.stderr, flush=True)
    return time.monotonic()


def fmu_path(fmi_version: int = 2, model: str = "ClampPipe") -> Path:
    """Path of one of the package's own FMUs, built (or rebuilt after a source change) on first use.

    fmi_version : 2 or 3.
    model : ``"ClampPipe"`` (default) or ``"EngineCasing"``.

    Safe to call from several processes at once: a file lock serialises the check and the build.
    """
    if fmi_version not in FMI_VERSIONS:
        raise InvalidArgumentError(f"fmi_version must be 2 or 3, not {fmi_version!r}")
    if model not in MODELS:
        raise InvalidArgumentError(f"model must be one of {', '.join(MODELS)}, not {model!r}")
    cache = _cache_dir()
    cache.mkdir(parents=True, exist_ok=True)
    stamp = cache / "sources.sha256"
    target = cache / f"{model}-fmi{fmi_version}.fmu"
    digest = _sources_hash()
    with open(cache / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not target.is_file() or not stamp.is_file() or stamp.read_text().strip() != digest:
            stamp.unlink(missing_ok=True)
            t0 = _say_building(cache)
            build_fmus(cache, build_dir=cache / ".cmake")
            print(f"clamp: FMUs built in {time.monotonic() - t0:.0f} s", file=sys.stderr, flush=True)
            stamp.write_text(digest + "\n")
    return target


def casing_fmu_path(fmi_version: int = 2) -> Path:
    """Path of the package's EngineCasing FMU (the engine-casing vibration source), built on first use.

    The same cache and rebuild rule as :func:`fmu_path`; ``casing_fmu_path(v)`` is
    ``fmu_path(v, model="EngineCasing")``.

    Example
    -------
    >>> casing_fmu_path(3).name                              # doctest: +SKIP
    'EngineCasing-fmi3.fmu'
    """
    return fmu_path(fmi_version, model="EngineCasing")


def fmu_identity(path: str | os.PathLike) -> dict:
    """What identifies an FMU file: FMI version, GUID / instantiation token, model version, SHA-256."""
    path = Path(path)
    with zipfile.ZipFile(path) as z:
        root = ElementTree.fromstring(z.read("modelDescription.xml"))
    return {
        "fmu_file": path.name,
        "fmi_version": root.get("fmiVersion"),
        "guid": root.get("guid") or root.get("instantiationToken"),
        "model_version": root.get("version"),
        "fmu_sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
    }
