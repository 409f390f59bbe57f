"""The calibrated FMU: valid, its defaults are the identified clamp, it reproduces the identified curve."""
import zipfile
from xml.etree import ElementTree as ET

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from classifier.identify import export_fmu, read_identification


@pytest.fixture(scope="module")
def fmu2(nonlinear_ident, tmp_path_factory):
    return export_fmu(nonlinear_ident, tmp_path_factory.mktemp("fmu") / "clamp-cal-fmi2.fmu", 2,
                      data_files=["a.csv", "b.csv"])


def test_valid_and_recorded(fmu2, nonlinear_ident):
    assert validate_fmu(str(fmu2)) == []
    rec = read_identification(fmu2)
    assert rec["method"] == "fmu" and rec["linear"] is False
    for name in ("k", "c", "b", "F_c", "f_n", "zeta"):
        assert rec[name][0] == pytest.approx(nonlinear_ident.estimates[name].value, rel=1e-12)
        assert rec[name][1] == pytest.approx(nonlinear_ident.estimates[name].sigma, rel=1e-12)
    with zipfile.ZipFile(fmu2) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    assert "clamp-identify" in root.get("description")
    files = [f.get("path") for f in root.iter("File") if f.get("path")]
    assert files == ["a.csv", "b.csv"]


def test_start_values_are_the_identified_ones(fmu2, nonlinear_ident):
    md = fmpy.read_model_description(str(fmu2))
    start = {v.name: v.start for v in md.modelVariables}
    m = nonlinear_ident.model
    assert start["spring"] in ("1", 1)
    for name in ("m", "k", "c", "b", "F_c", "v_eps"):
        assert float(start[name]) == pytest.approx(getattr(m, name), rel=1e-15)


def test_default_simulation_reproduces_the_identified_curve(fmu2, nonlinear_curves):
    """No start values given: the FMU's own defaults run the 2 g sweep and match the data to the noise."""
    res = fmpy.simulate_fmu(str(fmu2), output=["f_drive", "transmissibility", "k_eff"])
    assert res["k_eff"][-1] == pytest.approx(read_identification(fmu2)["k"][0], rel=1e-12)
    data = nonlinear_curves[1]
    keep = data.frequency > data.frequency.min() + 0.5
    T = np.interp(data.frequency[keep], res["f_drive"], res["transmissibility"])
    rel = (T - data.transmissibility[keep]) / data.transmissibility[keep]
    assert np.sqrt(np.mean(rel**2)) < 0.0065


def test_fmi3_valid_with_annotation(linear_ident, tmp_path):
    path = export_fmu(linear_ident, tmp_path / "lin3.fmu", 3)
    assert validate_fmu(str(path)) == []
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    assert root.find("Annotations/Annotation[@type='clamp-identify']/Identification") is not None
    assert read_identification(path)["linear"] is True


def test_xml_only_keeps_the_token(linear_ident, tmp_path):
    from classifier.fmu import fmu_identity, fmu_path

    path = export_fmu(linear_ident, tmp_path / "xml-only.fmu", 2, rebuild=False)
    assert validate_fmu(str(path)) == []
    assert fmu_identity(path)["guid"] == fmu_identity(fmu_path(2))["guid"]
