"""Linear steady states of the FMU against closed forms.

Receptance of m x'' + c x' + k x = F0 cos(W t): |X/F| = 1 / |k - m W^2 + i c W|, phase
-atan2(c W, k - m W^2). Base-excitation transmissibility of the absolute acceleration:
T(r) = sqrt(1 + (2 zeta r)^2) / sqrt((1 - r^2)^2 + (2 zeta r)^2). The FMU's own
period-by-period fundamental (outputs x_amp, transmissibility, phase) is checked.
"""
import numpy as np
import pytest

from classifier.fmu import ClampPipe

M, K, C = 0.162, 1.129e5, 9.996
WN = np.sqrt(K / M)
ZETA = C / (2 * np.sqrt(K * M))


def settle_time(f_hz):
    # 22 time constants 1/(zeta wn) (transient below 3e-10), rounded up to whole drive periods
    return np.ceil(22 / (ZETA * WN) * f_hz) / f_hz


@pytest.mark.parametrize("f_hz", [60.0, 125.0, 133.0, 136.0, 180.0])
def test_receptance_and_phase(any_fmu, f_hz):
    version, path = any_fmu
    W = 2 * np.pi * f_hz
    H = 1.0 / (K - M * W ** 2 + 1j * C * W)
    with ClampPipe(version, path) as fmu:
        t_end = settle_time(f_hz)
        r = fmu.run(dict(spring=1, b=0.0, k=K, c=C, m=M, excitation=3, F0=6.378, f_exc=f_hz),
                    stop_time=t_end, output_interval=t_end / 4, outputs=["x_amp", "phase", "transmissibility"])
    assert r.ok
    assert r.values["x_amp"][-1] == pytest.approx(6.378 * abs(H), rel=2e-6)
    assert r.values["phase"][-1] == pytest.approx(np.angle(H), abs=2e-6)
    # force transmissibility |F_support / F0| = |k + i c W| |H|
    assert r.values["transmissibility"][-1] == pytest.approx(abs((K + 1j * C * W) * H), rel=2e-6)


@pytest.mark.parametrize("ratio", [0.5, 0.9, 1.0, 1.05, 1.5])
def test_base_transmissibility(any_fmu, ratio):
    version, path = any_fmu
    f_hz = ratio * WN / (2 * np.pi)
    T = np.sqrt(1 + (2 * ZETA * ratio) ** 2) / np.sqrt((1 - ratio ** 2) ** 2 + (2 * ZETA * ratio) ** 2)
    with ClampPipe(version, path) as fmu:
        t_end = settle_time(f_hz)
        # a "sweep" from f to f is a fixed-frequency base sine
        r = fmu.run(dict(spring=1, b=0.0, k=K, c=C, m=M, excitation=4, amp_g=1.0, f_start=f_hz, f_stop=f_hz),
                    stop_time=t_end, output_interval=t_end / 4, outputs=["transmissibility", "f_drive"])
    assert r.ok
    assert r.values["f_drive"][-1] == pytest.approx(f_hz)
    assert r.values["transmissibility"][-1] == pytest.approx(T, rel=2e-6)


def test_sweep_frequency_is_linear_and_holds_at_the_end(fmu2):
    with ClampPipe(2, fmu2) as fmu:
        r = fmu.run(dict(excitation=4, f_start=150.0, f_stop=140.0, sweep_rate=2.0, amp_g=1.0),
                    stop_time=6.0, output_interval=0.5, outputs=["f_drive", "a_base"])
    expected = np.maximum(150.0 - 2.0 * r.time, 140.0)
    assert np.allclose(r.values["f_drive"], expected, rtol=0, atol=1e-9)
    assert np.max(np.abs(r.values["a_base"])) <= 9.80665 + 1e-9
