"""The EngineCasing model in Python: the same formulas as ``fmu_src/EngineCasing/model.c``.

An engine-casing vibration source, a pure function of time t (s). The shaft holds
``f_shaft_start`` until ``run_up_start``, ramps linearly at ``run_up_rate`` (Hz/s, a magnitude;
the ramp runs down when ``f_shaft_stop < f_shaft_start``) and then holds ``f_shaft_stop``:

    f(t)     = f_start                                   t < t0
             = f_start + s rate (t - t0)                 t0 <= t < t0 + T_ramp
             = f_stop                                    t >= t0 + T_ramp
    theta(t) = 2 pi integral_0^t f dt                    (closed form, piecewise; theta(0) = 0)

with s = sign(f_stop - f_start), T_ramp = |f_stop - f_start| / rate. The casing acceleration
(m/s^2) is

    a_1x     = amp_1x (f / f_ref)^amplitude_exponent cos(theta)
    a_2x     = amp_2x (f / f_ref)^amplitude_exponent cos(2 theta + phase_2x)
    a_noise  = noise_rms sqrt(2 / N) sum_j cos(2 pi f_j t + phi_j)
    a_casing = a_1x + a_2x + a_noise

a random-phase multisine with N = noise_components, df = (noise_f_high - noise_f_low) / N,
f_j = noise_f_low + (j + u_j) df and phi_j = 2 pi p_j, the draws u_0, p_0, u_1, p_1, ... of
splitmix64 seeded with ``seed``. As in the C code, each cosine is evaluated at the fractional
part of its argument in revolutions (the same value, where cos is most accurate), so this
module and the FMU agree to ~1e-15 relative.

Functions take the parameters as keywords (defaults: :func:`casing_parameters`, the FMU's start
values) and are vectorised over a numpy array of times; :class:`CasingSignal` is a fast scalar
evaluator for a scipy right-hand side.

Example
-------
>>> import numpy as np
>>> from classifier.cosim.casing import casing_acceleration, shaft_frequency, CasingSignal
>>> float(shaft_frequency(5.2))                    # 0.2 s hold, then 10 Hz/s from 50 Hz
100.0
>>> out = casing_acceleration(np.linspace(0.0, 11.0, 11001), noise_rms=0.0)
>>> sorted(out)
['a_1x', 'a_2x', 'a_casing', 'a_noise', 'f_shaft', 'theta_shaft']
>>> a = CasingSignal(f_shaft_stop=120.0)
>>> isinstance(a(0.5), float)
True
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from ..units import G_STANDARD
from ..errors import InvalidArgumentError

TWO_PI = 2.0 * math.pi
_MASK64 = (1 << 64) - 1

#: Start values of the FMU's parameters (SI; the integers are noise_components and seed).
DEFAULTS = {
    "f_shaft_start": 50.0,        # Hz
    "f_shaft_stop": 150.0,        # Hz
    "run_up_rate": 10.0,          # Hz/s
    "run_up_start": 0.2,          # s
    "amp_1x": G_STANDARD,          # m/s^2 at f_ref (1 g)
    "amp_2x": 4.903325,           # m/s^2 at f_ref
    "f_ref": 135.0,               # Hz
    "amplitude_exponent": 2.0,    # -
    "phase_2x": 0.0,              # rad
    "noise_rms": 0.5,             # m/s^2
    "noise_f_low": 20.0,          # Hz
    "noise_f_high": 2000.0,       # Hz
    "noise_components": 64,       # -
    "seed": 1,                    # -
}

#: Inclusive ranges, as the FMU enforces them (fmu_src/EngineCasing/model.c).
RANGES = {
    "f_shaft_start": (0.0, 1e5), "f_shaft_stop": (0.0, 1e5), "run_up_rate": (1e-6, 1e6),
    "run_up_start": (0.0, 1e6), "amp_1x": (0.0, 1e6), "amp_2x": (0.0, 1e6), "f_ref": (1e-3, 1e5),
    "amplitude_exponent": (0.0, 4.0), "phase_2x": (-TWO_PI, TWO_PI), "noise_rms": (0.0, 1e6),
    "noise_f_low": (1e-6, 1e6), "noise_f_high": (1e-6, 1e6),
    "noise_components": (0, 4096), "seed": (0, 2147483647),
}
_INTEGERS = ("noise_components", "seed")


def casing_parameters() -> dict:
    """The default parameters (a fresh dict of the FMU's start values, SI units).

    Example
    -------
    >>> casing_parameters()["f_ref"]
    135.0
    """
    return dict(DEFAULTS)


def _params(p: Mapping) -> dict:
    """Defaults overridden by ``p``, checked as the FMU checks them (ValueError naming the value)."""
    unknown = sorted(set(p) - set(DEFAULTS))
    if unknown:
        raise TypeError(f"unknown EngineCasing parameter(s): {', '.join(unknown)}")
    q = dict(DEFAULTS)
    for name, value in p.items():
        lo, hi = RANGES[name]
        if name in _INTEGERS:
            if isinstance(value, bool) or int(value) != value:
                raise InvalidArgumentError(f"{name} = {value!r} is not an integer")
            value = int(value)
        else:
            value = float(value)
            if not math.isfinite(value):
                raise InvalidArgumentError(f"{name} = {value} is not a finite number")
        if not lo <= value <= hi:
            raise InvalidArgumentError(f"{name} = {value:.9g} is outside its range [{lo:g}, {hi:g}]")
        q[name] = value
    if not q["noise_f_low"] < q["noise_f_high"]:
        raise InvalidArgumentError(f"noise_f_low = {q['noise_f_low']:.9g} Hz must be below "
                         f"noise_f_high = {q['noise_f_high']:.9g} Hz")
    return q


def _schedule(q: dict) -> tuple[float, float, float]:
    """(sweep sign, ramp duration T_ramp in s, shaft revolutions during the ramp)."""
    f0, f1 = q["f_shaft_start"], q["f_shaft_stop"]
    sign = 1.0 if f1 > f0 else -1.0 if f1 < f0 else 0.0
    duration = abs(f1 - f0) / q["run_up_rate"]
    return sign, duration, 0.5 * (f0 + f1) * duration


def _frequency(t, q, sign, duration):
    t = np.asarray(t, dtype=float)
    tau = t - q["run_up_start"]
    ramp = q["f_shaft_start"] + sign * q["run_up_rate"] * tau
    return np.where(tau < 0.0, q["f_shaft_start"], np.where(tau < duration, ramp, q["f_shaft_stop"]))


def _cycles(t, q, sign, duration, ramp_cycles):
    """theta / 2 pi: the shaft revolutions since t = 0."""
    t = np.asarray(t, dtype=float)
    f0, t0 = q["f_shaft_start"], q["run_up_start"]
    tau = t - t0
    ramp = f0 * t + 0.5 * sign * q["run_up_rate"] * tau * tau
    after = f0 * t0 + ramp_cycles + q["f_shaft_stop"] * (tau - duration)
    return np.where(tau < 0.0, f0 * t, np.where(tau < duration, ramp, after))


def _frac(x):
    return x - np.floor(x)


def shaft_frequency(t, **p):
    """Shaft frequency f(t) in Hz (hold, linear ramp, hold), over a scalar or array of times t (s).

    Example
    -------
    >>> float(shaft_frequency(0.1)), float(shaft_frequency(5.2)), float(shaft_frequency(20.0))
    (50.0, 100.0, 150.0)
    >>> float(shaft_frequency(1.2, f_shaft_start=150.0, f_shaft_stop=50.0))   # a run-down
    140.0
    """
    q = _params(p)
    sign, duration, _ = _schedule(q)
    return _frequency(t, q, sign, duration)


def shaft_angle(t, **p):
    """Shaft angle theta(t) = 2 pi integral_0^t f dt in rad, unwrapped, in closed form.

    Example
    -------
    >>> round(float(shaft_angle(0.2)) / (2 * 3.141592653589793), 12)    # 50 Hz for 0.2 s
    10.0
    """
    q = _params(p)
    return TWO_PI * _cycles(t, q, *_schedule(q))


def splitmix64(seed: int, count: int) -> list[int]:
    """The first ``count`` outputs of splitmix64 started at ``seed`` (uint64 arithmetic mod 2^64).

    Example
    -------
    >>> splitmix64(1234567, 2)
    [6457827717110365317, 3203168211198807973]
    """
    state, out = seed & _MASK64, []
    for _ in range(count):
        state = (state + 0x9E3779B97F4A7C15) & _MASK64
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK64
        out.append(z ^ (z >> 31))
    return out


def _noise_table(q: dict) -> tuple[np.ndarray, np.ndarray]:
    """(f_j in Hz, p_j = phi_j / 2 pi) of the multisine."""
    n = q["noise_components"]
    u = np.array([(z >> 11) * 2.0 ** -53 for z in splitmix64(q["seed"], 2 * n)], dtype=float)
    df = (q["noise_f_high"] - q["noise_f_low"]) / n if n > 0 else 0.0
    f = q["noise_f_low"] + (np.arange(n) + u[0::2]) * df
    return f, u[1::2]


def noise_components(**p) -> tuple[np.ndarray, np.ndarray]:
    """The multisine's frequencies f_j (Hz) and phases phi_j (rad, in [0, 2 pi)), j = 0 .. N-1.

    f_j = noise_f_low + (j + u_j) df lies in the j-th of N equal slices of the band.

    Example
    -------
    >>> f, phi = noise_components(noise_components=4, noise_f_low=100.0, noise_f_high=200.0)
    >>> [int((fj - 100.0) // 25.0) for fj in f]
    [0, 1, 2, 3]
    """
    q = _params(p)
    f, cyc = _noise_table(q)
    return f, TWO_PI * cyc


def _noise(t, q, f, cyc, chunk: int = 1 << 20):
    t = np.asarray(t, dtype=float)
    n = len(f)
    if n == 0 or q["noise_rms"] == 0.0:
        return np.zeros_like(t)
    gain = q["noise_rms"] * math.sqrt(2.0 / n)
    flat = t.ravel()
    out = np.empty_like(flat)
    step = max(1, chunk // n)
    for i in range(0, flat.size, step):
        tt = flat[i:i + step, None]
        out[i:i + step] = np.cos(TWO_PI * _frac(f[None, :] * tt + cyc[None, :])).sum(axis=1)
    return gain * out.reshape(t.shape)


def _evaluate(t, q, f, cyc) -> dict:
    sign, duration, ramp_cycles = _schedule(q)
    t = np.asarray(t, dtype=float)
    freq = _frequency(t, q, sign, duration)
    c = _cycles(t, q, sign, duration, ramp_cycles)
    scale = np.power(freq / q["f_ref"], q["amplitude_exponent"])
    a1 = q["amp_1x"] * scale * np.cos(TWO_PI * _frac(c))
    a2 = q["amp_2x"] * scale * np.cos(TWO_PI * _frac(2.0 * c) + q["phase_2x"])
    an = _noise(t, q, f, cyc)
    return {"a_casing": a1 + a2 + an, "a_1x": a1, "a_2x": a2, "a_noise": an, "f_shaft": freq,
            "theta_shaft": TWO_PI * c}


def casing_acceleration(t, **p) -> dict:
    """All outputs of the FMU at times t (s): a dict of arrays shaped like t.

    Keys: ``a_casing``, ``a_1x``, ``a_2x``, ``a_noise`` (m/s^2), ``f_shaft`` (Hz) and
    ``theta_shaft`` (rad, unwrapped).

    Example
    -------
    >>> out = casing_acceleration([0.0, 10.2], noise_rms=0.0)
    >>> [round(float(v), 6) for v in out["a_1x"]]     # (50/135)^2 g and (150/135)^2 g at theta = 0 mod 2 pi
    [1.345219, 12.106975]
    """
    q = _params(p)
    f, cyc = _noise_table(q)
    return _evaluate(t, q, f, cyc)


class CasingSignal:
    """A fast scalar evaluator of a_casing(t), for a scipy right-hand side.

    The multisine table and the shaft schedule are computed once; a call costs a few
    microseconds with the default 64 components.

    Parameters
    ----------
    params : a parameter dict (e.g. from :func:`casing_parameters`), optional.
    **overrides : parameters by keyword, applied on top of ``params``.

    Example
    -------
    >>> from scipy.integrate import solve_ivp                          # doctest: +SKIP
    >>> a_base = CasingSignal(noise_rms=0.2)
    >>> rhs = lambda t, y: [y[1], -1e5 / 0.162 * y[0] - a_base(t)]     # doctest: +SKIP
    """

    def __init__(self, params: Mapping | None = None, **overrides):
        self.params = _params({**(params or {}), **overrides})
        q = self.params
        self._sign, self._duration, self._ramp_cycles = _schedule(q)
        self._f, self._cyc = _noise_table(q)
        n = len(self._f)
        self._gain = q["noise_rms"] * math.sqrt(2.0 / n) if n > 0 and q["noise_rms"] > 0.0 else 0.0

    @property
    def noise_components(self) -> tuple[np.ndarray, np.ndarray]:
        """(f_j in Hz, phi_j in rad) of the multisine."""
        return self._f.copy(), TWO_PI * self._cyc

    def frequency(self, t: float) -> float:
        """Shaft frequency (Hz) at time t (s)."""
        q, tau = self.params, t - self.params["run_up_start"]
        if tau < 0.0:
            return q["f_shaft_start"]
        if tau < self._duration:
            return q["f_shaft_start"] + self._sign * q["run_up_rate"] * tau
        return q["f_shaft_stop"]

    def cycles(self, t: float) -> float:
        """Shaft revolutions theta / 2 pi at time t (s)."""
        q = self.params
        f0, t0 = q["f_shaft_start"], q["run_up_start"]
        tau = t - t0
        if tau < 0.0:
            return f0 * t
        if tau < self._duration:
            return f0 * t + 0.5 * self._sign * q["run_up_rate"] * tau * tau
        return f0 * t0 + self._ramp_cycles + q["f_shaft_stop"] * (tau - self._duration)

    def noise(self, t: float) -> float:
        """a_noise (m/s^2) at time t (s)."""
        if self._gain == 0.0:
            return 0.0
        x = self._f * t + self._cyc
        return self._gain * float(np.cos(TWO_PI * (x - np.floor(x))).sum())

    def outputs(self, t: float) -> dict:
        """All outputs at one time t (s), as floats (the keys of :func:`casing_acceleration`)."""
        q = self.params
        freq, c = self.frequency(t), self.cycles(t)
        scale = (freq / q["f_ref"]) ** q["amplitude_exponent"]
        a1 = q["amp_1x"] * scale * math.cos(TWO_PI * (c - math.floor(c)))
        a2 = q["amp_2x"] * scale * math.cos(TWO_PI * (2.0 * c - math.floor(2.0 * c)) + q["phase_2x"])
        an = self.noise(t)
        return {"a_casing": a1 + a2 + an, "a_1x": a1, "a_2x": a2, "a_noise": an, "f_shaft": freq,
                "theta_shaft": TWO_PI * c}

    def __call__(self, t: float) -> float:
        """a_casing (m/s^2) at time t (s)."""
        return self.outputs(float(t))["a_casing"]
