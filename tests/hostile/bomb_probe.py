"""Run in a subprocess: load a model or baseline file, print the peak resident memory growth (MiB) and the
outcome as one JSON line (the parent asserts on both; a crash fails the parent, not pytest)."""
from __future__ import annotations

import json
import resource
import sys


def main(kind: str, path: str) -> None:
    from classifier.model.baseline_file import load_baseline_model
    from classifier.model.persistence import load_predictor
    from classifier.errors import ClampError
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    try:
        (load_predictor if kind == "model" else load_baseline_model)(path)
        outcome = "loaded"
    except ClampError as exc:
        outcome = f"ClampError: {exc}"
    grown = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    print(json.dumps({"outcome": outcome, "grown_mib": grown}))


if __name__ == "__main__":
    main(*sys.argv[1:])
