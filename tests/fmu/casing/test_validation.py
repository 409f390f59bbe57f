"""The EngineCasing FMUs pass both checkers, hold what they declare, and rebuild from their sources."""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.build import build_platform_binary
from fmpy.validation import validate_fmu

from classifier.cosim.casing import DEFAULTS, RANGES

from .casing_instance import OUTPUTS, RUN_UP, rel_error

def test_fmpy_validate_finds_nothing(casing):
    assert validate_fmu(casing[1]) == []


def test_fmutool_check_is_clean(casing, tmp_path):
    exe = shutil.which("fmutool") or str(Path(sys.executable).with_name("fmutool"))
    proc = subprocess.run([exe, "-input", casing[1], "-check"], capture_output=True, text=True, cwd=tmp_path,
                          timeout=120)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, text
    assert "seems to be compliant with FMI" in text and "No semantic error" in text, text
    levels = [line.split("|")[0].strip() for line in text.splitlines() if "|" in line]
    assert set(levels) <= {"INFO"}, text


def test_fmu_holds_both_interfaces_binary_sources_and_documented_variables(casing):
    version, path = casing
    md = read_model_description(path)
    assert md.coSimulation.modelIdentifier == md.modelExchange.modelIdentifier == "EngineCasing"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert md.numberOfContinuousStates == 0 and md.numberOfEventIndicators == 0
    names = zipfile.ZipFile(path).namelist()
    assert ("binaries/linux64/EngineCasing.so" if version == 2 else "binaries/x86_64-linux/EngineCasing.so") in names
    for src in ("model.c", "config.h", "instance.c", "state_codec.c", f"fmi{version}_layer.c", "token.h"):
        assert f"sources/{src}" in names
    assert ("sources/buildDescription.xml" in names) == (version == 3)
    variables = {v.name: v for v in md.modelVariables}
    for v in md.modelVariables:
        assert v.description, v.name
        if v.type in ("Real", "Float64"):
            assert v.unit, f"{v.name} has no unit"
        if v.causality == "parameter":
            assert v.variability == "fixed" and v.min is not None and v.max is not None, v.name
            lo, hi = RANGES[v.name]           # the mirror enforces the same ranges ...
            assert (float(v.min), float(v.max)) == (lo, hi), v.name
            assert float(v.start) == DEFAULTS[v.name], v.name   # ... and has the same defaults
    assert set(DEFAULTS) == {v.name for v in md.modelVariables if v.causality == "parameter"}
    assert {v.name for v in md.modelVariables if v.causality == "output"} == set(OUTPUTS)
    assert variables["f_shaft"].unit == "Hz" and variables["f_shaft"].displayUnit == "rpm"
    hz = next(u for u in md.unitDefinitions if u.name == "Hz")
    assert [(d.name, d.factor) for d in hz.displayUnits] == [("rpm", 60.0)]
    if version == 3:
        assert variables["time"].causality == "independent"


def test_source_fmu_rebuilds_with_fmpy(casing, tmp_path):
    """The sources inside the FMU are enough for fmpy to compile a working binary."""
    version, path = casing
    unzipdir = Path(extract(path, unzipdir=tmp_path / "fmu"))
    shutil.rmtree(unzipdir / "binaries")
    (tmp_path / "build").mkdir()
    build_platform_binary(unzipdir, build_dir=tmp_path / "build")
    assert any((unzipdir / "binaries").rglob("EngineCasing.so"))
    kw = dict(stop_time=0.2, output_interval=1e-3, output=OUTPUTS, start_values=RUN_UP)
    rebuilt, reference = simulate_fmu(str(unzipdir), **kw), simulate_fmu(path, **kw)
    for name in OUTPUTS:
        assert rel_error(rebuilt[name], reference[name]) <= 1e-14, name
