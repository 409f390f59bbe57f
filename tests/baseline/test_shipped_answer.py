"""Issue 22 items 2-6 with the shipped baseline model, on FMU-made recordings of the paper's protocol (1 g and
2 g up-sweeps, 110-150 Hz at 1 Hz/s; the law's nominal assembly installed at 10 N m)."""
import json

import pytest

from classifier.cli import main
from classifier.predict_baseline import BaselineInputError, predict_with_baseline
from classifier.resources import SHIPPED_BASELINE


@pytest.fixture(scope="module")
def sessions(tmp_path_factory):
    from classifier.rig import synthesize_recording, write_csv

    folder = tmp_path_factory.mktemp("shipped")

    def session(torque, name, seed, **kw):
        paths = []
        for level in (1.0, 2.0):
            rec = synthesize_recording({"spring": 3, "torque": torque}, level, "up", sample_rate=2000.0,
                                       noise=0.002, seed=seed + int(level), **kw)
            paths.append(str(folder / f"{name}_{level:g}g.csv"))
            write_csv(rec, paths[-1])
        return paths

    return {"install": session(10.0, "install", 1), "today": session(4.0, "today", 5),
            "demo": session(10.0, "demo", 9, f_low=125.0, f_high=145.0, rate=2.0)}


def test_the_same_session_twice_is_in_domain_unchanged_and_named(sessions):
    """Item 5: a re-measured unchanged clamp is the normal case (today: out of domain, FRAC gap -12)."""
    r = predict_with_baseline(sessions["install"], sessions["install"], SHIPPED_BASELINE)
    assert r["in_training_domain"] is True and r["out_of_domain_reasons"] == []
    assert r["change_exceeds_repeatability"] is False
    assert r["severity"] == "tight" and r["severity_set"] == ["tight"]
    assert r["preload_loss_interval_nm"][0] == 0.0


def test_the_installation_torque_is_used_and_the_identities_hold(sessions):
    """Items 2 and 3: with the installation torque, torque now = installation - loss (median and interval),
    and the answer differs from the one without it (which says what it assumed)."""
    without = predict_with_baseline(sessions["install"], sessions["today"], SHIPPED_BASELINE)
    known = predict_with_baseline(sessions["install"], sessions["today"], SHIPPED_BASELINE,
                                  installation_torque_nm=10.0)
    assert "assumed log-uniform 7.5-12 N m" in without["assumption"]
    assert "10 N m (given)" in known["assumption"]
    assert known["torque_now_nm"] + known["preload_loss_nm"] == pytest.approx(10.0, abs=2e-4)
    lo, hi = known["torque_now_interval_nm"]
    assert known["preload_loss_interval_nm"] == pytest.approx([10.0 - hi, 10.0 - lo], abs=2e-4)
    assert known["preload_loss_interval_nm"] != without["preload_loss_interval_nm"]
    assert known["preload_loss_interval_nm"][0] <= 6.0 <= known["preload_loss_interval_nm"][1]
    for r in (without, known):
        members = [k for k in ("severe", "loose", "tight") if k in r["severity_set"]]
        assert r["severity_set"] == members                                   # ordered and contiguous
        assert abs(r["p_loosened"] - r["probabilities"]["severe"] - r["probabilities"]["loose"]) < 2e-4
        assert r["p_loosened"] > 0.5 and "tight" not in r["severity_set"]


def test_an_out_of_domain_answer_names_no_class_and_gives_its_reasons_in_words(sessions):
    """Item 5: an installation torque the training pairs never had is outside the domain: no class."""
    r = predict_with_baseline(sessions["install"], sessions["install"], SHIPPED_BASELINE, installation_torque_nm=4.0)
    assert r["in_training_domain"] is False
    assert r["severity"] is None and r["severity_set"] == []
    assert any("outside the training pairs' installation range 7.5-12 N m" in s for s in r["out_of_domain_reasons"])
    assert not any("pair_" in s or "a_feat_" in s for s in r["out_of_domain_reasons"])


def test_recordings_of_another_protocol_are_refused(sessions):
    """Item 4: the demo's 2 Hz/s 125-145 Hz recordings, which single-session predict refuses."""
    with pytest.raises(BaselineInputError, match="outside the baseline model's training protocol.*clamp train --pairs"):
        predict_with_baseline(sessions["demo"], sessions["demo"], SHIPPED_BASELINE)
    assert main(["predict", "--baseline", *sessions["demo"], "--", *sessions["demo"]]) == 2


def test_the_text_leads_with_the_decision_and_explains_a_flag_beside_a_zero_loss(sessions, capsys):
    assert main(["predict", "--baseline", *sessions["install"], "--installation-torque", "10", "--json", "--",
                 *sessions["today"]]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["installation_torque_nm"] == 10.0
    if r["change_exceeds_repeatability"] and r["preload_loss_interval_nm"][0] <= 0.05:
        assert r["change_note"]
    assert main(["predict", "--baseline", *sessions["install"], "--", *sessions["today"]]) == 0
    text = capsys.readouterr().out.splitlines()
    assert text[0].startswith("P(torque now < 7.5 N m) = ") and "severe < 3 N m <= loose < 7.5 N m <= tight" in text[0]
    assert text[1].startswith("severity: ") and text[2].startswith("torque now: ") and text[4].startswith("assumed: ")
