"""The numpy part of model files: the numpy prediction path against scikit-learn's, the fallback for a
family without one, the old format, and refusal of damaged or unsafe numpy members."""
import hashlib
import io
import json
import zipfile

import numpy as np
import pandas as pd
import pytest
import skops.io as sio

from classifier.default_model import SHIPPED
from classifier.features import FEATURES
from classifier.model import Dataset, load_model, load_predictor, save_model, train
from classifier.model.numpy_estimators import NotExportable, NumpyTorqueBins, export_bins
from classifier.model.persistence import FORMAT_VERSION, MANIFEST, PAYLOAD, ModelFileError
from classifier.model.torque_model import TorqueBinClassifier, distribution_families
from classifier.severity import severity_of

COLS = ["p_severe", "p_loose", "p_tight", "p_loosened", "torque_nm", "torque_low_nm", "torque_high_nm"]


def _torques(n, rng):
    return np.exp(rng.uniform(np.log(0.5), np.log(12.0), n))


def _features(torque, rng, p=4, noise=0.3):
    """p features, each a different function of log torque plus noise."""
    lt = np.log(torque)[:, None]
    return np.hstack([np.cos(k * lt) + k * lt for k in range(1, p + 1)]) + noise * rng.standard_normal((len(torque), p))


@pytest.mark.parametrize("family", ["logistic", "knn"])
def test_numpy_estimator_agrees_with_scikit_learn(family):
    rng = np.random.default_rng(3)
    t = _torques(700, rng)
    X = _features(t, rng)
    fitted = TorqueBinClassifier(distribution_families()[family]).fit(X, t)
    fast = NumpyTorqueBins.from_parts(*export_bins(fitted))
    Q = np.vstack([_features(_torques(300, rng), rng), X[:5]])       # new rows, and training rows (distance 0)
    ref, got = fitted.predict_proba(Q), fast.predict_proba(Q)
    assert np.allclose(got, ref, rtol=1e-12, atol=1e-15)
    assert np.allclose(got.sum(axis=1), 1.0)
    d_ref, d_got = fitted.predict_distribution(Q), fast.predict_distribution(Q)
    assert np.allclose(d_got.median(), d_ref.median(), rtol=1e-12)


def test_binary_logistic_and_constant_bins():
    rng = np.random.default_rng(4)
    t = np.where(rng.random(300) < 0.5, 1.0, 10.0)                   # two torque bins only
    X = np.log(t)[:, None] + 0.5 * rng.standard_normal((300, 1))
    fitted = TorqueBinClassifier(distribution_families()["logistic"]).fit(X, t)
    assert len(fitted.estimator_.classes_) == 2
    fast = NumpyTorqueBins.from_parts(*export_bins(fitted))
    Q = np.linspace(-1, 3, 41)[:, None]
    assert np.allclose(fast.predict_proba(Q), fitted.predict_proba(Q), rtol=1e-12, atol=1e-15)
    one = TorqueBinClassifier(distribution_families()["logistic"]).fit(X[:10], np.full(10, 5.0))
    assert np.array_equal(NumpyTorqueBins.from_parts(*export_bins(one)).predict_proba(Q),
                          one.predict_proba(Q))


def test_tree_family_has_no_numpy_path():
    rng = np.random.default_rng(5)
    t = _torques(200, rng)
    fitted = TorqueBinClassifier(distribution_families()["hist_gb"]).fit(_features(t, rng), t)
    with pytest.raises(NotExportable):
        export_bins(fitted)


def _dataset(n, seed):
    """A generator-contract frame whose features are noisy functions of log torque (two rows per assembly)."""
    rng = np.random.default_rng(seed)
    torque = np.repeat(_torques((n + 1) // 2, rng), 2)[:n]
    coef = np.random.default_rng(11).normal(size=(len(FEATURES), 2))
    data = {f.name: (np.full(n, 1.0 if f.name == "level_lo_g" else 2.0) if f.context
                     else a + b * np.log(torque) + 0.1 * rng.standard_normal(n))
            for (a, b), f in zip(coef, FEATURES)}
    frame = pd.DataFrame(data).assign(torque_nm=torque, severity=severity_of(torque),
                                      group=[f"a{seed}-{i // 2}" for i in range(n)], status="ok",
                                      sample_id=[f"r{seed}-{i}" for i in range(n)])
    return Dataset(frame)


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    d = tmp_path_factory.mktemp("numpy")
    data = _dataset(240, seed=1)
    out = {}
    for fams in (["logistic"], ["knn"], ["hist_gb"]):
        m = train(data=data, feature_sets=["two_level_peak", "one_level_peak"], families=fams, n_splits=3)
        out[fams[0]] = save_model(m, d / f"{fams[0]}.clamp-model")
    return out


@pytest.mark.parametrize("family", ["logistic", "knn"])
def test_numpy_path_gives_the_skops_answers(models, family):
    full, fast = load_model(models[family]), load_predictor(models[family])
    assert fast.prediction_path == "numpy" and [s.family for s in fast.set_models] == [family, family]
    frame = _dataset(200, seed=2).frame
    frame.loc[frame.index[:20], "f_res_lo_hz"] = 1e4                  # some rows far out of the domain
    frame.loc[frame.index[20:40], "T_peak_hi"] = np.nan               # some on the smaller feature set
    a, b = full.predict_frame(frame), fast.predict_frame(frame)
    assert np.allclose(b[COLS].to_numpy(float), a[COLS].to_numpy(float), rtol=1e-12, atol=1e-15, equal_nan=True)
    for c in ("severity_set", "best_guess", "ood", "reasons", "feature_set", "confident"):
        assert (a[c] == b[c]).all(), c
    assert a["ood"][:20].all() and set(a["feature_set"][20:40]) == {"one_level_peak"}


def test_a_family_without_numpy_path_falls_back_to_skops_and_says_so(models):
    m = load_predictor(models["hist_gb"])
    assert m.prediction_path.startswith("skops") and "hist_gb" in m.prediction_path
    frame = _dataset(40, seed=3).frame
    assert np.allclose(m.predict_frame(frame)[COLS].to_numpy(float),
                       load_model(models["hist_gb"]).predict_frame(frame)[COLS].to_numpy(float))


def test_shipped_model_numpy_and_skops_paths_agree():
    """On synthetic feature vectors spread over each feature set's training domain (from its own domain
    check: median +- 2 robust sd), and some beyond it."""
    full, fast = load_model(SHIPPED), load_predictor(SHIPPED)
    assert fast.prediction_path == "numpy" and full.feature_sets == fast.feature_sets
    rng = np.random.default_rng(0)
    for s_full, s_fast in zip(full.set_models, fast.set_models):
        g = s_fast.guard
        X = g.center + 2 * g.scale * rng.standard_normal((400, len(g.center)))
        X[:10] += 8 * g.scale
        a, b = s_full.answer(X), s_fast.answer(X)
        for k in a:
            assert np.allclose(b[k], a[k], rtol=1e-12, atol=1e-15), (s_full.name, k)
        assert [s_full.guard.check(x) for x in X] == [g.check(x) for x in X]


def _members(path):
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist()}


def _write(path, members):
    with zipfile.ZipFile(path, "w") as z:
        for n, data in members.items():
            z.writestr(n, data)
    return path


def test_the_numpy_part_is_checksummed(models, tmp_path):
    m = _members(models["logistic"])
    manifest = json.loads(m[MANIFEST])
    assert manifest["format_version"] == FORMAT_VERSION == 3
    assert manifest["numpy_sha256"]["predict.npz"] == hashlib.sha256(m["predict.npz"]).hexdigest()
    bad = dict(m)
    b = bytearray(bad["predict.npz"])
    b[len(b) // 2] ^= 0xFF
    bad["predict.npz"] = bytes(b)
    with pytest.raises(ModelFileError, match="predict.npz checksum mismatch"):
        load_predictor(_write(tmp_path / "t.clamp-model", bad))


def test_pickled_arrays_are_refused_even_with_a_matching_checksum(models, tmp_path):
    m = _members(models["logistic"])
    with np.load(io.BytesIO(m["predict.npz"])) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["s0.class_prior"] = np.array([{"not": "numbers"}], dtype=object)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    m["predict.npz"] = buf.getvalue()
    manifest = json.loads(m[MANIFEST])
    manifest["numpy_sha256"]["predict.npz"] = hashlib.sha256(m["predict.npz"]).hexdigest()
    m[MANIFEST] = json.dumps(manifest).encode()
    with pytest.raises(ModelFileError, match="numpy part could not be read"):
        load_predictor(_write(tmp_path / "p.clamp-model", m))


def test_format_2_files_are_read_through_skops_and_format_1_refused(models, tmp_path):
    m = _members(models["logistic"])
    manifest = json.loads(m[MANIFEST])
    payload = sio.loads(m[PAYLOAD], trusted=sio.get_untrusted_types(data=m[PAYLOAD]))
    payload["format_version"] = 2
    blob = sio.dumps(payload)
    manifest.update(format_version=2, payload_sha256=hashlib.sha256(blob).hexdigest())
    del manifest["numpy_sha256"]
    old = _write(tmp_path / "v2.clamp-model", {MANIFEST: json.dumps(manifest).encode(), PAYLOAD: blob})
    model = load_predictor(old)
    assert model.prediction_path.startswith("skops") and "version 2) has no numpy part" in model.prediction_path
    assert model.feature_sets == load_model(models["logistic"]).feature_sets
    manifest["format_version"] = 1
    older = _write(tmp_path / "v1.clamp-model", {MANIFEST: json.dumps(manifest).encode(), PAYLOAD: blob})
    for load in (load_model, load_predictor):
        with pytest.raises(ModelFileError, match="format version 1 predates"):
            load(older)

