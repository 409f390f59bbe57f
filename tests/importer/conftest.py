"""The importer harness (fmi_harness.c), built once per session, and the FMUs it runs."""
import pytest

from classifier.fmu import fmu_path

from .harness import Fmu, HarnessUnavailable, build_harness


@pytest.fixture(scope="session")
def harness_exe(tmp_path_factory):
    try:
        return build_harness(tmp_path_factory.mktemp("harness"))
    except HarnessUnavailable as exc:   # pragma: no cover - CI has gcc
        pytest.skip(str(exc))


@pytest.fixture(scope="session")
def clamp_fmus(harness_exe, tmp_path_factory):
    """FMI version -> the ClampPipe FMU, unpacked for the harness."""
    work = tmp_path_factory.mktemp("fmus")
    return {v: Fmu(fmu_path(v), work, harness_exe) for v in (2, 3)}


@pytest.fixture(params=[2, 3], ids=["fmi2", "fmi3"])
def clamp(request, clamp_fmus):
    return clamp_fmus[request.param]


@pytest.fixture(scope="session")
def casing_fmus(harness_exe, tmp_path_factory):
    """FMI version -> the EngineCasing FMU, unpacked for the harness."""
    work = tmp_path_factory.mktemp("casing")
    return {v: Fmu(fmu_path(v, model="EngineCasing"), work, harness_exe) for v in (2, 3)}
