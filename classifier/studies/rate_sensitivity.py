"""How much the curve features, and a model's answers, move with the sweep rate and direction.

``python -m classifier.studies.rate_sensitivity [--assemblies N] [--model MODEL]`` draws N assemblies of the
default spec (``datasets/specs/default.toml``), runs each through the FMU at 1 and 2 g on the spec's band at
several sweep rates (Hz/s), up and down, puts every curve on the spec's grid with one fixed draw of the
spec's sensor noise (so that a difference between two rates is the rate's alone), and reports per rate
(and per direction, and per base level off the nominal one by a few per cent):

- the median and 90th percentile over assemblies of the change of the main features (resonance per level,
  Hz; peak transmissibility per level, relative; the resonance shift and the peak change between levels)
  against the same assembly at the trained rate, up-sweep;
- the same change caused by sensor noise alone (a second noise draw at the trained rate): the floor;
- with a model: the share of assemblies whose most probable class changes, and the median |torque change|.

These numbers set the tolerances of :mod:`classifier.model.protocol_domain`.

Example
-------
>>> table = rate_sensitivity(n_assemblies=4, rates=(1.0, 2.0))                 # doctest: +SKIP
>>> sorted(table[0])[:3]                                                        # doctest: +SKIP
['T_peak_hi', 'T_peak_lo', 'dT_peak']
"""
from __future__ import annotations

import argparse
from dataclasses import replace

import numpy as np
import pandas as pd

from ..curves import TransmissibilityCurve
from ..features import compute_features
from ..fmu import ClampPipe
from ..fmu.rig_protocol import run_sweep
from ..generate.sampling import draw_assembly
from ..generate.spec import load_spec
from ..resources import data_file, installed_model
from ..model.persistence import load_model

MAIN = ("f_res_lo_hz", "f_res_hi_hz", "T_peak_lo", "T_peak_hi", "df_res_hz", "dT_peak")
RELATIVE = ("T_peak_lo", "T_peak_hi")        # reported as relative changes; the others in their own unit
DEFAULT_SPEC = data_file("specs/default.toml")


def _curves(fmu, spec, assembly, rate, direction, noise, level_scale=1.0):
    """The stored curves (both levels) of one assembly at one rate and direction, like the generator's; the
    base is driven at ``level_scale`` times each level while the curve keeps the nominal level's label."""
    p = spec.protocol
    proto = replace(p, rate_hz_per_s=rate)
    out = []
    for j, level in enumerate(spec.excitation.levels_g):
        curve, status, _ = run_sweep(fmu, assembly.fmu_parameters(), level * level_scale, direction, proto)
        if curve is None:
            return None
        T = curve.on_grid(spec.grid) * (1.0 + spec.noise_rel * noise[j])
        order = slice(None) if direction == "up" else slice(None, None, -1)
        out.append(TransmissibilityCurve(spec.grid[order], T[order], level, direction, "fmu",
                                         {"g_n": spec.excitation.g_n}))
    return out


def rate_sensitivity(n_assemblies: int = 60, rates=(0.5, 0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.5, 2.0, 4.0),
                     spec_path=DEFAULT_SPEC, model_path=None, seed: int = 1,
                     level_scales=(0.95, 0.98, 1.02, 1.05)) -> list[dict]:
    """Rows, one per (rate, direction) and one for noise alone: see the module docstring.

    Each row: ``rate`` (Hz/s), ``direction``, ``n`` (assemblies), per main feature ``<name>`` = (median,
    90th percentile) of the absolute change, and with a model ``class_flips`` (share) and
    ``torque_change_nm`` (median |change|).
    """

    spec = load_spec(spec_path)
    model = None
    if model_path is not None:
        model = load_model(model_path)
    trained = spec.protocol.rate_hz_per_s
    rng = np.random.default_rng(seed)
    cases = ([("noise", trained, "up", 1.0)] + [(f"{r:g} Hz/s", r, "up", 1.0) for r in rates]
             + [("down", trained, "down", 1.0)] + [(f"level x{s:g}", trained, "up", s) for s in level_scales])
    feats = {name: [] for name, _, _, _ in cases}
    ref = []
    with ClampPipe(2) as fmu:
        i = 0
        while len(ref) < n_assemblies and i < 5 * n_assemblies:
            assembly, _ = draw_assembly(spec, i)
            i += 1
            noise = rng.standard_normal((len(spec.excitation.levels_g), len(spec.grid)))
            base = _curves(fmu, spec, assembly, trained, "up", noise)
            if base is None:
                continue
            row = {}
            for name, r, d, scale in cases:
                nz = rng.standard_normal(noise.shape) if name == "noise" else noise
                c = _curves(fmu, spec, assembly, r, d, nz, scale)
                if c is None:
                    break
                row[name] = compute_features(c)
            else:
                ref.append(compute_features(base))
                for name in row:
                    feats[name].append(row[name])
    ref_frame = pd.DataFrame(ref)
    ref_pred = model.predict_frame(ref_frame) if model is not None else None
    rows = []
    for name, r, d, scale in cases:
        frame = pd.DataFrame(feats[name])
        out = {"case": name, "rate": r, "direction": d, "level_scale": scale, "n": len(frame)}
        for f in MAIN:
            delta = frame[f].to_numpy() - ref_frame[f].to_numpy()
            if f in RELATIVE:
                delta = delta / ref_frame[f].to_numpy()
            a = np.abs(delta[np.isfinite(delta)])
            out[f] = (float(np.median(a)), float(np.percentile(a, 90))) if a.size else (np.nan, np.nan)
        if model is not None:
            pred = model.predict_frame(frame)
            out["class_flips"] = float(np.mean(pred["best_guess"].to_numpy() != ref_pred["best_guess"].to_numpy()))
            out["torque_change_nm"] = float(np.nanmedian(np.abs(pred["torque_nm"].to_numpy()
                                                               - ref_pred["torque_nm"].to_numpy())))
        rows.append(out)
    return rows


def format_table(rows: list[dict]) -> str:
    """The rows as a text table (median / 90th percentile of each |change|)."""
    head = ["case", "n"] + [f + (" (rel)" if f in RELATIVE else "") for f in MAIN]
    if "class_flips" in rows[0]:
        head += ["class flips", "|dtorque| N m"]
    lines = [" | ".join(head)]
    for r in rows:
        cells = [r["case"], str(r["n"])]
        for f in MAIN:
            m, p = r[f]
            cells.append(f"{m:.3g} / {p:.3g}")
        if "class_flips" in r:
            cells += [f"{r['class_flips']:.3f}", f"{r['torque_change_nm']:.3g}"]
        lines.append(" | ".join(cells))
    return "\n".join(lines)


def main(argv=None) -> int:  # pragma: no cover - a measurement, run by hand
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--assemblies", type=int, default=60)
    ap.add_argument("--model", default=None, help="model file (default: the shipped one)")
    ap.add_argument("--spec", default=str(DEFAULT_SPEC))
    a = ap.parse_args(argv)
    if a.model is None:
        a.model = str(installed_model())
    print(format_table(rate_sensitivity(a.assemblies, spec_path=a.spec, model_path=a.model)))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
