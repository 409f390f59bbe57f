"""Paired samples: one clamp assembly measured at installation and again after a preload loss.

A spec with a ``[pairs]`` table (:class:`~classifier.generate.spec.PairSpec`) makes one row per pair. The
pair's random stream is the sample's (``sample_rng(seed, index)``); draw order:

1. one uniform for the installation torque (``[torque]``), seven standard normals for the assembly's
   scatter (``SCATTERED`` order): exactly the draws of the single-session sample with that seed and index,
   so session ``a`` is that sample's assembly (same torque, nut factor, k, c, b, F_c, m, clearance);
2. one uniform: unchanged (probability ``unchanged_share``) or not; one loss fraction (``[pairs.loss]``,
   always drawn); the torque now is ``tau_now = tau_install (1 - loss)`` (0 when unchanged) at the same
   nut factor, i.e. the remaining preload expressed as torque;
3. per session (a, then b): a standard normal for the sensor gain ``exp(gain_sigma z)`` and one for the
   stiffness factor ``exp(stiffness_sigma z)`` on k (temperature);
4. the sensor noise of session a's curves, then of session b's (one normal per grid point and curve).

Session b's assembly uses the same standard normals as a, at tau_now (the law's sigmas at tau_now).

Session drift (``damping_sigma``, ``cubic_sigma``, ``friction_sigma``; 0 unless a spec sets them): each
session's viscous damping c, cubic stiffness b and Coulomb friction F_c are multiplied by
``exp(sigma z)``, z standard normal, drawn from the pair's own drift stream (:func:`drift_factors`, not
the sample's, so a spec without drift makes the same pairs as before). Assumptions, stated: the three drift
independently of each other, of the session's temperature and of the preload loss, the same way for an
unchanged clamp (re-seating of the joint, lubricant and temperature between inspections); lognormal, so
b keeps its sign (a softening clamp stays softening).

Pair features (:data:`PAIR_FEATURES`, :func:`pair_features`): changes of resonance, peak, damping, the
nonlinearity indices and the two-level physical parameters between the sessions, and the frequency
response assurance criterion's gap ``1 - FRAC`` per level (blind to a gain, Heylen & Lammens 1996).

Example
-------
>>> from classifier.fmu import ClampPipe
>>> from classifier.generate.spec import load_spec
>>> with ClampPipe() as fmu:                                                     # doctest: +SKIP
...     row = simulate_pair(load_spec("datasets/specs/pairs.toml"), 0, fmu)
>>> row["torque_install"], row["torque_now"], row["pair_rel_f_res_lo_hz"]          # doctest: +SKIP
"""
from __future__ import annotations

import dataclasses
import math
from typing import Mapping, Sequence

import numpy as np
import pyarrow as pa

from ..severity import SEVERITY_THRESHOLDS_NM, severity_index
from ..curves import TransmissibilityCurve
from ..features import FEATURE_NAMES, compute_features
from .sampling import assembly_from_draws, sample_rng, severity_of
from .simulate import measure_session
from .spec import SCATTERED, Spec, SpecError

#: N m: a clamp is loosened when its torque now is below this (the tight class's lower edge)
LOOSENED_BELOW_NM = SEVERITY_THRESHOLDS_NM[1]

#: (feature, how the change is measured, unit): "rel" b/a - 1, "log" ln(b/a), "diff" b - a
_CHANGES: tuple[tuple[str, str, str], ...] = (
    ("f_res_lo_hz", "rel", "-"), ("f_res_hi_hz", "rel", "-"), ("f0_backbone_hz", "rel", "-"),
    ("bw_lo_hz", "rel", "-"), ("bw_hi_hz", "rel", "-"), ("amp_res_lo_um", "rel", "-"),
    ("amp_res_hi_um", "rel", "-"),
    ("T_peak_lo", "log", "-"), ("T_peak_hi", "log", "-"), ("zeta_peak_lo", "log", "-"),
    ("zeta_peak_hi", "log", "-"), ("zeta_bw_lo", "log", "-"), ("zeta_bw_hi", "log", "-"),
    ("df_res_rel", "diff", "-"), ("dT_peak_rel", "diff", "-"), ("dzeta_peak_rel", "diff", "-"),
    ("backbone_hz_per_g", "diff", "Hz/g"), ("backbone_alpha", "diff", "1e9/(m^2 s^2)"),
    ("friction_est", "diff", "m/s^2"), ("zeta_viscous_est", "diff", "-"), ("asym_lo", "diff", "-"),
    ("asym_hi", "diff", "-"), ("dbw_rel", "diff", "-"),
)
#: names of the pair features, in order, with units
PAIR_FEATURES: dict[str, str] = {f"pair_{kind}_{name}": unit for name, kind, unit in _CHANGES}
PAIR_FEATURES.update({"pair_log10_frac_gap_lo": "-", "pair_log10_frac_gap_hi": "-"})
PAIR_FEATURE_NAMES: list[str] = list(PAIR_FEATURES)

SESSIONS = ("a", "b")
#: per-session drawn quantities (SI): the assembly the FMU ran and the session's rig state
SESSION_COLUMNS = {"torque": "N m", "preload": "N", "unseated": "-", "clearance": "m", "m": "kg", "k": "N/m",
                   "c": "N s/m", "b": "N/m^3", "F_c": "N", "v_eps": "m/s", "gain": "-", "k_factor": "-"}
PAIR_LABELS = {"sample": "-", "status": "-", "message": "-", "torque_install": "N m", "torque_now": "N m",
               "preload_loss": "N m", "loss_fraction": "-", "unchanged": "-", "loosened": "-",
               "severity_install": "-", "severity_now": "-", "severity_rank_now": "-", "nut_factor": "-"}
_INTS = ("sample", "unchanged", "loosened", "severity_rank_now")
_STRINGS = ("status", "message", "severity_install", "severity_now")


def _change(a: float, b: float, kind: str) -> float:
    if not (math.isfinite(a) and math.isfinite(b)):
        return math.nan
    if kind == "diff":
        return b - a
    if a == 0 or (kind == "log" and (a <= 0 or b <= 0)):
        return math.nan
    return b / a - 1.0 if kind == "rel" else math.log(b / a)


def _by_level(curves: Sequence[TransmissibilityCurve]) -> dict[int, TransmissibilityCurve]:
    """One curve per level (key: level in mg), the up-sweep where there is one."""
    out: dict[int, TransmissibilityCurve] = {}
    for c in sorted(curves, key=lambda c: c.direction != "up"):
        out.setdefault(int(round(c.level_g * 1000)), c)
    return out


def frac(a: TransmissibilityCurve, b: TransmissibilityCurve) -> float:
    """Frequency response assurance criterion of two curves on a's frequencies inside both bands:
    (sum Ta Tb)^2 / (sum Ta^2 sum Tb^2), in [0, 1], 1 for proportional curves; NaN with < 5 common points."""
    fa, ta = np.asarray(a.frequency, float), np.asarray(a.transmissibility, float)
    fb, tb = np.asarray(b.frequency, float), np.asarray(b.transmissibility, float)
    ob = np.argsort(fb)
    fb, tb = fb[ob], tb[ob]
    okb = np.isfinite(tb)
    fb, tb = fb[okb], tb[okb]
    if len(fb) < 2:
        return math.nan
    sel = np.isfinite(ta) & (fa >= fb[0]) & (fa <= fb[-1])
    if sel.sum() < 5:
        return math.nan
    x, y = ta[sel], np.interp(fa[sel], fb, tb)
    return float(np.dot(x, y) ** 2 / (np.dot(x, x) * np.dot(y, y)))


def pair_features(a_features: Mapping[str, float], b_features: Mapping[str, float],
                  a_curves: Sequence[TransmissibilityCurve] = (),
                  b_curves: Sequence[TransmissibilityCurve] = ()) -> dict[str, float]:
    """The pair features (:data:`PAIR_FEATURES`) of a baseline session ``a`` and a current session ``b``.

    ``*_features`` are :func:`classifier.features.compute_features` dicts; the curves give the FRAC gaps
    (lowest and highest level both sessions measured; NaN without curves).

    >>> x = pair_features({"f_res_lo_hz": 135.0, "T_peak_lo": 20.0}, {"f_res_lo_hz": 132.3, "T_peak_lo": 20.0})
    >>> round(x["pair_rel_f_res_lo_hz"], 6), x["pair_log_T_peak_lo"]
    (-0.02, 0.0)
    """
    out = {f"pair_{kind}_{name}": _change(float(a_features.get(name, math.nan)),
                                           float(b_features.get(name, math.nan)), kind)
           for name, kind, _ in _CHANGES}
    la, lb = _by_level(a_curves), _by_level(b_curves)
    common = sorted(set(la) & set(lb))
    for tag, pick in (("lo", 0), ("hi", -1)):
        value = math.nan
        if common and (tag == "lo" or len(common) >= 2):
            r = frac(la[common[pick]], lb[common[pick]])
            value = math.log10(max(1.0 - r, 1e-12)) if math.isfinite(r) else math.nan
        out[f"pair_log10_frac_gap_{tag}"] = value
    return out


def pair_schema(spec: Spec) -> pa.Schema:
    """The columns of a paired dataset made from ``spec`` (fixed before any pair runs)."""
    fields = []
    for name, unit in PAIR_LABELS.items():
        kind = pa.int64() if name in _INTS else pa.string() if name in _STRINGS else pa.float64()
        fields.append(pa.field(name, kind, metadata={"unit": unit}))
    names = FEATURE_NAMES
    for s in SESSIONS:
        for name, unit in SESSION_COLUMNS.items():
            fields.append(pa.field(f"{s}_{name}", pa.float64(), metadata={"unit": unit, "session": s}))
        for key in spec.curve_keys():
            fields += [pa.field(f"{s}_T_{key}", pa.list_(pa.float64()),
                                metadata={"unit": "-", "grid": "clamp.frequency_grid_hz", "session": s}),
                       pa.field(f"{s}_f_res_{key}", pa.float64(), metadata={"unit": "Hz", "session": s}),
                       pa.field(f"{s}_T_peak_{key}", pa.float64(), metadata={"unit": "-", "session": s}),
                       pa.field(f"{s}_status_{key}", pa.string(), metadata={"unit": "-", "session": s})]
        for prefix, note in (("feat_", "measured"), ("clean_feat_", "no gain, no noise (ceiling only)")):
            for name in names:
                fields.append(pa.field(f"{s}_{prefix}{name}", pa.float64(),
                                       metadata={"unit": "see classifier.features", "session": s, "noise": note}))
    for prefix, note in (("", "measured"), ("clean_", "no gain, no noise (ceiling only)")):
        for name, unit in PAIR_FEATURES.items():
            fields.append(pa.field(f"{prefix}{name}", pa.float64(), metadata={"unit": unit, "noise": note}))
    return pa.schema(fields)


def draw_pair(spec: Spec, index: int):
    """The two sessions' assemblies and rig states of pair ``index``, and the stream (positioned for the
    sensor noise). Returns ``(labels, (assembly_a, gain_a), (assembly_b, gain_b), rng)``."""
    if spec.pairs is None:
        raise SpecError(f"{spec.path}: no [pairs] table: not a paired spec")
    ps = spec.pairs
    rng = sample_rng(spec.seed, index)
    tau_install = spec.torque.sample(rng)
    z = dict(zip(SCATTERED, rng.standard_normal(len(SCATTERED))))
    unchanged = bool(rng.random() < ps.unchanged_share)
    loss = ps.loss.sample(rng)
    loss = 0.0 if unchanged else float(loss)
    tau_now = tau_install * (1.0 - loss)
    rig = rng.standard_normal(4)  # gain a, stiffness a, gain b, stiffness b
    gains = np.exp(ps.gain_sigma * rig[[0, 2]])
    k_factors = np.exp(ps.stiffness_sigma * rig[[1, 3]])
    a = assembly_from_draws(spec, index, tau_install, z, k_factor=float(k_factors[0]))
    b = assembly_from_draws(spec, index, tau_now, z, nut_factor=a.nut_factor, k_factor=float(k_factors[1]))
    drift = drift_factors(spec, index)
    a, b = _drifted(a, drift[0]), _drifted(b, drift[1])
    labels = {"torque_install": float(tau_install), "torque_now": float(tau_now),
              "preload_loss": float(tau_install - tau_now), "loss_fraction": loss, "unchanged": int(unchanged),
              "loosened": int(tau_now < LOOSENED_BELOW_NM), "severity_install": severity_of(tau_install),
              "severity_now": severity_of(tau_now), "severity_rank_now": int(severity_index(tau_now)),
              "nut_factor": a.nut_factor}
    return labels, (a, float(gains[0]), float(k_factors[0])), (b, float(gains[1]), float(k_factors[1])), rng


def drift_factors(spec: Spec, index: int) -> np.ndarray:
    """(2, 3) per session (a, b) the factors on c, b and F_c (:class:`~classifier.generate.spec.PairSpec`'s
    drift sigmas), from the pair's own stream ``default_rng([seed, index, 2])`` (independent of the sample's)."""
    ps = spec.pairs
    sig = np.array([ps.damping_sigma, ps.cubic_sigma, ps.friction_sigma])
    z = np.random.default_rng([int(spec.seed), int(index), 2]).standard_normal((2, 3))
    return np.exp(sig[None, :] * z)


def _drifted(assembly, factors):
    """The assembly with its c, b and F_c multiplied by ``factors`` (unchanged for factors of 1)."""
    if np.all(factors == 1.0):
        return assembly
    return dataclasses.replace(assembly, c=assembly.c * float(factors[0]), b=assembly.b * float(factors[1]),
                               F_c=assembly.F_c * float(factors[2]))


def simulate_pair(spec: Spec, index: int, fmu) -> dict:
    """The row of pair ``index`` (columns: :func:`pair_schema`, datasets/specs/README.md). Never raises:
    a failed or escaped session gives that status with the reason in ``message``."""
    row: dict = {"sample": index, "status": "ok", "message": ""}
    try:
        labels, *sessions, rng = draw_pair(spec, index)
    except Exception as exc:  # noqa: BLE001 - recorded, never crashes the run
        row.update(status="failed", message=f"drawing the pair: {type(exc).__name__}: {exc}")
        return row
    row.update(labels)
    feats, clean_feats, measured, clean_curves, problems = {}, {}, {}, {}, []
    for s, (assembly, gain, k_factor) in zip(SESSIONS, sessions):
        d = assembly.as_dict()
        row.update({f"{s}_{n}": d[n] for n in SESSION_COLUMNS if n in d})
        row[f"{s}_gain"], row[f"{s}_k_factor"] = gain, k_factor
        part, curves, clean, probs = measure_session(spec, assembly, rng, fmu, gain=gain, prefix=f"{s}_")
        row.update(part)
        problems += probs
        measured[s], clean_curves[s] = curves, clean
    if problems:
        row["status"] = "escape" if any(st == "escape" for st, _ in problems) else "failed"
        row["message"] = "; ".join(m for _, m in problems)
        return row
    try:
        for s in SESSIONS:
            feats[s] = compute_features(measured[s])
            clean_feats[s] = compute_features(clean_curves[s])
            row.update({f"{s}_feat_{k}": float(v) for k, v in feats[s].items()})
            row.update({f"{s}_clean_feat_{k}": float(v) for k, v in clean_feats[s].items()})
        row.update(pair_features(feats["a"], feats["b"], measured["a"], measured["b"]))
        row.update({f"clean_{k}": v for k, v in pair_features(clean_feats["a"], clean_feats["b"],
                                                              clean_curves["a"], clean_curves["b"]).items()})
    except Exception as exc:  # noqa: BLE001
        row.update(status="failed", message=f"features: {type(exc).__name__}: {exc}")
    return row
