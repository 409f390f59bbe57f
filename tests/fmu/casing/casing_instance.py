"""One EngineCasing instance for the tests: an FmuSession with the tests' shorthands. No relative
imports: the serialized-state test loads this file in a fresh process too."""
import math

import numpy as np

from classifier.fmu import FmuSession

OUTPUTS = ["a_casing", "a_1x", "a_2x", "a_noise", "f_shaft", "theta_shaft"]
TWO_PI = 2 * math.pi
RUN_UP = dict(f_shaft_start=40.0, f_shaft_stop=160.0, run_up_rate=30.0, run_up_start=0.1, phase_2x=0.7,
              amplitude_exponent=1.5, noise_components=32, seed=7, noise_rms=0.8)


class Casing(FmuSession):
    """One EngineCasing instance (interface "CS" or "ME"), its log messages collected."""

    def __init__(self, version, path, interface="CS", logging=False):
        super().__init__(path, "casing", interface="CoSimulation" if interface == "CS" else "ModelExchange",
                         logging=logging)
        assert self.fmi_version == version
        self.version = version

    def text(self):
        return " | ".join(m for _, _, m in self.messages)

    def get(self, names=OUTPUTS):
        return np.array(super().get(names))

    def start(self, params=None, start_time=0.0):
        self.initialize(params, start_time=start_time)
        return self

    def steps(self, t0, n, h):
        out = []
        for i in range(n):
            self.do_step(t0 + i * h, h)
            out.append(self.get())
        return np.array(out)


def rel_error(a, b):
    """max |a - b| over the largest |b|: the error relative to the signal's size."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(np.max(np.abs(b)), 1e-300))
