"""The engine system as a system description: an SSP package and an OSP system structure.

The system is the one :class:`classifier.cosim.master.CoSimMaster` runs: the EngineCasing FMU's
``a_casing`` (m/s^2) drives the ClampPipe FMU's ``a_base_in``; the clamp uses the calibrated law
(``spring = 3``) with the base-acceleration input (``excitation = 2``) at a tightening torque (N m).

* :func:`write_ssp` writes an SSP 1.0 package (``.ssp``, a zip): ``SystemStructure.ssd``, the two
  FMUs under ``resources/`` and one parameter set ``resources/torque_<T>Nm.ssv`` per torque, bound
  to the clamp; the DefaultExperiment carries the OSP fixed-step annotation (base step, s).
  Ecos runs it (``EcosSimulation(ssp_path=..., step_size=h)``, ``init(parameter_set=name)``);
  :func:`run_ssp_fmpy` runs it with fmpy's SSP support.
* :func:`write_osp` writes ``OspSystemStructure.xml`` (OSP libcosim's format) beside copies of the
  two FMUs, with the torque's start values inline.

FMI 2.0 FMUs by default: fmpy's SSP support and libcosim take FMI 2 Co-Simulation only (Ecos takes
either). Names and units: SI, the torque in N m.

Example
-------
>>> from classifier.cosim.ssp import write_ssp, run_ssp_fmpy, parameter_set_name
>>> ssp = write_ssp("engine.ssp", torques=(1.0, 5.0))                         # doctest: +SKIP
>>> r = run_ssp_fmpy(ssp, torque=5.0, stop=0.1, step=1e-4)                   # doctest: +SKIP
>>> r["time"][-1], parameter_set_name(5.0)                                    # doctest: +SKIP
(0.1, 'torque_5Nm')
"""
from __future__ import annotations

import os
import shutil
import tempfile
import zipfile
from pathlib import Path
from typing import Mapping, Sequence
from xml.sax.saxutils import quoteattr

import numpy as np

from ..errors import ClampError
from ..fmu import fmu_path
from ..fmu.ssp_fmpy import simulate_ssp_with_set
from .master import CLAMP_COUPLED

#: the component names in both descriptions, and the connection between them
CLAMP, CASING = "clamp", "casing"
CONNECTION = ((CASING, "a_casing"), (CLAMP, "a_base_in"))
#: clamp outputs declared as (unconnected) connectors, so that an SSP importer can record them
CLAMP_CONNECTORS = ("x", "v", "a_abs", "F_support")
CASING_CONNECTORS = ("a_casing", "theta_shaft", "f_shaft")


class SystemDescriptionError(ClampError):
    """A system description that cannot be written or read: the message names the file or value."""


def parameter_set_name(torque: float) -> str:
    """The parameter-set name (and .ssv stem) of a torque (N m): ``torque_5Nm``, ``torque_2.5Nm``."""
    return f"torque_{float(torque):g}Nm"


def clamp_start_values(torque: float) -> dict:
    """The clamp's start values for the coupled system at ``torque`` (N m)."""
    t = float(torque)
    if not (0.5 <= t <= 12.0):
        raise SystemDescriptionError(f"torque = {torque:g} N m is outside the clamp law's range 0.5-12 N m")
    return {**CLAMP_COUPLED, "torque": t}


def _typed(value) -> tuple[str, str]:
    """SSP / OSP element name and text of a start value: Integer for int, Real otherwise."""
    if isinstance(value, (bool, np.bool_)):
        raise SystemDescriptionError(f"Boolean start value {value!r} is not used by this system")
    if isinstance(value, (int, np.integer)):
        return "Integer", str(int(value))
    return "Real", repr(float(value))


def ssv_text(torque: float, extra: Mapping[str, float] | None = None) -> str:
    """The SSP parameter set (.ssv) of one torque: the clamp's start values, names relative to it."""
    values = {**clamp_start_values(torque), **dict(extra or {})}
    rows = []
    for name, value in values.items():
        kind, text = _typed(value)
        rows.append(f'    <ssv:Parameter name={quoteattr(name)}><ssv:{kind} value="{text}"/></ssv:Parameter>')
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"\n'
            f'                  version="1.0" name="{parameter_set_name(torque)}">\n'
            '  <ssv:Parameters>\n' + "\n".join(rows) + '\n  </ssv:Parameters>\n</ssv:ParameterSet>\n')


def _connectors(names_kinds: Sequence[tuple[str, str]]) -> str:
    return "\n".join(f'          <ssd:Connector name="{n}" kind="{k}"><ssc:Real/></ssd:Connector>'
                     for n, k in names_kinds)


def ssd_text(torques: Sequence[float], step: float, stop: float) -> str:
    """SystemStructure.ssd: the two components, their connection, a binding per torque's .ssv."""
    bindings = "\n".join(f'          <ssd:ParameterBinding source="resources/{parameter_set_name(t)}.ssv"/>'
                         for t in torques)
    casing = _connectors([(n, "output") for n in CASING_CONNECTORS])
    clamp = _connectors([("a_base_in", "input")] + [(n, "output") for n in CLAMP_CONNECTORS])
    (se, sc), (ee, ec) = CONNECTION
    return f'''<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations"
    name="EngineClamp" version="1.0" generationTool="clamp-classifier">
  <ssd:System name="EngineClamp" description="EngineCasing drives ClampPipe: a_casing (m/s2) is the clamp's a_base_in">
    <ssd:Elements>
      <ssd:Component name="{CASING}" source="resources/EngineCasing.fmu" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
{casing}
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="{CLAMP}" source="resources/ClampPipe.fmu" type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
{clamp}
        </ssd:Connectors>
        <ssd:ParameterBindings>
{bindings}
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="{se}" startConnector="{sc}" endElement="{ee}" endConnector="{ec}"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="{float(stop)!r}">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{float(step)!r}"/></osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
'''


def _fmus(clamp_fmu, casing_fmu) -> tuple[Path, Path]:
    clamp = Path(clamp_fmu) if clamp_fmu else fmu_path(2)
    casing = Path(casing_fmu) if casing_fmu else fmu_path(2, model="EngineCasing")
    for p in (clamp, casing):
        if not p.is_file():
            raise SystemDescriptionError(f"{p}: no such FMU")
    return clamp, casing


def write_ssp(path: str | os.PathLike, torques: Sequence[float] = (1.0, 5.0, 10.0), *, step: float = 1e-4,
              stop: float = 1.0, clamp_fmu: str | os.PathLike | None = None,
              casing_fmu: str | os.PathLike | None = None) -> Path:
    """Write the SSP package to ``path`` (written to a temporary name, then renamed: never half).

    torques : one parameter set per torque (N m, 0.5-12).
    step, stop : the default experiment's base step and stop time (s).
    clamp_fmu, casing_fmu : the FMUs to pack (default: the package's own FMI 2.0 builds).
    """
    torques = [float(t) for t in torques]
    if not torques or len(set(map(parameter_set_name, torques))) != len(torques):
        raise SystemDescriptionError(f"torques {torques}: need at least one, each once")
    if not (step > 0 and stop > 0):
        raise SystemDescriptionError(f"step = {step} s and stop = {stop} s must be positive")
    clamp, casing = _fmus(clamp_fmu, casing_fmu)
    texts = {f"resources/{parameter_set_name(t)}.ssv": ssv_text(t) for t in torques}
    texts["SystemStructure.ssd"] = ssd_text(torques, step, stop)
    out = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=out.name + ".", suffix=".part", dir=out.parent if str(out.parent) else ".")
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            for name, text in texts.items():
                z.writestr(name, text)
            z.write(clamp, "resources/ClampPipe.fmu")
            z.write(casing, "resources/EngineCasing.fmu")
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


def osp_text(torque: float, step: float, clamp_source: str = "ClampPipe.fmu",
             casing_source: str = "EngineCasing.fmu") -> str:
    """OspSystemStructure.xml for one torque (N m), base step ``step`` (s)."""
    rows = []
    for name, value in clamp_start_values(torque).items():
        kind, text = _typed(value)
        rows.append(f'        <InitialValue variable="{name}"><{kind} value="{text}"/></InitialValue>')
    (se, sc), (ee, ec) = CONNECTION
    return f'''<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>{float(step)!r}</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="{CASING}" source="{casing_source}"/>
    <Simulator name="{CLAMP}" source="{clamp_source}">
      <InitialValues>
{chr(10).join(rows)}
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
    <VariableConnection>
      <Variable simulator="{se}" name="{sc}"/>
      <Variable simulator="{ee}" name="{ec}"/>
    </VariableConnection>
  </Connections>
</OspSystemStructure>
'''


def write_osp(folder: str | os.PathLike, torque: float, *, step: float = 1e-4,
              clamp_fmu: str | os.PathLike | None = None, casing_fmu: str | os.PathLike | None = None) -> Path:
    """Write ``folder/OspSystemStructure.xml`` for ``torque`` (N m) and copy the two FMI 2.0 FMUs
    beside it; returns the XML's path (what libcosim's ``from_osp_config_file`` takes)."""
    if not step > 0:
        raise SystemDescriptionError(f"step = {step} s must be positive")
    text = osp_text(torque, step)
    clamp, casing = _fmus(clamp_fmu, casing_fmu)
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(clamp, out / "ClampPipe.fmu")
    shutil.copyfile(casing, out / "EngineCasing.fmu")
    xml = out / "OspSystemStructure.xml"
    xml.write_text(text)
    return xml


def run_ssp_fmpy(ssp: str | os.PathLike, torque: float, *, stop: float, step: float) -> dict[str, np.ndarray]:
    """Run the SSP with fmpy's SSP support (fixed step, Jacobi, every connector starting at 0: its
    first step sees no coupling), the torque's parameter set applied to the clamp.

    Returns ``time`` (s, the communication points t_1 ... t_n) and one array per connector, keyed
    ``component.connector`` (``clamp.x`` m, ``casing.a_casing`` m/s^2, ...).
    """
    return simulate_ssp_with_set(ssp, f"resources/{parameter_set_name(torque)}.ssv", CLAMP, stop=stop, step=step)
