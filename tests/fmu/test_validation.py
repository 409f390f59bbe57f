"""Both FMUs pass two independent checkers: fmpy's validator and fmu-manipulation-toolbox."""
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu


def test_fmpy_validate_finds_nothing(any_fmu):
    _, path = any_fmu
    assert validate_fmu(path) == []


def test_fmutool_check_is_clean(any_fmu, tmp_path):
    _, path = any_fmu
    exe = shutil.which("fmutool") or str(Path(sys.executable).with_name("fmutool"))
    proc = subprocess.run([exe, "-input", path, "-check"], capture_output=True, text=True, cwd=tmp_path,
                          timeout=120)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, text
    assert "seems to be compliant with FMI" in text, text
    assert "No semantic error" in text, text
    levels = [line.split("|")[0].strip() for line in text.splitlines() if "|" in line]
    assert set(levels) <= {"INFO"}, text


def test_fmu_holds_both_interfaces_binary_and_sources(any_fmu):
    version, path = any_fmu
    md = read_model_description(path)
    assert md.coSimulation is not None and md.modelExchange is not None
    assert md.coSimulation.modelIdentifier == "ClampPipe"
    names = zipfile.ZipFile(path).namelist()
    platform = "binaries/linux64/ClampPipe.so" if version == 2 else "binaries/x86_64-linux/ClampPipe.so"
    assert platform in names
    for src in ("sources/model.c", "sources/config.h", f"sources/fmi{version}_layer.c"):
        assert src in names
    if version == 3:
        assert "sources/buildDescription.xml" in names


def test_every_variable_has_unit_and_description(any_fmu):
    _, path = any_fmu
    md = read_model_description(path)
    for v in md.modelVariables:
        assert v.description, v.name
        if v.type in ("Real", "Float64") and v.name not in ("amp_g", "transmissibility"):
            assert v.unit or v.declaredType, f"{v.name} has no unit"
        if v.causality == "parameter" and v.type in ("Real", "Float64"):
            assert v.min is not None and v.max is not None, f"{v.name} has no min/max"


@pytest.mark.parametrize("version", [2, 3])
def test_source_fmu_rebuilds_with_fmpy(version, tmp_path):
    """The sources inside the FMU are enough for fmpy to compile a working binary."""
    import numpy as np
    from fmpy import extract, simulate_fmu
    from fmpy.build import build_platform_binary

    from classifier.fmu import fmu_path

    original = str(fmu_path(version))
    unzipdir = Path(extract(original, unzipdir=tmp_path / "fmu"))
    shutil.rmtree(unzipdir / "binaries")
    (tmp_path / "build").mkdir()
    build_platform_binary(unzipdir, build_dir=tmp_path / "build")
    assert any((unzipdir / "binaries").rglob("ClampPipe.so"))
    kw = dict(stop_time=0.05, output_interval=1e-4, output=["x"])
    rebuilt = simulate_fmu(str(unzipdir), **kw)
    reference = simulate_fmu(original, **kw)
    assert np.max(np.abs(rebuilt["x"] - reference["x"])) <= 1e-12
