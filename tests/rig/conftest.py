"""Fixtures of the rig tests: one FMU instance and FMU recordings made once per session."""
import pytest

from classifier.rig import synthesize_recording

CLAMP = {"spring": 3, "torque": 5.0}        # the calibrated clamp law at 5 N m


@pytest.fixture(scope="session")
def rig_fmu():
    from classifier.fmu import ClampPipe

    with ClampPipe(2) as fmu:
        yield fmu


@pytest.fixture(scope="session")
def fmu_recording(rig_fmu):
    """``fmu_recording(level_g, direction, sample_rate, f_low, f_high, **effects)``, cached."""
    cache = {}

    def make(level_g=1.0, direction="up", sample_rate=10000.0, f_low=131.0, f_high=139.0, clamp=None, **effects):
        key = (level_g, direction, sample_rate, f_low, f_high, repr(clamp), repr(sorted(effects.items())))
        if key not in cache:
            cache[key] = synthesize_recording(clamp or CLAMP, level_g, direction, sample_rate=sample_rate,
                                              f_low=f_low, f_high=f_high, fmu=rig_fmu, **effects)
        return cache[key]

    return make
