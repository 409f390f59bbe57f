"""Models: the torque distribution and its conformal sets and intervals, domain guard, training, prediction."""
import numpy as np
import pandas as pd
import pytest

from hypothesis import given, settings
from hypothesis import strategies as st

from classifier.model import load_dataset, severity_of, train
from classifier.model.evaluate import (binary_metrics, evaluate_model, set_metrics, severity_metrics,
                                       trivial_baselines)
from classifier.model.ood import DomainGuard
from classifier.model.predictive import TORQUE_EDGES_NM, PredictiveCalibration, TorqueDistribution, torque_bin
from classifier.model.torque_model import TorqueBinClassifier, choose_family, distribution_families

from tests.feature_data import synthetic_frame


def test_severity_thresholds():
    assert severity_of([2.999, 3.0, 7.499, 7.5]).tolist() == ["severe", "loose", "loose", "tight"]


def test_torque_distribution_closed_forms():
    """A piecewise log-uniform distribution: CDF, quantile and class masses against hand-computed values."""
    p = np.zeros(len(TORQUE_EDGES_NM) - 1)
    p[:8] = np.diff(np.log(TORQUE_EDGES_NM[:9]))             # log-uniform over the severe band 0.5-3 N m
    d = TorqueDistribution(p)
    assert d.class_probabilities()[0].tolist() == pytest.approx([1.0, 0.0, 0.0])
    assert d.median()[0] == pytest.approx(np.sqrt(0.5 * 3.0))   # geometric mean of the band's ends
    assert d.cdf(1.0)[0] == pytest.approx(np.log(1 / 0.5) / np.log(3 / 0.5))
    u = np.linspace(0.01, 0.99, 7)
    for ui in u:
        assert d.cdf(d.quantile(ui))[0] == pytest.approx(ui)
    lo, hi = d.interval(0.9)
    assert lo[0] == pytest.approx(0.5 * 6 ** 0.05) and hi[0] == pytest.approx(0.5 * 6 ** 0.95)
    # the whole range, log-uniform: classes in proportion to their log widths
    full = TorqueDistribution(np.diff(np.log(TORQUE_EDGES_NM)))
    w = np.log([3 / 0.5, 7.5 / 3, 12 / 7.5]) / np.log(24)
    assert full.class_probabilities()[0] == pytest.approx(w)
    assert TORQUE_EDGES_NM[0] == 0.5 and TORQUE_EDGES_NM[-1] == 12.0 and {3.0, 7.5} <= set(np.round(TORQUE_EDGES_NM, 12))


@given(st.lists(st.floats(0, 1), min_size=14, max_size=14).filter(lambda v: sum(v) > 1e-3),
       st.floats(0, 1), st.lists(st.floats(0, 1), min_size=3, max_size=3))
@settings(max_examples=200, deadline=None)
def test_sets_never_contradict_the_interval(probs, interval_level, set_levels):
    """Class-conditional set levels, each at most the interval's: the set only holds classes the torque
    interval touches, always holds the median's class; the median lies in the interval; everything lies in
    the law's range."""
    d = TorqueDistribution(np.array(probs))
    levels = np.minimum(set_levels, interval_level)
    lo, hi = d.interval(interval_level)
    members = d.class_sets(levels)[0]
    bands = ((0.5, 3.0), (3.0, 7.5), (7.5, 12.0))
    touched = [not (hi[0] < t_lo or lo[0] >= t_hi) for t_lo, t_hi in bands]
    assert all(t for m, t in zip(members, touched) if m)
    med = d.median()[0]
    assert members[int(np.searchsorted([3.0, 7.5], med, side="right"))]
    assert 0.5 <= lo[0] <= med <= hi[0] <= 12.0


def _log_torque_problem(n, rng, noise=0.35):
    """Torque log-uniform on 0.5-12 N m, one feature = ln(torque) + Gaussian noise: the posterior is known."""
    t = np.exp(rng.uniform(np.log(0.5), np.log(12.0), n))
    return (np.log(t) + noise * rng.standard_normal(n))[:, None], t


def test_conformal_levels_cover_fresh_assemblies():
    """Calibrated on one sample, the interval and the set cover 88-92 % of 6000 fresh draws; the set is
    smaller where the feature is informative."""
    rng = np.random.default_rng(2)
    X, t = _log_torque_problem(3000, rng)
    est = TorqueBinClassifier(distribution_families()["logistic"]).fit(X[:1500], t[:1500])
    cal = PredictiveCalibration(0.9).fit(est.predict_distribution(X[1500:]), t[1500:])
    assert max(cal.set_levels_) <= cal.interval_level_
    Xt, tt = _log_torque_problem(6000, rng)
    d = est.predict_distribution(Xt)
    lo, hi = cal.interval(d)
    assert 0.88 <= np.mean((tt >= lo) & (tt <= hi)) <= 0.92
    sets = cal.sets(d)
    true_class = np.searchsorted([3.0, 7.5], tt, side="right")
    hit = sets[np.arange(len(tt)), true_class]
    assert 0.88 <= np.mean(hit) <= 0.93
    for k in range(3):                     # class-conditional: every class covered, not only on average
        assert 0.85 <= np.mean(hit[true_class == k]) <= 0.96, k
    assert (lo >= 0.5).all() and (hi <= 12.0).all()
    # the exact posterior median (Gaussian in ln t truncated to the range) is near the model's
    med = d.median()
    assert np.median(np.abs(np.log(med) - Xt[:, 0].clip(np.log(0.5), np.log(12)))) < 0.2


def test_torque_model_on_a_constant_bin_and_unseen_bins():
    X = np.zeros((10, 1))
    one = TorqueBinClassifier(distribution_families()["logistic"]).fit(X, np.full(10, 5.0))
    p = one.predict_proba(X[:1])[0]
    assert p.argmax() == torque_bin(5.0) and p.min() > 0 and p.sum() == pytest.approx(1)


def test_domain_guard_names_the_feature_and_distance():
    rng = np.random.default_rng(3)
    a = rng.normal(size=3000)
    X = np.column_stack([a, a + 0.05 * rng.normal(size=3000)])
    g = DomainGuard().fit(X, feature_names=["f_hz", "g"], units={"f_hz": "Hz"})
    flagged = np.mean([bool(g.check(x)) for x in X[:500]])
    assert flagged < 0.02
    r = g.check(np.array([10.0, 10.0]))
    assert any(s.startswith("f_hz = 10 Hz is above the training range") and "robust sd" in s for s in r)
    r = g.check(np.array([1.5, -1.5]))  # each inside its range, the pair never seen together
    assert len(r) == 1 and "unusual combination" in r[0] and "f_hz" in r[0]


def test_selection_rule():
    assert choose_family({"logistic": 0.505, "knn": 0.50, "hist_gb": 0.40}) == "hist_gb"
    assert choose_family({"logistic": 0.504, "knn": 0.50, "hist_gb": 0.501}) == "logistic"  # within 1 %: simpler


def test_set_and_binary_metrics_by_hand():
    sets = np.array([[1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], bool)
    m = set_metrics(np.array([0, 0, 2, 1]), sets)
    assert m["set_coverage"] == pytest.approx(0.75) and m["set_mean_size"] == pytest.approx(7 / 4)
    assert m["confident_wrong_fraction"] == pytest.approx(0.25) and m["set_size_fraction"]["1"] == 0.5
    b = binary_metrics([1.0, 2.0, 8.0, 9.0], [0.9, 0.4, 0.2, 0.6], prior_below=0.5, threshold_nm=7.5)
    assert b["recall_loosened"] == 0.5 and b["recall_tight"] == 0.5 and b["balanced_accuracy"] == 0.5
    # a prior of 0.8 below the threshold moves the decision: p / 0.8 > (1 - p) / 0.2 needs p > 0.8
    b = binary_metrics([1.0, 9.0], [0.85, 0.7], prior_below=0.8, threshold_nm=7.5)
    assert b["balanced_accuracy"] == 1.0
    base = trivial_baselines([0, 0, 1, 2], [1.0, 2.0, 5.0, 9.0])
    assert base["majority_accuracy"] == 0.5 and base["median_torque_mae_nm"] == pytest.approx((2.5 + 1.5 + 1.5 + 5.5) / 4)


def test_severity_metrics_by_hand():
    m = severity_metrics(np.array([0, 0, 1, 2]), np.eye(3)[[0, 2, 1, 2]])
    assert m["balanced_accuracy"] == pytest.approx((0.5 + 1 + 1) / 3)
    assert m["ordinal_mae"] == pytest.approx(0.5) and m["confusion"][0] == [1, 0, 1]
    assert m["recall"]["severe"] == 0.5 and m["precision"]["tight"] == 0.5


def test_training_learns_the_synthetic_law(synthetic_model, synthetic_paths):
    model = synthetic_model
    assert model.feature_sets == ["two_level_hysteresis", "one_level_peak"]
    rec = model.set_models[0].cv
    assert set(rec["family_scores"]) == {"logistic", "knn"}
    assert rec["family"] == choose_family(rec["family_scores"])
    assert rec["cv"]["balanced_accuracy"] > 0.85
    metrics, frame = evaluate_model(model, load_dataset(synthetic_paths[1]))
    assert metrics["balanced_accuracy"] > 0.85 and metrics["torque_mae_nm"] < 1.0
    assert 0.8 <= metrics["interval_coverage"] <= 0.98 and 0.8 <= metrics["set_coverage"] <= 0.99
    assert metrics["ood_fraction"] < 0.05
    assert model.info["data"]["spec_sha256"][0] and model.info["versions"]["scikit-learn"]


def test_predict_picks_the_reduced_set_and_flags_ood(synthetic_model):
    row = synthetic_frame(4, seed=5).iloc[0]
    full = synthetic_model.predict(row)
    assert full.feature_set == "two_level_hysteresis" and not full.ood
    assert full.best_guess in full.severity_set and sum(full.probabilities.values()) == pytest.approx(1)
    assert full.severity == (full.severity_set[0] if len(full.severity_set) == 1 else None)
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
                  families=["logistic", "knn"], n_splits=3, min_rows=20)
    # 24 assemblies: 50 neighbours do not fit in a training fold; the family is skipped, not fatal
    assert "knn" in model.set_models[0].cv["failed_families"]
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
    from classifier.training_report.figures import reliability

    y = np.array([0, 1, 0, 1, 1, 1])
    p = np.array([0.1, 0.1, 0.2, 0.9, 0.9, 0.95])
    w = np.array([1, 3, 1, 1, 1, 1.0])
    mean, freq = reliability(y, p, w, n_bins=2)
    assert freq[0] == pytest.approx(3 / 5) and freq[-1] == pytest.approx(1.0)
