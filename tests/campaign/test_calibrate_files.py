"""`clamp calibrate` end to end on a campaign written as real files (FMU-made TDMS and CSV recordings of clamps of
the alternative law at a third of the default scatter): the bundle, its identities, the identified parameters
against the clamps' true ones, the warnings of a thin campaign, and the refusals."""
import json

import pytest

from classifier.cli.main import main
from classifier.resources import file_sha256

from .rig_files import write_campaign


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    folder = tmp_path_factory.mktemp("campaign")
    manifest, truth = write_campaign(folder, [("c1", 2.0, ["s1", "s2"]), ("c2", 9.0, ["s1"])], seed=7)
    return folder, manifest, truth


def test_the_bundle_records_what_it_rests_on(calibrated, capsys):
    folder, manifest, truth = calibrated
    assert main(["calibrate", str(manifest), "--out", str(folder / "rig")]) == 0
    captured = capsys.readouterr()
    assert "identified 3/3 clamp sessions" in captured.err and "s left" in captured.err
    rig = folder / "rig"
    assert sorted(p.name for p in rig.iterdir()) == ["identified.csv", "law.png", "report.md", "rig.json"]
    data = json.loads((rig / "rig.json").read_text())
    assert data["format"] == "clamp-rig" and data["campaign"]["sha256"] == file_sha256(manifest)
    assert {f["sha256"] for f in data["campaign"]["files"]} == {file_sha256(p) for p in folder.glob("c*_s*")}
    assert data["fmu"]["guid"] and data["software"]["numpy"]
    # the thin campaign says what it cannot support
    text = " ".join(data["warnings"])
    assert "only 2 labelled clamps" in text and "repeat pairs" in text and "no [fleet] prior" in text
    assert data["scatter"]["f_n"]["scale"] is None           # one clamp per torque: cannot estimate the scatter
    report = (rig / "report.md").read_text()
    assert "What the campaign cannot support" in report and "Not yet in this bundle" in report


def test_the_identified_parameters_are_the_clamps_own(calibrated):
    folder, _, truth = calibrated
    import csv

    rows = list(csv.DictReader(open(folder / "rig" / "identified.csv")))
    assert [(r["clamp"], r["session"]) for r in rows] == [("c1", "s1"), ("c1", "s2"), ("c2", "s1")]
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
