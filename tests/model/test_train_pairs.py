"""``clamp train --pairs``: the baseline model trained beside the single-session one on small generated data
(the small spec's band and rate), one report with the baseline section (targets, figures, ceilings), and the
refusals (not paired, shared assemblies, too few pairs) that leave nothing written."""
import json
import math
import re
import zipfile

import numpy as np
import pandas as pd
import pytest
from sklearn.metrics import balanced_accuracy_score, mean_absolute_error

from classifier.cli import main
from classifier.generate.command import generate
from classifier.model import load_model
from classifier.model.baseline_data import load_pairs, min_unchanged, pairs_shortfall
from classifier.model.baseline_file import load_baseline_model
from classifier.model.persistence import ModelFileError

from ..generate.conftest import REPO

SPECS = REPO / "datasets" / "specs"


def _generate(folder, spec, name, replace):
    text = (SPECS / spec).read_text()
    for old, new in replace:
        assert old in text
        text = text.replace(old, new)
    (folder / f"{name}.toml").write_text(text)
    generate(folder / f"{name}.toml", folder / f"{name}.parquet", workers=1, progress=False)
    return folder / f"{name}.parquet"


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    """60 single-session assemblies, 120 training pairs (half unchanged: >= 49 for a finite 2 % threshold),
    40 held-out pairs and the 8 pairs of pairs_small.toml, all with distinct seeds."""
    d = tmp_path_factory.mktemp("pairs_train")
    return {"single": _generate(d, "small.toml", "single", [("samples = 12", "samples = 60"), ("seed = 7", "seed = 11")]),
            "pairs": _generate(d, "pairs_small.toml", "pairs", [("samples = 8", "samples = 120"),
                                                                ("unchanged_share = 0.3", "unchanged_share = 0.5")]),
            "pairs_test": _generate(d, "pairs_small.toml", "pairs_test", [("samples = 8", "samples = 40"),
                                                                          ("seed = 7", "seed = 8")]),
            "few": _generate(d, "pairs_small.toml", "few", [("seed = 7", "seed = 9")])}


@pytest.fixture(scope="module")
def trained(data, tmp_path_factory):
    out = tmp_path_factory.mktemp("trained")
    code = main(["train", "--data", str(data["single"]), "--pairs", str(data["pairs"]), "--pairs-test",
                 str(data["pairs_test"]), "--out", str(out / "m.clamp-model"), "--report", str(out / "report"),
                 "--families", "logistic", "--splits", "3", "--quiet"])
    assert code == 0
    return out


def test_both_models_written_and_loadable(trained, data):
    single = load_model(trained / "m.clamp-model")
    baseline = load_baseline_model(trained / "m.clamp-baseline")          # default: beside --out
    assert single.feature_sets and baseline.view == "measured" and baseline.n_splits == 3
    pairs = pd.read_parquet(data["pairs"])
    assert baseline.n_ == int((pairs["status"] == "ok").sum()) - baseline.dropped_
    assert sorted(p.name for p in trained.iterdir()) == ["m.clamp-baseline", "m.clamp-model", "report"]


def test_the_report_has_the_baseline_section_with_its_ceilings(trained):
    text = (trained / "report" / "report.md").read_text()
    assert text.count("# Training report") == 1                      # one report, both modes
    section = text[text.index("## Baseline mode"):]
    header = section.splitlines()[4]
    for column in ("target (issue 17)", "baseline model", "ceiling: noise-free pairs", "ceiling: true parameters",
                   "today's session alone", "single-session model on today's session"):
        assert column in header
    for row, target in (("loosened (now < 7.5 N m) balanced accuracy", ">= 0.97"),
                        ("preload-loss MAE (N m)", "<= 1"), ("false alarms, unchanged clamps re-measured", "<= 0.02")):
        assert f"| {row} | {target} |" in section
    assert "Targets: " in section
    m = json.loads((trained / "report" / "metrics.json").read_text())["baseline_mode"]
    assert m["evaluated_on"] == "held_out" and not m["skipped_views"]
    for view in ("model", "noise_free", "true_parameters", "current_only", "single_session"):
        f = m["figures"][view]
        assert 0 <= f["loosened_balanced_accuracy"] <= 1 and f["loss_mae_nm"] >= 0


def test_the_section_figures_recomputed_from_the_saved_model(trained, data):
    """The model column from the written baseline model on the held-out pairs, with sklearn's metrics."""
    m = json.loads((trained / "report" / "metrics.json").read_text())["baseline_mode"]
    model = load_baseline_model(trained / "m.clamp-baseline")
    test = pd.read_parquet(data["pairs_test"])
    test = test[test["status"] == "ok"]
    a = model.answer(test)
    ok = a["complete"]
    t = test[ok]
    p = a["p_loosened"][ok]
    prior = model.prior_loosened_
    decided = p / prior > (1 - p) / (1 - prior)
    ba = balanced_accuracy_score(t["torque_now"] < 7.5, decided)
    f = m["figures"]["model"]
    assert f["loosened_balanced_accuracy"] == pytest.approx(ba)
    assert f["loss_mae_nm"] == pytest.approx(mean_absolute_error(t["preload_loss"], a["loss_nm"][ok]))
    unchanged = t["unchanged"].to_numpy() == 1
    assert f["false_alarm_rate"] == pytest.approx(np.mean(a["change"][ok][unchanged]))
    train = pd.read_parquet(data["pairs"])
    usable = (train["status"] == "ok") & np.isfinite(train[model.input_names].to_numpy(float)).all(axis=1)
    med = np.median(train.loc[usable, "preload_loss"])            # the constant answer: the training median
    assert m["figures"]["trivial"]["loss_mae_nm"] == pytest.approx(np.mean(np.abs(t["preload_loss"] - med)))
    info = json.loads(zipfile.ZipFile(trained / "m.clamp-baseline").read("manifest.json"))["info"]
    assert info["held_out"]["loss_mae_nm"] == pytest.approx(f["loss_mae_nm"])


def test_without_pairs_no_baseline_model(data, tmp_path):
    assert main(["train", "--data", str(data["single"]), "--out", str(tmp_path / "m.clamp-model"),
                 "--report", str(tmp_path / "r"), "--families", "logistic", "--splits", "3", "--quiet"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.clamp-model", "r"]
    assert "Baseline mode" not in (tmp_path / "r" / "report.md").read_text()


def _refused(argv, tmp_path, capsys, with_report=True):
    report = ["--report", str(tmp_path / "o" / "r")] if with_report else []
    code = main(["train", *argv, "--out", str(tmp_path / "o" / "m.clamp-model"), *report,
                 "--families", "logistic", "--splits", "3", "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").rglob("*"))
    return err


@pytest.mark.parametrize("case, message", [
    ("pairs_is_single", "not a paired dataset"),
    ("data_is_pairs", "a paired dataset .* give it with --pairs"),
    ("same_pairs", "--pairs-test shares .* assemblies with the training pairs"),
    ("too_few", "complete pairs .* unchanged"),
    ("spec", "a spec, not data"),
    ("test_without_pairs", "need --pairs"),
    ("unknown_pairs_family", "--pairs-families: unknown family deep_net"),
    ("pairs_test_without_report", "--pairs-test needs --report"),
])
def test_bad_paired_input_is_one_line_and_writes_nothing(data, tmp_path, capsys, case, message):
    single, pairs = str(data["single"]), str(data["pairs"])
    argv = {"pairs_is_single": ["--data", single, "--pairs", single],
            "data_is_pairs": ["--data", pairs, "--pairs", pairs],
            "same_pairs": ["--data", single, "--pairs", pairs, "--pairs-test", pairs],
            "too_few": ["--data", single, "--pairs", str(data["few"])],
            "spec": ["--data", single, "--pairs", str(SPECS / "pairs_small.toml")],
            "test_without_pairs": ["--data", single, "--pairs-test", pairs],
            "unknown_pairs_family": ["--data", single, "--pairs", pairs, "--pairs-families", "deep_net"],
            "pairs_test_without_report": ["--data", single, "--pairs", pairs, "--pairs-test",
                                          str(data["pairs_test"])]}[case]
    assert re.search(message, _refused(argv, tmp_path, capsys, with_report=case != "pairs_test_without_report"))


def test_a_failure_while_writing_leaves_nothing_half_written(data, tmp_path, monkeypatch, capsys):
    """The baseline model's file cannot be written: neither the model, the report nor a temporary file is left."""
    import classifier.model.baseline_file as bf

    def fail(*a, **k):
        raise ModelFileError("disk full (simulated)")

    monkeypatch.setattr(bf, "save_baseline_model", fail)
    code = main(["train", "--data", str(data["single"]), "--pairs", str(data["pairs"]), "--out",
                 str(tmp_path / "m.clamp-model"), "--report", str(tmp_path / "r"), "--families", "logistic",
                 "--splits", "3", "--quiet"])
    assert code == 2 and "disk full" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_min_unchanged_is_where_the_conformal_threshold_becomes_finite():
    from classifier.model.baseline import conformal_quantile

    for a in (0.02, 0.05, 0.1):
        n = min_unchanged(a)
        assert math.isfinite(conformal_quantile(np.zeros(n), 1 - a))
        assert conformal_quantile(np.zeros(n - 1), 1 - a) == math.inf
    assert min_unchanged(0.02) == 49        # ceil(50 x 0.98) = 49 <= 49; ceil(49 x 0.98) = 49 > 48


def test_shortfall_counts_only_complete_ok_pairs(data):
    frame = load_pairs(data["pairs"]).frame
    assert pairs_shortfall(frame, n_splits=3) is None
    few = frame.copy()
    few.loc[few["unchanged"] == 1, "status"] = "failed"           # no unchanged pair left
    assert "0 unchanged" in pairs_shortfall(few, n_splits=3)
