"""Single-harmonic balance (HB1) of the forced Duffing oscillator.

Equation (force excitation, per unit mass: w_n^2 = k/m, mu = c/(2m), alpha = b/m,
f = F/m)::

    x'' + 2 mu x' + w_n^2 x + alpha x^3 = f cos(W t)

With ``x = a cos(W t - gamma)`` and the fundamental of ``x^3`` equal to
``(3/4) a^3 cos(.)``::

    [(w_n^2 - W^2 + 3/4 alpha a^2)^2 + (2 mu W)^2] a^2 = f^2

a cubic in ``u = a^2``; all its positive real roots are the branches.  Under base
acceleration ``A_b cos(W t)`` the relative coordinate z sees the force ``-m A_b``
(so f = A_b, phase shifted by pi).

Stability (slow flow of ``x = Re(A e^{iWt})``, keeping first derivatives of A):
a branch is stable iff ``d(f^2)/d(a^2) > 0`` (no saddle) and the damping
condition ``mu (w_n^2 + W^2 + 3/2 alpha a^2) > 0`` (negative trace) hold.

Validity: HB1 is within ~2 % of the exact backbone for a hardening cubic at any
eps = |alpha| a^2 / w_n^2 <= 10, and within 1 % for a softening cubic up to
eps = 0.5; beyond, :class:`~classifier.physics.validity.WeakNonlinearityWarning`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .validity import nonlinearity_eps, warn_if_hb1_invalid

__all__ = [
    "FrequencyResponse",
    "positive_real_roots",
    "hb1_amplitude",
    "hb1_force_response",
    "hb1_base_response",
    "hb1_phase",
    "hb1_is_stable",
    "hb1_backbone",
    "hb1_frequencies_of_amplitude",
    "hb1_fold_frequencies",
    "hb1_transmissibility",
    "linear_receptance",
    "linear_transmissibility",
]


@dataclass
class FrequencyResponse:
    """All steady-state branches on a frequency grid.

    Attributes
    ----------
    W : ndarray, shape (n,)
        Excitation angular frequency, rad/s.
    a : ndarray, shape (n, 3)
        Amplitudes (m), ascending along axis 1; NaN where a branch does not exist.
    stable : ndarray of bool, shape (n, 3)
        Stability of each branch (False where absent).
    eps : ndarray, shape (n, 3)
        ``|alpha| a^2 / w_n^2`` of each branch (NaN where absent).
    T : ndarray or None, shape (n, 3)
        Absolute-acceleration transmissibility (base excitation only).
    """

    W: np.ndarray
    a: np.ndarray
    stable: np.ndarray
    eps: np.ndarray
    T: np.ndarray | None = None

    @property
    def n_branches(self) -> np.ndarray:
        """Number of branches at each frequency (1 or 3; 2 exactly at a fold)."""
        return np.sum(np.isfinite(self.a), axis=1)

    def points(self, stable: bool | None = None):
        """Flattened ``(W, a)`` of all existing points, optionally only (un)stable ones."""
        W = np.broadcast_to(self.W[:, None], self.a.shape)
        ok = np.isfinite(self.a)
        if stable is not None:
            ok &= self.stable == stable
        return W[ok], self.a[ok]

    def max_stable(self) -> np.ndarray:
        """Largest stable amplitude at each frequency (m); the up-sweep envelope is not implied."""
        return np.nanmax(np.where(self.stable, self.a, np.nan), axis=1)


def positive_real_roots(c3, c2, c1, c0, rel_tol=1e-6):
    """Positive real roots of ``c3 u^3 + c2 u^2 + c1 u + c0`` for arrays of coefficients.

    The variable is first scaled by the root of the linear part, ``|c0 / c1|``.  Where
    the cubic and quadratic terms are then negligible (< 1e-8, e.g. alpha -> 0) the
    root near the linear one is found by Newton's method and the cubic deflated to a
    quadratic (solved stably; roots that overflow are dropped); otherwise batched
    companion-matrix eigenvalues are used, polished by two Newton steps.  Returns an
    array of shape (n, 3), ascending, NaN-padded.

    Examples
    --------
    >>> positive_real_roots([1.0], [-6.0], [11.0], [-6.0]).round(12)
    array([[1., 2., 3.]])
    """
    c3, c2, c1, c0 = np.broadcast_arrays(*(np.atleast_1d(np.asarray(c, dtype=float))
                                           for c in (c3, c2, c1, c0)))
    n = c3.shape[0]
    out = np.full((n, 3), np.nan)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        s = np.where((c1 != 0) & (c0 != 0), np.abs(c0 / np.where(c1 == 0, 1, c1)), 1.0)
        norm = np.where(c0 != 0, np.abs(c0), 1.0)
        C3, C2, C1, C0 = c3 * s**3 / norm, c2 * s**2 / norm, c1 * s / norm, c0 / norm
    small = (np.abs(C3) < 1e-8) & (np.abs(C2) < 1e-8) & (c1 != 0) & (c0 != 0)
    for i in np.flatnonzero(small):
        out[i] = _perturbative_roots(C3[i], C2[i], C1[i], C0[i]) * s[i]
    cub = ~small & (C3 != 0)
    if np.any(cub):
        p2, p1, p0 = C2[cub] / C3[cub], C1[cub] / C3[cub], C0[cub] / C3[cub]
        comp = np.zeros((p2.size, 3, 3))
        comp[:, 0, :] = -np.stack([p2, p1, p0], axis=1)
        comp[:, 1, 0] = 1.0
        comp[:, 2, 1] = 1.0
        ev = np.linalg.eigvals(comp)
        scale = np.maximum(np.abs(ev).max(axis=1, keepdims=True), 1e-300)
        real = np.abs(ev.imag) <= rel_tol * scale
        r = np.where(real, ev.real, np.nan)
        for _ in range(2):  # polish
            f = ((r + p2[:, None]) * r + p1[:, None]) * r + p0[:, None]
            df = (3 * r + 2 * p2[:, None]) * r + p1[:, None]
            step = np.where(np.abs(df) > 1e-300, f / np.where(df == 0, 1, df), 0.0)
            r = np.where(np.abs(step) < 1e-3 * np.abs(r), r - step, r)
        out[cub] = np.sort(np.where(r > 0, r, np.nan), axis=1) * s[cub][:, None]
    rest = ~small & ~cub
    for i in np.flatnonzero(rest):  # quadratic or linear leftovers
        coeffs = np.trim_zeros(np.array([C2[i], C1[i], C0[i]]), "f")
        if coeffs.size < 2:
            continue
        rr = np.roots(coeffs)
        rr = np.sort(rr[(np.abs(rr.imag) < 1e-12) & (rr.real > 0)].real)
        out[i, : rr.size] = rr * s[i]
    return out


def _perturbative_roots(C3, C2, C1, C0):
    """Roots of a cubic whose two leading coefficients are tiny: Newton + deflation."""
    v = -C0 / C1
    for _ in range(30):
        f = ((C3 * v + C2) * v + C1) * v + C0
        df = (3 * C3 * v + 2 * C2) * v + C1
        dv = f / df
        v -= dv
        if abs(dv) <= 1e-15 * abs(v):
            break
    q2, q1 = C3, C2 + v * C3
    q0 = C1 + v * q1
    roots = [v]
    disc = q1 * q1 - 4 * q2 * q0
    if q2 != 0 and disc >= 0:
        t = -0.5 * (q1 + np.copysign(np.sqrt(disc), q1))
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            roots += [t / q2, q0 / t if t != 0 else np.nan]
    r = np.array(roots, dtype=float)
    r = np.sort(r[np.isfinite(r) & (r > 0)])
    res = np.full(3, np.nan)
    res[: r.size] = r[:3]
    return res


def _hb1_cubic(W, w_n, mu, alpha, f):
    D = w_n**2 - W**2
    g = 0.75 * alpha
    return g * g * np.ones_like(W), 2 * D * g, D * D + (2 * mu * W) ** 2, -(f**2) * np.ones_like(W)


def hb1_is_stable(a, W, w_n, mu, alpha):
    """HB1 stability of a steady state of amplitude ``a`` (m) at ``W`` (rad/s).

    Stable iff ``d(f^2)/d(a^2) = G_r^2 + (2 mu W)^2 + 3/2 alpha a^2 G_r > 0`` with
    ``G_r = w_n^2 - W^2 + 3/4 alpha a^2``, and ``mu (w_n^2 + W^2 + 3/2 alpha a^2) > 0``.

    Examples
    --------
    >>> bool(hb1_is_stable(0.0, 1.0, 1.0, 0.01, 0.0))
    True
    """
    a, W = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(W, dtype=float))
    u = a * a
    g = 0.75 * alpha
    Gr = w_n**2 - W**2 + g * u
    dfdu = Gr**2 + (2 * mu * W) ** 2 + 2 * g * u * Gr
    damping = mu * (w_n**2 + W**2 + 2 * g * u)
    return (dfdu > 0) & (damping > 0) & np.isfinite(a)


def hb1_phase(a, W, w_n, mu, alpha):
    """Phase lag ``gamma`` (rad, in [0, pi]) of ``x = a cos(W t - gamma)`` behind the force.

    ``gamma = atan2(2 mu W, w_n^2 - W^2 + 3/4 alpha a^2)``.

    Examples
    --------
    >>> round(float(hb1_phase(1.0, 1.0, 1.0, 0.01, 0.0)), 6)   # linear, at resonance
    1.570796
    """
    a = np.asarray(a, dtype=float)
    return np.arctan2(2 * mu * np.asarray(W, float), w_n**2 - np.asarray(W, float) ** 2 + 0.75 * alpha * a * a)


def hb1_amplitude(W, w_n, mu, alpha, f, warn=True) -> FrequencyResponse:
    """All HB1 branches of ``x'' + 2 mu x' + w_n^2 x + alpha x^3 = f cos(W t)``.

    Parameters
    ----------
    W : array_like
        Excitation angular frequencies, rad/s.
    w_n : float
        Linear natural angular frequency, rad/s.
    mu : float
        Half the damping per unit mass c/(2m), 1/s.
    alpha : float
        b/m, 1/(m^2 s^2) (> 0 hardening, < 0 softening).
    f : float
        Force amplitude per unit mass F/m, m/s^2.
    warn : bool
        Issue :class:`WeakNonlinearityWarning` outside the HB1 range.

    Returns
    -------
    FrequencyResponse

    Examples
    --------
    >>> r = hb1_amplitude([1.0], 1.0, 0.01, 0.0, 0.02)   # linear: a = f / (2 mu w_n)
    >>> float(r.a[0, 0])
    1.0
    """
    W = np.atleast_1d(np.asarray(W, dtype=float))
    u = positive_real_roots(*_hb1_cubic(W, w_n, mu, alpha, f))
    a = np.sqrt(u)
    eps = nonlinearity_eps(a, w_n, alpha)
    if warn:
        warn_if_hb1_invalid(eps, alpha, where="hb1_amplitude")
    stable = hb1_is_stable(a, W[:, None], w_n, mu, alpha)
    return FrequencyResponse(W=W, a=a, stable=stable, eps=eps)


def hb1_force_response(W, m, c, k, b, F0, warn=True) -> FrequencyResponse:
    """HB1 of ``m x'' + c x' + k x + b x^3 = F0 cos(W t)`` (SI units; see hb1_amplitude).

    Examples
    --------
    >>> r = hb1_force_response([0.0], 2.0, 0.1, 4.0e4, 0.0, 1.0)   # static: a = F0 / k
    >>> float(r.a[0, 0])
    2.5e-05
    """
    return hb1_amplitude(W, np.sqrt(k / m), c / (2 * m), b / m, F0 / m, warn=warn)


def hb1_base_response(W, m, c, k, b, A_base, warn=True) -> FrequencyResponse:
    """HB1 of the relative displacement z under base acceleration ``A_base cos(W t)``.

    ``m z'' + c z' + k z + b z^3 = -m A_base cos(W t)``; the amplitude equation is
    that of :func:`hb1_amplitude` with ``f = A_base`` (m/s^2).  The result carries the
    transmissibility ``T`` (see :func:`hb1_transmissibility`).

    Examples
    --------
    >>> r = hb1_base_response([2 * 3.14159], 1.0, 0.02, 39.478, 0.0, 9.80665)
    >>> round(float(r.T[0, 0]), 1)
    314.2
    """
    w_n, mu, alpha = np.sqrt(k / m), c / (2 * m), b / m
    r = hb1_amplitude(W, w_n, mu, alpha, A_base, warn=warn)
    r.T = hb1_transmissibility(r.a, r.W[:, None], w_n, mu, alpha, A_base)
    return r


def hb1_transmissibility(a, W, w_n, mu, alpha, A_base):
    """Absolute-acceleration transmissibility of an HB1 state under base excitation.

    The pipe's absolute acceleration is ``-(c z' + k z + b z^3) / m``; its fundamental
    for ``z = a cos(W t - gamma)`` has amplitude
    ``a sqrt((w_n^2 + 3/4 alpha a^2)^2 + (2 mu W)^2)``; T is that over ``A_base``.
    For alpha = 0 it equals :func:`linear_transmissibility`.

    Examples
    --------
    >>> round(float(hb1_transmissibility(1.0, 1.0, 1.0, 0.01, 0.0, 0.02)), 3)
    50.01
    """
    a = np.asarray(a, dtype=float)
    return a * np.sqrt((w_n**2 + 0.75 * alpha * a * a) ** 2 + (2 * mu * np.asarray(W, float)) ** 2) / A_base


def hb1_backbone(a, w_n, alpha):
    """HB1 backbone ``W = sqrt(w_n^2 + 3/4 alpha a^2)`` (rad/s); NaN where the bracket < 0.

    Examples
    --------
    >>> round(float(hb1_backbone(1.0, 1.0, 0.4)), 6)
    1.140175
    """
    a = np.asarray(a, dtype=float)
    s = w_n**2 + 0.75 * alpha * a * a
    return np.sqrt(np.where(s >= 0, s, np.nan))


def hb1_frequencies_of_amplitude(a, w_n, mu, alpha, f):
    """The two excitation frequencies (rad/s) at which amplitude ``a`` (m) is an HB1 state.

    The HB1 analogue of the paper's Eq. 35: with ``s = W^2``, ``q = w_n^2 + 3/4 alpha a^2``,
    ``s = q - 2 mu^2 -+ sqrt((q - 2 mu^2)^2 - q^2 + f^2 / a^2)``.  NaN where no
    positive s exists (above the peak, or beyond a softening barrier).

    Returns
    -------
    (W_low, W_high) : tuple of ndarray

    Examples
    --------
    >>> lo, hi = hb1_frequencies_of_amplitude(0.5, 1.0, 0.01, 0.0, 0.02)   # half the linear peak
    >>> round(float(lo), 4), round(float(hi), 4)
    (0.9824, 1.0171)
    """
    a = np.asarray(a, dtype=float)
    q = w_n**2 + 0.75 * alpha * a * a
    p = q - 2 * mu**2
    with np.errstate(divide="ignore", invalid="ignore"):
        rad = p * p - q * q + f**2 / (a * a)
        root = np.sqrt(np.where(rad >= 0, rad, np.nan))
        s_lo, s_hi = p - root, p + root
        W_lo = np.sqrt(np.where(s_lo >= 0, s_lo, np.nan))
        W_hi = np.sqrt(np.where(s_hi >= 0, s_hi, np.nan))
    return W_lo, W_hi


def hb1_fold_frequencies(w_n, mu, alpha, f):
    """Fold (jump) points of the HB1 response curve, where ``d(f^2)/d(a^2) = 0``.

    Eliminating W between the amplitude equation and the fold condition gives, with
    ``g = 3/4 alpha``, ``u = a^2``::

        16 mu^2 g^3 u^5 + 16 mu^2 g^2 w_n^2 u^4 - 4 g^2 f^2 u^3 + 8 mu^2 g f^2 u^2 + f^4 = 0

    and ``W^2 = w_n^2 + g u + f^2 / (2 g u^2)``.

    Returns
    -------
    (W, a) : tuple of ndarray
        Fold frequencies (rad/s, ascending) and amplitudes (m); empty below the
        onset of hysteresis or for alpha = 0.

    Examples
    --------
    >>> W, a = hb1_fold_frequencies(1.0, 0.01, 0.1, 0.02)
    >>> W.size
    2
    """
    if alpha == 0 or f == 0:
        return np.array([]), np.array([])
    g = 0.75 * alpha
    coeffs = [16 * mu**2 * g**3, 16 * mu**2 * g**2 * w_n**2, -4 * g**2 * f**2, 8 * mu**2 * g * f**2, 0.0, f**4]
    roots = np.roots(coeffs)
    u = roots[(np.abs(roots.imag) <= 1e-8 * np.abs(roots)) & (roots.real > 0)].real
    s = w_n**2 + g * u + f**2 / (2 * g * u**2)
    ok = s > 0
    W, a = np.sqrt(s[ok]), np.sqrt(u[ok])
    order = np.argsort(W)
    return W[order], a[order]


def linear_receptance(W, m, c, k):
    """Complex receptance ``X/F = 1 / (k - m W^2 + i c W)`` (m/N); x = Re(X e^{iWt}).

    Examples
    --------
    >>> abs(complex(linear_receptance(0.0, 1.0, 0.1, 4.0)))
    0.25
    """
    W = np.asarray(W, dtype=float)
    return 1.0 / (k - m * W**2 + 1j * c * W)


def linear_transmissibility(r, zeta):
    """Linear base-excitation transmissibility (absolute acceleration / base acceleration).

    ``T(r) = sqrt(1 + (2 zeta r)^2) / sqrt((1 - r^2)^2 + (2 zeta r)^2)``, r = W / w_n.

    Examples
    --------
    >>> round(float(linear_transmissibility(1.0, 0.02)), 4)
    25.02
    """
    r = np.asarray(r, dtype=float)
    return np.sqrt(1 + (2 * zeta * r) ** 2) / np.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2)
