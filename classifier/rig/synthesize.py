"""Synthetic rig recordings made with the ClampPipe FMU (its internal base sine, excitation 4): a linear sweep
(:func:`synthesize_recording`) or a stepped sine (:func:`synthesize_stepped_recording`).

The FMU's ``a_base`` (base acceleration) and ``a_abs`` (absolute acceleration of the pipe) are sampled at
``1 / sample_rate``; sensor effects are added afterwards, reproducibly (``seed``): white noise, DC offsets,
harmonics of the response and dropped samples. The FMU's own ``transmissibility`` and ``f_drive`` outputs
on the same run go into ``meta`` as the reference (``meta["fmu_frequency_hz"]``,
``meta["fmu_transmissibility"]``).

Example
-------
>>> rec = synthesize_recording({"spring": 3, "torque": 5.0}, 1.0, f_low=132, f_high=138,
...                            sample_rate=5000, noise=0.01)                     # doctest: +SKIP
>>> rec.duration, rec.units                                                       # doctest: +SKIP
(6.0002, {'base': 'm/s^2', 'response': 'm/s^2'})
"""
from __future__ import annotations

from typing import Mapping

import numpy as np
from scipy.signal import hilbert

from ..fmu_enums import Excitation
from ..curves import peak_of
from .recording import Recording
from .units import G_N
from ..errors import InvalidArgumentError


def _pair(value) -> tuple[float, float]:
    if np.ndim(value) == 0:
        return float(value), float(value)
    a, b = value
    return float(a), float(b)


def add_sensor_effects(base: np.ndarray, response: np.ndarray, *, noise=0.0, dc_offset=0.0,
                       harmonics: Mapping[int, float] | None = None, dropped: int = 0,
                       g_n: float = G_N, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Return copies of base and response (m/s^2) with sensor effects.

    noise : RMS of white Gaussian noise in g, one value for both channels or ``(base, response)``.
    dc_offset : offset in g, one value or ``(base, response)``.
    harmonics : order -> amplitude relative to the response's fundamental, e.g. ``{2: 0.05, 3: 0.02}``:
        ``h A(t) cos(k phi(t))`` with A, phi the response's analytic-signal envelope and phase.
    dropped : number of isolated samples set to NaN in both channels (random positions).
    """
    rng = np.random.default_rng(seed)
    b, r = np.array(base, float), np.array(response, float)
    if harmonics:
        z = hilbert(r - r.mean())
        amp, ph = np.abs(z), np.angle(z)
        for k, h in harmonics.items():
            r = r + h * amp * np.cos(int(k) * ph)
    nb, nr = _pair(noise)
    db, dr = _pair(dc_offset)
    b += db * g_n + nb * g_n * rng.standard_normal(b.size)
    r += dr * g_n + nr * g_n * rng.standard_normal(r.size)
    if dropped:
        pos = rng.choice(np.arange(10, b.size - 10), size=int(dropped), replace=False)
        b[pos] = np.nan
        r[pos] = np.nan
    return b, r


def _run_fmu(fmu, fmi_version, params, stop_time, sample_rate, inputs=None):
    """One FMU run recording base and response at ``sample_rate`` (its own instance unless ``fmu`` is given)."""
    from ..fmu import ClampPipe  # the FMU only when a recording is made

    own = fmu is None
    fmu = ClampPipe(fmi_version) if own else fmu
    try:
        run = fmu.run(params, stop_time=stop_time, output_interval=1.0 / sample_rate,
                      outputs=["a_base", "a_abs", "f_drive", "transmissibility"], tolerance=1e-8, inputs=inputs)
    finally:
        if own:
            fmu.close()
    if not run.ok:
        raise RuntimeError(f"FMU run failed ({run.status}): {run.message}")
    return run


def synthesize_recording(clamp_params: Mapping[str, float], level_g: float, direction: str = "up",
                         sample_rate: float = 10000.0, f_low: float = 110.0, f_high: float = 150.0,
                         rate: float = 1.0, noise=0.0, dc_offset=0.0, harmonics: Mapping[int, float] | None = None,
                         dropped: int = 0, seed: int = 0, fmu=None, fmi_version: int = 2) -> Recording:
    """Run the FMU's base sweep and return it as a :class:`Recording` (SI, uniform grid).

    Parameters
    ----------
    clamp_params : FMU parameters of the clamp, e.g. ``{"spring": Spring.CLAMP_LAW, "torque": 5.0}`` (the calibrated
        law) or ``{"spring": Spring.CUBIC, "b": 0.0}`` (linear); :mod:`classifier.fmu_enums` names the values.
    level_g : base acceleration amplitude (g).
    direction : ``"up"`` (f_low -> f_high) or ``"down"``.
    sample_rate : Hz; f_low, f_high : Hz; rate : sweep rate (Hz/s).
    noise, dc_offset, harmonics, dropped, seed : see :func:`add_sensor_effects`.
    fmu : an open :class:`classifier.fmu.ClampPipe` to reuse (else one is opened and closed).

    Raises
    ------
    RuntimeError : the FMU run did not finish (status not ok).
    """
    if direction not in ("up", "down"):
        raise InvalidArgumentError("direction must be 'up' or 'down'")
    f_start, f_stop = (f_low, f_high) if direction == "up" else (f_high, f_low)
    params = dict(clamp_params)
    params.update(excitation=Excitation.BASE_SWEEP, amp_g=float(level_g), f_start=float(f_start), f_stop=float(f_stop),
                  sweep_rate=float(rate))
    g_n = float(params.get("g_n", G_N))
    stop = abs(f_high - f_low) / rate
    run = _run_fmu(fmu, fmi_version, params, stop, sample_rate)
    base, resp = add_sensor_effects(run.values["a_base"], run.values["a_abs"], noise=noise, dc_offset=dc_offset,
                                    harmonics=harmonics, dropped=dropped, g_n=g_n, seed=seed)
    meta = {"clamp_params": dict(clamp_params), "level_g": float(level_g), "direction": direction,
            "sweep_rate_hz_s": float(rate), "f_low_hz": float(f_low), "f_high_hz": float(f_high),
            "noise_g": noise, "dc_offset_g": dc_offset, "harmonics": dict(harmonics or {}), "dropped": int(dropped),
            "fmu_frequency_hz": run.values["f_drive"], "fmu_transmissibility": run.values["transmissibility"]}
    return Recording(base, resp, float(sample_rate), 0.0, {"base": "a_base", "response": "a_abs"},
                     {"base": "m/s^2", "response": "m/s^2"}, g_n, "", "synthetic", meta)


def fmu_reference_peak(rec: Recording) -> tuple[float, float]:
    """Peak (Hz, -) of the FMU's own per-period transmissibility output stored in a synthetic recording."""
    f = rec.meta["fmu_frequency_hz"]
    T = rec.meta["fmu_transmissibility"]
    ok = T > 0
    # one value per drive period: keep the samples where the output changes
    f, T = f[ok], T[ok]
    change = np.flatnonzero(np.diff(T) != 0) + 1
    return peak_of(f[change], T[change])


def synthesize_stepped_recording(clamp_params: Mapping[str, float], level_g: float, frequencies,
                                 dwell: float = 0.5, sample_rate: float = 10000.0, noise=0.0, dc_offset=0.0,
                                 harmonics: Mapping[int, float] | None = None, dropped: int = 0, seed: int = 0,
                                 fmu=None, fmi_version: int = 2) -> Recording:
    """A stepped sine through the FMU (its base sine, excitation 4, at one frequency per dwell), sampled at
    ``sample_rate`` as a :class:`Recording`.

    frequencies : Hz, in the order visited. dwell : s at each, rounded to whole drive periods and then to the
    nearest sample (the FMU restarts its base sine at each change: at a whole period it is continuous; the
    rounding to a sample leaves a phase step under pi f / sample_rate rad). The motion carries over between
    dwells (one run). Sensor effects as :func:`synthesize_recording`. ``meta["dwells_s"]`` holds every dwell's
    length as run (s), ``meta["fmu_transmissibility"]`` the FMU's own per-period output.

    Raises RuntimeError if the FMU run did not finish.
    """
    freqs = np.asarray(frequencies, float)
    if freqs.ndim != 1 or freqs.size < 2 or not np.all(freqs > 0):
        raise InvalidArgumentError("frequencies must be two or more positive values (Hz)")
    counts = np.array([max(1, int(round(max(2, np.ceil(dwell * f - 1e-9)) / f * sample_rate))) for f in freqs])
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    change = {int(i): float(f) for i, f in zip(starts[1:], freqs[1:])}
    params = dict(clamp_params)
    params.update(excitation=Excitation.BASE_SWEEP, amp_g=float(level_g), f_start=float(freqs[0]), f_stop=float(freqs[0]),
                  sweep_rate=1.0)
    g_n = float(params.get("g_n", G_N))

    def inputs(t):
        f = change.get(int(round(t * sample_rate)))
        return {} if f is None else {"f_start": f, "f_stop": f}

    run = _run_fmu(fmu, fmi_version, params, int(counts.sum()) / sample_rate, sample_rate, inputs)
    base, resp = add_sensor_effects(run.values["a_base"], run.values["a_abs"], noise=noise, dc_offset=dc_offset,
                                    harmonics=harmonics, dropped=dropped, g_n=g_n, seed=seed)
    meta = {"clamp_params": dict(clamp_params), "level_g": float(level_g), "frequencies_hz": freqs,
            "dwell_s": float(dwell), "dwells_s": counts / sample_rate, "noise_g": noise, "dc_offset_g": dc_offset,
            "fmu_frequency_hz": run.values["f_drive"], "fmu_transmissibility": run.values["transmissibility"]}
    return Recording(base, resp, float(sample_rate), 0.0, {"base": "a_base", "response": "a_abs"},
                     {"base": "m/s^2", "response": "m/s^2"}, g_n, "", "synthetic", meta)
