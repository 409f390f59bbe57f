"""Shared fixtures: the package's FMUs, built once per session."""
import pytest

from classifier.fmu import fmu_path


@pytest.fixture(scope="session")
def fmu2():
    return str(fmu_path(2))


@pytest.fixture(scope="session")
def fmu3():
    return str(fmu_path(3))


@pytest.fixture(scope="session", params=[2, 3], ids=["fmi2", "fmi3"])
def any_fmu(request):
    return request.param, str(fmu_path(request.param))


# the datasets of the features, model and predict tests (tests/feature_data.py), shared by their folders
from tests.feature_data import fmu_curves, fmu_dataset, synthetic_model, synthetic_paths  # noqa: E402,F401
