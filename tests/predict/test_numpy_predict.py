"""``clamp predict`` with the shipped model: through the model file's numpy part, importing neither
scikit-learn nor skops (nor pandas); the documented result type; no training inside predict."""
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import pytest

import classifier.resources as resources
from classifier.cli import main
from classifier.predict import CurveSummary, PredictResult, predict_files

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "datasets" / "rig_samples"
FULL = [str(SAMPLES / "protocol_1g_up.tdms"), str(SAMPLES / "protocol_2g_up.tdms")]

PROBE = """
import json, sys
from classifier.cli import main
code = main(["predict", *sys.argv[1:], "--no-physics", "--json"])
heavy = sorted({m.split(".")[0] for m in sys.modules} & {"sklearn", "skops", "pandas", "matplotlib"})
print(json.dumps({"code": code, "heavy": heavy}), file=sys.stderr)
"""


def test_predict_imports_neither_sklearn_nor_skops():
    proc = subprocess.run([sys.executable, "-c", PROBE, *FULL], capture_output=True, text=True, cwd=ROOT)
    probe = json.loads(proc.stderr.strip().splitlines()[-1])
    assert probe["code"] == 0, proc.stderr
    assert not {"sklearn", "skops", "matplotlib"} & set(probe["heavy"]), probe   # pandas: see the next test
    answer = json.loads(proc.stdout)
    assert answer["prediction_path"] == "numpy" and answer["protocol"]["ok"]


def test_predict_does_not_import_pandas_in_the_model_part():
    """pandas comes only from the rig readers' package (classifier.rig imports its CSV reader); the model
    part of the path (loading the numpy part, predicting) imports none of pandas, sklearn, skops."""
    code = ("import sys; from classifier.model.persistence import load_predictor; "
            "from classifier.default_model import SHIPPED; m = load_predictor(SHIPPED); "
            "m.predict({}); print(sorted({k.split('.')[0] for k in sys.modules} & {'sklearn', 'skops', 'pandas'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert out.stdout.strip() == "[]"


def test_result_type_is_documented_and_round_trips_to_json():
    r = predict_files(FULL, physics=False)
    assert isinstance(r, PredictResult) and all(isinstance(c, CurveSummary) for c in r.curves)
    for cls in (PredictResult, CurveSummary):
        for f in dataclasses.fields(cls):
            assert f"{f.name} :" in cls.__doc__ or f"{f.name}," in cls.__doc__, (cls.__name__, f.name)
    d = json.loads(json.dumps(r.to_dict()))
    assert "physics" not in d and d["curves"][0]["level_g"] == 1.0
    assert set(d) == {f.name for f in dataclasses.fields(PredictResult)} - {"physics"}
    lo, hi = r.torque_interval_nm
    assert lo <= r.torque_nm <= hi and r.prediction_path == "numpy"


def test_a_missing_default_model_is_not_trained_inside_predict(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(resources, "SHIPPED_MODEL", tmp_path / "absent.clamp-model")
    monkeypatch.setenv("CLAMP_CACHE", str(tmp_path / "cache"))
    code = main(["predict", *FULL, "--no-physics"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "no default model" in err and "--model" in err and "--build-model" in err
    assert not (tmp_path / "cache").exists()          # nothing generated, nothing trained


@pytest.mark.parametrize("flag", ["--json", None])
def test_cli_output_from_the_result(flag, capsys):
    code = main(["predict", *FULL, "--no-physics"] + ([flag] if flag else []))
    out, err = capsys.readouterr()
    assert code == 0, err
    if flag:
        assert json.loads(out)["feature_set"] == "two_level_curve"
    else:
        assert "severity:" in out and "torque:" in out and "protocol_2g_up.tdms (2 g, up:" in out


def test_an_answer_without_a_prediction_prints_and_serialises():
    """No feature set complete: no probabilities, no P(loosened), no interval. The text says n/a, the JSON
    holds nulls (valid JSON, no NaN), and nothing raises."""
    from classifier.predict import prediction_text

    r = predict_files(FULL, physics=False)
    empty = dataclasses.replace(r, severity_set=[], severity=None, best_guess="", p_loosened=None,
                                probabilities={k: None for k in r.probabilities}, torque_nm=None,
                                torque_interval_nm=[None, None])
    text = prediction_text(empty)
    assert "P(torque < 7.5 N m) = n/a" in text and "severe n/a" in text
    assert json.loads(json.dumps(empty.to_dict(), allow_nan=False))["p_loosened"] is None
