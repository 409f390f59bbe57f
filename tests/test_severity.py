"""The severity vocabulary at its thresholds: severe < 3 N m <= loose < 7.5 N m <= tight (brief, Sec. 3).

The expectations are the brief's numbers written out, not read from the module's constants, so a moved
threshold or a boundary on the wrong side fails here.
"""
import numpy as np
import pytest

from classifier.severity import SEVERITIES, SEVERITY_THRESHOLDS_NM, severity_name, severity_of, severity_rank


@pytest.mark.parametrize("torque, name", [(0.5, "severe"), (2.99, "severe"), (2.999999, "severe"), (3.0, "loose"),
                                          (3.01, "loose"), (7.49, "loose"), (7.499999, "loose"), (7.5, "tight"),
                                          (7.51, "tight"), (12.0, "tight")])
def test_class_at_the_thresholds_neighbours(torque, name):
    assert severity_name(torque) == name
    assert severity_of([torque]).tolist() == [name]


def test_vocabulary_as_stated():
    assert SEVERITIES == ("severe", "loose", "tight")
    assert SEVERITY_THRESHOLDS_NM == (3.0, 7.5)
    assert severity_rank(["severe", "loose", "tight"]).tolist() == [0, 1, 2]


def test_array_in_array_out():
    out = severity_of(np.array([[1.0, 5.0], [8.0, 3.0]]))
    assert out.shape == (2, 2) and out.tolist() == [["severe", "loose"], ["tight", "loose"]]


def test_unknown_name_is_refused_by_name():
    with pytest.raises(ValueError, match=r"unknown severity 'medium'; expected one of severe, loose, tight"):
        severity_rank(["tight", "medium"])


def test_every_name_of_the_tight_edge_is_7_5():
    """The loosened / tight decision's threshold (pairs, baseline, protocol study) is the vocabulary's."""
    from classifier.generate.pairs import LOOSENED_BELOW_NM
    from classifier.studies.protocol_study_eval import LOOSENED_NM

    assert LOOSENED_BELOW_NM == 7.5 and LOOSENED_NM == 7.5


def test_torques_as_text_are_numbers():
    """Torques read from a text table (strings) are compared as numbers, not as text."""
    assert severity_of(["2.99", "10", "7.5"]).tolist() == ["severe", "tight", "tight"]


def test_ranks_are_indices_even_when_empty():
    ranks = severity_rank([])
    assert ranks.dtype.kind == "i" and ranks.shape == (0,)
    assert np.asarray(SEVERITIES)[severity_rank(["loose"])].tolist() == ["loose"]
