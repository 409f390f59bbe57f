"""predict_with_baseline on FMU-made rig recordings (classifier.rig.synthesize) of one clamp before and
after a preload loss, with a baseline model trained on a small paired set made by the generator."""
import numpy as np
import pytest

from classifier.generate.command import generate
from classifier.generate.sampling import assembly_from_draws
from classifier.generate.spec import SCATTERED, load_spec
from classifier.model.baseline import BaselineModel
from classifier.model.baseline_file import save_baseline_model
from classifier.predict_baseline import BaselineInputError, predict_with_baseline

from ..generate.conftest import REPO

PAIRS_SMALL = REPO / "datasets" / "specs" / "pairs_small.toml"


@pytest.fixture(scope="module")
def small_model(tmp_path_factory):
    """120 pairs of the small paired spec, half unchanged (>= 49 unchanged pairs give a finite 2 % threshold)."""
    folder = tmp_path_factory.mktemp("bl")
    text = PAIRS_SMALL.read_text().replace("samples = 8", "samples = 120").replace(
        "unchanged_share = 0.3", "unchanged_share = 0.5")
    spec_path = folder / "train.toml"
    spec_path.write_text(text)
    generate(spec_path, folder / "train.parquet", workers=1, progress=False)
    import pandas as pd

    frame = pd.read_parquet(folder / "train.parquet")
    model = BaselineModel(families=["logistic"]).fit(frame)
    return save_baseline_model(model, folder / "small.clamp-baseline"), load_spec(spec_path)


def _recordings(tmp_path, spec, torque, nut, name, seed):
    """CSV recordings (1 g and 2 g up-sweeps of the spec's band and rate) of the law's nominal assembly."""
    from classifier.rig import synthesize_recording, write_csv

    a = assembly_from_draws(spec, 0, torque, dict.fromkeys(SCATTERED, 0.0), nut_factor=nut)
    paths = []
    for level in (1.0, 2.0):
        rec = synthesize_recording(a.fmu_parameters(), level, "up", sample_rate=2000.0, f_low=125.0, f_high=145.0,
                                   rate=2.0, noise=0.002, seed=seed + int(level))
        paths.append(tmp_path / f"{name}_{level:g}g.csv")
        write_csv(rec, paths[-1])
    return paths


def test_a_loss_is_seen_and_an_unchanged_clamp_is_not_flagged(tmp_path, small_model):
    model_path, spec = small_model
    nut = 0.2
    install = _recordings(tmp_path, spec, 10.0, nut, "install", 10)
    loose = _recordings(tmp_path, spec, 4.0, nut, "today", 20)          # 60 % of the preload lost: 6 N m
    again = _recordings(tmp_path, spec, 10.0, nut, "again", 30)         # the same clamp re-measured
    r = predict_with_baseline(install, loose, model_path)
    assert r["change_exceeds_repeatability"] is True
    lo, hi = r["preload_loss_interval_nm"]
    assert lo <= 6.0 <= hi           # a wide interval: 120 training pairs
    assert "loose" in r["severity_set"] and r["p_loosened"] > 0.5
    assert r["torque_now_interval_nm"][0] <= 4.0 <= r["torque_now_interval_nm"][1]
    assert r["levels_g"] == [1.0, 2.0] and "two sessions of the same clamp" in r["basis"]["text"]
    u = predict_with_baseline(install, again, model_path)
    assert u["change_exceeds_repeatability"] is False
    assert u["preload_loss_interval_nm"][0] == 0.0
    assert u["change_statistic"] < u["change_threshold"] < r["change_statistic"]
    assert "tight" in u["severity_set"]


def test_sessions_measured_differently_are_refused(tmp_path, small_model):
    model_path, spec = small_model
    install = _recordings(tmp_path, spec, 10.0, 0.2, "install", 10)
    with pytest.raises(BaselineInputError, match="measured differently"):
        predict_with_baseline(install, install[:1], model_path)
    with pytest.raises(BaselineInputError, match="no current files"):
        predict_with_baseline(install, [], model_path)


def test_a_model_with_the_installation_torque_needs_it(tmp_path, small_model):
    import pandas as pd

    model_path, spec = small_model
    frame = pd.read_parquet(model_path.parent / "train.parquet")
    model = BaselineModel(view="measured+install", families=["logistic"]).fit(frame)
    install = _recordings(tmp_path, spec, 10.0, 0.2, "install", 10)
    today = _recordings(tmp_path, spec, 4.0, 0.2, "today", 20)
    with pytest.raises(BaselineInputError, match="needs the installation torque"):
        predict_with_baseline(install, today, model)
    r = predict_with_baseline(install, today, model, installation_torque_nm=10.0)
    assert r["inputs"]["log_torque_install"] == pytest.approx(np.log(10.0), abs=1e-6)
    assert "installation torque 10 N m is an input" in r["basis"]["text"]
    lo, hi = r["preload_loss_interval_nm"]
    assert lo <= 6.0 <= hi


def test_the_command_line_with_the_shipped_baseline_model(tmp_path, capsys):
    """`clamp predict --baseline B1 B2 -- C1 C2`: a clamp installed at 10 N m that lost 60 % of its preload
    (recordings of the paper's protocol, the law's nominal assembly), against its own baseline, with the
    shipped baseline model; JSON and text."""
    import json

    from classifier.cli import main
    from classifier.rig import synthesize_recording, write_csv

    def session(torque, name, seed):
        paths = []
        for level in (1.0, 2.0):
            rec = synthesize_recording({"spring": 3, "torque": torque}, level, "up", sample_rate=2000.0,
                                       noise=0.002, seed=seed + int(level))
            paths.append(str(tmp_path / f"{name}_{level:g}g.csv"))
            write_csv(rec, paths[-1])
        return paths

    base, today = session(10.0, "install", 1), session(4.0, "today", 5)
    assert main(["predict", "--baseline", *base, "--json", "--", *today]) == 0
    r = json.loads(capsys.readouterr().out)
    lo, hi = r["preload_loss_interval_nm"]
    assert r["change_exceeds_repeatability"] is True and lo <= 6.0 <= hi
    assert r["torque_now_interval_nm"][0] <= 4.0 <= r["torque_now_interval_nm"][1]
    assert main(["predict", "--baseline", *base, "--", *today]) == 0
    text = capsys.readouterr().out
    assert text.startswith("P(torque now < 7.5 N m) = ") and "change since the baseline: YES" in text
    assert "preload lost:" in text


def test_a_model_that_records_its_spec_checks_the_protocol_and_knows_its_installation_law(tmp_path, small_model):
    """Issue 22 items 2 and 4: a baseline model written by train_baseline records its pairs' spec; recordings
    of that protocol pass the check, others are refused, and the assumed installation law is the spec's."""
    from classifier.model.baseline_data import load_pairs
    from classifier.model.train import train_baseline

    model_path, spec = small_model
    m = train_baseline(load_pairs(model_path.parent / "train.parquet"))
    path = save_baseline_model(m, tmp_path / "recorded.clamp-baseline", info=m.info)
    install = _recordings(tmp_path, spec, 10.0, 0.2, "install", 10)
    today = _recordings(tmp_path, spec, 4.0, 0.2, "today", 20)
    r = predict_with_baseline(install, today, path)
    assert r["protocol"]["ok"] is True and "assumed log-uniform 7.5-12 N m" in r["assumption"]
    from classifier.rig import synthesize_recording, write_csv

    other = []
    for level in (1.0, 2.0):        # the paper's protocol: 110-150 Hz at 1 Hz/s, not the small spec's
        rec = synthesize_recording({"spring": 3, "torque": 10.0}, level, "up", sample_rate=2000.0, noise=0.002,
                                   seed=3 + int(level))
        other.append(tmp_path / f"other_{level:g}g.csv")
        write_csv(rec, other[-1])
    with pytest.raises(BaselineInputError, match="training protocol"):
        predict_with_baseline(other, other, path)
