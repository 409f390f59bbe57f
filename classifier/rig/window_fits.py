"""Least-squares fit of the fundamental of both channels over short, overlapping windows.

For window ``j`` (``L`` samples, centre ``t_j``, local time ``tau``):

1. the tracked drive phase is fitted by a quadratic, ``Phi(tau) = a0 + a1 tau + a2 tau^2``; the drive
   frequency at the centre is ``a1 / 2 pi`` (Hz), its rate ``a2 / pi`` (Hz/s), and the RMS residual says
   whether the window is a clean sine (a frequency step inside it, or noise, makes it large);
2. each channel is fitted by ``p cos Phi + q sin Phi + d`` (sine + cosine at the tracked frequency and a DC
   term); the amplitude of the fundamental is ``hypot(p, q)``: DC offsets go into ``d``, harmonics are nearly
   orthogonal to the basis over several periods and do not bias it, and noise averages out.

Both fits are weighted by a Hann taper over the window, which leaves a pure sine exact but cuts the leakage
of harmonics and of the sweep's amplitude change by orders of magnitude against a flat window (at 50 %
overlap the tapers sum to a constant). Missing samples get weight 0 in both fits. Everything is vectorised over windows (batched 3 x 3 solves) and
processed in chunks to bound memory.

Example
-------
>>> import numpy as np
>>> fs = 10000.0; t = np.arange(40000) / fs
>>> phase = 2 * np.pi * (130 * t + 0.5 * t ** 2)                                # 130 -> 134 Hz
>>> base = np.sin(phase) + 0.2; resp = 5 * np.sin(phase - 1.0) + 0.4 * np.sin(3 * phase)
>>> w = window_fits(phase, base, resp, fs, window=600, hop=300)
>>> np.allclose(w["response_amplitude"] / w["base_amplitude"], 5, rtol=1e-5), np.allclose(w["lag"], -1.0, atol=1e-5)
(True, True)
>>> bool(np.allclose(w["frequency"], 130 + w["time"], atol=1e-6))
True
"""
from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

CHUNK = 512  # windows per vectorised batch


def _solve3(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Batched solve of symmetric 3 x 3 systems; singular windows give NaN."""
    out = np.full(b.shape, np.nan)
    ok = np.abs(np.linalg.det(A)) > 0
    if ok.any():
        out[ok] = np.linalg.solve(A[ok], b[ok][..., None])[..., 0]
    return out


def _normal(basis: list[np.ndarray], w: np.ndarray, y: np.ndarray | None = None):
    k = len(basis)
    A = np.empty(w.shape[:1] + (k, k))
    wb = [w * b for b in basis]
    for i in range(k):
        for j in range(i, k):
            A[:, i, j] = A[:, j, i] = np.einsum("ij,ij->i", wb[i], basis[j]) if basis[j].ndim == 2 \
                else wb[i] @ basis[j]
    if y is None:
        return A, wb
    return A, np.stack([np.einsum("ij,ij->i", v, y) for v in wb], axis=1)


def window_fits(phase: np.ndarray, base: np.ndarray, response: np.ndarray, fs: float, window: int, hop: int,
                t0: float = 0.0) -> dict[str, np.ndarray]:
    """Fit every window of ``window`` samples, starting every ``hop`` samples.

    Parameters
    ----------
    phase : tracked drive phase (rad), finite everywhere.
    base, response : accelerations (any one unit; NaN = missing).
    fs : sample rate (Hz); t0 : time of sample 0 (s).

    Returns
    -------
    dict of arrays over windows: ``time`` (s, centre), ``frequency`` (Hz), ``rate`` (Hz/s),
    ``phase_rms`` (rad), ``valid`` (fraction of samples present), ``base_amplitude``,
    ``response_amplitude`` (unit of the input), ``base_dc``, ``response_dc``, ``lag`` (rad, phase of the
    response's fundamental relative to the base's, in (-pi, pi]), ``base_phase`` (rad, unwrapped phase of the
    base's fundamental at the window centre; see :func:`refine_frequency`).
    """
    n = phase.size
    if n < window:
        return {k: np.empty(0) for k in ("time", "frequency", "rate", "phase_rms", "valid", "base_amplitude",
                                         "response_amplitude", "base_dc", "response_dc", "lag", "base_phase")}
    present = ~(np.isnan(base) | np.isnan(response))
    weight_all = present.astype(float)
    b_all = np.where(present, base, 0.0)
    r_all = np.where(present, response, 0.0)
    tau = (np.arange(window) - 0.5 * (window - 1)) / fs
    tau2 = tau * tau
    ones = np.ones(window)
    taper = np.sin(np.pi * (np.arange(window) + 0.5) / window) ** 2      # Hann, no zero end points
    P = sliding_window_view(phase, window)[::hop]
    W = sliding_window_view(weight_all, window)[::hop]
    B = sliding_window_view(b_all, window)[::hop]
    R = sliding_window_view(r_all, window)[::hop]
    nw = P.shape[0]
    out = {k: np.empty(nw) for k in ("frequency", "rate", "phase_rms", "valid", "base_amplitude",
                                     "response_amplitude", "base_dc", "response_dc", "lag", "base_phase")}
    out["time"] = t0 + (np.arange(nw) * hop + 0.5 * (window - 1)) / fs
    mid = window // 2
    for s in range(0, nw, CHUNK):
        sl = slice(s, min(nw, s + CHUNK))
        out["valid"][sl] = W[sl].mean(axis=1)
        w = W[sl] * taper
        sw = w.sum(axis=1)
        # 1. quadratic fit of the phase, relative to its centre value
        p = P[sl] - P[sl, mid:mid + 1]
        A, wb = _normal([ones, tau, tau2], w)
        rhs = np.stack([np.einsum("ij,ij->i", v, p) for v in wb], axis=1)
        a = _solve3(A, rhs)
        model = a[:, :1] + a[:, 1:2] * tau + a[:, 2:3] * tau2
        res = (p - model) * np.sqrt(w)
        out["phase_rms"][sl] = np.sqrt(np.einsum("ij,ij->i", res, res) / np.maximum(sw, 1))
        out["frequency"][sl] = a[:, 1] / (2 * np.pi)
        out["rate"][sl] = a[:, 2] / np.pi
        # 2. fundamental of both channels at the fitted phase
        c = np.cos(model)
        sn = np.sin(model)
        A, wb = _normal([c, sn, np.broadcast_to(ones, c.shape)], w)
        coef = {}
        for name, Y in (("base", B[sl]), ("response", R[sl])):
            rhs = np.stack([np.einsum("ij,ij->i", v, Y) for v in wb], axis=1)
            x = _solve3(A, rhs)
            coef[name] = x[:, 0] - 1j * x[:, 1]        # y = Re[(p - i q) exp(i Phi)]
            out[f"{name}_amplitude"][sl] = np.abs(coef[name])
            out[f"{name}_dc"][sl] = x[:, 2]
        out["lag"][sl] = np.angle(coef["response"] / coef["base"])
        # the basis is relative to P[mid]: the base's phase at the centre is a0 + arg(B) (mod 2 pi), unwrapped
        # next to the tracked value P[mid] + a0
        out["base_phase"][sl] = P[sl, mid] + a[:, 0] + np.angle(coef["base"] * np.exp(-1j * P[sl, mid]))
    return out


def refine_frequency(w: dict[str, np.ndarray], hop: int, fs: float, usable: np.ndarray) -> np.ndarray:
    """Drive frequency (Hz) per window from the fitted phase of the base's fundamental at the window centres.

    ``base_phase`` is the phase of the base signal itself at each centre (tracked phase plus the least-squares
    correction), so its central difference over two hops is the mean frequency between the neighbours' centres:
    exact for a linear sweep and free of the tracking's edge errors. Windows without two usable neighbours keep
    the quadratic-fit value ``w["frequency"]``.
    """
    f = w["frequency"].copy()
    th = w["base_phase"]
    if th.size < 3:
        return f
    track = 2 * np.pi * f * hop / fs                              # expected advance per hop (rad)
    step = np.diff(th)
    step = step + 2 * np.pi * np.round((0.5 * (track[1:] + track[:-1]) - step) / (2 * np.pi))
    both = usable[:-2] & usable[1:-1] & usable[2:]
    inner = np.flatnonzero(both) + 1
    f[inner] = (step[inner - 1] + step[inner]) / (2 * np.pi * 2 * hop / fs)
    return f
