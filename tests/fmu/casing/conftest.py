"""The EngineCasing FMUs, FMI 2 and 3."""
import pytest

from classifier.fmu import casing_fmu_path


@pytest.fixture(scope="module", params=[2, 3], ids=["fmi2", "fmi3"])
def casing(request):
    return request.param, str(casing_fmu_path(request.param))
