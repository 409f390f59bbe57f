"""Open any rig file: detect its format from its content (the extension only breaks ties), read it.

Detection, on the first 64 KiB:

============  ==========================================================================
``tdms``      starts with the TDMS lead-in tag ``TDSm``
``mat73``     HDF5 signature at byte 0 or 512 (MATLAB v7.3, or plain HDF5 with the same variables)
``mat``       starts with ``MATLAB 5.0 MAT-file`` (v5/v7 header text)
``uff58``     first lines ``-1`` then a dataset number (58, or 58b with binary data; others skipped)
``curves``    text (CSV) whose header names ``frequency_hz``, ``transmissibility``, ``level_g``
``csv``       other text with a delimited header line
============  ==========================================================================

Binary content that matches none of these, a missing or empty file, and a content that contradicts a
known extension (``.tdms`` that is not TDMS...) are :class:`RigDataError`.

Example
-------
>>> import numpy as np, tempfile, os
>>> from classifier.rig.recording import Recording
>>> from classifier.rig.tdms_io import write_tdms
>>> t = np.arange(4000) / 5000; rec = Recording(9.80665 * np.sin(2*np.pi*135*t), 2 * np.cos(2*np.pi*135*t), 5000.0)
>>> path = os.path.join(tempfile.mkdtemp(), "no_extension"); write_tdms(rec, path)
>>> detect_format(path), read_recording(path).format
('tdms', 'tdms')
"""
from __future__ import annotations

import os

from .errors import RigDataError
from .recording import Recording
from .sweep import sweep_to_curve
from .textfile import is_curve_header, looks_binary, read_head, split_header

EXTENSIONS = {".csv": "csv", ".tsv": "csv", ".tdms": "tdms", ".uff": "uff58",
              ".unv": "uff58", ".uf": "uff58", ".58": "uff58", ".mat": "mat"}


def _is_uff(head: bytes) -> bool:
    lines = [ln.strip() for ln in head.decode("latin-1").splitlines()[:3]]
    lines = [ln for ln in lines if ln] if lines else []
    return len(lines) >= 2 and lines[0] == "-1" and lines[1].split()[0].rstrip("b").isdigit()


def detect_format(path) -> str:
    """``"csv"``, ``"curves"``, ``"tdms"``, ``"uff58"``, ``"mat"`` or ``"mat73"``; RigDataError otherwise."""
    path = os.fspath(path)
    head = read_head(path)
    ext = os.path.splitext(path)[1].lower()
    expected = EXTENSIONS.get(ext)
    if head.startswith(b"TDSm"):
        found = "tdms"
    elif head[:8] == b"\x89HDF\r\n\x1a\n" or head[512:520] == b"\x89HDF\r\n\x1a\n":
        found = "mat73"
    elif head.startswith(b"MATLAB 5.0 MAT-file"):
        found = "mat"
    elif _is_uff(head):                     # before the text test: 58b has a text header, binary data
        found = "uff58"
    elif not looks_binary(head[:4096]):
        _, header, _ = split_header(path)
        found = "curves" if is_curve_header(header) else "csv"
    else:
        raise RigDataError(path, "unknown format: binary content that is not TDMS, MAT (v5/v7.3) or UFF 58")
    family = {"mat73": "mat", "curves": "csv"}.get(found, found)
    if expected and expected != family:
        raise RigDataError(path, f"the extension says {expected} but the content is {found}")
    return found


def read_recording(path, **overrides) -> Recording:
    """Read a recording of any supported format (detected from the content).

    Parameters
    ----------
    path : the file.
    **overrides : ``base_channel=``, ``response_channel=``, ``units=`` (a unit for both channels or
        ``{"base": ..., "response": ...}``), ``g_n=`` (m/s^2 per g), ``sample_rate=`` (Hz).

    Raises
    ------
    RigDataError : unknown format, a curve table (use :func:`load_curves`), or any problem of the reader.
    """
    path = os.fspath(path)
    allowed = {"base_channel", "response_channel", "units", "g_n", "sample_rate"}
    unknown = set(overrides) - allowed
    if unknown:
        raise TypeError(f"unknown override(s) {', '.join(sorted(unknown))}; allowed: {', '.join(sorted(allowed))}")
    fmt = detect_format(path)
    if fmt == "curves":
        raise RigDataError(path, "is a processed curve table (frequency_hz, transmissibility, level_g), not a "
                                 "recording: use load_curves")
    # each format's reader is imported when a file of that format comes: pandas (CSV, about 0.3 s), npTDMS,
    # pyuff and h5py would otherwise all load at every start-up (benchmarks/bench_startup.py)
    if fmt == "csv":
        from .csv_io import read_csv as reader
    elif fmt == "tdms":
        from .tdms_io import read_tdms as reader
    elif fmt == "uff58":
        from .uff_io import read_uff58 as reader
    else:
        from .mat_io import read_mat as reader
    return reader(path, **overrides)


def load_curves(path, *, level_g=None, direction=None, n_periods=None, **overrides):
    """Transmissibility curves of a rig file: a curve table as it is, a recording through
    :func:`classifier.rig.sweep.sweep_to_curve` (one curve).

    Returns
    -------
    list of :class:`~classifier.curves.TransmissibilityCurve`
    """
    path = os.fspath(path)
    if detect_format(path) == "curves":
        from .curve_table import read_curve_table     # pandas: imported only for curve tables (see above)

        return read_curve_table(path)
    rec = read_recording(path, **overrides)
    kw = {"n_periods": n_periods} if n_periods is not None else {}
    return [sweep_to_curve(rec, level_g=level_g, direction=direction, source=os.path.basename(path), **kw)]
