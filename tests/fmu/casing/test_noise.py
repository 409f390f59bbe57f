"""The EngineCasing noise: the splitmix64 generator, the multisine table, its RMS and band."""

import numpy as np
import pytest

from classifier.cosim.casing import DEFAULTS, noise_components, splitmix64

from .casing_instance import TWO_PI, Casing

def test_splitmix64_reference_vector_and_noise_table():
    # the published reference outputs of splitmix64 for seed 1234567
    assert splitmix64(1234567, 5) == [6457827717110365317, 3203168211198807973, 9817491932198370423,
                                      4593380528125082431, 16408922859458223821]
    f, phi = noise_components(noise_components=64, seed=1)
    z = splitmix64(1, 128)
    u = np.array([(x >> 11) / 2.0 ** 53 for x in z])
    df = (2000 - 20) / 64
    np.testing.assert_array_equal(f, 20 + (np.arange(64) + u[0::2]) * df)
    np.testing.assert_array_equal(phi, TWO_PI * u[1::2])
    assert np.all((f >= 20 + np.arange(64) * df) & (f < 20 + np.arange(1, 65) * df))


def test_noise_rms_and_band(casing):
    """2 s of the FMU's noise alone at 8 kHz: its RMS is noise_rms and its power lies in the band."""
    version, path = casing
    p = dict(amp_1x=0.0, amp_2x=0.0, noise_rms=0.5, noise_f_low=200.0, noise_f_high=1500.0, noise_components=64)
    fs, n = 8000.0, 16000
    with Casing(version, path) as c:
        c.start(p)
        vr = [c.vr("a_noise")]
        x = np.empty(n)
        for i in range(n):
            c.do_step(i / fs, 1 / fs)
            x[i] = c.get_vr(vr)[0]
    assert np.sqrt(np.mean(x ** 2)) == pytest.approx(0.5, rel=0.03)
    spectrum = np.abs(np.fft.rfft(x * np.hanning(n))) ** 2
    freq = np.fft.rfftfreq(n, 1 / fs)
    inside = (freq >= 200.0 - 3.0) & (freq <= 1500.0 + 3.0)
    assert spectrum[inside].sum() / spectrum.sum() > 0.9999
    # every component is where the table says (equal amplitudes: equal peaks, up to the window's scalloping)
    f_j, _ = noise_components(**{**DEFAULTS, **p})
    assert np.all((f_j >= 200.0) & (f_j < 1500.0))
    local = np.array([spectrum[np.abs(freq - fj) <= 1.0].max() for fj in f_j])
    assert local.min() > 0.4 * spectrum.max()


@pytest.mark.parametrize("p", [dict(noise_components=0), dict(noise_rms=0.0)])
def test_no_noise(casing, p):
    version, path = casing
    with Casing(version, path) as c:
        y = c.start(p).steps(0.0, 50, 1e-3)
    assert np.all(y[:, 3] == 0.0) and np.all(y[:, 0] == y[:, 1] + y[:, 2])
