"""What a campaign's size buys (classifier/campaign/learning_curve.py): parts of a campaign drawn from a known
world, held against its truth and against the whole campaign."""
import numpy as np
import pytest

from classifier.campaign.learning_curve import learning_curve
from classifier.physics.rig_law import RigLaw

from .worlds import draw_rows


@pytest.fixture(scope="module")
def rows():
    loose = draw_rows([1.0, 2.0, 4.0, 6.0], 4, law="alternative", scale=0.3, seed=31)
    tight = draw_rows([9.0, 12.0], 4, law="alternative", scale=0.3, seed=32, sessions=3,
                      session_sd={"zeta": 0.04, "F_c": 0.06})
    return loose + tight


def test_a_campaign_of_the_shipped_world_leaves_the_law_at_every_size_and_more_pairs_narrow_the_interval():
    shipped = (draw_rows([1.0, 2.0, 4.0, 6.0], 4, scale=0.3, seed=31)
               + draw_rows([9.0, 12.0], 4, scale=0.3, seed=32, sessions=3, session_sd={"zeta": 0.04, "F_c": 0.06}))
    lc = learning_curve(shipped, RigLaw.shipped())      # the clamps follow the shipped (calibrated) law
    assert lc["reference"] == "truth" and [p["labelled"] for p in lc["labelled"]] == [6, 12, 24]
    # the shipped law stands, exactly, where it is not refuted; a test at 5 % refutes it by chance now and then
    # (here once in the 12 parts and parameters: F_c at 12 clamps)
    exact = [v["rms_in_scatter_sd"] < 1e-9 and v["band_holds"] == 1.0 for p in lc["labelled"] for v in p["law"].values()]
    assert sum(exact) >= 11, exact
    sd = [np.mean([v["sd_in_scatter_sd"] for v in p["law"].values()]) for p in lc["labelled"]]
    assert sd[2] < sd[0], sd                            # and the band about it narrows with the campaign
    assert [p["pairs"] for p in lc["pairs"]] == [4, 8, 16]
    # n unchanged pairs, none flagged: the 90 % Clopper-Pearson upper end is 1 - 0.05^(1/n)
    for p in lc["pairs"]:
        assert p["false_alarm_interval_none_flagged"][1] == pytest.approx(1 - 0.05 ** (1 / p["pairs"]), abs=1e-3)


def test_without_a_truth_the_parts_are_held_against_the_whole_campaign(rows):
    lc = learning_curve(rows)
    assert lc["reference"] == "campaign"
    whole = lc["labelled"][-1]["law"]
    assert all(v["rms_in_scatter_sd"] < 1e-9 for v in whole.values())          # the whole campaign is itself
    assert any(v["rms_in_scatter_sd"] > 0.01 for v in lc["labelled"][0]["law"].values())
