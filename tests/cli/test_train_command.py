"""``clamp train`` through its argparse registration: files written, user mistakes as UserError."""
import argparse
import json

import pytest

from classifier.errors import ClampError as UserError
from classifier.model import load_model
from classifier.cli.train import add_train_parser


def run(argv):
    parser = argparse.ArgumentParser(prog="clamp")
    add_train_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["train", *argv])
    return args.func(args)


def test_train_writes_model_and_report(synthetic_paths, tmp_path, capsys):
    train_file, test_file = synthetic_paths
    out, rep = tmp_path / "sub" / "m.clamp-model", tmp_path / "report"
    code = run(["--data", str(train_file), "--test", str(test_file), "--out", str(out), "--report", str(rep),
                "--feature-sets", "two_level_peak", "--families", "logistic", "knn", "--splits", "3", "--quiet"])
    assert code == 0 and "wrote" in capsys.readouterr().out
    model = load_model(out)
    assert model.feature_sets == ["two_level_peak"] and "held_out" in model.info
    metrics = json.loads((rep / "metrics.json").read_text())
    held = metrics["held_out"]
    for key in ("balanced_accuracy", "precision", "recall", "ordinal_mae", "torque_mae_nm", "interval_coverage",
                "set_coverage", "set_mean_size", "baselines"):
        assert key in held
    rows = metrics["held_out_against_ceiling"]     # the model beside the trivial baselines on the same rows
    assert rows["balanced_accuracy"]["baseline"] == pytest.approx(1 / 3)
    assert "| 3-class balanced accuracy |" in (rep / "report.md").read_text()
    assert [p["torque_true_nm"] for p in metrics["paper_tables"]] == [1.0, 5.0, 10.0]
    for png in ("confusion_two_level_peak.png", "calibration_two_level_peak.png", "importance_two_level_peak.png",
                "features_vs_torque.png", "confusion_held_out.png"):
        assert (rep / png).stat().st_size > 1000


@pytest.mark.parametrize("argv, message", [
    (["--data", "absent.parquet", "--out", "m"], "no such data file"),
    (["--splits", "1"], "--splits"),
    (["--coverage", "90"], "--coverage"),
    (["--families", "deep_net"], "unknown family"),
    (["--feature-sets", "everything"], "unknown feature set"),
])
def test_user_mistakes_are_one_line_errors(synthetic_paths, tmp_path, argv, message):
    base = ["--data", str(synthetic_paths[0]), "--out", str(tmp_path / "m.clamp-model")]
    with pytest.raises(UserError, match=message) as exc:
        run(argv + base if argv[0] != "--data" else argv)
    assert "\n" not in str(exc.value)


def test_a_test_set_sharing_assemblies_is_refused_before_training(synthetic_paths, tmp_path):
    """Two files made with the same seed hold the same assemblies: the report would leak, so clamp train
    refuses at once, naming the set and an assembly."""
    train_file, _ = synthetic_paths
    with pytest.raises(UserError, match="shares .* assemblies with the training data"):
        run(["--data", str(train_file), "--test", str(train_file), "--out", str(tmp_path / "m.clamp-model"),
             "--report", str(tmp_path / "r"), "--quiet"])
    assert not (tmp_path / "m.clamp-model").exists()
