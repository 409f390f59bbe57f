"""The one clamp-parameter type (classifier/physics/clamp.py): conversions against hand formulas, and every
type that holds clamp parameters is one."""
import math

import numpy as np
import pytest

from classifier.generate.sampling import Assembly
from classifier.physics import clamp_law, clamp_law_alt
from classifier.physics.clamp import ClampAtTorque, ClampParameters
from classifier.physics.table2 import EquationCoefficients, equation_coefficients


def test_modal_form_round_trip_against_hand_formulas():
    p = ClampParameters.from_modal(136.0, 0.02, -7.4e10, 0.15, m=0.162, v_eps=0.01)
    w = 2 * math.pi * 136.0
    assert p.k == pytest.approx(0.162 * w * w, rel=1e-15)
    assert p.c == pytest.approx(2 * 0.02 * math.sqrt(p.k * 0.162), rel=1e-12)
    assert p.b == pytest.approx(-7.4e10 * 0.162, rel=1e-15)
    assert (p.f_n, p.zeta, p.alpha) == (pytest.approx(136.0, rel=1e-14), pytest.approx(0.02, rel=1e-14),
                                        pytest.approx(-7.4e10, rel=1e-15))
    assert p.mu == pytest.approx(p.c / (2 * 0.162)) and p.F_c == 0.15 and p.v_eps == 0.01
    assert p.clearance is None


def test_fmu_parameters_are_floats_of_one_clamp():
    p = clamp_law.clamp_parameters(5.0)
    d = p.fmu_parameters()
    assert d == {"spring": 1, "m": float(p.m), "k": float(p.k), "c": float(p.c), "b": float(p.b),
                 "F_c": float(p.F_c), "v_eps": float(p.v_eps)}
    assert all(type(v) is float for k, v in d.items() if k != "spring")
    s = p.scalar()
    assert type(s) is ClampParameters and s.clearance == pytest.approx(float(p.clearance))
    with pytest.raises(TypeError):
        clamp_law.clamp_parameters([1.0, 2.0]).fmu_parameters()


def test_law_output_is_the_type_and_vectorised():
    tau = np.array([1.0, 5.0, 10.0])
    for law in (clamp_law, clamp_law_alt):
        p = law.clamp_parameters(tau)
        assert isinstance(p, ClampAtTorque) and isinstance(p, ClampParameters)
        assert np.allclose(p.f_n, np.sqrt(p.k / p.m) / (2 * np.pi)) and p.f_n.shape == (3,)
        assert np.allclose(p.zeta, p.c / (2 * np.sqrt(p.k * p.m)))
        assert np.array_equal(p.torque, tau)


def test_equation_coefficients_add_the_force():
    e = equation_coefficients(0.162, 9.996, 7.947e4, 6.378, 854.513, b=1.736e11)
    assert isinstance(e, EquationCoefficients) and isinstance(e, ClampParameters)
    pum = e.per_unit_mass
    assert list(pum) == ["c_m", "k_m", "b_m", "f", "W"]
    assert pum["k_m"] == pytest.approx(7.947e4 / 0.162) and pum["f"] == pytest.approx(6.378 / 0.162)
    assert e.w_n == pytest.approx(math.sqrt(7.947e4 / 0.162))


def test_assembly_is_a_clamp_with_its_labels():
    a = Assembly(index=3, torque=5.0, nut_factor=0.21, preload=5000.0, unseated=0.5, m=0.16, k=1.2e5, c=5.0,
                 b=-1e10, F_c=0.1, v_eps=0.05, clearance=1e-4)
    assert isinstance(a, ClampAtTorque)
    assert list(a.as_dict()) == ["index", "torque", "clearance", "nut_factor", "preload", "unseated", "m", "k",
                                 "c", "b", "F_c", "v_eps", "severity"]
    assert a.as_dict()["severity"] == "loose" and a.fmu_parameters()["k"] == 1.2e5
