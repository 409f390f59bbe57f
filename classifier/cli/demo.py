"""``clamp demo [--out DIR]``: the main job, end to end (:mod:`classifier.demo` does the work).

Builds (or finds) the ClampPipe FMU, runs the paper's rig protocol through it at 1, 5 and 10 N m beside
Tables 3-5, draws the backbone, generates a small dataset and trains on it, writes sample rig recordings
and predicts them (also against a clamp's own baseline), and leaves the pictures and ``summary.md`` in DIR.
Exit status 0, or 1 when a rig-protocol run did not finish.
"""
from __future__ import annotations

from pathlib import Path

from .errors import FLAGGED, OK


def _say(line: str) -> None:
    print(line, flush=True)


def run_demo(out: Path) -> int:
    """Run the demo into ``out`` and print its summary; returns the exit status."""
    from ..demo import run_demo as demo

    result = demo(out, say=_say)
    print(result.text.split("## Training")[0])
    print("\n".join(result.baseline_lines).strip() + "\n")
    print(f"pictures and summary in {out}/ ({result.seconds:.0f} s)")
    return OK if result.all_runs_finished else FLAGGED


def run(args) -> int:
    return run_demo(Path(args.out))


def add_parser(sub):
    d = sub.add_parser("demo", help="the main job: the paper's rig protocol through the FMU, end to end",
                       description="Build the FMU, run the paper's rig protocol at 1, 5 and 10 N m beside Tables 3-5, "
                                   "draw the backbone, generate a small dataset, train on it and predict three clamps "
                                   "from sample rig recordings; pictures and summary.md go to DIR.")
    d.add_argument("--out", default="out/demo", metavar="DIR", help="output folder (default out/demo)")
    d.set_defaults(func=run, _parser=d)
    return d
