"""Write a calibrated ClampPipe FMU: the identified parameters are its start values and its defaults.

What changes against the package's FMU:

* start values: ``spring`` = 1 (cubic + friction), ``m``, ``k``, ``c``, ``b``, ``F_c``, ``v_eps`` identified;
  and a reference experiment, the identified sweep at the highest level (``excitation`` = 4, ``amp_g``,
  ``f_start``, ``f_stop``, ``sweep_rate``, ``g_n``) with a matching ``DefaultExperiment`` (stop time = sweep
  duration, step = the curve's resolution / rate), so a plain ``fmpy.simulate_fmu(path)`` reproduces it;
* the record: the model ``description`` gets a one-line summary, and the full identification (parameters,
  standard errors, goodness, data files, date, versions) goes into ``VendorAnnotations/Tool
  name="clamp-identify"`` (FMI 2) or ``Annotations/Annotation type="clamp-identify"`` (FMI 3).

The ClampPipe binary initialises its parameters from compiled-in defaults, not from the XML. So by default
(``rebuild=True``) the binary is recompiled from ``fmu_src/`` with those defaults set to the same values
(:func:`classifier.fmu.defaults_build.build_with_start_values`, ~2 s; the sources are not copied, CMake gets
the values): XML start values and the binary's initial values then agree, as FMI requires,
and the instantiation token is the new build's own (binary and XML agree on it). With ``rebuild=False`` the
package's binary and token are kept and only the XML changes: the start values are then *declared* only,
and an importer must apply them (``fmpy.simulate_fmu(path, apply_default_start_values=True)``).

Example
-------
>>> path = export_fmu(ident, "clamp-calibrated.fmu", fmi_version=2)       # doctest: +SKIP
>>> fmpy.simulate_fmu(str(path))["transmissibility"].max()                 # doctest: +SKIP
26.0...
"""
from __future__ import annotations

import datetime as _dt
import io
import os
import platform
import tempfile
import zipfile
from importlib import metadata
from pathlib import Path
from xml.etree import ElementTree as ET

from ..fmu_enums import SELECTORS, Excitation, Spring
from ..fmu import fmu_path
from .identification import PARAMETERS, Identification
from ..fmu.defaults_build import build_with_start_values
from ..errors import InvalidArgumentError
from ..fmu.session import FmuFileError

__all__ = ["export_fmu", "read_identification", "TOOL_NAME"]

TOOL_NAME = "clamp-identify"
_RECORDED = PARAMETERS + ("k", "c", "b", "m", "v_eps")


def _versions() -> dict:
    out = {"python": platform.python_version()}
    for dist in ("clamp-classifier", "numpy", "scipy", "fmpy"):
        try:
            out[dist.replace("-", "_")] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist.replace("-", "_")] = "unknown"
    return out


def _g(x: float) -> str:
    return repr(float(x))


def _reference(ident: Identification) -> dict:
    ups = sorted(ident.curves, key=lambda c: (c["level_g"], c["direction"] == "up"))
    return ups[-1]


def _start_values(ident: Identification, ref: dict) -> dict:
    m = ident.model
    f0, f1 = (ref["f_low_hz"], ref["f_high_hz"]) if ref["direction"] == "up" else (ref["f_high_hz"], ref["f_low_hz"])
    return {"spring": str(int(Spring.CUBIC)), "m": _g(m.m), "k": _g(m.k), "c": _g(m.c), "b": _g(m.b), "F_c": _g(m.F_c),
            "v_eps": _g(m.v_eps), "excitation": str(int(Excitation.BASE_SWEEP)), "amp_g": _g(ref["level_g"]), "f_start": _g(f0),
            "f_stop": _g(f1), "sweep_rate": _g(ref["rate_hz_per_s"]), "g_n": _g(ref["g_n"])}


def _record(ident: Identification, ref: dict, date: str, data_files) -> ET.Element:
    rec = ET.Element("Identification", {"date": date, "method": ident.method, "linear": str(ident.linear).lower(),
                                        "model": "m x'' + c v + k x + b x^3 + F_c tanh(v/v_eps) = -m a_base"})
    for name in _RECORDED:
        e = ident.estimates[name]
        ET.SubElement(rec, "Parameter", {"name": name, "value": _g(e.value), "sigma": _g(e.sigma), "unit": e.unit,
                                         "fixed": "true" if name in ("m", "v_eps") else "false"})
    ET.SubElement(rec, "Goodness", {"rms_relative": _g(ident.rms_relative), "r2": _g(ident.r2),
                                    "fmu_rms_relative": _g(ident.fmu_rms_relative),
                                    "eps_max": _g(ident.eps_max), "hb1_valid": str(ident.hb1_valid).lower()})
    ET.SubElement(rec, "ReferenceExperiment", {k: str(v) for k, v in ref.items()})
    data = ET.SubElement(rec, "Data")
    files = list(data_files) or sorted({c["source"] for c in ident.curves if c["source"]})
    for f in files:
        ET.SubElement(data, "File", {"path": str(f)})
    for c in ident.curves:
        ET.SubElement(data, "Curve", {k: str(v) for k, v in c.items()})
    for msg in ident.messages:
        ET.SubElement(rec, "Message").text = msg
    ET.SubElement(rec, "Versions", _versions())
    return rec


def _set_starts(root: ET.Element, fmi_version: int, starts: dict):
    found = set()
    mv = root.find("ModelVariables")
    for var in mv:
        if not isinstance(var.tag, str):  # a comment
            continue
        name = var.get("name")
        if name not in starts:
            continue
        target = var if fmi_version == 3 else next(ch for ch in var if isinstance(ch.tag, str))
        target.set("start", starts[name])
        found.add(name)
    missing = set(starts) - found
    if missing:
        raise FmuFileError(f"the FMU has no variable(s) {sorted(missing)}")


def _insert_record(root: ET.Element, fmi_version: int, rec: ET.Element):
    if fmi_version == 2:
        va = root.find("VendorAnnotations")
        if va is None:
            va = ET.Element("VendorAnnotations")
            root.insert(list(root).index(root.find("ModelVariables")), va)
        for old in [t for t in va.findall("Tool") if t.get("name") == TOOL_NAME]:
            va.remove(old)
        ET.SubElement(va, "Tool", {"name": TOOL_NAME}).append(rec)
    else:
        an = root.find("Annotations")
        if an is None:
            an = ET.SubElement(root, "Annotations")  # last child of fmiModelDescription
        for old in [t for t in an.findall("Annotation") if t.get("type") == TOOL_NAME]:
            an.remove(old)
        ET.SubElement(an, "Annotation", {"type": TOOL_NAME}).append(rec)


def export_fmu(ident: Identification, out: str | os.PathLike, fmi_version: int = 2, data_files=(),
               source: str | os.PathLike | None = None, rebuild: bool = True) -> Path:
    """Write the calibrated FMU to ``out`` and return its path (see module doc).

    Parameters
    ----------
    ident : the identification (:func:`classifier.identify.identification.identify`).
    out : path of the FMU to write (its folder must exist).
    fmi_version : 2 or 3.
    data_files : names of the data files to record (default: the curves' sources).
    source : FMU to copy when ``rebuild`` is False (default: the package's own, :func:`classifier.fmu.fmu_path`).
    rebuild : compile the binary with the identified values as its defaults (see module doc).
    """
    if fmi_version not in (2, 3):
        raise InvalidArgumentError(f"fmi_version must be 2 or 3, not {fmi_version!r}")
    out = Path(out)
    if not out.parent.is_dir():
        raise FileNotFoundError(f"folder {out.parent} does not exist")
    ref = _reference(ident)
    starts = _start_values(ident, ref)
    with tempfile.TemporaryDirectory(prefix="clamp-identify-") as work:
        if rebuild:
            values = {k: float(v) for k, v in starts.items() if k not in SELECTORS}
            values.update(spring=Spring.CUBIC, excitation=Excitation.BASE_SWEEP)
            source = build_with_start_values(values, fmi_version, work)
        elif source is None:
            source = fmu_path(fmi_version)
        _write(ident, out, fmi_version, data_files, source, ref, starts)
    return out


def _write(ident, out: Path, fmi_version, data_files, source, ref, starts):
    with zipfile.ZipFile(source) as zin:
        xml = zin.read("modelDescription.xml")
        root = ET.fromstring(xml, parser=ET.XMLParser(target=ET.TreeBuilder(insert_comments=True)))
        if root.get("fmiVersion", "").split(".")[0] != str(fmi_version):
            raise FmuFileError(f"{source} is FMI {root.get('fmiVersion')}, not {fmi_version}")
        _set_starts(root, fmi_version, starts)
        de = root.find("DefaultExperiment")
        if de is None:
            de = ET.Element("DefaultExperiment")
            root.insert(list(root).index(root.find("ModelVariables")), de)
        duration = (ref["f_high_hz"] - ref["f_low_hz"]) / ref["rate_hz_per_s"]
        de.attrib.update({"startTime": "0", "stopTime": _g(duration),
                          "stepSize": _g(ref["resolution_hz"] / ref["rate_hz_per_s"]), "tolerance": "1e-07"})
        date = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
        e = ident.estimates
        root.set("description", (root.get("description", "") + f" | calibrated by {TOOL_NAME} {date} ({ident.method}):"
                                 f" f_n = {e['f_n'].value:.4f} +- {e['f_n'].sigma:.2g} Hz,"
                                 f" zeta = {e['zeta'].value:.5f} +- {e['zeta'].sigma:.2g},"
                                 f" b = {e['b'].value:.4g} +- {e['b'].sigma:.2g} N/m3,"
                                 f" F_c = {e['F_c'].value:.4g} +- {e['F_c'].sigma:.2g} N, m = {e['m'].value:g} kg"
                                 f"{' (linear)' if ident.linear else ''}"))
        _insert_record(root, fmi_version, _record(ident, ref, date, data_files))
        ET.indent(root.find("VendorAnnotations" if fmi_version == 2 else "Annotations"), space="  ", level=1)
        buf = io.BytesIO()
        ET.ElementTree(root).write(buf, encoding="UTF-8", xml_declaration=True)
        tmp = out.with_name(out.name + ".part")
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
            for item in zin.infolist():
                data = buf.getvalue() if item.filename == "modelDescription.xml" else zin.read(item.filename)
                zout.writestr(item, data)
    tmp.replace(out)


def read_identification(path: str | os.PathLike) -> dict:
    """The clamp-identify record of an exported FMU: {parameter name: (value, sigma)} plus "date", "method".

    >>> read_identification("clamp-calibrated.fmu")["k"]                     # doctest: +SKIP
    (117563.4..., 3.1...)
    """
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    rec = root.find(f"VendorAnnotations/Tool[@name='{TOOL_NAME}']/Identification")
    if rec is None:
        rec = root.find(f"Annotations/Annotation[@type='{TOOL_NAME}']/Identification")
    if rec is None:
        raise FmuFileError(f"{path} has no {TOOL_NAME} record")
    out = {p.get("name"): (float(p.get("value")), float(p.get("sigma"))) for p in rec.findall("Parameter")}
    out.update(date=rec.get("date"), method=rec.get("method"), linear=rec.get("linear") == "true")
    return out
