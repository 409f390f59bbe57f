"""Issue 22 items 8-10: the single-session answer leads with the decision, explains best_guess, and its
picture shows the training curves' spread without identifying the clamp under --no-physics."""
import json
from pathlib import Path

import numpy as np
import pytest

from classifier.cli import main

SAMPLES = Path(__file__).resolve().parents[2] / "datasets" / "rig_samples"
PAPER = [str(SAMPLES / "protocol_1g_up.tdms"), str(SAMPLES / "protocol_2g_up.tdms")]


def test_the_text_leads_with_the_decision_the_thresholds_and_the_prior(capsys):
    assert main(["predict", *PAPER, "--no-physics", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    p, p0, lr = r["p_loosened"], r["p_loosened_prior"], r["likelihood_ratio_loosened"]
    # the prior alone: the shipped model's training share of loosened clamps (log-uniform 0.5-12 N m:
    # ln(7.5/0.5) / ln(12/0.5) = 0.852, up to the add-one counts)
    assert p0 == pytest.approx(np.log(15) / np.log(24), abs=0.01)
    assert lr == pytest.approx((p / (1 - p)) / (p0 / (1 - p0)), rel=1e-3)
    assert r["thresholds_nm"] == {"severe_below": 3.0, "tight_from": 7.5}
    assert "balanced accuracy" in r["best_guess_rule"]
    assert main(["predict", *PAPER, "--no-physics"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"P(torque < 7.5 N m) = {p:.2f}")
    assert "severe < 3 N m <= loose < 7.5 N m <= tight" in lines[0]
    assert f"before the measurement (training prior) {p0:.2f}" in lines[0]
    assert lines[1].startswith("severity: ") and lines[2].startswith("torque: ")
    if r["best_guess"] and len(r["severity_set"]) > 1:
        assert "best guess" in lines[3] and "its share of the training data" in lines[3]


def test_plot_without_physics_identifies_nothing_and_shows_bands(tmp_path, monkeypatch, capsys):
    import classifier.predict as predict

    def no_identification(curves):
        raise AssertionError("--no-physics must not identify the clamp")

    monkeypatch.setattr(predict, "_fitted_curves", no_identification)
    png = tmp_path / "p.png"
    assert main(["predict", *PAPER, "--no-physics", "--plot", str(png)]) == 0
    assert png.is_file() and png.stat().st_size > 10_000
    out = capsys.readouterr().out
    assert out.startswith("P(torque < 7.5 N m)")


def test_the_bands_are_the_spread_of_the_training_curves_at_the_answer_torques():
    from classifier.predict import NEAREST_FOR_BAND, _training_curves
    from classifier.resources import SHIPPED_MODEL
    from classifier.rig.dispatch import load_curves

    import pyarrow.parquet as pq

    curves = [c for p in PAPER for c in load_curves(p)]
    # independently: the 25 stored assemblies nearest to 9 N m and their 10 % / 90 % curves at 1 g
    table = pq.read_table(Path(SHIPPED_MODEL).with_name("default.curves.parquet")).to_pandas()
    table = table[table.status == "ok"]
    near = np.argsort(np.abs(np.log(table.torque.to_numpy()) - np.log(9.0)))[:NEAREST_FOR_BAND]
    T = np.vstack(table["T_up_1g"].iloc[near].to_numpy())
    ref10, ref90 = np.nanquantile(T, [0.1, 0.9], axis=0)
    bands = _training_curves(Path(SHIPPED_MODEL), [1.0, 9.0], curves)
    assert set(bands) == {(c.level_g, c.direction) for c in curves}
    _, _, _, _, q10, _, q90 = bands[(1.0, "up")][1]
    assert np.allclose(q10, ref10) and np.allclose(q90, ref90)
    for per_torque in bands.values():
        (t1, lo1, hi1, f, a10, a50, a90), (t2, lo2, hi2, _, b10, b50, b90) = per_torque
        assert lo1 <= 1.0 <= hi1 and lo2 <= 9.0 <= hi2 and NEAREST_FOR_BAND >= 10
        assert np.all(a10 <= a50 + 1e-12) and np.all(a50 <= a90 + 1e-12)
        assert np.nanmean(a90 - a10) > 0.5                     # a spread, not one training curve
