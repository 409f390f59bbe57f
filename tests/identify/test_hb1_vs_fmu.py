"""The physics HB1 with friction against the FMU's sweep of the same clamp (the identification's premise)."""
import numpy as np

from classifier.identify.identification import check_curves
from classifier.physics.hb1_friction import hb1_sweep

from .conftest import make_curves

G = 9.80665


def test_hb1_close_to_fmu_sweep(nonlinear_truth):
    """Steady-state HB1 vs the FMU's 1 Hz/s sweep of the same clamp: within 3 % RMS away from the jump."""
    for c in check_curves(make_curves(nonlinear_truth.fmu_parameters(), seed=0, levels=((1.0, 0.1),)), min_levels=1):
        T, a = hb1_sweep(c.frequency, c.level_g, c.direction, nonlinear_truth, G)
        rel = (T - c.transmissibility) / c.transmissibility
        assert np.sqrt(np.mean(rel**2)) < 0.03
        assert abs(c.frequency[np.argmax(T)] - c.peak()[0]) < 0.3
