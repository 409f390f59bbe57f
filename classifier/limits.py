"""Size limits of every file the project reads, in one place, each with its reason.

Files come from other labs by e-mail and shared drives: every reader treats its input as hostile and checks
the size a format states before it allocates (a file's size on disk, a zip member's size in the zip's
directory, a recording's claimed sample count) and the size it actually gets while reading where the format
can lie (a zip member inflates in chunks and stops at the limit). A refusal is :class:`LimitError` (a
:class:`~classifier.errors.ClampError`, one line); the readers turn it into their own error type
(``ModelFileError``, ``RigDataError``, ``SpecError``) naming the file.

The limits (bytes unless said):

=============================  ==========  =================================================================
``MODEL_FILE_BYTES``           256 MiB     a model or baseline file; the shipped ones are 60 KB and 530 KB,
                                           a k-NN model of 10^5 rows x 29 features ~25 MB
``MODEL_MEMBERS``              16          members of a model/baseline zip (they have 2 or 4)
``MODEL_MEMBER_BYTES``         256 MiB     one inflated member (payload, numpy arrays); as above
``MODEL_META_BYTES``           8 MiB       one inflated JSON member (manifest, predict.json: ~30 KB today)
``MODEL_ARRAY_BYTES``          256 MiB     one array of the numpy part, from its .npy header
``RECORDING_FILE_BYTES``       2 GiB       a binary rig recording (TDMS, MAT) on disk: 4 channels of the
                                           largest recording below as float64
``RECORDING_TEXT_BYTES``       256 MiB     a text recording (CSV, UFF 58 ASCII): ~9 M rows of 3 columns
                                           (15 min at 10 kHz); pandas and pyuff hold a few times it in memory
``RECORDING_SAMPLES``          2**26       samples per channel a recording may claim (67 M: 22 min at
                                           50 kHz; 512 MiB as float64), checked before the data are read
``RECORDING_VALUES``           2**28       values of all variables of a MAT file together (2 GiB as float64)
``CURVE_TABLE_BYTES``          256 MiB     a processed curve table (CSV; one curve is ~10 KB)
``SPEC_BYTES``                 1 MiB       a TOML spec (the shipped ones are < 5 KB)
``MANIFEST_BYTES``             4 MiB       a campaign manifest or its recordings table (1000 recordings ~100 KB)
=============================  ==========  =================================================================

Example
-------
>>> import io
>>> read_bounded(io.BytesIO(b"x" * 10), 16, "member m")
b'xxxxxxxxxx'
>>> read_bounded(io.BytesIO(b"x" * 10), 4, "member m")
Traceback (most recent call last):
...
classifier.limits.LimitError: member m is larger than its limit of 4 bytes
"""
from __future__ import annotations

import os

from .errors import ClampError

MiB = 1 << 20
GiB = 1 << 30

MODEL_FILE_BYTES = 256 * MiB
MODEL_MEMBERS = 16
MODEL_MEMBER_BYTES = 256 * MiB
MODEL_META_BYTES = 8 * MiB
MODEL_ARRAY_BYTES = 256 * MiB
RECORDING_FILE_BYTES = 2 * GiB
RECORDING_TEXT_BYTES = 256 * MiB
RECORDING_SAMPLES = 1 << 26
RECORDING_VALUES = 1 << 28
CURVE_TABLE_BYTES = 256 * MiB
SPEC_BYTES = 1 * MiB
MANIFEST_BYTES = 4 * MiB

#: bytes inflated per read while a member is checked against its limit
CHUNK_BYTES = 1 * MiB


class LimitError(ClampError):
    """A file or part of a file larger than its stated limit (one line)."""


def human(n: float) -> str:
    """A byte count as text: ``1.5 GiB``, ``12 KiB``, ``7 bytes``."""
    for unit, size in (("GiB", GiB), ("MiB", MiB), ("KiB", 1024)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{int(n)} bytes"


def check_file_size(path, limit: int, what: str) -> int:
    """The size of ``path`` on disk (bytes); LimitError when it exceeds ``limit``."""
    size = os.path.getsize(path)
    if size > limit:
        raise LimitError(f"{what} is {human(size)}, over the limit of {human(limit)}")
    return size


def check_claim(claimed: float, limit: float, what: str, unit: str = "bytes") -> None:
    """LimitError when a size a file claims (``claimed``) exceeds ``limit``."""
    if not claimed <= limit:            # also refuses NaN
        shown = (human(claimed), human(limit)) if unit == "bytes" else (f"{claimed:.4g} {unit}", f"{limit:.4g} {unit}")
        raise LimitError(f"{what} claims {shown[0]}, over the limit of {shown[1]}")


def read_bounded(stream, limit: int, what: str) -> bytes:
    """All of a binary ``stream`` read in chunks of :data:`CHUNK_BYTES`, stopping with LimitError as soon as
    more than ``limit`` bytes came (a zip member whose directory lies is never inflated in full)."""
    parts, total = [], 0
    while True:
        chunk = stream.read(min(CHUNK_BYTES, limit + 1 - total))
        if not chunk:
            return b"".join(parts)
        total += len(chunk)
        if total > limit:
            raise LimitError(f"{what} is larger than its limit of {human(limit)}")
        parts.append(chunk)


def read_zip_member(zf, name: str, limit: int) -> bytes:
    """Member ``name`` of an open :class:`zipfile.ZipFile`: its size in the directory checked, then inflated
    in chunks up to ``limit`` (LimitError; KeyError when it is absent)."""
    info = zf.getinfo(name)
    check_claim(info.file_size, limit, f"member {name}")
    with zf.open(info) as fh:
        return read_bounded(fh, limit, f"member {name}")


def check_zip_directory(zf, max_members: int) -> None:
    """LimitError when a zip holds more than ``max_members`` entries."""
    n = len(zf.infolist())
    if n > max_members:
        raise LimitError(f"{n} members in the zip, over the limit of {max_members}")
