"""Model and baseline files rewritten with checksums recomputed: refused with one ModelFileError line naming
the part, before use (issue 26)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from classifier.model.baseline_file import load_baseline_model
from classifier.model.persistence import ModelFileError, load_model, load_predictor
from tests.hostile import model_files as mf

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = [ROOT / "datasets/rig_samples/protocol_1g_up.tdms", ROOT / "datasets/rig_samples/protocol_2g_up.tdms"]


def _short_vector(a):
    a["s0.est.mean"] = a["s0.est.mean"][:7]


def _wrong_matrix(a):
    a["s0.precision"] = np.ones((3, 5))


def _nan_coef(a):
    a["s1.est.coef"] = a["s1.est.coef"].copy()
    a["s1.est.coef"][2, 3] = np.nan


def _string_array(a):
    a["s2.low"] = np.array(["x"] * 8)


def _class_out_of_range(a):
    a["s0.est.classes"] = a["s0.est.classes"] + 5


def _extra_array(a):
    a["s9.low"] = np.zeros(3)


CASES = {"short_vector": (_short_vector, "s0.est.mean: shape (7,), expected (29,)"),
         "wrong_matrix": (_wrong_matrix, "s0.precision: shape (3, 5), expected (29, 29)"),
         "nan_coef": (_nan_coef, "s1.est.coef: 1 value(s) not finite"),
         "string_array": (_string_array, "s2.low: dtype <U1, expected float"),
         "class_out_of_range": (_class_out_of_range, "s0.est.classes: values outside [0, 14)"),
         "extra_array": (_extra_array, "s9.low: not an array of any feature set")}


@pytest.mark.parametrize("case", sorted(CASES))
def test_tampered_arrays_are_refused_naming_the_part(tmp_path, case):
    change, expected = CASES[case]
    path = mf.with_arrays(tmp_path / "m.clamp-model", change)
    with pytest.raises(ModelFileError) as err:
        load_predictor(path)
    msg = str(err.value)
    assert "\n" not in msg and "predict.npz" in msg and expected in msg, msg


def test_cli_predict_with_wrong_shapes_exits_2_with_one_line(tmp_path):
    """The issue's run: a 29-vector replaced by 7 values, a 29x29 matrix by 3x5, NaN coefficients (today:
    internal error ValueError, exit 3)."""
    def change(a):
        _short_vector(a)
        _wrong_matrix(a)
        _nan_coef(a)
    path = mf.with_arrays(tmp_path / "m.clamp-model", change)
    run = subprocess.run([sys.executable, "-m", "classifier.cli", "predict", "--model", str(path), "--no-physics",
                          *map(str, SAMPLES)], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert run.returncode == 2, run.stderr
    lines = [ln for ln in run.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "predict.npz" in lines[0] and "shape" in lines[0], run.stderr


def _meta_change(change):
    import json
    parts = mf.members()
    meta = json.loads(parts["predict.json"])
    change(meta)
    parts["predict.json"] = json.dumps(meta).encode()
    return parts


@pytest.mark.parametrize("change, expected", [
    (lambda m: m["sets"][0]["calibration"].update(set_levels=[0.1, 1.7, 0.5]),
     "sets[0].calibration.set_levels[1]: 1.7 is outside [0, 1]"),
    (lambda m: m["sets"][1]["calibration"].update(interval_level=float("nan")), "interval_level: nan"),
    (lambda m: m["sets"][2]["guard"]["units"].__setitem__(0, "kHz"), "sets[2].guard.units"),
    (lambda m: m["sets"].pop(), "3 feature sets, the manifest has 4"),
    (lambda m: m["sets"][0]["features"].reverse(), "sets[0].features"),
])
def test_tampered_predict_json_is_refused(tmp_path, change, expected):
    path = mf.write(tmp_path / "m.clamp-model", _meta_change(change))
    with pytest.raises(ModelFileError, match="predict.json") as err:
        load_predictor(path)
    assert expected in str(err.value) and "\n" not in str(err.value)


def test_skops_path_validates_the_fitted_sets(tmp_path):
    """The skops payload is checked with the same rules: a payload whose sets disagree with the manifest's
    features (here the manifest's first set has lost a feature) is refused naming the payload."""
    import json
    parts = mf.members()
    man = json.loads(parts["manifest.json"])
    man["feature_sets"][0]["features"] = man["feature_sets"][0]["features"][:-1]
    parts["manifest.json"] = json.dumps(man).encode()
    path = mf.write(tmp_path / "m.clamp-model", parts)
    with pytest.raises(ModelFileError, match="payload") as err:
        load_model(path)
    assert "\n" not in str(err.value)


def test_shipped_files_pass_the_validator():
    assert load_predictor(mf.SHIPPED_MODEL).prediction_path == "numpy"
    assert len(load_model(mf.SHIPPED_MODEL).set_models) == 4
    assert load_baseline_model(mf.SHIPPED_BASELINE).n_ > 0


def _baseline_with(tmp_path, change_state=None, change_manifest=None):
    import json

    import skops.io as sio

    from classifier.model.baseline_file import STATE
    model = load_baseline_model(mf.SHIPPED_BASELINE)
    state = {k: getattr(model, k) for k in STATE}
    if change_state:
        change_state(state)
    parts = mf.members(mf.SHIPPED_BASELINE)
    parts["payload.skops"] = sio.dumps(state)
    man = json.loads(parts["manifest.json"])
    if change_manifest:
        change_manifest(man)
    parts["manifest.json"] = json.dumps(man).encode()
    return mf.write(tmp_path / "b.clamp-baseline", parts)


@pytest.mark.parametrize("state, manifest, expected", [
    (lambda s: s["calibration_"].set_levels_.__setitem__(0, 1.5), None, "calibration_.set_levels[0]: 1.5"),
    (lambda s: s["loss_models_"].pop(), None, "loss_models_: expected 3"),
    (lambda s: s.update(coverage=float("nan")), None, "coverage: nan"),
    (lambda s: s.update(class_prior_=s["class_prior_"][:2]), None, "class_prior_: shape (2,)"),
    (None, lambda m: m["inputs"].pop(), "inputs: not the manifest's inputs"),
])
def test_tampered_baseline_is_refused(tmp_path, state, manifest, expected):
    path = _baseline_with(tmp_path, state, manifest)
    with pytest.raises(ModelFileError) as err:
        load_baseline_model(path)
    assert expected in str(err.value) and "\n" not in str(err.value), str(err.value)
