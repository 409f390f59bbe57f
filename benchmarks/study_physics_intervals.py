"""The physics torque on 24 FMU-made assemblies drawn with the default spec's scatter (the protocol of
tests/identify/test_torque.py: 110-150 Hz up-sweeps at 1 Hz/s, 1 g and 2 g, 0.5 % noise), written as JSON:
per assembly the drawn torque, the posterior median and 90 % interval, the misfit p-value, the identified
parameters with their standard errors, the FMU stage's message and the seconds (wall, CPU).

Run it on two versions of the code and compare the files (issue 25: the intervals before and after the
faster identification): ``python benchmarks/study_physics_intervals.py out/after.json [--compare out/before.json]``.
The curves are made once and cached beside the output (``*.curves.pkl``) so both runs see the same data.
"""
from __future__ import annotations

import argparse
import json
import pickle
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def curves(cache: Path):
    sys.path.insert(0, str(ROOT))
    from classifier.generate.sampling import draw_assembly
    from classifier.generate.spec import load_spec
    from tests.identify.test_torque import N_ASSEMBLIES, _fmu_curves

    if cache.is_file():
        return pickle.loads(cache.read_bytes())
    spec = load_spec("default")
    data = []
    for i in range(N_ASSEMBLIES):
        a, _ = draw_assembly(spec, 5000 + i)
        data.append((a.torque, _fmu_curves(a.fmu_parameters(), i)))
    cache.write_bytes(pickle.dumps(data))
    return data


def run(data) -> list[dict]:
    from classifier.identify.torque import physics_torque
    from classifier.physics.torque_posterior import TorquePosterior

    tp, out = TorquePosterior(), []
    for tau, cs in data:
        t, c = time.perf_counter(), time.process_time()
        r = physics_torque(cs, posterior=tp, law_curves=False)
        out.append({"torque": tau, "median": r.torque, "interval": list(r.interval), "p": r.law_misfit["p_value"],
                    "flag": r.law_misfit["flag"], "theta": {n: r.parameters[n] for n in ("f_n", "zeta", "alpha", "F_c")},
                    "fmu_msg": r.identification.fmu.message, "wall": time.perf_counter() - t,
                    "cpu": time.process_time() - c})
        print(f"{tau:6.2f} N m: {r.torque:5.2f} ({r.interval[0]:5.2f}-{r.interval[1]:5.2f}), p = "
              f"{r.law_misfit['p_value']:.3f}, {out[-1]['cpu']:.2f} s CPU", flush=True)
    return out


def compare(before: list[dict], after: list[dict]) -> None:
    d = np.array([[x["interval"][0] - y["interval"][0], x["interval"][1] - y["interval"][1],
                   x["median"] - y["median"], x["p"] - y["p"]] for x, y in zip(before, after)])
    lo, hi, med, p = np.abs(d).max(axis=0)
    cover = [sum(v["interval"][0] <= v["torque"] <= v["interval"][1] for v in r) for r in (before, after)]
    print(f"largest change: interval ends {lo:.4f} / {hi:.4f} N m, median {med:.4f} N m, p-value {p:.4f}; "
          f"intervals holding the drawn torque {cover[0]} -> {cover[1]} of {len(after)}")
    for n in ("f_n", "zeta", "alpha", "F_c"):
        z = [abs(x["theta"][n]["value"] - y["theta"][n]["value"]) / y["theta"][n]["sigma"] for x, y in zip(before, after)]
        print(f"  {n}: largest shift {max(z):.2f} standard errors")
    print(f"median CPU per physics torque: {np.median([x.get('cpu', np.nan) for x in before]):.2f} -> "
          f"{np.median([y['cpu'] for y in after]):.2f} s")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out", type=Path, help="JSON file to write")
    p.add_argument("--compare", type=Path, help="an earlier run's JSON to compare with")
    a = p.parse_args(argv)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    cache = (a.compare or a.out).with_suffix(".curves.pkl")
    result = run(curves(cache))
    a.out.write_text(json.dumps(result, indent=1))
    if a.compare:
        compare(json.loads(a.compare.read_text()), result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
