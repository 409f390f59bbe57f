"""``clamp paper [--out DIR]``: regenerate ``DIR/paper-reproduction.md`` and its figures."""
from __future__ import annotations

from .errors import OK


def run(args) -> int:
    from ..physics.paper_report import write_report  # numpy, scipy, matplotlib and the FMU: only here

    path = write_report(args.out)
    print(f"wrote {path} and its figures")
    return OK


def add_parser(sub):
    r = sub.add_parser("paper", help="regenerate the paper-reproduction document and figures",
                       description="Reproduce Table 2 and Eq. 30-34 of the paper; write DIR/paper-reproduction.md "
                                   "and its figures (DIR/figures/).")
    r.add_argument("--out", default="docs", metavar="DIR", help="output folder (default docs)")
    r.set_defaults(func=run, _parser=r)
    return r
