"""Order tracking against signals whose order amplitudes are known exactly."""
import numpy as np
import pytest

from classifier.cosim.orders import order_track, order_transmissibility


def run_up(t):
    return 2 * np.pi * (50.0 * t + 5.0 * t * t)      # shaft 50 Hz rising at 10 Hz/s


def test_two_orders_and_noise_are_separated():
    t = np.arange(0.0, 2.0, 1e-4)
    theta = run_up(t)
    rng = np.random.default_rng(3)
    amp1 = 1.0 + 0.5 * t                              # slowly growing 1x
    y = amp1 * np.cos(theta + 0.4) + 0.7 * np.cos(2 * theta - 1.0) + 0.02 * rng.normal(size=t.size)   # white, 0.02 rms
    tc, a1, p1 = order_track(t, y, theta, order=1, window=0.1)
    _, a2, p2 = order_track(t, y, theta, order=2, window=0.1)
    np.testing.assert_allclose(a1, 1.0 + 0.5 * tc, rtol=1e-2)   # the noise's share: ~0.3 % rms
    np.testing.assert_allclose(a2, 0.7, rtol=1e-2)
    np.testing.assert_allclose(p1, 0.4, atol=1e-2)
    np.testing.assert_allclose(p2, -1.0, atol=1e-2)


def test_transmissibility_of_a_known_filter():
    t = np.arange(0.0, 1.0, 1e-4)
    theta = run_up(t)
    excitation = 3.0 * np.cos(theta)
    response = 7.5 * np.cos(theta - 0.8)
    tc, T, lag = order_transmissibility(t, response, excitation, theta, order=1, window=0.1)
    np.testing.assert_allclose(T, 2.5, rtol=1e-4)      # the window's side lobes: -92 dB
    np.testing.assert_allclose(lag, 0.8, atol=1e-4)


@pytest.mark.parametrize("kwargs, match", [
    (dict(window=1e-4), "window"),
    (dict(window=5.0), "window"),
])
def test_bad_windows(kwargs, match):
    t = np.arange(0.0, 1.0, 1e-4)
    with pytest.raises(ValueError, match=match):
        order_track(t, np.cos(run_up(t)), run_up(t), **kwargs)


def test_non_uniform_time_is_refused():
    t = np.sort(np.random.default_rng(0).uniform(0, 1, 1000))
    with pytest.raises(ValueError, match="uniformly"):
        order_track(t, np.cos(run_up(t)), run_up(t))
