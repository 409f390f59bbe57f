"""Build a ClampPipe FMU whose compiled-in defaults are given values.

The package's FMU binary takes its initial parameter values from ``fmu_src/ClampPipe/config.h`` (``DEFAULT_*``), not
from ``modelDescription.xml``: an importer that sets nothing (``fmpy.simulate_fmu(path)``) runs those.
A calibrated FMU whose start values are to be its real defaults is therefore compiled from ``fmu_src/``
with those defaults given to CMake (``-DCLAMP_DEFAULTS=K=1.2e5;...``): the build writes them into a
generated ``model_defaults.h``, which config.h reads before its own ``#ifndef DEFAULT_*`` values (the
sources are not copied or edited). The instantiation token is a hash of the sources and that header,
so it differs from the package FMU's, and the binary and its modelDescription.xml agree on it.

Example
-------
>>> path = build_with_defaults({"K": 1.2e5, "SPRING": "SPRING_CUBIC"}, 2, "/tmp/work")   # doctest: +SKIP
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

# private names of fmu/build.py: fmu/ is to export them as public names (cmake_executable, fmi_headers_dir)
from .build import FmuBuildError, cmake_executable, fmi_headers, source_dir

__all__ = ["build_with_defaults", "CONFIG_DEFAULTS"]

#: config.h macro suffix (DEFAULT_<name>) for each FMU parameter this package sets.
CONFIG_DEFAULTS = {"m": "M", "k": "K", "c": "C", "b": "B", "F_c": "F_C", "v_eps": "V_EPS", "spring": "SPRING",
                   "excitation": "EXCITATION", "amp_g": "AMP_G", "f_start": "F_START", "f_stop": "F_STOP",
                   "sweep_rate": "SWEEP_RATE", "g_n": "G_N"}


def _definitions(defaults: dict) -> str:
    """The CMake list ``NAME=VALUE;...``; every NAME must be a ``DEFAULT_NAME`` of config.h."""
    config = (source_dir() / "ClampPipe" / "config.h").read_text()
    items = []
    for name, value in defaults.items():
        n = len(re.findall(rf"^#ifndef\s+DEFAULT_{re.escape(name)}\s*$", config, re.MULTILINE))
        if n != 1:
            raise ValueError(f"config.h has {n} overridable definitions of DEFAULT_{name}, expected 1")
        text = value if isinstance(value, str) else repr(float(value))
        if not re.fullmatch(r"[A-Za-z0-9_.+-]+", text):
            raise ValueError(f"DEFAULT_{name} = {text!r} is not a number or an enumeration name")
        items.append(f"{name}={text}")
    return ";".join(items)


def build_with_defaults(defaults: dict, fmi_version: int, workdir: str | os.PathLike) -> Path:
    """Compile the ClampPipe FMU with ``DEFAULT_<NAME>`` set to ``defaults[NAME]``; return the FMU's path.

    defaults : config.h suffix -> float (written with full precision) or a C expression string.
    workdir : scratch folder (sources, CMake build and the FMU go under it).
    Raises :class:`classifier.fmu.FmuBuildError` if the build fails.
    """
    work = Path(workdir).resolve()
    out = work / "out"
    cmake = cmake_executable()
    configure = [cmake, "-S", str(source_dir()), "-B", str(work / "build"), "-DCMAKE_BUILD_TYPE=Release",
                 f"-DFMI_HEADERS_DIR={fmi_headers()}", f"-DCLAMP_FMU_OUT={out}",
                 f"-DCLAMP_DEFAULTS={_definitions(defaults)}", f"-DPython3_EXECUTABLE={sys.executable}"]
    for command in (configure, [cmake, "--build", str(work / "build"), "-j", "2"]):
        proc = subprocess.run(command, capture_output=True, text=True)
        if proc.returncode != 0:
            raise FmuBuildError(f"calibrated FMU build failed: {(proc.stdout + proc.stderr)[-2000:]}")
    path = out / f"ClampPipe-fmi{fmi_version}.fmu"
    if not path.is_file():
        raise FmuBuildError(f"the build did not produce {path}")
    return path
