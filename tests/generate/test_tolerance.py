"""The default spec's FMU tolerance is converged: every stored curve within 0.1 % of tolerance 1e-10."""
import numpy as np
import pytest

from classifier.fmu import ClampPipe
from dataclasses import replace

from classifier.fmu.rig_protocol import run_sweep
from classifier.generate.spec import load_spec
from classifier.physics.clamp_law import clamp_parameters

from .conftest import DEFAULT


@pytest.mark.parametrize("torque", [0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0])
def test_default_tolerance_is_converged(fmu2, torque):
    spec = load_spec(DEFAULT)
    p = spec.protocol
    law = clamp_parameters(torque)
    clamp = {"spring": 1, **{n: float(getattr(law, n)) for n in ("m", "k", "c", "b", "F_c", "v_eps")}}
    with ClampPipe(2, path=fmu2) as fmu:
        for level in spec.excitation.levels_g:
            curves = [run_sweep(fmu, clamp, level, "up",
                                replace(p, tolerance=tol))[0]
                      for tol in (p.tolerance, 1e-10)]
            coarse, fine = (c.on_grid(spec.grid) for c in curves)
            assert np.max(np.abs(coarse / fine - 1)) < 1e-3
