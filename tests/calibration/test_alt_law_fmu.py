"""The alternative clamp law through the ClampPipe FMU on the paper's rig protocol, as the generator runs
every assembly: spring 1 (cubic) with the law's explicit m, k, c, b, F_c, v_eps; base sine up-sweep
110-150 Hz at 1 Hz/s, 1 g and 2 g, g = 9.8 m/s^2. Reference: the paper's Tables 3-5
(datasets/paper/rig_tables_3_5.csv): each row within +-1 Hz and +-1.0 transmissibility, resonance down and
transmissibility up from 1 g to 2 g at every torque, the rise ordered 1 N m >= 5 N m > 10 N m."""
import numpy as np
import pytest

from classifier.physics import clamp_law as default_law
from classifier.physics import clamp_law_alt as alt_law
from classifier.calibration import alt_law as AF

from ..paper_rows import assert_measured_signs_and_order, assert_rows_within_tolerance, rows_through_fmu


@pytest.fixture(scope="module")
def protocol_rows():
    def clamp_for(torque):
        p = alt_law.clamp_parameters(torque)
        return {"spring": 1, **{n: float(p[n]) for n in ("m", "k", "c", "b", "F_c", "v_eps")}}

    return rows_through_fmu(clamp_for)


def test_each_row_within_tolerance(protocol_rows):
    assert_rows_within_tolerance(protocol_rows)


def test_shifts_have_the_measured_signs_and_order(protocol_rows):
    assert_measured_signs_and_order(protocol_rows)


def test_friction_heavier_rise_than_the_default_law_at_1_nm(protocol_rows):
    """The documented split: at 1 N m the rise from 1 g to 2 g is at least 1.5x the default law's."""
    (_, T1), _ = protocol_rows[(1, 1)]
    (_, T2), _ = protocol_rows[(1, 2)]
    default = AF.fmu_rows(default_law.clamp_parameters)
    assert T2 - T1 > 1.5 * (default[1, 1] - default[0, 1])


def test_fmu_sweep_lags_the_hb1_steady_state(protocol_rows):
    """Two independent computations of the same rows: the swept FMU resonance lags the HB1 steady state
    (up-sweep) by a small positive amount, and the peak values agree within a few tenths."""
    hb1 = AF.hb1_rows(alt_law.constants())
    fmu = np.array([protocol_rows[(t[0], t[1])][0] for t in AF.TARGETS])
    lag = fmu[:, 0] - hb1[:, 0]
    assert np.all((lag > 0.0) & (lag < 0.6)), lag
    assert np.all(np.abs(fmu[:, 1] - hb1[:, 1]) < 0.3)
