"""Every continuous state has a nominal, in the model description and from the FMU, of the size
the state has (the receptance at Table 2's harmonic force), so that importers' absolute
tolerances (nominal x relative tolerance) fit a signal of some 1e-4 m."""
import ctypes
import math
import zipfile
from xml.etree import ElementTree

import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model
from fmpy import extract

from classifier.fmu import fmu_path

STATES = ["x", "v", "q_x_c", "q_x_s", "q_a_c", "q_a_s", "q_F_c", "q_F_s"]


def declared(version):
    with zipfile.ZipFile(fmu_path(version)) as z:
        root = ElementTree.fromstring(z.read("modelDescription.xml"))
    out = {}
    if version == 2:
        for sv in root.iter("ScalarVariable"):
            real = sv.find("Real")
            if sv.get("name") in STATES:
                out[sv.get("name")] = real.get("nominal")
    else:
        for v in root.find("ModelVariables"):
            if v.get("name") in STATES:
                out[v.get("name")] = v.get("nominal")
    return out


@pytest.mark.parametrize("version", [2, 3])
def test_states_declare_nominals_the_fmu_reports(version, tmp_path):
    nominal = declared(version)
    assert set(nominal) == set(STATES) and all(nominal[s] is not None for s in STATES), nominal
    md = read_model_description(str(fmu_path(version)))
    unzip = extract(str(fmu_path(version)), unzipdir=str(tmp_path))
    cls = FMU2Model if version == 2 else FMU3Model
    fmu = cls(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.modelExchange.modelIdentifier,
              instanceName="n")
    fmu.instantiate()
    got = (ctypes.c_double * len(STATES))()
    fmu.getNominalsOfContinuousStates(got, len(STATES))
    fmu.freeInstance()
    order = [u.variable.derivative.name for u in md.derivatives]   # the states, in the FMU's order
    assert [float(nominal[name]) for name in order] == list(got)


def test_nominal_of_x_has_the_size_of_the_response():
    m, k, c, F0, w = 0.162, 1.129e5, 9.996, 6.378, 2 * math.pi * 136.0
    x_amp = F0 / abs(k - m * w * w + 1j * c * w)          # steady-state amplitude, closed form
    v_amp = w * x_amp
    nominal = {name: float(value) for name, value in declared(2).items()}
    assert 0.1 <= nominal["x"] / x_amp <= 10
    assert 0.1 <= nominal["v"] / v_amp <= 10
    assert 0.1 <= nominal["q_x_c"] / (math.pi * x_amp) <= 10   # Q = pi x_amp over a period
