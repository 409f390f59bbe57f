"""`clamp calibrate` end to end on a campaign written as real files (FMU-made TDMS and CSV recordings of clamps of
the alternative law at a third of the default scatter): the bundle, its identities, the identified parameters
against the clamps' true ones, the warnings of a thin campaign, and the refusals."""
import json

import pytest

from classifier.cli.main import main
from classifier.resources import file_sha256

from classifier.campaign.synthetic import write_campaign


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    folder = tmp_path_factory.mktemp("campaign")
    manifest, truth = write_campaign(folder, [("c1", 2.0, ["s1", "s2"]), ("c2", 9.0, ["s1", "s2"])],
                                     seed=7)
    return folder, manifest, truth


def test_the_bundle_records_what_it_rests_on(calibrated, capsys):
    folder, manifest, truth = calibrated
    assert main(["calibrate", str(manifest), "--out", str(folder / "rig")]) == 0
    captured = capsys.readouterr()
    assert "identified 4/4 clamp sessions" in captured.err and "s left" in captured.err
    rig = folder / "rig"
    assert sorted(p.name for p in rig.iterdir()) == ["identified.csv", "law.png", "report.md", "rig.json", "spec.toml"]
    data = json.loads((rig / "rig.json").read_text())
    assert data["format"] == "clamp-rig" and data["campaign"]["sha256"] == file_sha256(manifest)
    assert {f["sha256"] for f in data["campaign"]["files"]} == {file_sha256(p) for p in folder.glob("c*_s*")}
    assert data["fmu"]["guid"] and data["software"]["numpy"]
    # the thin campaign says what it cannot support
    text = " ".join(data["warnings"])
    assert "only 2 labelled clamps" in text and "repeat pairs" in text and "no [fleet] prior" in text
    assert data["scatter"]["f_n"]["scale"] is None           # one clamp per torque: cannot estimate the scatter
    report = (rig / "report.md").read_text()
    assert "What the campaign cannot support" in report and "No model trained" in report


def test_the_identified_parameters_are_the_clamps_own(calibrated):
    folder, _, truth = calibrated
    import csv

    rows = list(csv.DictReader(open(folder / "rig" / "identified.csv")))
    assert [(r["clamp"], r["session"]) for r in rows] == [("c1", "s1"), ("c1", "s2"), ("c2", "s1"), ("c2", "s2")]
    for r in rows:
        t = truth[r["clamp"]]
        assert abs(float(r["f_n"]) - t["f_n"]) < 0.3                     # Hz
        assert abs(float(r["zeta"]) / t["zeta"] - 1) < 0.1
        assert abs(float(r["F_c"]) - t["F_c"]) < 0.03                    # N


def test_an_existing_bundle_is_not_replaced_without_overwrite(calibrated, capsys):
    folder, manifest, _ = calibrated
    (folder / "other").mkdir()
    assert main(["calibrate", str(manifest), "--out", str(folder / "other")]) == 2
    assert "exists; choose another --out or pass --overwrite" in capsys.readouterr().err


def test_train_generates_the_rigs_world_and_a_model_that_answers(calibrated, tmp_path, capsys):
    """--train: the rig's spec drawn through the FMU (a small dataset here), a model trained on it, and that model
    answering the campaign's own recordings through clamp predict; the model's data come from the rig's spec."""
    import hashlib

    from classifier.campaign.bundle import write_bundle
    from classifier.campaign.calibrate import calibrate_rows
    from classifier.campaign.identified import IdentifiedSession
    from classifier.campaign.manifest import read_manifest
    from classifier.model.persistence import read_manifest as read_model_manifest

    folder, manifest, _ = calibrated
    import csv

    rows = [IdentifiedSession(r["clamp"], r["session"], float(r["torque_nm"]), tuple(r["files"].split(";")),
                              {p: float(r[p]) for p in ("f_n", "zeta", "alpha", "F_c")},
                              {p: float(r[f"{p}_se"]) for p in ("f_n", "zeta", "alpha", "F_c")}, {},
                              float(r["rms_relative"]))
            for r in csv.DictReader(open(folder / "rig" / "identified.csv"))]
    lines = []
    rig = write_bundle(calibrate_rows(rows, read_manifest(manifest)), tmp_path / "rig",
                       train={"samples": 120, "pairs": 150, "workers": 2}, log=lines.append)
    assert (rig / "model.clamp-model").is_file() and (rig / "train.parquet").is_file()
    assert (rig / "baseline.clamp-baseline").is_file() and (rig / "pairs.parquet").is_file()
    assert not (tmp_path / "rig.work").exists() and any("generated samples" in x for x in lines)
    spec_sha = hashlib.sha256((rig / "spec.toml").read_bytes()).hexdigest()
    info = read_model_manifest(rig / "model.clamp-model")
    assert spec_sha in json.dumps(info)
    models = json.loads((rig / "rig.json").read_text())["models"]
    assert models["dataset"]["samples"] == 120 and models["recalibration"]["clamps"] == 2
    assert info["info"]["rig_calibration"]["name"] == "synthetic: alternative law, scatter x0.3 (not a rig)"
    files = sorted(str(p) for p in folder.glob("c1_s1_*"))
    assert main(["predict", *files, "--model", str(rig / "model.clamp-model"), "--no-physics", "--json"]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert answer["model"] == str(rig / "model.clamp-model") and answer["severity_set"]
    assert answer["rig_calibration"]["name"] == "synthetic: alternative law, scatter x0.3 (not a rig)"
    # the bundle's fleet prior (none in this campaign: the training prior, stated) reaches the answer
    assert main(["predict", *files, "--model", str(rig / "model.clamp-model"), "--no-physics", "--json",
                 "--prior", str(rig)]) == 0
    fleet = json.loads(capsys.readouterr().out)["fleet_prior"]
    assert fleet["name"].startswith("training prior") and 0 < fleet["p_loosened_prior"] < 1
    # the rig's baseline model: the re-measured tight clamp (9 N m) is its measured unchanged pair, the loose one
    # (2 N m) lies outside the installation range and is said to be left out
    base = models["baseline"]
    chk = base["false_alarm_check"]
    assert chk["n"] == 1 and [p["clamp"] for p in base["measured_unchanged"]] == ["c2"]
    assert any(s.startswith("c1 (s1/s2): 2 N m, outside the installation range") for s in base["skipped"])
    assert base["detector"] in ("loss", "frequency") and set(base["detectors_compared"]) == {"loss", "frequency"}
    pairs_spec = (rig / "pairs_spec.toml").read_text()
    assert 'law = "rig"' in pairs_spec and f"damping_sigma = {base['drift']['damping_sigma']:.6g}" in pairs_spec
    b1, b2 = (sorted(str(p) for p in folder.glob(f"c2_{s}_*")) for s in ("s1", "s2"))
    assert main(["predict", "--baseline-model", str(rig), "--baseline", *b1, "--json", "--", *b2]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert answer["rig_calibration"]["name"] == "synthetic: alternative law, scatter x0.3 (not a rig)"
    assert answer["false_alarm_rate_stated"] == chk["false_alarm_stated"]
    assert answer["change_statistic"] == pytest.approx(base["measured_unchanged"][0]["change_statistic"], abs=1e-3)
    assert "## The rig's baseline model" in (rig / "report.md").read_text()
    # a folder without the model file is refused by name
    (tmp_path / "empty").mkdir()
    assert main(["predict", "--baseline-model", str(tmp_path / "empty"), "--baseline", *b1, "--", *b2]) == 2
    assert "a folder without baseline.clamp-baseline" in capsys.readouterr().err


def test_recalibration_on_the_campaign_sets_the_levels_from_its_clamps():
    """Split conformal on campaign clamps, against the closed form: n = 9 clamps, coverage 0.8 -> the
    ceil(10 x 0.8) = 8th smallest score; a feature set whose features the clamps lack keeps its levels."""
    from classifier.campaign.identified import IdentifiedSession
    from classifier.campaign.recalibrate import recalibrate_model
    from classifier.model.predictive import TorqueDistribution
    from classifier.model.trained import SetModel, TrainedModel

    class Fixed:                                   # a distribution model: the same distribution for every row
        def predict_distribution(self, X):
            p = np.full((len(X), 14), 1 / 14)
            return TorqueDistribution(p)

    import numpy as np
    from classifier.model.predictive import PredictiveCalibration

    sm = SetModel("f", ["x"], Fixed(), PredictiveCalibration.from_levels(0.8, 0.0, [0.0, 0.0, 0.0]), None,
                  "fixed", np.ones(3) / 3, {})
    other = SetModel("g", ["y"], Fixed(), PredictiveCalibration.from_levels(0.8, 0.5, [0.5, 0.5, 0.5]), None,
                     "fixed", np.ones(3) / 3, {})
    model = TrainedModel([sm, other], coverage=0.8)
    torques = [0.6, 0.9, 1.5, 2.5, 4.0, 6.0, 8.0, 10.0, 11.5]
    rows = [IdentifiedSession(f"c{i}", "s", t, (), {}, {}, {"x": 1.0}, 0.0) for i, t in enumerate(torques)]
    done = recalibrate_model(model, rows)
    scores = np.sort(TorqueDistribution(np.full((9, 14), 1 / 14)).torque_score(np.array(torques)))
    assert np.isclose(sm.calibration.interval_level_, scores[7])
    assert done["sets"]["f"]["clamps"] == 9 and done["sets"]["f"]["bounds"] == (0.8, 0.9)
    assert other.calibration.interval_level_ == 0.5 and "kept the simulated levels" in done["sets"]["g"]["note"]
    # the campaign only widens: a simulated level above the campaign's stays
    wide = SetModel("w", ["x"], Fixed(), PredictiveCalibration.from_levels(0.8, 0.99, [0.99] * 3), None, "fixed",
                    np.ones(3) / 3, {})
    recalibrate_model(TrainedModel([wide], coverage=0.8), rows)
    assert wide.calibration.interval_level_ == 0.99 and wide.calibration.set_levels_ == [0.99] * 3
    # two loose clamps, fewer than the 4 a per-class level needs at 80 %: one marginal set level, the 8th smallest
    # of the true classes' scores, never above the interval's
    class_scores = TorqueDistribution(np.full((9, 14), 1 / 14)).class_scores()
    true_class = np.searchsorted([3.0, 7.5], torques, side="right")
    marginal = np.sort(class_scores[np.arange(9), true_class])[7]
    assert done["sets"]["f"]["set_coverage"] == "marginal" and "loose" in done["sets"]["f"]["thin_classes"]
    assert np.allclose(sm.calibration.set_levels_, min(marginal, sm.calibration.interval_level_))


def test_a_clamp_at_the_end_of_the_range_is_left_out_of_the_intervals_calibration():
    """A label of 12 N m (the law's upper end): an interval inside 0.5-12 N m holds it only at level 1."""
    from classifier.campaign.identified import IdentifiedSession
    from classifier.campaign.recalibrate import recalibrate_model
    from classifier.model.predictive import PredictiveCalibration, TorqueDistribution
    from classifier.model.trained import SetModel, TrainedModel

    class Fixed:
        def predict_distribution(self, X):
            return TorqueDistribution(np.full((len(X), 14), 1 / 14))

    import numpy as np

    sm = SetModel("f", ["x"], Fixed(), PredictiveCalibration.from_levels(0.8, 0.0, [0.0] * 3), None, "fixed",
                  np.ones(3) / 3, {})
    torques = [0.6, 0.9, 1.5, 2.5, 4.0, 6.0, 8.0, 10.0, 11.5, 12.0, 12.0]
    rows = [IdentifiedSession(f"c{i}", "s", t, (), {}, {}, {"x": 1.0}, 0.0) for i, t in enumerate(torques)]
    done = recalibrate_model(TrainedModel([sm], coverage=0.8), rows)
    inside = np.array(torques[:9])
    scores = np.sort(TorqueDistribution(np.full((9, 14), 1 / 14)).torque_score(inside))
    assert done["sets"]["f"]["interval_clamps"] == 9 and np.isclose(sm.calibration.interval_level_, scores[7])
    assert sm.calibration.interval_level_ < 1.0
