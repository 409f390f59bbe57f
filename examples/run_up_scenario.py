"""The run-up scenario: an engine order crosses the clamp resonance, at 10, 5 and 1 N m.

    python examples/run_up_scenario.py [--out docs/cosim] [--no-reference]

The shaft runs up from 50 to 150 Hz at 10 Hz/s; its 2x order crosses the clamp's resonance
(about 135 Hz) at 67.5 Hz shaft speed and its 1x order at 135 Hz. For each torque the fmpy
master co-simulates the two FMUs at the default step; the monolithic scipy reference runs
beside it for the agreement and the time saved (against the tight reference and against scipy
at the loosest rtol as accurate as the co-simulation). Writes the pictures, convergence
included, the rollback master's table and summary.json to --out.
"""
import argparse
import json
from pathlib import Path

import numpy as np

from classifier.cosim import figures
from classifier.cosim.studies import CONTAINER_STEP, convergence_study, rollback_study, run_up_study
from classifier.fmu import casing_fmu_path, fmu_path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/cosim", help="folder for pictures and summary.json")
    ap.add_argument("--no-reference", action="store_true", help="skip the scipy reference (much faster)")
    args = ap.parse_args()
    out = Path(args.out)
    clamp, casing = fmu_path(3), casing_fmu_path(3)

    study = run_up_study(clamp, casing, reference=not args.no_reference)
    figures.run_up_response(study, out / "run_up_response.png")
    figures.run_up_transmissibility(study, out / "run_up_transmissibility.png")
    summary = {"run_up": {}}
    for tq, e in study.items():
        row = {"wall_cosim_s": round(e["wall_cosim"], 2), "steps": e["cosim"].steps}
        for k in (1, 2):
            f, T, _ = e["orders"][k]
            row[f"peak_T_{k}x"] = round(float(T.max()), 3)
            row[f"peak_f_{k}x_Hz"] = round(float(f[np.argmax(T)]), 2)
        if "reference" in e:
            row["wall_reference_s"] = round(e["wall_reference"], 2)
            row["time_saved_x"] = round(e["wall_reference"] / e["wall_cosim"], 1)
            eq = e["equal_accuracy"]
            row["reference_equal_accuracy"] = {"rtol": eq["rtol"], "error_x": float(f"{eq['error']:.3g}"),
                                               "wall_s": round(eq["wall"], 2)}
            row["time_saved_equal_accuracy_x"] = round(eq["wall"] / e["wall_cosim"], 1)
            row["error_x"] = float(f"{e['error']['x']:.3g}")
            row["error_a_abs"] = float(f"{e['error']['a_abs']:.3g}")
        summary["run_up"][f"{tq:g} N m"] = row
        print(f"{tq:g} N m: {row}")

    conv = convergence_study(fmu_path(2), casing_fmu_path(2), container_dir="out/cosim/containers",
                             container_steps=[4e-5, 2e-5, CONTAINER_STEP, 5e-6])
    figures.convergence(conv, out / "convergence.png")
    summary["convergence"] = {k: conv[k] for k in ("steps", "errors", "order", "container", "output")}
    summary["rollback"] = rollback_study(fmu_path(3), casing_fmu_path(3))
    for row in summary["rollback"]:
        print(f"rollback rtol {row['rtol']}: {row}")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"orders: {conv['order']}, container {conv['container']['order']:.2f}; pictures in {out}")


if __name__ == "__main__":
    main()
