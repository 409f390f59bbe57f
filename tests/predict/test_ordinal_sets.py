"""Issue 22 item 1: every severity set is a contiguous range of classes (severity is ordinal), also under
per-class (Mondrian) calibration, and keeps each class's coverage."""
import numpy as np
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from classifier.model.predictive import CLASS_BINS, TORQUE_EDGES_NM, PredictiveCalibration, TorqueDistribution
from classifier.severity import SEVERITY_THRESHOLDS_NM

N_BINS = len(TORQUE_EDGES_NM) - 1


def _contiguous(row) -> bool:
    idx = np.flatnonzero(row)
    return len(idx) > 0 and idx[-1] - idx[0] + 1 == len(idx)


def test_a_bimodal_distribution_with_per_class_levels_gets_a_range_not_a_hole():
    p = np.zeros(N_BINS)
    p[CLASS_BINS[0]] = 0.55 / 8          # F(3 N m) = 0.55
    p[CLASS_BINS[1]] = 0.05 / 4          # F(7.5 N m) = 0.60
    p[CLASS_BINS[2]] = 0.40 / 2
    dist = TorqueDistribution(p[None, :])
    cal = PredictiveCalibration.from_levels(0.9, 0.95, [0.9, 0.05, 0.9])   # loose's level lower than its score 0.1
    assert dist.class_sets(np.array(cal.set_levels_)).tolist() == [[True, False, True]]   # the Mondrian hole
    assert cal.sets(dist).tolist() == [[True, True, True]]


@settings(max_examples=300, deadline=None)
@given(arrays(float, (4, N_BINS), elements=st.floats(0.0, 1.0)).filter(lambda a: (a.sum(axis=1) > 1e-3).all()),
       st.floats(0.5, 0.999), st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3))
def test_every_set_is_a_contiguous_range_holding_the_median_class(bins, interval_level, set_levels):
    from classifier.model.predictive import median_class

    dist = TorqueDistribution(bins)
    levels = [min(v, interval_level) for v in set_levels]
    cal = PredictiveCalibration.from_levels(0.9, interval_level, levels)
    sets = cal.sets(dist)
    lo, hi = cal.interval(dist)
    med = median_class(dist)
    for i, row in enumerate(sets):
        assert _contiguous(row)
        assert row[med[i]]
        # the classes in the set lie inside the torque interval (its level is no lower than any set level)
        members = np.flatnonzero(row)
        edges = (0.0,) + SEVERITY_THRESHOLDS_NM + (np.inf,)
        assert edges[members[0]] <= hi[i] + 1e-9 and edges[members[-1] + 1] >= lo[i] - 1e-9
    # filling only adds classes: each Mondrian member stays
    assert np.all(sets | ~dist.class_sets(np.asarray(levels)))


def test_filling_keeps_per_class_coverage_on_a_calibration_set():
    rng = np.random.default_rng(3)
    n = 3000
    t = np.exp(rng.uniform(np.log(0.5), np.log(12), n))
    # noisy, sometimes bimodal distributions around the truth
    centre = np.clip(np.log(t) + rng.normal(0, 0.6, n), np.log(0.5), np.log(12))
    mids = np.log(np.sqrt(TORQUE_EDGES_NM[1:] * TORQUE_EDGES_NM[:-1]))
    p = np.exp(-0.5 * ((mids[None, :] - centre[:, None]) / 0.4) ** 2) + 0.3 * (rng.random((n, 1)) < 0.3) * \
        np.exp(-0.5 * ((mids[None, :] - np.log(11)) / 0.2) ** 2)

    cal = PredictiveCalibration(0.9).fit(TorqueDistribution(p[: n // 2]), t[: n // 2])
    test = TorqueDistribution(p[n // 2:])
    sets = cal.sets(test)
    true = np.searchsorted(SEVERITY_THRESHOLDS_NM, t[n // 2:], side="right")
    for k in range(3):
        sel = true == k
        assert sets[sel, k].mean() >= 0.9 - 3 * np.sqrt(0.09 / sel.sum())
    assert all(_contiguous(r) for r in sets)

