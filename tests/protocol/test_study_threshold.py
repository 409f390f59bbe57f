"""The protocol study's loosened / tight figure uses the severity vocabulary's 7.5 N m (brief, Sec. 3):
torques on either side of it by 0.01 N m are scored on their own side."""
import numpy as np
import pytest

from classifier.studies.protocol_study_eval import LOOSENED_NM, PairRows, SingleRows

# a decision that is right for every row when the threshold is 7.5 N m: p(loosened) 0.9 below, 0.1 above
TORQUE = np.array([2.99, 3.01, 7.0, 7.2, 7.49, 7.5, 7.51, 9.0])
P_LOOSENED = np.where(TORQUE < 7.5, 0.9, 0.1)


def test_threshold_is_the_tight_class_edge():
    assert LOOSENED_NM == 7.5


def test_single_session_loosened_figure_at_the_threshold():
    n = len(TORQUE)
    rows = SingleRows(ids=np.arange(n), rank=np.zeros(n, int), torque=TORQUE, best=np.zeros(n, int),
                      p_loosened=P_LOOSENED, torque_pred=TORQUE + 0.5, prior=0.5)
    fig = rows.figures()
    assert fig["loosened_balanced_accuracy"] == 1.0
    assert fig["torque_mae_nm"] == pytest.approx(0.5)
    # the one row at 7.49 N m decided "tight": recall of loosened 4/5, of tight 3/3
    wrong = SingleRows(**{**rows.__dict__, "p_loosened": np.where(TORQUE < 7.45, 0.9, 0.1)})
    assert wrong.figures()["loosened_balanced_accuracy"] == pytest.approx((4 / 5 + 1) / 2)


def test_pair_loosened_figure_at_the_threshold():
    n = len(TORQUE)
    unchanged = np.arange(n) % 2 == 0
    rows = PairRows(ids=np.arange(n), torque_now=TORQUE, loss=np.zeros(n), unchanged=unchanged,
                    p_loosened=P_LOOSENED, loss_pred=np.full(n, 0.25), change=np.zeros(n, bool), prior=0.5)
    fig = rows.figures()
    assert fig["loosened_balanced_accuracy"] == 1.0
    # 7.5 N m decided "loosened": tight recall 2/3
    wrong = PairRows(**{**rows.__dict__, "p_loosened": np.where(TORQUE < 7.505, 0.9, 0.1)})
    assert wrong.figures()["loosened_balanced_accuracy"] == pytest.approx((1 + 2 / 3) / 2)
