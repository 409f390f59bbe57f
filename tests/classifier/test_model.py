"""Models: ordinal classifier, conformal intervals, domain guard, training and prediction."""
import numpy as np
import pandas as pd
import pytest
from sklearn.linear_model import LinearRegression, LogisticRegression

from classifier.model import load_dataset, severity_of, train
from classifier.model.conformal import ConformalRegressor
from classifier.model.evaluate import evaluate_model, severity_metrics
from classifier.model.families import choose_classifier, choose_regressor
from classifier.model.ood import DomainGuard
from classifier.model.ordinal import OrdinalClassifier

from .conftest import synthetic_frame


def test_severity_thresholds():
    assert severity_of([2.999, 3.0, 7.499, 7.5]).tolist() == ["severe", "loose", "loose", "tight"]


def test_ordinal_probabilities_are_ordered_and_normalised():
    rng = np.random.default_rng(0)
    X = rng.uniform(0, 3, (600, 1))
    y = np.clip(np.floor(X[:, 0] + 0.3 * rng.standard_normal(600)), 0, 2).astype(int)
    clf = OrdinalClassifier(LogisticRegression(), calibration="sigmoid", cv=3, prior="training").fit(X, y)
    grid = np.linspace(0, 3, 31)[:, None]
    p = clf.predict_proba(grid)
    cum = clf.cumulative_proba(grid)
    assert np.allclose(p.sum(axis=1), 1) and (p >= 0).all()
    assert (np.diff(cum, axis=1) <= 1e-12).all()                  # P(y>0) >= P(y>1)
    assert (np.diff(cum[:, 0]) >= -1e-9).all()                    # more X, more likely above each threshold
    assert clf.predict(np.array([[0.2], [1.5], [2.8]])).tolist() == [0, 1, 2]
    # calibration: mean predicted probability of each class ~ its frequency
    assert np.allclose(clf.predict_proba(X).mean(axis=0), np.bincount(y) / len(y), atol=0.03)


def test_uniform_prior_reweights_to_balanced_classes():
    rng = np.random.default_rng(1)
    X = rng.normal(size=(900, 1))
    y = np.repeat([0, 1, 2], [600, 200, 100])  # features carry no information
    pu = OrdinalClassifier(LogisticRegression(), cv=3).fit(X, y).predict_proba(X).mean(axis=0)
    pt = OrdinalClassifier(LogisticRegression(), cv=3, prior="training").fit(X, y).predict_proba(X).mean(axis=0)
    assert np.allclose(pt, [2 / 3, 2 / 9, 1 / 9], atol=0.03)
    assert np.allclose(pu, 1 / 3, atol=0.03)


def test_conformal_interval_covers_fresh_data():
    rng = np.random.default_rng(2)

    def draw(n):
        X = rng.uniform(0, 10, (n, 1))
        return X, X[:, 0] + rng.normal(0, 0.2 + 0.2 * X[:, 0], n)  # heteroscedastic

    X, y = draw(1500)
    m = ConformalRegressor(LinearRegression(), alpha=0.1, lower_bound=None).fit(X, y)
    Xt, yt = draw(4000)
    lo, hi = m.predict_interval(Xt)
    assert 0.87 <= np.mean((yt >= lo) & (yt <= hi)) <= 0.93
    w = hi - lo
    assert w[Xt[:, 0] > 8].mean() > 2 * w[Xt[:, 0] < 2].mean()  # adapts to the scale


def test_domain_guard_names_the_feature_and_distance():
    rng = np.random.default_rng(3)
    a = rng.normal(size=3000)
    X = np.column_stack([a, a + 0.05 * rng.normal(size=3000)])
    g = DomainGuard().fit(X, ["f_hz", "g"], units={"f_hz": "Hz"})
    flagged = np.mean([bool(g.check(x)) for x in X[:500]])
    assert flagged < 0.02
    r = g.check(np.array([10.0, 10.0]))
    assert any(s.startswith("f_hz = 10 Hz is above the training range") and "robust sd" in s for s in r)
    r = g.check(np.array([1.5, -1.5]))  # each inside its range, the pair never seen together
    assert len(r) == 1 and "unusual combination" in r[0] and "f_hz" in r[0]


def test_selection_rule():
    s = {"logistic": {"balanced_accuracy": 0.90, "ordinal_mae": 0.12, "log_loss": 0.3},
         "svm_rbf": {"balanced_accuracy": 0.903, "ordinal_mae": 0.10, "log_loss": 0.4},
         "hist_gb": {"balanced_accuracy": 0.88, "ordinal_mae": 0.05, "log_loss": 0.2}}
    assert choose_classifier(s) == "svm_rbf"  # tied on accuracy (within 0.005), lower ordinal MAE
    assert choose_regressor({"ridge_spline": {"mae": 1.01}, "svr_rbf": {"mae": 1.0}, "hist_gb": {"mae": 0.8}}) == "hist_gb"
    assert choose_regressor({"ridge_spline": {"mae": 1.01}, "svr_rbf": {"mae": 1.0}}) == "ridge_spline"


def test_severity_metrics_by_hand():
    m = severity_metrics(np.array([0, 0, 1, 2]), np.eye(3)[[0, 2, 1, 2]])
    assert m["balanced_accuracy"] == pytest.approx((0.5 + 1 + 1) / 3)
    assert m["ordinal_mae"] == pytest.approx(0.5) and m["confusion"][0] == [1, 0, 1]
    assert m["recall"]["severe"] == 0.5 and m["precision"]["tight"] == 0.5


def test_training_learns_the_synthetic_law(synthetic_model, synthetic_paths):
    model = synthetic_model
    assert model.feature_sets == ["two_level_hysteresis", "one_level_peak"]
    rec = model.set_models[0].cv
    assert set(rec["classifier_scores"]) == {"logistic", "svm_rbf", "knn"}
    assert rec["classifier_family"] == choose_classifier(rec["classifier_scores"])
    assert rec["cv"]["balanced_accuracy"] > 0.85
    metrics, frame = evaluate_model(model, load_dataset(synthetic_paths[1]))
    assert metrics["balanced_accuracy"] > 0.85 and metrics["torque_mae_nm"] < 1.0
    assert 0.8 <= metrics["interval_coverage"] <= 0.98
    assert metrics["ood_fraction"] < 0.05
    assert model.info["data"]["spec_sha256"][0] and model.info["versions"]["scikit-learn"]


def test_predict_picks_the_reduced_set_and_flags_ood(synthetic_model):
    row = synthetic_frame(4, seed=5).iloc[0]
    full = synthetic_model.predict(row)
    assert full.feature_set == "two_level_hysteresis" and not full.ood
    assert full.severity == full.best_guess and sum(full.probabilities.values()) == pytest.approx(1)
    lo, hi = full.torque_interval_nm
    assert lo <= full.torque_nm <= hi
    reduced = {n: row[n] for n in ("level_lo_g", "f_res_lo_hz", "T_peak_lo", "zeta_peak_lo", "amp_res_lo_um")}
    r = synthetic_model.predict(reduced)
    assert r.feature_set == "one_level_peak"
    far = dict(row)
    far["T_peak_lo"] = row["T_peak_lo"] + 50.0
    o = synthetic_model.predict(far)
    assert o.ood and o.severity is None and not o.confident and any("T_peak_lo" in s for s in o.reasons)
    none = synthetic_model.predict({"f_res_lo_hz": 135.0})
    assert none.ood and none.severity is None and "misses" in none.reasons[0]
    frame = synthetic_model.predict_frame(pd.DataFrame([row, pd.Series(far), pd.Series(reduced)]))
    assert frame["feature_set"].tolist() == ["two_level_hysteresis", "two_level_hysteresis", "one_level_peak"]
    assert frame["ood"].tolist() == [False, True, False]


def test_dataset_contract(fmu_dataset, tmp_path):
    d = load_dataset(fmu_dataset)
    assert len(d.frame) == 24 and d.dropped == {"escape": 1}
    assert d.sources[0]["metadata"]["seed"] == "7" and len(d.spec_hashes()[0]) == 64
    bad = pd.read_parquet(fmu_dataset)
    bad.loc[0, "severity"] = "tight" if bad.loc[0, "severity"] != "tight" else "severe"
    bad.to_parquet(tmp_path / "bad.parquet")
    with pytest.raises(ValueError, match="inconsistent"):
        load_dataset(tmp_path / "bad.parquet")
    pd.DataFrame({"x": [1]}).to_parquet(tmp_path / "nocols.parquet")
    with pytest.raises(ValueError, match="missing column"):
        load_dataset(tmp_path / "nocols.parquet")
    (tmp_path / "junk.parquet").write_text("not parquet")
    with pytest.raises(ValueError, match="not a readable Parquet"):
        load_dataset(tmp_path / "junk.parquet")
    with pytest.raises(FileNotFoundError):
        load_dataset(tmp_path / "absent.parquet")


def test_fmu_data_trains_and_predicts_from_curves(fmu_dataset, fmu_curves):
    model = train([fmu_dataset], feature_sets=["two_level_hysteresis", "two_level_peak"],
                  classifier_names=["logistic", "svm_rbf", "knn"],
                  regressor_names=["ridge_spline", "svr_rbf", "hist_gb"], n_splits=3, min_rows=20)
    # 24 assemblies: 15 neighbours do not fit in a calibration fold; the family is skipped, not fatal
    assert "severity knn" in model.set_models[0].cv["failed_families"]
    tau, curves = fmu_curves[0]
    p = model.predict(curves)
    assert p.feature_set == "two_level_hysteresis" and p.best_guess in ("severe", "loose", "tight")
    up_only = [c for c in curves if c.direction == "up"]
    assert model.predict(up_only).feature_set == "two_level_peak"
    assert np.isfinite(p.torque_nm) and p.torque_interval_nm[0] <= p.torque_nm <= p.torque_interval_nm[1]


def test_generator_small_spec_loads_with_canonical_names(tmp_path):
    """The generator's own file (datasets/specs/small.toml): feat_ columns, torque, sample, clamp.* metadata."""
    from pathlib import Path

    from classifier.generate.run import generate

    spec = Path(__file__).resolve().parents[2] / "datasets" / "specs" / "small.toml"
    out = tmp_path / "small.parquet"
    generate(spec, out, workers=1, progress=False)
    d = load_dataset(out)
    assert {"torque_nm", "severity", "group", "sample_id", "f_res_lo_hz", "df_res_hz"} <= set(d.frame.columns)
    assert len(d.spec_hashes()[0]) == 64 and d.sources[0]["metadata"]["seed"] == "7"
    assert (d.frame["severity"].to_numpy() == severity_of(d.torque)).all()
    ok = d.frame.dropna(subset=["f_res_lo_hz"])
    assert ok["f_res_lo_hz"].between(126, 144).all()


def test_weighted_reliability_matches_hand_count():
    from classifier.model.report import reliability

    y = np.array([0, 1, 0, 1, 1, 1])
    p = np.array([0.1, 0.1, 0.2, 0.9, 0.9, 0.95])
    w = np.array([1, 3, 1, 1, 1, 1.0])
    mean, freq = reliability(y, p, w, n_bins=2)
    assert freq[0] == pytest.approx(3 / 5) and freq[-1] == pytest.approx(1.0)
