"""``clamp paper [--out DIR]``: regenerate ``DIR/paper-reproduction.md`` and its figures."""
from __future__ import annotations

from .errors import OK


def run(args) -> int:
    # imported here: classifier.paper.report (matplotlib, scipy) takes ~2.5-2.9 s to import against ~0.04-0.19 s
    # for the whole command line (python -X importtime), which every other command would pay
    from ..paper.report import write_report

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
