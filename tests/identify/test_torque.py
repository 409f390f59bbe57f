"""Best-fitting torque of the calibrated law for curves made with the law itself at 1, 5, 10 N m."""
import pytest

from classifier.identify import fit_torque, severity
from tests.identify.conftest import make_curves


@pytest.mark.parametrize("tau", [1.0, 5.0, 10.0])
def test_torque_class_or_interval(tau):
    fit = fit_torque(make_curves({"spring": 3, "torque": tau}, seed=int(tau * 10)), n_grid=12)
    lo, hi = fit.interval
    assert fit.severity == severity(tau) or lo <= tau <= hi
    assert lo <= fit.torque <= hi
    assert fit.rms_relative < 0.0065  # the noise, 0.5 %


def test_severity_matches_the_dataset_definition():
    from classifier.model.dataset import severity_of

    taus = [0.5, 2.99, 3.0, 7.49, 7.5, 12.0]
    assert [severity(t) for t in taus] == [str(s) for s in severity_of(taus)]
