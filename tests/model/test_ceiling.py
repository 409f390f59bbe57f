"""The ceiling: the Bayes rule on true parameters is not beaten by strong learners, the vectorised draw is the
generator's, and the figures are consistent with what they claim."""
import dataclasses

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from classifier.generate.sampling import draw_assembly
from classifier.generate.spec import load_spec
from classifier.model.ceiling import balanced_accuracy, ceiling_from_parameters, frame_observation
from classifier.physics.torque_posterior import TorquePosterior

SPEC = load_spec("datasets/specs/default.toml")


def _generator_frame(n, seed):
    spec = dataclasses.replace(SPEC, seed=seed)
    return pd.DataFrame([draw_assembly(spec, i)[0].as_dict() for i in range(n)])


@pytest.fixture(scope="module")
def heldout():
    return _generator_frame(4000, seed=77)


@pytest.fixture(scope="module")
def train_frame():
    return pd.DataFrame(TorquePosterior().draw(8000, np.random.default_rng(5)))


def test_vectorised_draw_is_the_generators(heldout):
    d = pd.DataFrame(TorquePosterior().draw(4000, np.random.default_rng(11)))
    a, b = frame_observation(heldout), frame_observation(d)
    for j in range(4):
        assert stats.ks_2samp(a[:, j], b[:, j]).pvalue > 1e-3
    assert stats.ks_2samp(heldout["torque"], d["torque"]).pvalue > 1e-3
    assert stats.ks_2samp(np.log(heldout["nut_factor"]), np.log(d["nut_factor"])).pvalue > 1e-3


def _paired_se(truth, pa, pb, n_classes, n_boot=300, seed=0):
    rng = np.random.default_rng(seed)
    diffs = []
    for _ in range(n_boot):
        i = rng.integers(0, truth.size, truth.size)
        diffs.append(balanced_accuracy(truth[i], pa[i], n_classes)[0] - balanced_accuracy(truth[i], pb[i], n_classes)[0])
    return float(np.std(diffs))


def test_strong_learners_on_true_parameters_do_not_beat_the_bayes_rule(train_frame, heldout):
    from sklearn.ensemble import HistGradientBoostingClassifier
    from sklearn.neighbors import KNeighborsClassifier
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    tp = TorquePosterior()
    Xtr, Xte = frame_observation(train_frame), frame_observation(heldout)
    cls = lambda t: np.searchsorted([3.0, 7.5], np.asarray(t), side="right")
    ytr, yte = cls(train_frame["torque"]), cls(heldout["torque"])
    r = tp.posterior(Xte, misfit=False)
    prior = tp.prior_class_probabilities()
    bayes = np.argmax(r.class_probabilities() / prior, axis=1)
    ba_bayes = balanced_accuracy(yte, bayes, 3)[0]
    # the ceiling function gives the same figure on the same rows
    assert ceiling_from_parameters(heldout, posterior=tp)["balanced_accuracy"] == pytest.approx(ba_bayes, abs=1e-12)
    freq = np.bincount(ytr, minlength=3) / ytr.size
    models = {"hgb": HistGradientBoostingClassifier(max_iter=300, learning_rate=0.05, random_state=0),
              "knn": make_pipeline(StandardScaler(), KNeighborsClassifier(n_neighbors=100))}
    for name, model in models.items():
        model.fit(Xtr, ytr)
        pred = np.argmax(model.predict_proba(Xte) / freq, axis=1)   # the balanced-accuracy rule for the model
        ba = balanced_accuracy(yte, pred, 3)[0]
        se = _paired_se(yte, pred, bayes, 3)
        assert ba <= ba_bayes + 3 * se, (name, ba, ba_bayes, se)
        assert ba > ba_bayes - 0.08, (name, ba, ba_bayes)   # they learn nearly as much: the ceiling is tight
    # the strong-model figures (0.50-0.55) sit at or below the ceiling
    assert 0.50 <= ba_bayes <= 0.60


def test_ceiling_figures_are_consistent(heldout):
    c = ceiling_from_parameters(heldout)
    assert c["n"] == len(heldout)
    assert 0.88 <= c["interval_coverage"] <= 0.92
    assert c["torque_mae_nm"] < c["baseline_median_mae_nm"]
    assert c["baseline_majority_balanced_accuracy"] == pytest.approx(1 / 3)
    frac_severe = np.mean(heldout["torque"] < 3.0)
    assert c["baseline_majority_accuracy"] == pytest.approx(frac_severe)
    # the decision gets easier where the law's seating curve is steep (10 N m, half seated)
    assert c["below_5_balanced_accuracy"] < c["below_7.5_balanced_accuracy"] < c["below_9_balanced_accuracy"]
    for T in (3, 5, 7.5, 9, 11):
        assert 0.5 < c[f"below_{T:g}_balanced_accuracy"] <= 1.0
        assert c[f"below_{T:g}_auc"] >= c[f"below_{T:g}_balanced_accuracy"] - 0.02
    assert all(isinstance(v, float) for v in c.values())


def test_no_scatter_means_a_perfect_ceiling():
    """Without any scatter the law is strictly monotone in torque: the parameters give the class, and the
    torque wherever the law is not flat (above 3 N m; below, 1 - lam < 1e-2 and the parameters move by less
    than the posterior's 0.1 % variance floor)."""
    tp = TorquePosterior(scatter_scale=0.0)
    f = pd.DataFrame(tp.draw(500, np.random.default_rng(2)))
    c = ceiling_from_parameters(f, posterior=tp)
    assert c["balanced_accuracy"] > 0.99
    r = tp.from_parameters(f["m"], f["k"], f["c"], f["b"], f["F_c"], misfit=False)
    above = f["torque"].to_numpy() > 3.0
    assert np.max(np.abs(r.median() - f["torque"].to_numpy())[above]) < 0.02


def test_missing_columns_named():
    with pytest.raises(ValueError, match="F_c"):
        ceiling_from_parameters(pd.DataFrame({"m": [0.16], "k": [1e5], "c": [5.0], "b": [-1e10], "torque": [1.0]}))
