"""Identification of FMU-made curves at known parameters (see conftest): accuracy, honesty of the
standard errors, the linear verdict, and bad input."""
import numpy as np
import pytest

from classifier.identify import identify
from classifier.identify.identification import check_curves, fit_hb1

# tolerances of the task: f_n 0.2 Hz, zeta 5 %, b 20 %, F_c 30 %
F_TOL, ZETA_REL, B_REL, FC_REL = 0.2, 0.05, 0.20, 0.30


def test_nonlinear_clamp_identified_within_tolerances(nonlinear_ident, nonlinear_truth):
    e, t = nonlinear_ident.estimates, nonlinear_truth
    assert nonlinear_ident.method == "fmu"
    assert abs(e["f_n"].value - t.f_n) < F_TOL
    assert e["zeta"].value == pytest.approx(t.zeta, rel=ZETA_REL)
    assert e["b"].value == pytest.approx(t.b, rel=B_REL)
    assert e["alpha"].value == pytest.approx(t.b / t.m, rel=B_REL)
    assert e["F_c"].value == pytest.approx(t.F_c, rel=FC_REL)
    assert e["k"].value == pytest.approx(t.k, rel=3e-3) and e["c"].value == pytest.approx(t.c, rel=ZETA_REL)
    assert not nonlinear_ident.linear
    assert any("softening" in m for m in nonlinear_ident.messages)


def test_nonlinear_standard_errors_are_honest(nonlinear_ident, nonlinear_truth):
    """With the FMU as the model, the truth lies within 4 standard errors, and those are small."""
    e, t = nonlinear_ident.estimates, nonlinear_truth
    for name, true in (("f_n", t.f_n), ("zeta", t.zeta), ("b", t.b), ("F_c", t.F_c)):
        assert abs(e[name].value - true) < 4 * e[name].sigma, name
    assert e["b"].sigma < 0.05 * abs(t.b) and e["F_c"].sigma < 0.05 * t.F_c


def test_goodness_of_fit_at_noise_level(nonlinear_ident):
    assert nonlinear_ident.rms_relative == pytest.approx(0.005, rel=0.15)  # the 0.5 % noise, no model error
    assert nonlinear_ident.fmu_rms_relative == nonlinear_ident.rms_relative
    assert nonlinear_ident.r2 > 0.999
    assert nonlinear_ident.fmu.success
    assert nonlinear_ident.hb1.rms_relative > nonlinear_ident.rms_relative  # HB1 lacks the sweep lag
    assert 0.01 < nonlinear_ident.eps_max < 0.3 and nonlinear_ident.hb1_valid


def test_linear_clamp_reported_linear(linear_ident, linear_truth):
    e = linear_ident.estimates
    assert linear_ident.linear
    assert abs(e["b"].value) < 2 * e["b"].sigma
    assert e["F_c"].value < 2 * e["F_c"].sigma
    assert e["b"].sigma < 0.05 * 1.2e10  # zero b is measured, not merely unknown
    assert abs(e["f_n"].value - linear_truth.f_n) < F_TOL
    assert e["zeta"].value == pytest.approx(linear_truth.zeta, rel=ZETA_REL)
    assert any(m.startswith("linear clamp") for m in linear_ident.messages)


def test_hb1_stage_alone_is_close(nonlinear_curves, nonlinear_truth):
    s = fit_hb1(nonlinear_curves)
    f_n, zeta, alpha, F_c = s.theta
    assert abs(f_n - nonlinear_truth.f_n) < F_TOL
    assert zeta == pytest.approx(nonlinear_truth.zeta, rel=0.1)
    assert alpha == pytest.approx(nonlinear_truth.alpha, rel=0.25)


def test_as_dict_is_json_ready(nonlinear_ident):
    import json

    d = json.loads(json.dumps(nonlinear_ident.as_dict()))
    assert set(d["parameters"]) >= {"f_n", "zeta", "alpha", "b", "k", "c", "F_c", "m", "v_eps"}
    assert d["method"] == "fmu" and len(d["covariance"]["matrix"]) == 4


def test_one_level_is_refused(nonlinear_curves):
    with pytest.raises(ValueError, match="two or more base levels"):
        identify(nonlinear_curves[:1])


def test_bad_values_are_refused(nonlinear_curves):
    with pytest.raises(ValueError, match="mass"):
        identify(nonlinear_curves, mass=-1.0)
    short = [nonlinear_curves[0], type(nonlinear_curves[1])(np.arange(5.0) + 130, np.ones(5), 2.0)]
    with pytest.raises(ValueError, match="at least 8"):
        check_curves(short)
