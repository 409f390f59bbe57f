"""Shared fixtures: the four FMUs and one monolithic reference solution of the test run-up."""
import pytest

from classifier.cosim.reference import ReferenceSolution, clamp_coefficients
from classifier.cosim.studies import CONVERGENCE_CASING
from classifier.fmu import casing_fmu_path, fmu_path

TORQUE = 5.0
T_END = 1.0


@pytest.fixture(scope="session")
def fmus():
    """{(model, fmi_version): path} for ClampPipe ("clamp") and EngineCasing ("casing")."""
    return {(m, v): (fmu_path(v) if m == "clamp" else casing_fmu_path(v)) for m in ("clamp", "casing") for v in (2, 3)}


@pytest.fixture(scope="session")
def reference():
    """scipy solution of the coupled system over the 1 s run-up through the resonance (5 N m)."""
    return ReferenceSolution(clamp_coefficients(TORQUE), CONVERGENCE_CASING, 0.0, T_END)
