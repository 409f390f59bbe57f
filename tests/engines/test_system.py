"""The EngineCasing + ClampPipe system as a system description (classifier/cosim/ssp.py), run by fmpy's
SSP support, Ecos (SSP) and libcosim (OSP system structure), against the project's own master.

All three engines are fixed-step Jacobi masters: the clamp's input over the step from t_i is the
casing's a_casing(t_i), which is CoSimMaster's ``hold="zoh"``. Ecos and libcosim also start from
a_casing(0), so they must be the master's numbers up to the rounding of their clocks (bound 1e-9 of
the peak, as in test_engines.py; measured 8e-13 and 1e-14). fmpy's simulate_ssp starts every
connector at 0, so its first step sees a_base_in = 0 instead of a_casing(0) = 2.65 m/s^2: a velocity
impulse h a0 the clamp answers with a damped free vibration of amplitude h |a0| / w_d (w_d its
damped natural frequency; the linear single-degree-of-freedom closed form). After that step the
inputs are the master's; the difference from the master must stay under that amplitude (10 %
margin for the calibrated law's softening cubic and friction).
"""
import math
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.ssp.ssd import read_ssd

from classifier.cosim.master import CoSimMaster
from classifier.cosim.ssp import (SystemDescriptionError, parameter_set_name, run_ssp_fmpy, write_osp, write_ssp)
from classifier.fmu import fmu_path

from .engines import libcosim_system

H, T = 1e-4, 0.1
TORQUES = (1.0, 5.0)
AGREE = 1e-9


@pytest.fixture(scope="module")
def ssp(tmp_path_factory):
    return write_ssp(tmp_path_factory.mktemp("ssp") / "engine.ssp", torques=TORQUES, step=H, stop=T)


@pytest.fixture(scope="module")
def master():
    """torque -> the project's master, zero-order hold, on the same grid."""
    return {t: CoSimMaster(fmu_path(2), fmu_path(2, model="EngineCasing"), torque=t).run_fixed(T, H, hold="zoh")
            for t in TORQUES}


def rel_max(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


def test_ssp_package_is_schema_valid_and_complete(ssp):
    ssd = read_ssd(str(ssp), validate=True)        # fmpy checks it against the SSP 1.0 schema
    names = set(zipfile.ZipFile(ssp).namelist())
    assert {"SystemStructure.ssd", "resources/ClampPipe.fmu", "resources/EngineCasing.fmu"} <= names
    assert {f"resources/{parameter_set_name(t)}.ssv" for t in TORQUES} <= names
    assert sorted(c.name for c in ssd.system.elements) == ["casing", "clamp"]
    (c,) = ssd.system.connections
    assert (c.startElement, c.startConnector, c.endElement, c.endConnector) == ("casing", "a_casing", "clamp",
                                                                                "a_base_in")


def test_bad_torque_is_refused_with_its_value(tmp_path):
    with pytest.raises(SystemDescriptionError, match="torque = 20 N m is outside"):
        write_ssp(tmp_path / "bad.ssp", torques=(20.0,))
    assert list(tmp_path.iterdir()) == []          # nothing written half


@pytest.mark.parametrize("torque", TORQUES)
def test_ssp_in_fmpy_is_the_master_but_for_its_zero_start(ssp, master, torque):
    m = master[torque]
    r = run_ssp_fmpy(ssp, torque, stop=T, step=H)
    assert len(r["time"]) == len(m.time) - 1 and np.max(np.abs(r["time"] - m.time[1:])) < 1e-13
    # the inputs after the first step are the master's (the casing is a closed form of t)
    assert np.max(np.abs(r["clamp.a_base_in"][:-1] - m.a_base[1:-1])) < 1e-9
    law = simulate_fmu(str(fmu_path(2)), stop_time=1e-3, output_interval=1e-3, output=["k_eff", "c_eff"],
                       start_values=dict(spring=3, excitation=2, torque=torque))
    k, c, mass = law["k_eff"][-1], law["c_eff"][-1], 0.162
    wd = math.sqrt(k / mass) * math.sqrt(1 - c * c / (4 * k * mass))
    bound = H * abs(m.a_base[0]) / wd
    diff = np.max(np.abs(r["clamp.x"] - m.values["x"][1:]))
    assert 0.5 * bound < diff < 1.1 * bound          # the impulse's answer, no more
    assert rel_max(r["clamp.x"], m.values["x"][1:]) < 0.1


@pytest.mark.parametrize("torque", TORQUES)
def test_ssp_in_ecos_is_the_master(ecospy, ssp, master, torque):
    from ecospy import EcosLib, EcosSimulation

    EcosLib.set_log_level("err")
    m = master[torque]
    with EcosSimulation(ssp_path=str(ssp), step_size=H) as sim:
        assert sim.init(parameter_set=parameter_set_name(torque))
        assert sim.get_real("clamp::torque") == torque and sim.get_integer("clamp::spring") == 3
        x = [sim.get_real("clamp::x")]
        for _ in range(len(m.time) - 1):
            sim.step()
            x.append(sim.get_real("clamp::x"))
        assert sim.get_time() == pytest.approx(T)
        sim.terminate()
    assert rel_max(x, m.values["x"]) < AGREE


def test_the_torques_give_different_systems(master):
    """The casing drives the clamp below its resonance (quasi-static), so the torque moves x by only
    ~1 % here, but that is 1e7 times the engines' agreement: a set not applied would show."""
    assert rel_max(master[1.0].values["x"], master[5.0].values["x"]) > 1e-3


@pytest.mark.parametrize("torque", TORQUES)
def test_osp_structure_in_libcosim_is_the_master(libcosimpy, tmp_path, master, torque):
    m = master[torque]
    osp = write_osp(tmp_path / parameter_set_name(torque), torque, step=H)
    r = libcosim_system(osp, [("clamp", "x"), ("casing", "a_casing")], len(m.time) - 1)
    assert r.ok, r.message
    assert np.max(np.abs(r.t - m.time[1:])) < 1e-12
    assert rel_max(r.values["casing.a_casing"], m.a_base[1:]) < AGREE
    assert rel_max(r.values["clamp.x"], m.values["x"][1:]) < AGREE


def test_ssp_in_libcosim_takes_its_first_parameter_set(libcosimpy, ssp, master):
    """libcosim runs the SSP package too; libcosimpy 0.0.6 offers no choice of parameter set and
    libcosim applies the first binding (here torque 1 N m): the master's numbers at 1 N m."""
    m = master[TORQUES[0]]
    r = libcosim_system(ssp, [("clamp", "x"), ("clamp", "torque")], len(m.time) - 1, step=H)
    assert r.ok, r.message
    assert np.all(r.values["clamp.torque"] == TORQUES[0])
    assert rel_max(r.values["clamp.x"], m.values["x"][1:]) < AGREE
