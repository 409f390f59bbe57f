"""The hold after a sweep: once the sweep reaches f_stop the drive stays there, and the response settles
to the linear steady state at f_stop (closed forms, not the FMU's own numbers).

Base excitation of a linear SDOF, relative coordinate: m x'' + c x' + k x = -m A sin(W t). Relative
displacement |X| = m A / |k - m W^2 + i c W|; absolute-acceleration transmissibility
|k + i c W| / |k - m W^2 + i c W| with the phase of that ratio. A sweep 120 -> 140 Hz (or back) read well
after its end catches a hold computed at the wrong end of the sweep (the drive's phase or its periods
advanced at f_start), which the fixed-frequency tests (f_start = f_stop) cannot see.
"""
import numpy as np
import pytest

from classifier.fmu import ClampPipe

M, K, C = 0.162, 1.129e5, 9.996
G = 9.80665
ZETA = C / (2 * np.sqrt(K * M))
WN = np.sqrt(K / M)


@pytest.mark.parametrize("f_start, f_stop", [(120.0, 140.0), (140.0, 120.0)])
def test_hold_after_sweep_is_the_steady_state_at_f_stop(any_fmu, f_start, f_stop):
    version, path = any_fmu
    rate = 10.0                                     # Hz/s: the sweep ends at 2 s
    t_hold = abs(f_stop - f_start) / rate
    settle = 24 / (ZETA * WN)                       # 24 time constants after the end: transient < 1e-10
    stop = t_hold + np.ceil(settle * f_stop) / f_stop
    W = 2 * np.pi * f_stop
    D = K - M * W ** 2 + 1j * C * W
    with ClampPipe(version, path) as fmu:
        r = fmu.run(dict(spring=1, b=0.0, k=K, c=C, m=M, excitation=4, amp_g=1.0, f_start=f_start,
                         f_stop=f_stop, sweep_rate=rate),
                    stop_time=stop, output_interval=(stop - t_hold) / 4,
                    outputs=["x_amp", "transmissibility", "phase", "f_drive"])
    assert r.ok
    assert r.values["f_drive"][-1] == pytest.approx(f_stop, abs=1e-9)
    assert r.values["x_amp"][-1] == pytest.approx(M * G / abs(D), rel=1e-5)
    assert r.values["transmissibility"][-1] == pytest.approx(abs((K + 1j * C * W) / D), rel=1e-5)
    assert r.values["phase"][-1] == pytest.approx(np.angle((K + 1j * C * W) / D), abs=1e-5)


@pytest.mark.parametrize("f_start, f_stop", [(120.0, 135.0), (140.0, 125.0)])
def test_base_drive_is_the_closed_form_chirp(fmu2, f_start, f_stop):
    """a_base(t) = A sin(2 pi (f_start t + rate t^2 / 2)) during the sweep (rate signed), then the same phase
    carried on at f_stop: the drive's phase, not only its reported frequency, follows the sweep law. (15 Hz
    at 10 Hz/s: the sweep's rate term is 11.25 cycles, so a wrong one shows; over 20 Hz it is a whole 20.)"""
    rate, A = 10.0, 1.5 * G
    rs = np.sign(f_stop - f_start) * rate
    T = abs(f_stop - f_start) / rate
    with ClampPipe(2, fmu2) as fmu:
        r = fmu.run(dict(excitation=4, amp_g=1.5, f_start=f_start, f_stop=f_stop, sweep_rate=rate),
                    stop_time=T + 0.5, output_interval=1e-3, outputs=["a_base"])
    t = r.time
    cycles = np.where(t <= T, f_start * t + 0.5 * rs * t ** 2, f_start * T + 0.5 * rs * T ** 2 + f_stop * (t - T))
    assert np.max(np.abs(r.values["a_base"] - A * np.sin(2 * np.pi * cycles))) < 1e-6 * A
