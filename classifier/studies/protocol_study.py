"""The protocol study (issue 17): which rig protocol carries the most information per minute of rig time.

For each candidate protocol (:data:`~classifier.studies.protocol_study_specs.CANDIDATES`) the study generates a
single-session and a paired training and test set (cached, resumable, seeded:
:mod:`.protocol_study_data`), trains the single-session and the baseline model on them and reports their
held-out figures beside the ceilings (:mod:`.protocol_study_eval`), with bootstrap intervals and paired
differences on the same clamps (:mod:`.protocol_study_stats`), against the rig minutes of one session
(:func:`~classifier.studies.protocol_study_specs.rig_minutes`). :mod:`.protocol_study_report` writes
``docs/protocol-study.md`` and picks the recommended protocol.

One command::

    python -m classifier.studies.protocol_study --out docs/protocol-study.md

(about 25-30 minutes on two cores the first time; a second run reuses the data and takes a few minutes).
``--candidates``, ``--sizes``, ``--root``, ``--workers``, ``--n-boot`` change the defaults, ``--json``
writes the figures.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Callable, Sequence

from . import protocol_study_cache as evaluation_cache
from .protocol_study_cache import cache_key
from .protocol_study_data import ROOT, Sizes, ensure_data
from .protocol_study_eval import evaluate_pairs, evaluate_single
from .protocol_study_report import recommend, write_markdown
from .protocol_study_specs import CANDIDATES, DEFAULT_CANDIDATES, Candidate, SEEDS, SETTLING_S, rig_minutes
from .protocol_study_stats import N_BOOT, bootstrap, paired_difference

#: assemblies per file of the default study (single train/test, pairs train/test)
DEFAULT_SIZES = Sizes(400, 400, 400, 400)


def _study_one(c: Candidate, sizes: Sizes, root, workers: int, n_boot: int, log) -> tuple[dict, dict]:
    name = c.name
    t0 = time.perf_counter()
    paths = ensure_data(c, sizes, root, workers=workers, log=log)
    key = cache_key(paths, n_boot)
    cached = evaluation_cache.load(Path(root) / name, key)
    if cached is not None:
        log(f"{name}: figures from the cache")
        figures, rows = cached
        # the description and the rig time are the candidate's own (not part of the cached evaluation)
        figures.update(protocol=c.describe(), why=c.why, rig_minutes=rig_minutes(c))
        return figures, rows
    t1 = time.perf_counter()
    single, srows = evaluate_single(paths["train"], paths["test"])
    pairs, prows = evaluate_pairs(paths["pairs_train"], paths["pairs_test"])
    res = {"protocol": c.describe(), "why": c.why, "rig_minutes": rig_minutes(c), "single": single,
           "pairs": pairs, "single_ci": bootstrap(srows, n_boot), "pairs_ci": bootstrap(prows["measured"], n_boot),
           "seconds": {"data": round(t1 - t0, 1), "models": round(time.perf_counter() - t1, 1)}}
    log(f"{name}: {res['rig_minutes']:.2f} min; single BA {single['balanced_accuracy']['model']:.3f}, "
        f"loosened BA {single['loosened_balanced_accuracy']['model']:.3f}; baseline loosened BA "
        f"{pairs['measured']['loosened_balanced_accuracy']:.3f}, loss MAE {pairs['measured']['loss_mae_nm']:.2f} N m, "
        f"false alarms {pairs['measured']['false_alarm_rate']:.3f} ({res['seconds']})")
    rows = {"single": srows, "pairs": prows["measured"]}
    evaluation_cache.save(Path(root) / name, key, res, rows)
    return json.loads(json.dumps(res, default=float)), rows


def run_study(candidates: Sequence[str | Candidate] = DEFAULT_CANDIDATES, sizes: Sizes = DEFAULT_SIZES, root=ROOT,
              workers: int = 2, n_boot: int = N_BOOT, log: Callable[[str], None] | None = None) -> dict:
    """Run the study over ``candidates`` (names of CANDIDATES or Candidate values; the first is the
    reference of the paired differences).

    Returns {"settings", "candidates": {name: figures}, "differences": {name: vs the reference},
    "recommendation"} (JSON-able)."""
    log = log or (lambda s: None)
    unknown = [n for n in candidates if isinstance(n, str) and n not in CANDIDATES]
    if unknown:
        raise ValueError(f"unknown candidate(s) {', '.join(unknown)}; known: {', '.join(CANDIDATES)}")
    cands = [CANDIDATES[n] if isinstance(n, str) else n for n in candidates]
    names = [c.name for c in cands]
    if len(set(names)) != len(names) or len(names) < 2:
        raise ValueError(f"the study compares at least two candidates with different names, got {names}")
    results, rows = {}, {}
    for c in cands:
        results[c.name], rows[c.name] = _study_one(c, sizes, root, workers, n_boot, log)
    ref = names[0]
    diffs = {n: {mode: paired_difference(rows[ref][mode], rows[n][mode], n_boot) for mode in ("single", "pairs")}
             for n in names[1:]}
    study = {"settings": {"sizes": sizes.__dict__, "seeds": SEEDS, "settling_s": SETTLING_S, "n_boot": n_boot,
                          "reference": ref, "root": str(root)},
             "candidates": results, "differences": diffs}
    study["recommendation"] = recommend(study, rows, n_boot)
    return study


def main(argv=None) -> int:
    """``python -m classifier.studies.protocol_study --out docs/protocol-study.md``."""
    ap = argparse.ArgumentParser(prog="python -m classifier.studies.protocol_study", description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="docs/protocol-study.md", help="the Markdown report (default: %(default)s)")
    ap.add_argument("--json", default=None, help="also write the figures as JSON")
    ap.add_argument("--candidates", nargs="+", default=list(DEFAULT_CANDIDATES), choices=list(CANDIDATES),
                    help="candidate protocols, the reference first (default: %(default)s)")
    ap.add_argument("--sizes", nargs=4, type=int, default=list(DEFAULT_SIZES.__dict__.values()),
                    metavar=("TRAIN", "TEST", "PAIRS_TRAIN", "PAIRS_TEST"), help="assemblies per file")
    ap.add_argument("--root", default=str(ROOT), help="data cache (default: %(default)s)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--n-boot", type=int, default=N_BOOT, help="bootstrap resamples (default: %(default)s)")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    try:
        study = run_study(args.candidates, Sizes(*args.sizes), Path(args.root), args.workers, args.n_boot,
                          log=lambda s: print(s, flush=True))
    except ValueError as exc:
        print(f"protocol study: {exc}", file=sys.stderr)
        return 2
    study["settings"]["seconds"] = round(time.perf_counter() - t0, 1)
    study["settings"]["command"] = "python -m classifier.studies.protocol_study " + " ".join(argv or sys.argv[1:])
    write_markdown(study, args.out)
    if args.json:
        Path(args.json).write_text(json.dumps(study, indent=1, default=float), encoding="utf-8")
    print(f"wrote {args.out} ({study['settings']['seconds']:.0f} s)")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
