"""Shared helpers for text files: binary detection, ``# key: value`` metadata lines, delimiters.

Example
-------
>>> parse_meta(["# sample_rate_hz: 10000", "# units: base=g, response=m/s^2", "# a note"])
{'sample_rate_hz': '10000', 'units': 'base=g, response=m/s^2'}
>>> parse_units("base=g, response=m/s^2"), parse_units("g")
({'base': 'g', 'response': 'm/s^2'}, 'g')
"""
from __future__ import annotations

import os

from .. import limits
from .errors import RigDataError


def check_size(path, limit: int = limits.RECORDING_FILE_BYTES) -> int:
    """The size of the file (bytes); RigDataError when it is missing, a folder or over ``limit``
    (:mod:`classifier.limits`)."""
    if not os.path.exists(path):
        raise RigDataError(path, "no such file" + nearest_name(path))
    if os.path.isdir(path):
        raise RigDataError(path, "is a folder, not a file")
    try:
        return limits.check_file_size(path, limit, "the file")
    except limits.LimitError as exc:
        raise RigDataError(path, str(exc)) from None


def check_claim(path, claimed: float, limit: float, what: str, unit: str = "samples") -> None:
    """RigDataError when a count the file claims (e.g. samples of a channel) exceeds ``limit``."""
    try:
        limits.check_claim(claimed, limit, what, unit)
    except limits.LimitError as exc:
        raise RigDataError(path, str(exc)) from None


def read_head(path, nbytes: int = 65536) -> bytes:
    """The first bytes of a file; RigDataError for a missing, empty or too large file."""
    if check_size(path) == 0:
        raise RigDataError(path, "empty file")
    with open(path, "rb") as fh:
        return fh.read(nbytes)


def nearest_name(path) -> str:
    """'; did you mean X?' with the closest existing name in the file's folder ('' when none is close)."""
    import difflib

    folder, name = os.path.split(os.fspath(path))
    try:
        names = os.listdir(folder or ".")
    except OSError:
        return ""
    close = difflib.get_close_matches(name, names, n=1, cutoff=0.6)
    return f"; did you mean {os.path.join(folder, close[0]) if folder else close[0]}?" if close else ""


#: the one line for a text file that is no table of a recording or curves (pandas' parser text says nothing
#: to a user)
NOT_A_TABLE = "not a recording or curve table (no consistent table of numbers; formats: datasets/rig_samples/README.md)"


def looks_binary(head: bytes) -> bool:
    """True if the bytes are not text (NUL bytes, or not UTF-8/Latin-1 printable)."""
    if b"\x00" in head:
        return True
    text = head.decode("utf-8", errors="replace")
    bad = sum(1 for ch in text if ch == "\ufffd" or (ord(ch) < 32 and ch not in "\r\n\t\f"))
    return bad > max(2, 0.01 * len(text))


def split_header(path, limit: int = limits.RECORDING_TEXT_BYTES) -> tuple[list[str], str, int]:
    """Comment lines (starting with ``#``) before the header, the header line and its line number (0-based);
    RigDataError for a file over ``limit`` bytes."""
    head = read_head(path)
    check_size(path, limit)
    if looks_binary(head):
        raise RigDataError(path, "binary data, not a text (CSV) file")
    comments = []
    with open(path, "r", encoding="utf-8", errors="replace") as fh:
        for number, line in enumerate(fh):
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                comments.append(s)
                continue
            return comments, s, number
    raise RigDataError(path, "no header line and no data (only comments or blank lines)")


def parse_meta(comments: list[str]) -> dict[str, str]:
    """``# key: value`` (or ``# key = value``) comment lines as a dict, keys lower-cased."""
    meta = {}
    for c in comments:
        body = c.lstrip("#").strip()
        for sep in (":", "="):
            if sep in body:
                key, value = body.split(sep, 1)
                key = key.strip().lower().replace(" ", "_")
                if key and " " not in key.strip("_") and key.replace("_", "").isalnum():
                    meta[key] = value.strip()
                break
    return meta


def parse_units(text: str):
    """``"base=g, response=m/s^2"`` -> dict; a single unit (``"g"``) -> that string."""
    if "=" not in text:
        return text.strip()
    out = {}
    for part in text.replace(";", ",").split(","):
        if "=" in part:
            k, v = part.split("=", 1)
            out[k.strip().lower()] = v.strip()
    return out


#: the columns that make a CSV file a processed curve table (:mod:`classifier.rig.curve_table`)
CURVE_COLUMNS = ("frequency_hz", "transmissibility", "level_g")


def is_curve_header(header: str) -> bool:
    """True when a CSV header line names the curve-table columns."""
    h = header.lower()
    return all(c in h for c in CURVE_COLUMNS)


def delimiter_of(header: str) -> str | None:
    """``','``, ``';'``, tab, or None (whitespace) for a header line."""
    counts = {d: header.count(d) for d in (",", ";", "\t")}
    d = max(counts, key=counts.get)
    return d if counts[d] else None
