"""Smoke tie-in: Table 2's linear identification reproduced from its inputs."""
import pytest

from classifier.physics.table2 import G_PAPER, PAPER_TABLE2 as T2, identify_linear


def test_table2_from_its_inputs():
    r = identify_linear(T2["w_n"], T2["W"], 47.64 * G_PAPER, 0.16173, T2["alpha"], T2["beta"])
    assert r.k == pytest.approx(T2["k"], rel=5e-4)
    assert r.c == pytest.approx(T2["c"], rel=5e-4)
    assert r.F0 == pytest.approx(T2["F0"], rel=5e-4)
    assert r.A == pytest.approx(T2["A"], rel=5e-4)
    assert r.r == pytest.approx(T2["r"], abs=5e-4)
    assert r.zeta == pytest.approx(T2["zeta"], abs=5e-4)
    assert r.phase_paper == pytest.approx(T2["phase"], abs=5e-4)
