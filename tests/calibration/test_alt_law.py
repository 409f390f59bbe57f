"""The alternative law's calibration and the calibration machinery every law shares (classifier/calibration/)."""
import numpy as np
import pytest

from classifier.calibration import alt_law as ALT
from classifier.calibration import least_squares as LS
from classifier.calibration import rig_rows as R
from classifier.paper_data import rig_tables
from classifier.physics import clamp_law_alt as A


def _check_rows_against_paper(rows):
    table = rig_tables()
    paper = table[["frequency_hz", "transmissibility"]].to_numpy()
    assert list(zip(table.torque_nm, table.level_g)) == [(t[0], t[1]) for t in R.TARGETS]
    err = rows - paper
    assert np.all(np.abs(err[:, 0]) <= 1.0), err
    assert np.all(np.abs(err[:, 1]) <= 1.0), err
    shift = rows[1::2, 0] - rows[::2, 0]
    rise = rows[1::2, 1] - rows[::2, 1]
    assert np.all(shift < 0) and np.all(rise > 0), (shift, rise)
    assert rise[0] >= rise[1] > rise[2], rise


def test_hb1_rows_against_the_paper_and_single_valued():
    _check_rows_against_paper(ALT.hb1_rows(A.constants()))
    for tq, ag, _, _ in R.TARGETS:
        _, _, r = R.steady_state_peak(A.clamp_parameters(tq), ag)
        assert r["multi"] == 1 and not r["escaped"]


def test_ordering_penalties_vanish_on_the_paper_and_catch_violations():
    paper = rig_tables()[["frequency_hz", "transmissibility"]].to_numpy()
    assert LS.ordering_penalties(paper) == [0.0] * 6
    bad = paper.copy()
    bad[5, 1] = bad[4, 1] - 0.1     # 10 N m transmissibility falls with the level
    bad[3, 0] = bad[2, 0] + 0.2     # 5 N m resonance rises with the level
    pen = LS.ordering_penalties(bad)
    assert pen[0] == pytest.approx(0.15) and pen[4] == pytest.approx(0.5) and pen[2] == 0.0


def test_calibrate_recovers_a_known_solution_with_the_sweep_lag():
    """A linear toy 'law': HB1 rows = paper + J (q - q0); the 'sweep' adds a lag reachable by q. The
    calibration must land where the swept rows hit the paper (q_true, known by construction), not where the
    HB1 rows do (q0)."""
    paper = np.array([[t[2], t[3]] for t in R.TARGETS])
    J = np.random.default_rng(3).normal(size=(12, 3)) * 0.3
    q0, q_true = np.array([1.0, 2.0, 3.0]), np.array([1.5, 1.0, 3.2])
    lag = (J @ (q0 - q_true)).reshape(6, 2)

    def hb1(C):
        return paper + (J @ (C["q"] - q0)).reshape(6, 2)

    q, C, offset = LS.calibrate(lambda q: {"q": np.asarray(q)}, hb1, lambda C: hb1(C) + lag,
                               [np.zeros(3)], [-10] * 3, [10] * 3, [1.0] * 3, rounds=2, verbose=False)
    assert np.allclose(offset, lag, atol=1e-12)
    assert np.allclose(q, q_true, atol=1e-3)
    assert not np.allclose(q, q0, atol=0.1)
