"""Fixtures of the protocol tests: curves read from synthetic recordings of a given protocol, made once."""
import numpy as np
import pytest

from classifier.rig import Recording, sweep_to_curve
from classifier.rig.sdof import chirp_recording, sdof_response, stepped_recording
from classifier.rig.units import G_N


@pytest.fixture(scope="session")
def sdof_curve():
    """``sdof_curve(level_g, direction, f_low, f_high, rate, g_n=G_N, name=...)``: the curve of a linear SDOF
    (135 Hz, 2 %) swept by the analytic chirp, through the rig's sweep processing; cached."""
    cache = {}

    def make(level_g=1.0, direction="up", f_low=110.0, f_high=150.0, rate=1.0, g_n=G_N, name="rec.csv"):
        key = (level_g, direction, f_low, f_high, rate, g_n, name)
        if key not in cache:
            f0, f1 = (f_low, f_high) if direction == "up" else (f_high, f_low)
            rec = chirp_recording(135.0, 0.02, level_g * g_n / G_N, f0, f1, rate, 4000.0)
            rec = Recording(rec.base, rec.response, rec.sample_rate, g_n=g_n)
            cache[key] = sweep_to_curve(rec, source=name)
        return cache[key]

    return make


@pytest.fixture(scope="session")
def stepped_curve():
    f = np.arange(110.0, 150.01, 1.0)
    return sweep_to_curve(stepped_recording(135.0, 0.02, f, dwell=0.3, sample_rate=4000.0), source="stepped.tdms")


@pytest.fixture(scope="session")
def log_curve():
    fs, T = 4000.0, 20.0
    k = np.log(150.5 / 109.5) / T
    t = np.arange(int(T * fs)) / fs
    base = G_N * np.sin(2 * np.pi * 109.5 * (np.exp(k * t) - 1) / k)
    return sweep_to_curve(Recording(base, sdof_response(base, fs, 135.0, 0.02), fs), source="log.mat")
