"""Progress of long work as plain lines, readable in a log, under CI or ``nohup`` (where a tqdm bar, drawn
with carriage returns, shows nothing until the end).

:class:`ProgressLines` prints ``what: 1,200/10,000 samples (12 %), 1 min 40 s, about 12 min left`` to a
stream (default stderr), at most once per ``every_fraction`` of the work (default 5 %) unless
``every_s`` seconds (default 30 s) pass first, and once at the end. The estimate of the time left is the
work left at the mean rate so far (of this run: work done before a resume is not counted in the rate).

Example
-------
>>> import io
>>> out = io.StringIO()
>>> p = ProgressLines(4, "demo", unit="chunks", stream=out, clock=iter([0.0, 10, 20, 30, 40, 40]).__next__)
>>> for _ in range(4):
...     p.update(1)
>>> p.close()
>>> print(out.getvalue())
demo: 1/4 chunks (25 %), 10 s, about 30 s left
demo: 2/4 chunks (50 %), 20 s, about 20 s left
demo: 3/4 chunks (75 %), 30 s, about 10 s left
demo: 4/4 chunks (100 %), 40 s, done
<BLANKLINE>
"""
from __future__ import annotations

import sys
import time

__all__ = ["ProgressLines", "duration"]


def duration(seconds: float) -> str:
    """``seconds`` in words: ``"45 s"``, ``"3 min 20 s"``, ``"1 h 05 min"``.

    >>> duration(44.6), duration(200), duration(3900)
    ('45 s', '3 min 20 s', '1 h 05 min')
    """
    s = int(round(max(seconds, 0.0)))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s" if s < 600 else f"{round(s / 60)} min"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"


class ProgressLines:
    """Throttled progress lines with counts and the time left (module doc).

    total : units of work. what : the label of each line. unit : their name (plural). initial : units
    already done (a resumed run). stream : where to print (default ``sys.stderr``, looked up when printing).
    every_fraction, every_s : print when this fraction of the total or these seconds passed since the last
    line (``every_fraction=0``: every update). clock : seconds (default ``time.monotonic``; a test gives its
    own). emit : called with each line instead of printing it (e.g. a command's log function).
    """

    def __init__(self, total: int, what: str, unit: str = "samples", initial: int = 0, stream=None,
                 every_fraction: float = 0.05, every_s: float = 30.0, clock=time.monotonic, emit=None):
        self.emit = emit
        self.total, self.what, self.unit = int(total), what, unit
        self.done = self.initial = self._shown = int(initial)
        self.stream, self.every_fraction, self.every_s, self.clock = stream, every_fraction, every_s, clock
        self.t0 = self._t_shown = clock()
        self._closed = False

    def update(self, n: int = 1) -> None:
        """``n`` more units done; print a line if one is due."""
        self.done += int(n)
        now = self.clock()
        due = (self.done - self._shown >= self.every_fraction * self.total) or (now - self._t_shown >= self.every_s)
        if due and self.done < self.total:
            self._print(now)

    def close(self) -> None:
        """Print the last line (all done, or how far it got)."""
        if not self._closed and self.done != self._shown:
            self._print(self.clock())
        self._closed = True

    def line(self, now: float) -> str:
        """The progress line at time ``now``."""
        elapsed = now - self.t0
        pct = 100.0 * self.done / self.total if self.total else 100.0
        text = f"{self.what}: {self.done:,}/{self.total:,} {self.unit} ({pct:.0f} %), {duration(elapsed)}"
        ran = self.done - self.initial
        if self.done >= self.total:
            return text + ", done"
        if ran > 0 and elapsed > 0:
            return text + f", about {duration((self.total - self.done) * elapsed / ran)} left"
        return text

    def _print(self, now: float) -> None:
        if self.emit is not None:
            self.emit(self.line(now))
        else:
            print(self.line(now), file=self.stream or sys.stderr, flush=True)
        self._shown, self._t_shown = self.done, now

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
