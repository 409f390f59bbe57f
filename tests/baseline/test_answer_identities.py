"""Issue 22 items 1, 2 and D: every baseline answer comes from one joint distribution of (installation torque,
torque now) and satisfies its identities, over random distributions, calibrations and installation torques."""
import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from classifier.model.baseline_answer import change_note, joint_answer, median_in_set
from classifier.model.predictive import TORQUE_EDGES_NM, PredictiveCalibration, TorqueDistribution
from classifier.severity import SEVERITY_THRESHOLDS_NM

N_BINS = len(TORQUE_EDGES_NM) - 1
EDGES = (0.0,) + SEVERITY_THRESHOLDS_NM + (np.inf,)

bins = arrays(float, (N_BINS,), elements=st.floats(0.0, 1.0)).filter(lambda a: a.sum() > 1e-3)
levels = st.tuples(st.floats(0.5, 0.999), st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3))
laws = st.tuples(st.sampled_from(["uniform", "log-uniform"]), st.floats(0.5, 11.0), st.floats(0.1, 11.0)).map(
    lambda t: (t[0], t[1], min(12.0, t[1] + t[2])))


def _calibration(lv):
    level, set_levels = lv
    return PredictiveCalibration.from_levels(0.9, level, [min(v, level) for v in set_levels])


def _common_identities(a):
    members = np.flatnonzero(a["set"])
    assert len(members) and members[-1] - members[0] + 1 == len(members)           # a contiguous range
    assert median_in_set(a)                                                        # the median's class is in it
    lo, hi = a["torque_now_interval_nm"]
    assert lo - 1e-9 <= a["torque_now_nm"] <= hi + 1e-9
    p = a["probabilities"]
    assert p.sum() == pytest.approx(1.0) and a["p_loosened"] == pytest.approx(p[0] + p[1])
    # P(loosened) agrees with the set and the interval: the median decides which side of 1/2 it is on
    if a["torque_now_nm"] >= SEVERITY_THRESHOLDS_NM[1] + 1e-9:
        assert a["p_loosened"] <= 0.5 + 1e-6
    if a["torque_now_nm"] < SEVERITY_THRESHOLDS_NM[1] - 1e-9:
        assert a["p_loosened"] >= 0.5 - 1e-6
    if not a["set"][2]:
        assert a["p_loosened"] >= 0.5 - 1e-6
    if not (a["set"][0] or a["set"][1]):
        assert a["p_loosened"] <= 0.5 + 1e-6
    l_lo, l_hi = a["preload_loss_interval_nm"]
    assert 0.0 <= l_lo - 0 + 1e-9 and l_lo - 1e-9 <= a["preload_loss_nm"] <= l_hi + 1e-9


@settings(max_examples=250, deadline=None)
@given(bins, levels, st.floats(0.5, 12.0))
def test_known_installation_torque_now_is_installation_minus_loss(p, lv, t0):
    dist = TorqueDistribution(p[None, :])
    a = joint_answer(dist, _calibration(lv), installation_nm=t0)
    assume(a["mass_below_installation"] >= 0.01)          # else the answer is out of domain (no class named)
    _common_identities(a)
    assert a["torque_now_nm"] + a["preload_loss_nm"] == pytest.approx(t0)
    lo, hi = a["torque_now_interval_nm"]
    assert a["preload_loss_interval_nm"] == pytest.approx([t0 - hi, t0 - lo])
    assert hi <= t0 + 1e-9                                  # a clamp only loses preload
    members = np.flatnonzero(a["set"])
    assert EDGES[members[0]] <= hi + 1e-9 and EDGES[members[-1] + 1] >= lo - 1e-9   # the set lies in the interval
    assert all(EDGES[k] < t0 for k in members)


@settings(max_examples=200, deadline=None)
@given(bins, levels, laws)
def test_unknown_installation_torque_assumes_the_training_law_and_says_so(p, lv, law):
    dist = TorqueDistribution(p[None, :])
    cal = _calibration(lv)
    a = joint_answer(dist, cal, installation_nm=None, law=law)
    _common_identities(a)
    assert f"{law[1]:g}-{law[2]:g} N m" in a["assumption"] and "not given" in a["assumption"]
    lo, hi = a["torque_now_interval_nm"]
    # the loss interval holds installation - torque for every installation in the law and torque in the interval
    assert a["preload_loss_interval_nm"] == pytest.approx([max(0.0, law[1] - hi), max(0.0, law[2] - lo)])


def test_the_known_installation_torque_changes_the_answer():
    """Issue 22 item 3: the installation torque is used (torque now <= it), never ignored."""
    p = np.exp(-0.5 * ((np.arange(N_BINS) - 12) / 1.5) ** 2)            # centred near 8-9 N m
    dist = TorqueDistribution(p[None, :])
    cal = PredictiveCalibration.from_levels(0.9, 0.9, [0.9, 0.9, 0.9])
    unknown = joint_answer(dist, cal, None, ("log-uniform", 7.5, 12.0))
    known = joint_answer(dist, cal, 8.0)
    assert known["torque_now_interval_nm"][1] <= 8.0 < unknown["torque_now_interval_nm"][1]
    assert known["p_loosened"] > unknown["p_loosened"]
    assert known["torque_now_nm"] + known["preload_loss_nm"] == pytest.approx(8.0)


def test_a_flag_beside_a_loss_interval_from_zero_is_explained():
    """Issue 22 item 6: "Change: yes" beside a loss interval from 0 N m says why the two differ."""
    note = change_note(True, [0.0, 3.0], 0.9, 0.02)
    assert note and "98 % of unchanged clamps" in note and "small loss cannot be excluded" in note
    assert change_note(True, [1.0, 3.0], 0.9, 0.02) is None and change_note(False, [0.0, 3.0], 0.9, 0.02) is None
    assert "unconfirmed" in change_note(False, [1.0, 3.0], 0.9, 0.02)
    # the case: flagged with the detector's 4.1 N m beside a loss interval that excludes it
    note = change_note(True, [0.4, 2.2], 0.9, 0.02, statistic_nm=4.1)
    assert "4.1 N m" in note and "the two estimates disagree" in note
    assert change_note(True, [0.4, 5.0], 0.9, 0.02, statistic_nm=4.1) is None
