"""``clamp predict``: rig files of one clamp in, severity and torque out; bad input gives exit 2."""
import json
from pathlib import Path

import pytest

from classifier.cli import main

SAMPLES = Path(__file__).resolve().parents[2] / "datasets" / "rig_samples"
TWO_LEVELS = [str(SAMPLES / "sweep_1g_up.csv"), str(SAMPLES / "sweep_2g_up.tdms")]


@pytest.fixture(scope="module")
def model_file(fmu_dataset, tmp_path_factory):
    from classifier.model import train
    from classifier.model.persistence import save_model

    model = train([fmu_dataset], feature_sets=["two_level_curve", "two_level_peak", "one_level_curve"],
                  families=["logistic"], n_splits=3, min_rows=20)
    return str(save_model(model, tmp_path_factory.mktemp("model") / "tiny.clamp-model"))


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_result_for_two_levels(model_file, capsys):
    code, out, err = run(capsys, "predict", *TWO_LEVELS, "--model", model_file, "--json")
    assert code == 0, err
    r = json.loads(out)
    ph = r["physics"]                 # the clamp law's own torque fit, beside the classifier's
    assert 0.5 <= ph["interval_nm"][0] <= ph["torque_nm"] <= ph["interval_nm"][1] <= 12.0
    assert isinstance(ph["disagrees_with_classifier"], bool)
    assert r["levels_g"] == [1.0, 2.0] and not r["single_level"]
    assert r["prediction_path"] == "numpy"          # a logistic model file predicts from its plain arrays
    assert r["feature_set"].startswith("two_level")
    assert set(r["probabilities"]) == {"severe", "loose", "tight"}
    assert abs(sum(r["probabilities"].values()) - 1) < 1e-3
    lo, hi = r["torque_interval_nm"]
    assert r["torque_nm"] is not None and lo <= r["torque_nm"] <= hi
    assert r["severity"] in (None, "severe", "loose", "tight")
    # one distribution behind everything: the set only holds classes the interval reaches, inside 0.5-12 N m
    assert 0.5 <= lo and hi <= 12.0 and r["severity_set"]
    bands = {"severe": (0.5, 3.0), "loose": (3.0, 7.5), "tight": (7.5, 12.0)}
    assert all(not (hi < bands[c][0] or lo >= bands[c][1]) for c in r["severity_set"])
    assert r["severity"] is None or r["severity_set"] == [r["severity"]]
    assert "2 levels" in r["basis"]["text"]
    assert all(v is None or isinstance(v, float) for v in r["features"].values())
    # the sample clamp's resonances are those of the curves the readers recover
    assert all(125 < c["resonance_hz"] < 145 for c in r["curves"])


def test_text_output_and_plot(model_file, capsys, tmp_path):
    png = tmp_path / "p.png"
    code, out, err = run(capsys, "predict", *TWO_LEVELS, "--model", model_file, "--plot", str(png), "--no-physics")
    assert code == 0, err
    assert "severity:" in out and "torque:" in out and "in training domain:" in out
    assert png.is_file() and png.stat().st_size > 10_000


def test_single_level_is_allowed_with_a_warning(model_file, capsys):
    code, out, err = run(capsys, "predict", TWO_LEVELS[0], "--model", model_file, "--json", "--no-physics")
    assert code == 0
    assert "warning" in err and "one excitation level" in err
    r = json.loads(out)
    assert r["single_level"] and r["basis"]["text"].startswith("one level only")


@pytest.mark.parametrize("make, words", [
    (lambda p: None, "no such file"),
    (lambda p: p.write_bytes(b""), "empty"),
    (lambda p: p.write_bytes(bytes(range(256)) * 40), ""),
    (lambda p: p.write_text("time_s,base_g,response_g\n0,1\n"), ""),
])
def test_bad_files_exit_2_with_one_line(model_file, capsys, tmp_path, make, words):
    bad = tmp_path / "bad.csv"
    make(bad)
    png = tmp_path / "never.png"
    code, out, err = run(capsys, "predict", str(bad), TWO_LEVELS[1], "--model", model_file, "--plot", str(png))
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("clamp: error:") and "bad.csv" in lines[0]
    assert words in lines[0]
    assert "Traceback" not in err and not png.exists()


def test_bad_model_file_exit_2(capsys, tmp_path):
    fake = tmp_path / "fake.clamp-model"
    fake.write_bytes(b"not a model")
    code, out, err = run(capsys, "predict", *TWO_LEVELS, "--model", str(fake))
    assert code == 2 and "fake.clamp-model" in err and "Traceback" not in err
    code, out, err = run(capsys, "predict", *TWO_LEVELS, "--model", str(tmp_path / "missing.clamp-model"))
    assert code == 2 and "no such model file" in err


FULL = [str(SAMPLES / "protocol_1g_up.tdms"), str(SAMPLES / "protocol_2g_up.tdms")]


def test_shipped_model_refuses_another_protocol(capsys):
    """The format examples are swept at 2 Hz/s over 4 Hz bands: the shipped model (110-150 Hz at 1 Hz/s)
    refuses them with the reasons instead of answering silently (issue 14, item 5)."""
    code, out, err = run(capsys, "predict", *TWO_LEVELS, "--no-physics")
    assert code == 2 and out == ""
    line = err.strip()
    assert "outside the model's training protocol" in line and "2 Hz/s" in line and "--build-model" in line
    assert "sweep_1g_up.csv" in line and "sweep_2g_up.tdms" in line


def test_shipped_model_on_the_protocol_sample(capsys):
    """A 5 N m clamp of the calibrated law, swept as the model was trained: an answer that holds the truth
    and never contradicts itself."""
    code, out, err = run(capsys, "predict", *FULL, "--no-physics", "--json")
    assert code == 0, err
    r = json.loads(out)
    lo, hi = r["torque_interval_nm"]
    assert r["protocol"]["ok"] and lo <= 5.0 <= hi and 0.5 <= lo and hi <= 12.0
    assert "loose" in r["severity_set"] and r["severity"] in (None, "loose")
    assert r["feature_set"] == "two_level_curve"
