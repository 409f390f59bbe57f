"""The engines' fixtures: skipped only where the engine's package is not installed."""
import pytest

from classifier.fmu import fmu_path


@pytest.fixture(scope="session")
def ecospy():
    return pytest.importorskip("ecospy", reason="ecospy (the Ecos engine, `pip install ecospy`) is not installed")


@pytest.fixture(scope="session")
def libcosimpy():
    return pytest.importorskip("libcosimpy", reason="libcosimpy (OSP libcosim, `pip install libcosimpy`) is not "
                               "installed")


@pytest.fixture(params=[2, 3], ids=["fmi2", "fmi3"])
def version(request):
    return request.param


@pytest.fixture(scope="session")
def clamp_fmu():
    """FMI version -> the package's ClampPipe FMU (built on first use)."""
    return {v: fmu_path(v) for v in (2, 3)}
