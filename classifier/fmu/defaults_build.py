"""Build a ClampPipe FMU whose compiled-in defaults are given values.

The package's FMU binary takes its initial parameter values from ``fmu_src/ClampPipe/config.h`` (``DEFAULT_*``), not
from ``modelDescription.xml``: an importer that sets nothing (``fmpy.simulate_fmu(path)``) runs those.
A calibrated FMU whose start values are to be its real defaults is therefore compiled from ``fmu_src/``
with those defaults given to CMake (``-DCLAMP_DEFAULTS=K=1.2e5;...``): the build writes them into a
generated ``model_defaults.h`` in its build folder, which config.h reads before its own ``#ifndef DEFAULT_*``
values (the sources are neither copied nor edited). The instantiation token is a hash of the sources and that
header, so it differs from the package FMU's, and the binary and its modelDescription.xml agree on it.

Example
-------
>>> sorted(overridable_defaults())[:3]
['AMP_G', 'B', 'C']
>>> path = build_with_start_values({"k": 1.2e5, "spring": Spring.CUBIC}, 2, "/tmp/work")   # doctest: +SKIP
"""
from __future__ import annotations

import os
import re
from enum import IntEnum
from pathlib import Path

from ..errors import InvalidArgumentError
from ..fmu_enums import Spring  # noqa: F401  (the example)
from .build import FMI_VERSIONS, FmuBuildError, run_cmake, source_dir

__all__ = ["build_with_defaults", "build_with_start_values", "overridable_defaults", "CONFIG_DEFAULTS"]

#: config.h macro suffix (DEFAULT_<name>) for each FMU parameter this package sets.
CONFIG_DEFAULTS = {"m": "M", "k": "K", "c": "C", "b": "B", "F_c": "F_C", "v_eps": "V_EPS", "spring": "SPRING",
                   "excitation": "EXCITATION", "amp_g": "AMP_G", "f_start": "F_START", "f_stop": "F_STOP",
                   "sweep_rate": "SWEEP_RATE", "g_n": "G_N"}


def overridable_defaults() -> dict[str, int]:
    """config.h's ``DEFAULT_<NAME>`` a build may set: NAME -> how many ``#ifndef DEFAULT_<NAME>`` guards it
    has (1 for each a build can override)."""
    config = (source_dir() / "ClampPipe" / "config.h").read_text()
    counts: dict[str, int] = {}
    for name in re.findall(r"^#ifndef\s+DEFAULT_(\w+)\s*$", config, re.MULTILINE):
        counts[name] = counts.get(name, 0) + 1
    return counts


def _definitions(defaults: dict) -> str:
    """The CMake list ``NAME=VALUE;...``; every NAME must be a ``DEFAULT_NAME`` of config.h."""
    guards = overridable_defaults()
    items = []
    for name, value in defaults.items():
        n = guards.get(name, 0)
        if n != 1:
            raise InvalidArgumentError(f"defaults: config.h has {n} overridable definitions of DEFAULT_{name}, "
                                       "expected 1")
        text = value if isinstance(value, str) else repr(float(value))
        if not re.fullmatch(r"[A-Za-z0-9_.+-]+", text):
            raise InvalidArgumentError(f"defaults: DEFAULT_{name} = {text!r} is not a number or an enumeration name")
        items.append(f"{name}={text}")
    return ";".join(items)


def build_with_defaults(defaults: dict, fmi_version: int, workdir: str | os.PathLike) -> Path:
    """Compile the ClampPipe FMU with ``DEFAULT_<NAME>`` set to ``defaults[NAME]``; return the FMU's path.

    defaults : config.h suffix -> float (written with full precision) or a C enumeration name
        (``"SPRING_CUBIC"``).
    fmi_version : 2 or 3.
    workdir : scratch folder (the CMake build and the FMUs go under it).
    Raises :class:`classifier.errors.InvalidArgumentError` for a name config.h does not let a build set or a
    value that is neither a number nor a name, :class:`classifier.fmu.FmuBuildError` if the build fails.
    """
    if fmi_version not in FMI_VERSIONS:
        raise InvalidArgumentError(f"fmi_version must be 2 or 3, not {fmi_version!r}")
    work = Path(workdir).resolve()
    out = work / "out"
    run_cmake(work / "build", out, {"CLAMP_DEFAULTS": _definitions(defaults)}, what="calibrated FMU build")
    path = out / f"ClampPipe-fmi{fmi_version}.fmu"
    if not path.is_file():
        raise FmuBuildError(f"the build did not produce {path}")
    return path


def build_with_start_values(values: dict, fmi_version: int, workdir: str | os.PathLike) -> Path:
    """:func:`build_with_defaults` by FMU variable name: ``values`` maps a variable of :data:`CONFIG_DEFAULTS`
    to a number (SI units, as the variable) or, for a selector, its :mod:`classifier.fmu_enums` member
    (``Spring.CUBIC`` is config.h's ``SPRING_CUBIC``)."""
    unknown = [name for name in values if name not in CONFIG_DEFAULTS]
    if unknown:
        raise InvalidArgumentError(f"values: {', '.join(unknown)} not among the defaults a build sets "
                                   f"({', '.join(CONFIG_DEFAULTS)})")
    defaults = {}
    for name, value in values.items():
        suffix = CONFIG_DEFAULTS[name]
        defaults[suffix] = f"{suffix}_{value.name}" if isinstance(value, IntEnum) else float(value)
    return build_with_defaults(defaults, fmi_version, workdir)
