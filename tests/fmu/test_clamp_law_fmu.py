"""The calibrated clamp law (spring = 3) inside the FMU.

1. The C law and its Python mirror give the same parameters over 0.5-12 N m.
2. The paper's rig protocol run through the FMU (base sine up-sweep 110-150 Hz at 1 Hz/s,
   1 g and 2 g, g = 9.8 m/s^2) reproduces Tables 3-5: each row within +-1 Hz and +-1.0
   transmissibility, resonance down and transmissibility up from 1 g to 2 g at every
   torque, and the rise ordered 1 N m >= 5 N m > 10 N m.
"""
import numpy as np
import pytest

from classifier.fmu import ClampPipe
from classifier.physics.clamp_law import clamp_parameters

from ..paper_rows import assert_measured_signs_and_order, assert_rows_within_tolerance, rows_through_fmu

TORQUES = np.round(np.concatenate([np.linspace(0.5, 12.0, 24), [1.0, 5.0, 10.0]]), 6)
NAMES = {"k_eff": "k", "c_eff": "c", "b_eff": "b", "F_c_eff": "F_c", "v_eps_eff": "v_eps", "gap_eff": "clearance"}


@pytest.mark.parametrize("version", [2, 3])
def test_c_law_equals_python_mirror(version):
    with ClampPipe(version) as fmu:
        for torque in TORQUES:
            r = fmu.run({"spring": 3, "torque": float(torque)}, stop_time=1e-3, output_interval=1e-3,
                        outputs=list(NAMES))
            assert r.ok, r.message
            law = clamp_parameters(float(torque))
            for fmu_name, py_name in NAMES.items():
                assert r.values[fmu_name][0] == pytest.approx(float(law[py_name]), rel=1e-12, abs=1e-300), \
                    (torque, fmu_name)


@pytest.fixture(scope="module")
def protocol_rows():
    return rows_through_fmu(lambda torque: {"spring": 3, "torque": torque})


def test_each_row_within_tolerance(protocol_rows):
    assert_rows_within_tolerance(protocol_rows)


def test_shifts_have_the_measured_signs_and_order(protocol_rows):
    assert_measured_signs_and_order(protocol_rows)
