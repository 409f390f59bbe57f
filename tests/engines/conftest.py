"""The engines' fixtures: skipped only where the engine's package is not installed, or its native library cannot
load (ecospy on Linux needs Debian's libtbb12, which `.ci/run` installs where it is missing)."""
import importlib

import pytest

from classifier.fmu import fmu_path


@pytest.fixture(scope="session")
def ecospy():
    try:
        return importlib.import_module("ecospy")
    except ImportError:
        pytest.skip("ecospy (the Ecos engine, `pip install ecospy`) is not installed")
    except OSError as exc:          # the wheel's native engine cannot load
        pytest.skip(f"ecospy's native engine cannot load ({exc}); on Debian: apt-get install libtbb12")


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
