"""The argument parser of ``clamp``: argparse with nearest-name suggestions.

:class:`ClampParser` adds "did you mean ...?" to argparse's messages for a misspelled sub-command or
choice, and a sub-command's unknown option is reported with that sub-command's own usage
(:func:`parse`). :func:`suggest` is the one place that finds the nearest names.

>>> suggest("simulat", ["simulate", "generate", "train"])
'simulate'
>>> suggest("xyz", ["simulate", "generate"])
''
"""
from __future__ import annotations

import argparse
import difflib
import re
import sys
from typing import Iterable


def nearest(word: str, names: Iterable[str], n: int = 3) -> list[str]:
    """The names closest to ``word`` (difflib ratio >= 0.6, case-insensitive), best first."""
    names = list(names)
    lower = {name.lower(): name for name in names}
    return [lower[m] for m in difflib.get_close_matches(word.lower(), list(lower), n=n, cutoff=0.6)]


def suggest(word: str, names: Iterable[str]) -> str:
    """The names nearest to ``word`` joined with " or " ('' if none is close)."""
    return " or ".join(nearest(word, names))


def did_you_mean(word: str, names: Iterable[str]) -> str:
    """'; did you mean X?' for a misspelled ``word`` ('' if nothing is close)."""
    s = suggest(word, names)
    return f"; did you mean {s}?" if s else ""


#: the words being parsed (for hints that depend on them, e.g. a forgotten ``--`` after ``--baseline``)
_ARGV_SEEN: list[str] = []


class ClampParser(argparse.ArgumentParser):
    """argparse with suggestions for a misspelled sub-command, choice or option (exit status 2)."""

    def error(self, message: str):
        if "the following arguments are required: FILE" in message and "--baseline" in _ARGV_SEEN:
            message += ("; with --baseline, put -- between the baseline files and today's (clamp predict --baseline "
                        "B1 B2 -- C1 C2): without it every file is taken as a baseline file")
        m = re.search(r"invalid choice: '([^']*)' \(choose from (.*)\)", message)
        if m:
            choices = re.findall(r"'([^']*)'", m.group(2))
            message += did_you_mean(m.group(1), choices)
        m = re.match(r"unrecognized arguments: (.*)", message)
        if m:
            options = [o for o in self._option_string_actions if o.startswith("--")]
            flags = [w for w in m.group(1).split() if w.startswith("-")]
            hints = [(w, suggest(w.split("=")[0], options)) for w in flags]
            hints = [(w, s) for w, s in hints if s]
            if len(flags) == 1 and hints:
                message += f"; did you mean {hints[0][1]}?"
            elif hints:
                message += "; did you mean " + ", ".join(f"{s} for {w}" for w, s in hints) + "?"
        super().error(message)


def parse(parser: ClampParser, argv: list[str] | None) -> argparse.Namespace:
    """Parse ``argv``; an option the chosen sub-command does not know is reported with its usage."""
    _ARGV_SEEN[:] = list(argv if argv is not None else sys.argv[1:])
    args, extra = parser.parse_known_args(argv)
    if extra:
        owner = getattr(args, "_parser", parser)
        owner.error("unrecognized arguments: " + " ".join(extra))
    return args
