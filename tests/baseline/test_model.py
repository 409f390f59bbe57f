"""The baseline model on synthetic pairs with a known structure: conformal coverage of the torque-now and
preload-loss intervals and of the severity sets on fresh pairs, the false-alarm rate on fresh unchanged
pairs at the stated 2 %, detection of large losses, and a saved model predicting the same."""
import math

import numpy as np
import pytest

from classifier.model.baseline import BaselineModel, conformal_quantile
from classifier.model.baseline_figures import baseline_metrics
from classifier.model.baseline_file import load_baseline_model, save_baseline_model
from classifier.model.persistence import ModelFileError

from .synthetic_pairs import synthetic_pairs


@pytest.fixture(scope="module")
def fitted():
    train = synthetic_pairs(1500, 1)
    return BaselineModel(view="synthetic", columns=["x_change", "x_install"], families=["logistic"]).fit(train)


def test_conformal_quantile_by_hand():
    s = np.arange(1, 11, dtype=float)                    # 10 scores 1..10
    assert conformal_quantile(s, 0.9) == 10.0             # ceil(11 x 0.9) = 10th smallest
    assert conformal_quantile(s, 0.5) == 6.0              # ceil(5.5) = 6th
    assert conformal_quantile(s, 0.95) == math.inf        # ceil(10.45) = 11 > n


def test_coverage_on_fresh_pairs(fitted):
    test = synthetic_pairs(3000, 2)
    a = fitted.answer(test)
    m = baseline_metrics(test, a, fitted.prior_loosened_)
    sd = math.sqrt(0.9 * 0.1 / 3000)
    assert abs(m["torque_now"]["interval_coverage"] - 0.9) < 4 * sd + 0.01
    assert abs(m["loss_interval_coverage"] - 0.9) < 4 * sd + 0.015
    assert m["sets"]["set_coverage"] >= 0.9 - 4 * sd - 0.01
    # the interval lives in the law's range, the median inside it, the loss interval around its median
    assert np.all(a["torque_now_low_nm"] >= 0.5 - 1e-12) and np.all(a["torque_now_high_nm"] <= 12 + 1e-12)
    assert np.all((a["torque_now_low_nm"] <= a["torque_now_nm"]) & (a["torque_now_nm"] <= a["torque_now_high_nm"]))
    assert np.all((a["loss_low_nm"] >= 0) & (a["loss_low_nm"] <= a["loss_nm"]) & (a["loss_nm"] <= a["loss_high_nm"]))
    # the change is seen with 3 % noise in log torque: the loss is known to well under 1 N m
    assert m["loss_mae_nm"] < 0.6 and m["loss_mae_nm"] < 0.3 * m["baselines"]["loss_mae_constant_median_nm"]


@pytest.fixture(scope="module", params=["loss", "classifier"])
def fitted_detector(request, fitted):
    if request.param == "loss":
        return fitted
    return BaselineModel(view="synthetic", columns=["x_change", "x_install"], families=["logistic"],
                         detector="classifier").fit(synthetic_pairs(1500, 1))


def test_false_alarms_on_unchanged_pairs_at_the_stated_rate(fitted_detector):
    fitted = fitted_detector
    fresh = synthetic_pairs(6000, 3, unchanged_share=1.0)
    rate = float(np.mean(fitted.answer(fresh)["change"]))
    sd = math.sqrt(0.02 * 0.98 / 6000)
    assert rate <= 0.02 + 4 * sd + 0.01           # at most the stated 2 % (finite-sample conformal bound)
    assert rate >= 0.002                           # and not a detector that never flags
    changed = synthetic_pairs(3000, 4, unchanged_share=0.0)
    a = fitted.answer(changed)
    big = changed["loss_fraction"].to_numpy() > 0.3
    assert np.mean(a["change"][big]) > 0.97        # a 30 % loss is ten noise sigmas: always seen


def test_saved_model_predicts_the_same(fitted, tmp_path):
    path = save_baseline_model(fitted, tmp_path / "m.clamp-baseline", info={"data": "synthetic"})
    loaded = load_baseline_model(path)
    test = synthetic_pairs(50, 5)
    a, b = fitted.answer(test), loaded.answer(test)
    for k in ("torque_now_nm", "torque_now_low_nm", "loss_nm", "loss_high_nm", "change", "p_loosened"):
        np.testing.assert_array_equal(a[k], b[k])
    assert loaded.cv_["false_alarm_rate"] == pytest.approx(fitted.cv_["false_alarm_rate"])
    bad = tmp_path / "bad.clamp-baseline"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ModelFileError, match="not a baseline model file"):
        load_baseline_model(bad)


def test_too_few_pairs_is_a_clear_error():
    with pytest.raises(ValueError, match="complete pairs"):
        BaselineModel(view="s", columns=["x_change", "x_install"], families=["logistic"]).fit(synthetic_pairs(12, 6))
