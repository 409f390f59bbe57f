"""The default law's calibration (classifier/calibration/): its trial-constant law, the six rig rows by HB1
and by the time-domain rig protocol against the paper's Tables 3-5."""
import math

import numpy as np
import pytest

from classifier.calibration import default_law as DL
from classifier.calibration import rig_rows as R
from classifier.physics import clamp_law as L


def test_fit_module_law_matches_stored_law():
    C = DL.stored_constants()
    for tq in (0.5, 1.0, 5.0, 10.0, 12.0):
        a, b = DL.law_with(tq, C), L.clamp_parameters(tq)
        for name in ("m", "k", "c", "b", "F_c", "v_eps"):
            assert float(a[name]) == pytest.approx(float(b[name]), rel=1e-12)


def test_hb_linear_matches_closed_form():
    m, zeta, fn = 0.162, 0.02, 136.0
    wn = 2 * math.pi * fn
    k, c = m * wn * wn, 2 * m * wn * zeta
    r = R.steady_state_sweep(m, k, c, 0.0, 0.0, 0.01, 9.8, f=np.arange(130, 142, 0.01))
    fr = r["f"] / fn
    T = np.sqrt(1 + (2 * zeta * fr) ** 2) / np.sqrt((1 - fr ** 2) ** 2 + (2 * zeta * fr) ** 2)
    assert np.allclose(r["T"], T, rtol=1e-6)


def _check_rows(rows):
    tgt = np.array([[t[2], t[3]] for t in R.TARGETS])
    err = rows - tgt
    assert np.all(np.abs(err[:, 0]) <= R.TOL_F), err
    assert np.all(np.abs(err[:, 1]) <= R.TOL_T), err
    shift = rows[1::2, 0] - rows[::2, 0]
    rise = rows[1::2, 1] - rows[::2, 1]
    assert np.all(shift < 0), shift           # resonance falls 1 g -> 2 g
    assert np.all(rise > 0), rise             # transmissibility rises 1 g -> 2 g
    assert rise[0] >= rise[1] > rise[2], rise  # ordered 1 N m >= 5 N m > 10 N m


def test_six_rows_steady_state():
    _check_rows(DL.steady_state_rows())


def test_steady_state_single_valued_and_bounded():
    for tq, ag, _, _ in R.TARGETS:
        _, _, r = R.steady_state_peak(L.clamp_parameters(tq), ag)
        assert r["multi"] == 1 and not r["escaped"]


def test_six_rows_time_domain_sweep():
    """The rig protocol (110 -> 150 Hz at 1 Hz/s from rest, RK4 dt = 1e-4 s): ~7-10 s for the six sweeps."""
    td = DL.time_domain_rows()
    _check_rows(td)
    ss = DL.steady_state_rows()
    lag = td[:, 0] - ss[:, 0]
    assert np.all((lag > 0.0) & (lag < 0.5)), lag  # an up-sweep lags the steady-state peak slightly
