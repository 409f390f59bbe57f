"""The fleet's prior in the single-session answer (issue 21 item 4): P(loosened) under it from the measurement's
likelihood ratio, so a flat likelihood reads as the prior, not as a measurement."""
import json
import math

import pytest

from classifier.cli.main import main
from classifier.predict import fleet_answer
from classifier.resources import data_file

FILES = [str(data_file("rig_samples/protocol_1g_up.tdms")), str(data_file("rig_samples/protocol_2g_up.tdms"))]


@pytest.mark.parametrize("p0, lr", [(0.1, 1.0), (0.1, 9.0), (0.5, 0.25), (0.02, 40.0)])
def test_posterior_odds_are_the_ratio_times_the_prior_odds(p0, lr):
    post = fleet_answer({"name": "f", "p_loosened": p0}, lr)["p_loosened"]
    assert math.isclose(post / (1 - post), lr * p0 / (1 - p0), rel_tol=1e-3)
    if lr == 1.0:                                   # no evidence: the prior, unchanged
        assert math.isclose(post, p0, abs_tol=1e-4)


def test_no_ratio_leaves_the_prior_said():
    assert fleet_answer({"name": "f", "p_loosened": 0.2}, None) == {"name": "f", "p_loosened_prior": 0.2,
                                                                     "p_loosened": None}


def test_the_command_line_answer_under_a_fleet_share(capsys):
    assert main(["predict", *FILES, "--no-physics", "--json", "--prior", "0.1"]) == 0
    r = json.loads(capsys.readouterr().out)
    lr, fp = r["likelihood_ratio_loosened"], r["fleet_prior"]
    odds = lr * 0.1 / 0.9
    assert fp["p_loosened_prior"] == 0.1 and math.isclose(fp["p_loosened"], odds / (1 + odds), abs_tol=2e-4)
    # the training prior's answer is still there beside it, and differs from the fleet's
    assert r["p_loosened"] > 0.5 > fp["p_loosened"]


def test_the_text_answer_states_both(capsys):
    assert main(["predict", *FILES, "--no-physics", "--prior", "0.1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("P(torque < 7.5 N m) =") and "training prior" in lines[0]
    assert lines[1].startswith("under the fleet prior (10% loosened): P(torque < 7.5 N m) =")


def test_a_rig_bundles_prior(tmp_path, capsys):
    (tmp_path / "rig.json").write_text(json.dumps({"prior": {"name": "fleet prior: spec 10 N m",
                                                             "classes": {"severe": 0.05, "loose": 0.05, "tight": 0.9}}}))
    assert main(["predict", *FILES, "--no-physics", "--json", "--prior", str(tmp_path)]) == 0
    fp = json.loads(capsys.readouterr().out)["fleet_prior"]
    assert fp["name"] == "fleet prior: spec 10 N m" and fp["p_loosened_prior"] == 0.1


@pytest.mark.parametrize("value, words", [("1.5", "must lie between 0 and 1"), ("nowhere", "neither a share"),
                                          ("README.md", "not a rig bundle's rig.json")])
def test_a_bad_prior_is_one_line(value, words, capsys):
    if value == "README.md":
        value = str(data_file("../README.md"))
    assert main(["predict", *FILES, "--no-physics", "--prior", value]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0]
