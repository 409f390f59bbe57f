"""The ClampPipe FMU's variables as its model-description template declares them, without a build.

``fmu_src/ClampPipe/modelDescription_fmi2.xml.in`` (the template CMake fills in) names every variable with
its causality, unit, start value and description; reading it needs only the standard library, so the
command line can list the variables (``clamp simulate --help``) and check names before any FMU is built or
fmpy imported. A built FMU's own list is :attr:`classifier.fmu.ClampPipe.variables`.

Example
-------
>>> "torque" in settable_names() and "transmissibility" in recordable_names()
True
>>> template_variables()["amp_g"]["causality"]
'parameter'
"""
from __future__ import annotations

from functools import lru_cache
from xml.etree import ElementTree

from ..resources import fmu_sources

#: the template of the FMI 2 model description, under ``fmu_src/``
TEMPLATE = ("ClampPipe", "modelDescription_fmi2.xml.in")


@lru_cache(maxsize=1)
def template_variables() -> dict[str, dict]:
    """name -> {causality, unit ("" without one), start (text, or None), description} from the template;
    empty when the sources are not there (an installation without ``fmu_src/``) or cannot be read."""
    try:
        root = ElementTree.parse(fmu_sources().joinpath(*TEMPLATE)).getroot()
    except (OSError, ElementTree.ParseError):
        return {}
    out = {}
    for v in root.iter("ScalarVariable"):
        typ = next(iter(v), None)
        out[v.get("name")] = {"causality": v.get("causality"), "unit": (typ.get("unit") if typ is not None else None)
                              or "", "start": typ.get("start") if typ is not None else None,
                              "description": v.get("description", "")}
    return out


def settable_names() -> list[str]:
    """The variables a run may set: parameters and inputs, in the template's order."""
    return [n for n, v in template_variables().items() if v["causality"] in ("parameter", "input")]


def recordable_names() -> list[str]:
    """The variables a run may record: outputs and calculated parameters, in the template's order."""
    return [n for n, v in template_variables().items() if v["causality"] in ("output", "calculatedParameter")]
