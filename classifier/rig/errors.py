"""The one exception of the rig subpackage.

:class:`RigDataError` is raised for every problem with a user's file (missing, empty, wrong columns,
garbage, NaN runs, clipping, too short, unknown format). Its message is one line and names the file, so a
command line can print it and exit with status 2. It subclasses :class:`ValueError`.

Example
-------
>>> raise RigDataError("sweep.csv", "no column for the base channel (found: time_s, resp_g)")
Traceback (most recent call last):
...
classifier.rig.errors.RigDataError: sweep.csv: no column for the base channel (found: time_s, resp_g)
"""
from __future__ import annotations

import os

from ..errors import ClampError


class RigDataError(ClampError, ValueError):
    """A rig file that cannot be used; ``str(err)`` is ``"<file name>: <what is wrong>"``.

    Parameters
    ----------
    source : the file (path or name); only the base name goes into the message.
    reason : what is wrong, one line.
    """

    def __init__(self, source, reason: str):
        self.source = str(source)
        self.reason = " ".join(str(reason).split())  # one line
        name = os.path.basename(self.source) if self.source else "<recording>"
        super().__init__(f"{name}: {self.reason}")
