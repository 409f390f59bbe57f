"""The content checks of a model file's numpy part (classifier/model/file_validation.py) on a small hand-made
part of one feature set with 2 features: each documented rule (its module docstring's table) refused with its
exact one-line message, and its edge accepted (levels at 0 and 1, a scale of exactly 1e-12, a magnitude of
exactly 1e12, a bin prior summing to 1 within 1e-6, k = n neighbours, 14 bins). No model is trained."""
import copy

import numpy as np
import pytest

from classifier.model import file_validation as fv
from classifier.model.file_validation import Invalid, check_array, check_level, check_numpy_part, manifest_sets

MANIFEST = {"feature_sets": [{"name": "s", "features": [{"name": "a", "unit": "Hz"}, {"name": "b", "unit": "1"}]}]}


def part(kind="logistic", n_classes=3, n_train=5):
    """(meta, arrays) of a valid numpy part of MANIFEST's one set, estimator ``kind``."""
    entry = {"name": "s", "features": ["a", "b"], "family": kind,
             "calibration": {"coverage": 0.9, "interval_level": 0.9, "set_levels": [0.1, 0.5, 0.8]},
             "guard": {"feature_names": ["a", "b"], "units": ["Hz", "1"], "tolerance": 1.0, "joint_factor": 1.5,
                       "joint_limit": 10.0},
             "estimator": {"kind": kind, "smoothing": 0.01}, "no_numpy_path": None}
    a = {"class_prior": np.array([0.2, 0.3, 0.5]), "low": np.zeros(2), "high": np.ones(2), "scale": np.ones(2),
         "center": np.full(2, 0.5), "mean_z": np.zeros(2), "precision": np.eye(2),
         "est.bins": np.arange(n_classes, dtype=np.int64), "est.bin_prior": np.full(14, 1 / 14)}
    if kind in ("logistic", "knn"):
        a.update({"est.mean": np.zeros(2), "est.scale": np.ones(2), "est.classes": np.arange(n_classes)})
    if kind == "logistic":
        rows = 1 if n_classes == 2 else n_classes
        a.update({"est.coef": np.ones((rows, 2)), "est.intercept": np.zeros(rows)})
    if kind == "knn":
        a.update({"est.train": np.zeros((n_train, 2)), "est.labels": np.arange(n_train) % n_classes,
                  "est.k": np.array(3)})
    return {"layout": 1, "coverage": 0.9, "sets": [entry]}, {f"s0.{k}": v for k, v in a.items()}


def refusal(meta, arrays, manifest=MANIFEST) -> str:
    with pytest.raises(Invalid) as err:
        check_numpy_part(manifest, meta, arrays)
    assert "\n" not in str(err.value)
    return str(err.value)


@pytest.mark.parametrize("kind, n_classes", [("logistic", 3), ("logistic", 2), ("knn", 3), ("constant", 1)])
def test_valid_parts_pass(kind, n_classes):
    meta, arrays = part(kind, n_classes)
    assert check_numpy_part(MANIFEST, meta, arrays) is None


def test_a_set_without_estimator_needs_its_reason():
    meta, arrays = part()
    meta["sets"][0].update(estimator=None, no_numpy_path="family hist_gb: no numpy path")
    arrays = {k: v for k, v in arrays.items() if ".est." not in k}
    check_numpy_part(MANIFEST, meta, arrays)
    meta["sets"][0]["no_numpy_path"] = None
    assert refusal(meta, arrays) == "predict.json sets[0].estimator: missing, and no reason why (no_numpy_path)"


def _set(path, value):
    """A change of the meta: ``path`` a tuple of keys from sets[0]."""
    def change(meta, arrays):
        d = meta["sets"][0]
        for k in path[:-1]:
            d = d[k]
        d[path[-1]] = value
    return change


def _arr(key, value):
    def change(meta, arrays):
        arrays[f"s0.{key}"] = value
    return change


def _drop(key):
    def change(meta, arrays):
        del arrays[f"s0.{key}"]
    return change


W = "predict.json sets[0]"
A = "predict.npz s0."
CASES = [
    # the set's entry
    (_set(("name",), "t"), f"{W}.name: 't', the manifest says 's'"),
    (_set(("features",), ["b", "a"]), f"{W}.features: not the manifest's features of s"),
    (_set(("calibration",), [0.9]), f"{W}.calibration: not a table"),
    (_set(("calibration", "coverage"), 1.0), f"{W}.calibration.coverage: 1.0 is outside (0, 1)"),
    (_set(("calibration", "coverage"), 0), f"{W}.calibration.coverage: 0.0 is outside (0, 1)"),
    (_set(("calibration", "interval_level"), 1.01), f"{W}.calibration.interval_level: 1.01 is outside [0, 1]"),
    (_set(("calibration", "interval_level"), float("nan")), f"{W}.calibration.interval_level: nan is outside [0, 1]"),
    (_set(("calibration", "interval_level"), "0.9"), f"{W}.calibration.interval_level: '0.9' is not a number"),
    (_set(("calibration", "interval_level"), True), f"{W}.calibration.interval_level: True is not a number"),
    (_set(("calibration", "set_levels"), [0.1, 0.5]),
     f"{W}.calibration.set_levels: expected 3 levels, found [0.1, 0.5]"),
    (_set(("calibration", "set_levels"), None), f"{W}.calibration.set_levels: expected 3 levels, found None"),
    (_set(("calibration", "set_levels"), [0.125] * 12),
     f"{W}.calibration.set_levels: expected 3 levels, found [0.125, 0.125, 0.125, 0.125, 0.125, 0.125, 0.125, 0.125, "),
    (_set(("calibration", "set_levels"), [0.1, -0.5, 0.8]), f"{W}.calibration.set_levels[1]: -0.5 is outside [0, 1]"),
    (_set(("calibration", "set_levels"), [0.1, 0.5, 2]), f"{W}.calibration.set_levels[2]: 2.0 is outside [0, 1]"),
    (_set(("guard",), "guard"), f"{W}.guard: not a table"),
    (_set(("guard", "feature_names"), ["a"]), f"{W}.guard.feature_names: not the set's features"),
    (_set(("guard", "units"), ["kHz", "1"]), f"{W}.guard.units: not the manifest's units of the features"),
    (_set(("guard", "tolerance"), -1), f"{W}.guard.tolerance: -1.0 is outside [0, 1e+12]"),
    (_set(("guard", "joint_factor"), None), f"{W}.guard.joint_factor: None is not a number"),
    (_set(("guard", "joint_limit"), 2e12), f"{W}.guard.joint_limit: 2000000000000.0 is outside [0, 1e+12]"),
    (_set(("estimator",), ["logistic"]), f"{W}.estimator: not a table"),
    (_set(("estimator", "smoothing"), 1.5), f"{W}.estimator.smoothing: 1.5 is outside [0, 1]"),
    (_set(("estimator", "kind"), "tree"), f"{W}.estimator.kind: 'tree' is not logistic, knn or constant"),
    # the guard's arrays
    (_drop("low"), f"{A}low: missing"),
    (_drop("mean_z"), f"{A}mean_z: missing"),
    (_arr("high", np.ones(3)), f"{A}high: shape (3,), expected (2,)"),
    (_arr("center", np.array(["x", "y"])), f"{A}center: dtype <U1, expected float"),
    (_arr("center", np.array([True, False])), f"{A}center: dtype bool, expected float"),
    (_arr("low", np.array([np.nan, np.inf])), f"{A}low: 2 value(s) not finite"),
    (_arr("low", np.array([0.0, -np.inf])), f"{A}low: 1 value(s) not finite"),
    (_arr("low", np.array([0.0, -2e12])), f"{A}low: values beyond 1e+12 in magnitude (largest 2e+12)"),
    (_arr("scale", np.array([1.0, 0.0])), f"{A}scale: 1 value(s) below 1e-12"),
    (_arr("scale", np.array([-1.0, 1e-13])), f"{A}scale: 2 value(s) below 1e-12"),
    (_arr("precision", np.eye(3)), f"{A}precision: shape (3, 3), expected (2, 2)"),
    (_drop("precision"), f"{A}precision: missing"),
    (_arr("class_prior", np.array([0.5, 0.5])), f"{A}class_prior: shape (2,), expected (3,)"),
    (_arr("class_prior", np.array([0.5, 0.6, -0.1])), f"{A}class_prior: negative values"),
    (_arr("class_prior", [0.2, 0.3, 0.5]), f"{A}class_prior: not an array (list)"),
    # the estimator's arrays
    (_arr("est.bins", np.array([0.0, 1.0, 2.0])), f"{A}est.bins: dtype float64, expected integer"),
    (_arr("est.bins", np.zeros((2, 2), int)), f"{A}est.bins: shape (2, 2), expected (4,)"),
    (_arr("est.bins", np.zeros(0, int)), f"{A}est.bins: 0 bins, expected 1 to 14"),
    (_arr("est.bins", np.arange(15)), f"{A}est.bins: 15 bins, expected 1 to 14"),
    (_arr("est.bins", np.array([0, 1, 14])), f"{A}est.bins: values outside [0, 14)"),
    (_arr("est.bins", np.array([-1, 1, 2])), f"{A}est.bins: values outside [0, 14)"),
    (_arr("est.bins", np.array([1, 1, 2])), f"{A}est.bins: repeated values"),
    (_drop("est.bins"), f"{A}est.bins: missing"),
    (_arr("est.bin_prior", np.full(14, 1.1 / 14)), f"{A}est.bin_prior: not a probability vector (sum 1.1)"),
    (_arr("est.bin_prior", np.r_[-0.05, 0.05 + 2 / 14, np.full(12, 1 / 14)]),
     f"{A}est.bin_prior: not a probability vector (sum 1)"),
    (_arr("est.bin_prior", np.full(13, 1 / 13)), f"{A}est.bin_prior: shape (13,), expected (14,)"),
    (_arr("est.bin_prior", np.r_[1 + 2e-6, np.zeros(13)]), f"{A}est.bin_prior: not a probability vector (sum 1)"),
    (_arr("est.mean", np.zeros(3)), f"{A}est.mean: shape (3,), expected (2,)"),
    (_arr("est.scale", np.array([1.0, 1e-13])), f"{A}est.scale: 1 value(s) below 1e-12"),
    (_drop("est.scale"), f"{A}est.scale: missing"),
    (_arr("est.classes", np.array([4])), f"{A}est.classes: 1 class(es), expected at least 2"),
    (_arr("est.classes", np.array([0, 1, 14])), f"{A}est.classes: values outside [0, 14)"),
    (_arr("est.classes", np.array([0, 2, 2])), f"{A}est.classes: repeated values"),
    (_arr("est.classes", np.array([0.0, 1.0, 2.0])), f"{A}est.classes: dtype float64, expected integer"),
    (_arr("est.coef", np.ones((2, 2))), f"{A}est.coef: shape (2, 2), expected (3, 2)"),
    (_arr("est.coef", np.ones((3, 3))), f"{A}est.coef: shape (3, 3), expected (3, 2)"),
    (_arr("est.intercept", np.zeros(2)), f"{A}est.intercept: shape (2,), expected (3,)"),
    (_drop("est.intercept"), f"{A}est.intercept: missing"),
]


@pytest.mark.parametrize("change, message", CASES, ids=[m.split(": ", 1)[0] + "|" + m.split(": ", 1)[1][:30]
                                                         for _, m in CASES])
def test_refusals(change, message):
    meta, arrays = part()
    change(meta, arrays)
    assert refusal(meta, arrays).startswith(message)


def test_a_long_level_list_is_cut_at_60_characters():
    meta, arrays = part()
    meta["sets"][0]["calibration"]["set_levels"] = [0.125] * 12
    msg = refusal(meta, arrays)
    assert msg == f"{W}.calibration.set_levels: expected 3 levels, found " + repr([0.125] * 12)[:60]


@pytest.mark.parametrize("change, message", [
    (_arr("est.coef", np.ones((2, 2))), f"{A}est.coef: shape (2, 2), expected (1, 2)"),
    (_arr("est.intercept", np.zeros(2)), f"{A}est.intercept: shape (2,), expected (1,)"),
])
def test_binary_logistic_has_one_row(change, message):
    meta, arrays = part("logistic", 2)
    change(meta, arrays)
    assert refusal(meta, arrays) == message


@pytest.mark.parametrize("change, message", [
    (_arr("est.train", np.zeros((4, 2))), f"{A}est.train: shape (4, 2), expected (5, 2)"),
    (_arr("est.train", np.zeros((5, 3))), f"{A}est.train: shape (5, 3), expected (5, 2)"),
    (_arr("est.labels", np.array([0, 1, 2, 3, 0])), f"{A}est.labels: values outside [0, 3)"),
    (_arr("est.labels", np.array([0, 1, 2, -1, 0])), f"{A}est.labels: values outside [0, 3)"),
    (_arr("est.labels", np.zeros(5)), f"{A}est.labels: dtype float64, expected integer"),
    (_arr("est.k", np.array(0)), f"{A}est.k: 0 neighbours of 5 training rows"),
    (_arr("est.k", np.array(6)), f"{A}est.k: 6 neighbours of 5 training rows"),
    (_arr("est.k", np.array([3])), f"{A}est.k: shape (1,), expected ()"),
    (_arr("est.k", np.array(3.0)), f"{A}est.k: dtype float64, expected integer"),
    (_drop("est.k"), f"{A}est.k: missing"),
])
def test_knn_refusals(change, message):
    meta, arrays = part("knn")
    change(meta, arrays)
    assert refusal(meta, arrays) == message


def test_edges_accepted():
    for kind, change in [
        ("logistic", _set(("calibration", "set_levels"), [0, 1, 0.5])),
        ("logistic", _set(("calibration", "interval_level"), 1)),
        ("logistic", _set(("calibration", "interval_level"), np.float32(0.5))),
        ("logistic", _set(("calibration", "interval_level"), np.int64(0))),
        ("logistic", _set(("guard", "joint_limit"), 1e12)),
        ("logistic", _set(("guard", "tolerance"), 0)),
        ("logistic", _set(("estimator", "smoothing"), 1)),
        ("logistic", _arr("scale", np.array([1e-12, 1.0]))),
        ("logistic", _arr("low", np.array([1e12, -1e12]))),
        ("logistic", _arr("low", np.array([0, 1]))),                          # integers are numbers
        ("logistic", _arr("low", np.array([0, 1], np.uint8))),
        ("logistic", _arr("est.bins", np.arange(14))),
        ("logistic", _arr("est.bins", np.array([13], np.uint16))),
        ("logistic", _arr("est.bin_prior", np.r_[1 + 5e-7, np.zeros(13)])),
        ("logistic", _arr("class_prior", np.array([0.0, 0.5, 0.5]))),
        ("logistic", _arr("est.classes", np.array([13, 0, 7]))),
        ("knn", _arr("est.k", np.array(5))),
        ("knn", _arr("est.k", np.array(1))),
        ("knn", _arr("est.k", np.int64(2))),                                   # a numpy scalar, not an array
        ("knn", _arr("est.labels", np.array([2, 2, 2, 0, 0]))),
    ]:
        meta, arrays = part(kind)
        change(meta, arrays)
        check_numpy_part(MANIFEST, meta, arrays)


@pytest.mark.parametrize("change, message", [
    (lambda m, a: m.clear() or m.update(sets=None), "predict.json coverage: None is not a number"),
    (lambda m, a: m.update(coverage=1.0), "predict.json coverage: 1.0 is outside (0, 1)"),
    (lambda m, a: m.update(sets=None), "predict.json sets: no feature sets, the manifest has 1"),
    (lambda m, a: m.update(sets=m["sets"] * 2), "predict.json sets: 2 feature sets, the manifest has 1"),
    (lambda m, a: m.update(sets=[]), "predict.json sets: 0 feature sets, the manifest has 1"),
    (lambda m, a: a.update({"s1.low": np.zeros(2)}), "predict.npz s1.low: not an array of any feature set"),
    (lambda m, a: a.update({"junk": np.zeros(2)}), "predict.npz junk: not an array of any feature set"),
    (lambda m, a: m["sets"].__setitem__(0, "set"), "predict.json sets[0]: not a table"),
])
def test_part_refusals(change, message):
    meta, arrays = part()
    change(meta, arrays)
    assert refusal(meta, arrays) == message


def test_meta_not_a_table_and_other_part_names():
    _, arrays = part()
    with pytest.raises(Invalid, match=r"^predict\.json: not a table$"):
        check_numpy_part(MANIFEST, ["sets"], arrays)
    meta, arrays = part()
    arrays["s0.low"] = np.ones(5)
    with pytest.raises(Invalid) as err:
        check_numpy_part(MANIFEST, meta, arrays, "P.json", "P.npz")
    assert str(err.value) == "P.npz s0.low: shape (5,), expected (2,)"
    meta, arrays = part()
    meta["sets"][0]["name"] = "x"
    with pytest.raises(Invalid) as err:
        check_numpy_part(MANIFEST, meta, arrays, "P.json", "P.npz")
    assert str(err.value) == "P.json sets[0].name: 'x', the manifest says 's'"


def test_two_sets_are_checked_each_with_its_own_arrays():
    man = copy.deepcopy(MANIFEST)
    man["feature_sets"].append({"name": "t", "features": [{"name": "c", "unit": "g"}]})
    meta, arrays = part()
    meta2, arrays2 = part()
    e = meta2["sets"][0]
    e.update(name="t", features=["c"])
    e["guard"].update(feature_names=["c"], units=["g"])
    arrays2 = {"s1." + k[3:]: (v[:1] if v.shape == (2,) else v[:1, :1] if v.shape == (2, 2) else
                               v[:, :1] if k.endswith("coef") else v) for k, v in arrays2.items()}
    meta["sets"].append(e)
    both = {**arrays, **arrays2}
    check_numpy_part(man, meta, both)
    both["s1.precision"] = np.eye(2)
    assert refusal(meta, both, man) == "predict.npz s1.precision: shape (2, 2), expected (1, 1)"


@pytest.mark.parametrize("manifest, message", [
    ({}, "manifest.json feature_sets: missing or empty"),
    ({"feature_sets": []}, "manifest.json feature_sets: missing or empty"),
    ({"feature_sets": {"name": "s"}}, "manifest.json feature_sets: missing or empty"),
    ({"feature_sets": ["s"]}, "manifest.json feature_sets[0]: no feature list"),
    ({"feature_sets": [{"name": "s"}]}, "manifest.json feature_sets[0]: no feature list"),
    ({"feature_sets": [{"name": "s", "features": []}]}, "manifest.json feature_sets[0]: no feature list"),
    ({"feature_sets": [{"name": "s", "features": ["a"]}]}, "manifest.json feature_sets[0]: no feature list"),
    ({"feature_sets": [MANIFEST["feature_sets"][0], {"name": "s", "features": [{"name": 3, "unit": "g"}]}]},
     "manifest.json feature_sets[1]: a set, feature or unit name that is not text"),
    ({"feature_sets": [{"name": "s", "features": [{"name": "a"}]}]},
     "manifest.json feature_sets[0]: a set, feature or unit name that is not text"),
    ({"feature_sets": [{"features": [{"name": "a", "unit": "g"}]}]},
     "manifest.json feature_sets[0]: a set, feature or unit name that is not text"),
])
def test_manifest_sets_refusals(manifest, message):
    with pytest.raises(Invalid) as err:
        manifest_sets(manifest)
    assert str(err.value) == message


def test_manifest_sets():
    assert manifest_sets(MANIFEST) == [("s", ["a", "b"], ["Hz", "1"])]


def test_check_array_and_level_directly():
    a = check_array({"x": np.float64(2.5)}, "x", (), "f", "w.")
    assert isinstance(a, np.ndarray) and a.shape == () and float(a) == 2.5
    assert check_array({"x": np.zeros(0)}, "x", (0,), "f", "w.").shape == (0,)
    with pytest.raises(Invalid, match=r"^w\.x: not an array \(str\)$"):
        check_array({"x": "1.0"}, "x", (), "f", "w.")
    assert check_level(1, "w") == 1.0 and type(check_level(1, "w")) is float
    assert check_level(0.5, "w", open_ends=True) == 0.5
    assert check_level(5.0, "w", 5.0, 6.0) == 5.0 and check_level(6.0, "w", 5.0, 6.0) == 6.0
    for bad, msg in [(0.0, "w: 0.0 is outside (0, 1)"), (1, "w: 1.0 is outside (0, 1)"),
                     (float("inf"), "w: inf is outside (0, 1)")]:
        with pytest.raises(Invalid) as err:
            check_level(bad, "w", open_ends=True)
        assert str(err.value) == msg
    with pytest.raises(Invalid) as err:
        check_level(4.9, "w", 5.0, 6.5)
    assert str(err.value) == "w: 4.9 is outside [5, 6.5]"
    with pytest.raises(Invalid) as err:
        check_level(np.inf, "w", 0.0, np.inf)
    assert str(err.value) == "w: inf is outside [0, inf]"


def test_limits_as_documented():
    assert fv.MAX_MAGNITUDE == 1e12 and fv.MIN_SCALE == 1e-12
    assert fv.GUARD_VECTORS == ("low", "high", "scale", "center", "mean_z")


# --- a baseline model's state (check_baseline) on a stand-in with a real guard and torque estimator ----------

class Width:
    def __init__(self, n):
        self.n_features_in_ = n


class Cal:
    coverage, interval_level_, set_levels_ = 0.9, 0.9, [0.1, 0.5, 0.8]


def baseline_state():
    from types import SimpleNamespace

    from classifier.model.ood import DomainGuard
    from classifier.model.torque_model import TorqueBinClassifier

    X = np.random.default_rng(0).normal(size=(60, 2))
    return SimpleNamespace(
        input_names=["a", "b"], coverage=0.9, false_alarm=0.02, calibration_=Cal(),
        distribution_=TorqueBinClassifier(None).fit(X, np.full(60, 5.0)),           # one bin: "constant"
        class_prior_=np.array([0.2, 0.3, 0.5]), guard_=DomainGuard().fit(X, feature_names=["a", "b"]),
        loss_models_=[Width(2), Width(2), Width(2)], change_model_=None, change_columns_=None,
        change_threshold_=0.4, loss_widen_nm_=0.1, prior_loosened_=0.3)


BASE_MANIFEST = {"inputs": ["a", "b"]}
P = "payload.skops"


def _b(**changes):
    def change(m):
        for k, v in changes.items():
            setattr(m, k, v)
    return change


@pytest.mark.parametrize("change, manifest, message", [
    (None, {}, "manifest.json inputs: missing or not a list of names"),
    (None, {"inputs": []}, "manifest.json inputs: missing or not a list of names"),
    (None, {"inputs": "ab"}, "manifest.json inputs: missing or not a list of names"),
    (None, {"inputs": ["a", 2]}, "manifest.json inputs: missing or not a list of names"),
    (None, {"inputs": ["b", "a"]}, f"{P} inputs: not the manifest's inputs"),
    (_b(input_names=None), None, f"{P} view/columns: not a baseline model's (TypeError)"),
    (_b(coverage=1.0), None, f"{P} coverage: 1.0 is outside (0, 1)"),
    (_b(false_alarm=0.0), None, f"{P} false_alarm: 0.0 is outside (0, 1)"),
    (_b(false_alarm=None), None, f"{P} false_alarm: None is not a number"),
    (_b(calibration_=None), None, f"{P} calibration_.coverage: None is not a number"),
    (_b(guard_=None), None, f"{P} guard_: not a domain guard (AttributeError)"),
    (_b(distribution_=None), None, f"{P} distribution_: not a torque-bin model (AttributeError)"),
    (_b(class_prior_=np.array([0.5, 0.5])), None, f"{P} class_prior_: shape (2,), expected (3,)"),
    (_b(class_prior_=None), None, f"{P} class_prior_: dtype object, expected float"),
    (_b(loss_models_=[Width(2)] * 2), None, f"{P} loss_models_: expected 3 quantile models"),
    (_b(loss_models_=(Width(2),) * 3), None, f"{P} loss_models_: expected 3 quantile models"),
    (_b(loss_models_=[Width(2), Width(3), Width(2)]), None,
     f"{P} loss_models_[1]: takes 3 inputs, the manifest lists 2"),
    (_b(loss_models_=[Width(2), Width(2), object()]), None,
     f"{P} loss_models_[2]: takes None inputs, the manifest lists 2"),
    (_b(change_model_=Width(3)), None, f"{P} change_model_: takes 3 inputs, the manifest lists 2"),
    (_b(change_model_=Width(2), change_columns_=[1]), None, f"{P} change_model_: takes 2 inputs, the manifest lists 1"),
    (_b(change_model_=Width(1), change_columns_=[2]), None,
     f"{P} change_columns_: [2] is not a list of distinct input indices below 2"),
    (_b(change_model_=Width(1), change_columns_=[-1]), None,
     f"{P} change_columns_: [-1] is not a list of distinct input indices below 2"),
    (_b(change_model_=Width(2), change_columns_=[1, 1]), None,
     f"{P} change_columns_: [1, 1] is not a list of distinct input indices below 2"),
    (_b(change_model_=Width(0), change_columns_=[]), None,
     f"{P} change_columns_: [] is not a list of distinct input indices below 2"),
    (_b(change_model_=Width(1), change_columns_=["0"]), None,
     f"{P} change_columns_: ['0'] is not a list of distinct input indices below 2"),
    (_b(change_model_=Width(1), change_columns_="0"), None,
     f"{P} change_columns_: '0' is not a list of distinct input indices below 2"),
    (_b(change_threshold_=float("nan")), None, f"{P} change_threshold_: nan is not a number"),
    (_b(loss_widen_nm_=True), None, f"{P} loss_widen_nm_: True is not a number"),
    (_b(prior_loosened_="0.3"), None, f"{P} prior_loosened_: '0.3' is not a number"),
    (_b(prior_loosened_=None), None, f"{P} prior_loosened_: None is not a number"),
])
def test_baseline_state_refusals(change, manifest, message):
    m = baseline_state()
    if change:
        change(m)
    with pytest.raises(Invalid) as err:
        fv.check_baseline(BASE_MANIFEST if manifest is None else manifest, m)
    assert str(err.value) == message


def test_baseline_state_accepted():
    m = baseline_state()
    fv.check_baseline(BASE_MANIFEST, m)
    for change in (_b(change_model_=Width(1), change_columns_=[1]), _b(change_model_=Width(2), change_columns_=(0, 1)),
                   _b(change_model_=Width(1), change_columns_=[np.int64(0)]), _b(change_model_=Width(2)),
                   _b(change_threshold_=np.inf), _b(loss_widen_nm_=np.float64(0.2)), _b(prior_loosened_=0),
                   _b(calibration_=type("C", (), {"coverage": 0.5, "interval_level_": 0.9, "set_levels_": None})),):
        m = baseline_state()
        change(m)
        if getattr(m.calibration_, "set_levels_", 1) is None:
            with pytest.raises(Invalid, match="set_levels: expected 3 levels, found \\[\\]"):
                fv.check_baseline(BASE_MANIFEST, m)
            continue
        fv.check_baseline(BASE_MANIFEST, m)
    m = baseline_state()
    m.coverage = 2.0
    with pytest.raises(Invalid) as err:
        fv.check_baseline(BASE_MANIFEST, m, part="B.skops")
    assert str(err.value) == "B.skops coverage: 2.0 is outside (0, 1)"


def test_baseline_state_with_a_real_torque_estimator():
    from classifier.model.torque_model import TorqueBinClassifier, distribution_families

    rng = np.random.default_rng(1)
    t = np.exp(rng.uniform(np.log(0.5), np.log(12), 120))
    X = np.column_stack([np.log(t), rng.normal(size=120)])
    m = baseline_state()
    m.distribution_ = TorqueBinClassifier(distribution_families()["logistic"]).fit(X, t)
    fv.check_baseline(BASE_MANIFEST, m)
    m.distribution_ = TorqueBinClassifier(distribution_families()["logistic"]).fit(X[:, :1], t)
    with pytest.raises(Invalid) as err:
        fv.check_baseline(BASE_MANIFEST, m)
    assert str(err.value) == f"{P} distribution_.mean: shape (1,), expected (2,)"
    m.distribution_ = TorqueBinClassifier(None)
    m.distribution_.smoothing, m.distribution_.bins_, m.distribution_.bin_prior_ = 0.01, [3], np.full(14, 1 / 14)
    m.distribution_.estimator_ = Width(2)                       # no numpy path (a tree model): its width checked
    fv.check_baseline(BASE_MANIFEST, m)
    m.distribution_.estimator_ = Width(5)
    with pytest.raises(Invalid) as err:
        fv.check_baseline(BASE_MANIFEST, m)
    assert str(err.value) == f"{P} distribution_: takes 5 inputs, the manifest lists 2"


# --- the skops payload's fitted sets (check_set_models) ------------------------------------------------------

@pytest.fixture(scope="module")
def fitted_sets(synthetic_model, tmp_path_factory):
    from classifier.model.persistence import read_manifest, save_model

    path = save_model(synthetic_model, tmp_path_factory.mktemp("sets") / "m.clamp-model")
    return read_manifest(path), synthetic_model.set_models


def test_fitted_sets_against_the_manifest(fitted_sets):
    man, sets = fitted_sets
    assert fv.check_set_models(man, sets) is None
    with pytest.raises(Invalid) as err:
        fv.check_set_models(man, sets[:1])
    assert str(err.value) == "payload.skops: 1 feature sets, the manifest has 2"
    with pytest.raises(Invalid) as err:
        fv.check_set_models(man, sets * 2, part="P")
    assert str(err.value) == "P: 4 feature sets, the manifest has 2"


def test_a_fitted_set_with_wrong_arrays_names_the_set(fitted_sets):
    man, sets = fitted_sets
    s = copy.copy(sets[0])
    s.class_prior = np.array([0.5, 0.5])
    with pytest.raises(Invalid) as err:
        fv.check_set_models(man, [s, sets[1]])
    assert str(err.value) == "payload.skops set two_level_hysteresis: s0.class_prior: shape (2,), expected (3,)"
    s.class_prior = sets[0].class_prior
    s.calibration = None
    with pytest.raises(Invalid) as err:
        fv.check_set_models(man, [s, sets[1]], part="P")
    assert str(err.value) == ("P set two_level_hysteresis: not a fitted feature set (AttributeError: 'NoneType' "
                              "object has no attribute 'coverage')")


def test_a_set_without_numpy_path_has_its_input_width_checked(fitted_sets):
    from classifier.model.torque_model import TorqueBinClassifier

    man, sets = fitted_sets
    p = len(sets[1].features)
    for width, ok in ((p, True), (p + 1, False), (None, True)):
        s = copy.copy(sets[1])
        d = TorqueBinClassifier(None)
        d.smoothing, d.bins_, d.bin_prior_ = 0.01, np.array([2, 3]), np.full(14, 1 / 14)
        d.estimator_ = Width(width) if width is not None else type("NoWidth", (), {})()
        s.distribution = d
        if ok:
            fv.check_set_models(man, [sets[0], s])
            continue
        with pytest.raises(Invalid) as err:
            fv.check_set_models(man, [sets[0], s])
        assert str(err.value) == f"payload.skops set one_level_peak: the estimator takes {p + 1} features, the set has {p}"


def test_a_fitted_set_with_wrong_levels_names_the_set_and_the_field(fitted_sets):
    from classifier.model.predictive import PredictiveCalibration

    man, sets = fitted_sets
    s = copy.copy(sets[0])
    s.calibration = PredictiveCalibration.from_levels(0.9, 0.9, [1.5, 0.5, 0.8])
    with pytest.raises(Invalid) as err:
        fv.check_set_models(man, [s, sets[1]])
    assert str(err.value) == ("payload.skops set two_level_hysteresis: sets[0].calibration.set_levels[0]: 1.5 is "
                              "outside [0, 1]")


def test_a_long_error_of_a_fitted_set_is_cut_at_120_characters(fitted_sets):
    class Broken:
        @property
        def coverage(self):
            raise RuntimeError("word " * 60)

    man, sets = fitted_sets
    s = copy.copy(sets[0])
    s.calibration = Broken()
    with pytest.raises(Invalid) as err:
        fv.check_set_models(man, [s, sets[1]])
    assert str(err.value) == ("payload.skops set two_level_hysteresis: not a fitted feature set (RuntimeError: "
                              + ("word " * 60).strip()[:120] + ")")
