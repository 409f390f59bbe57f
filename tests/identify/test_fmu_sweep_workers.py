"""The FMU sweeps of one evaluation run side by side (one FMU instance per curve, in threads): the same
numbers as one instance running them in turn, in the curves' order."""
import numpy as np

from classifier.identify.fmu_sweep import FmuSweeper
from classifier.identify.torque import law_model
from tests.identify.conftest import make_curves


def test_side_by_side_sweeps_equal_serial_ones():
    curves = make_curves({"spring": 3, "torque": 4.0}, seed=3, levels=((1.0, 0.1), (2.0, 0.05), (1.5, 0.1)))
    p = law_model(4.0)
    with FmuSweeper(workers=1) as one, FmuSweeper(workers=2) as two:
        serial = one.transmissibility(p, curves)
        parallel = two.transmissibility(p, curves)
        again = two.transmissibility(law_model(9.0), curves)
        assert two.n_runs == 6 and one.n_runs == 3
        assert two.last_status == [("ok", "")] * 3
    assert len(parallel) == 3
    for a, b, c in zip(serial, parallel, curves):
        assert a.shape == c.frequency.shape and np.array_equal(a, b)
    assert not any(np.array_equal(a, b) for a, b in zip(parallel, again))      # each run its own parameters
