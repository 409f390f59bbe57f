"""Exit statuses of ``clamp`` and what the command line does with an error.

=====  =====================================================================================
 0     success
 1     the command ran but its result is flagged: ``clamp simulate`` stopped early (the FMU
       discarded a step: a softening response escaped its potential well; the rows up to there
       are written), ``clamp demo`` with a rig-protocol run that did not finish
 2     bad input: a wrong or misspelled argument, a missing or unusable file (spec, rig
       recording, model file), a value out of range, an FMU that cannot be built (no compiler);
       one line ``clamp: error: ...`` on stderr naming the file, variable or value
 3     internal failure (a bug): one line on stderr with where the full log is
130    interrupted (Ctrl-C); ``clamp generate`` keeps its finished chunks (``--resume``)
=====  =====================================================================================

A user's mistake never shows a traceback: library code raises a :class:`classifier.errors.ClampError`
subclass, command code raises :class:`UserError` for a bad argument, and :func:`report` prints the
first line. Anything else is an internal failure: the traceback goes to a log file
(``$CLAMP_CACHE/logs/``, default ``~/.cache/clamp/logs/``; the system temp folder if that cannot be
written) and stderr gets one line naming it.
"""
from __future__ import annotations

import os
import sys
import tempfile
import time
import traceback
from pathlib import Path

from ..errors import ClampError

OK, FLAGGED, BAD_INPUT, INTERNAL, INTERRUPTED = 0, 1, 2, 3, 130


class UserError(ClampError):
    """A mistake in what the user asked for on the command line: one line, exit status 2."""


def _log_dir() -> Path:
    from ..resources import user_cache

    return user_cache() / "logs"


def write_log(text: str) -> Path:
    """Write ``text`` to a new log file and return its path (the user cache, else the temp folder)."""
    name = f"clamp-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}.log"
    for folder in (_log_dir(), Path(tempfile.gettempdir())):
        try:
            folder.mkdir(parents=True, exist_ok=True)
            path = folder / name
            path.write_text(text)
            return path
        except OSError:
            continue
    return Path(os.devnull)


def _header(argv) -> str:
    from .. import __version__

    return (f"clamp {__version__}, Python {sys.version.split()[0]}, {time.strftime('%Y-%m-%d %H:%M:%S %z')}\n"
            f"command: clamp {' '.join(argv)}\n\n")


def report_user_error(exc: BaseException, argv) -> int:
    """Print a user's mistake in one line (the rest of a long message to a log); returns 2."""
    lines = str(exc).strip().splitlines() or [type(exc).__name__]
    first = lines[0]
    if len(lines) > 1:
        log = write_log(_header(argv) + str(exc) + "\n")
        first += f" (details: {log})"
    print(f"clamp: error: {first}", file=sys.stderr)
    return BAD_INPUT


def report_internal(exc: BaseException, argv) -> int:
    """An unexpected exception: the traceback to a log file, one line to stderr; returns 3."""
    log = write_log(_header(argv) + "".join(traceback.format_exception(exc)))
    what = " ".join(str(exc).split())[:200]
    print(f"clamp: internal error: {type(exc).__name__}{': ' + what if what else ''} "
          f"(full log: {log}; please report it)", file=sys.stderr)
    return INTERNAL
