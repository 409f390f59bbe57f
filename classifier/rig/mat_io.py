"""MATLAB .mat recordings: v5/v7 (scipy.io) and v7.3 (HDF5, h5py); reader and writer.

Layouts read (top-level variables, or the fields of the one struct in the file):

- **named vectors** (what :func:`write_mat` writes): ``base``, ``response`` (vectors; any names the channel
  rules of :mod:`classifier.rig.channels` accept), ``fs`` or ``sample_rate_hz`` (Hz) or ``dt`` (s) or a
  ``time``/``t`` vector (s); units in ``units`` (a struct ``units.base = 'g'``, or one string for both) or
  ``base_unit`` / ``response_unit`` strings; optional ``g_n`` (m/s^2 per g);
- **matrix**: ``data`` (samples x channels) with ``channel_names`` (cell array of strings) and optionally
  ``channel_units`` (cell array), plus the time base as above.

v7.3 files are HDF5 with a 512-byte MATLAB header; arrays are stored transposed (MATLAB is column-major),
strings as uint16 with ``MATLAB_class = 'char'``, structs as groups. The v7.3 writer follows that layout so
MATLAB's ``load`` reads it and h5py sees the same variable names.

Example
-------
>>> import numpy as np, tempfile, os
>>> from classifier.rig.recording import Recording
>>> t = np.arange(4000) / 5000; rec = Recording(9.80665 * np.sin(2*np.pi*135*t), 2 * np.cos(2*np.pi*135*t), 5000.0)
>>> d = tempfile.mkdtemp(); write_mat(rec, os.path.join(d, "a.mat")); write_mat(rec, os.path.join(d, "b.mat"), version="7.3")
>>> [(r.format, r.sample_rate, r.units["base"]) for r in (read_mat(os.path.join(d, "a.mat")), read_mat(os.path.join(d, "b.mat")))]
[('mat', 5000.0, 'g'), ('mat73', 5000.0, 'g')]
"""
from __future__ import annotations

import os
import time as _time

import numpy as np

from .. import limits
from .channels import is_time_name, pick_channels
from .errors import RigDataError
from .recording import Recording, make_recording
from .textfile import check_claim, check_size
from .units import to_si_factor
from ..errors import InvalidArgumentError

HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def is_hdf5(head: bytes) -> bool:
    """True for HDF5 (signature at byte 0, or at 512 after a MATLAB v7.3 header)."""
    return head[:8] == HDF5_SIGNATURE or head[512:520] == HDF5_SIGNATURE


# -- loading into plain python objects ---------------------------------------------------------------------
def _check_v5_claims(path) -> None:
    """The variables' claimed sizes (scipy's ``whosmat``: headers only) against
    :data:`classifier.limits.RECORDING_VALUES`, before any data are read."""
    from scipy.io import whosmat

    try:
        total = sum(float(np.prod([float(n) for n in shape])) for _, shape, _ in whosmat(path))
    except Exception as exc:  # scipy raises ValueError, TypeError, MatReadError...
        raise RigDataError(path, f"not a readable MAT file ({type(exc).__name__}: {str(exc)[:80]})") from None
    check_claim(path, total, limits.RECORDING_VALUES, "the variables", "values")


def _load_v5(path) -> dict:
    from scipy.io import loadmat  # readers load their library when their format comes (start-up)

    _check_v5_claims(path)
    try:
        d = loadmat(path, squeeze_me=True, simplify_cells=True)
    except Exception as exc:  # scipy raises ValueError, TypeError, MatReadError...
        raise RigDataError(path, f"not a readable MAT file ({type(exc).__name__}: {str(exc)[:80]})") from None
    return {k: v for k, v in d.items() if not k.startswith("__")}


def _h5_value(f, obj, budget: list, depth: int = 0):
    """The plain value of an HDF5 object; ``budget`` ([values left]) bounds what all datasets together may
    claim (:data:`classifier.limits.RECORDING_VALUES`), checked from each dataset's shape before reading."""
    import h5py  # only for v7.3 files (HDF5); ~0.2 s at start-up otherwise

    if depth > 16:
        raise RigDataError(f.filename, "variables nested deeper than 16 levels (or a cycle of references)")
    if isinstance(obj, h5py.Group):
        return {k: _h5_value(f, obj[k], budget, depth + 1) for k in obj.keys() if not k.startswith("#")}
    budget[0] -= float(obj.size or 0)
    check_claim(f.filename, limits.RECORDING_VALUES - budget[0], limits.RECORDING_VALUES, "the variables",
                "values")
    cls = obj.attrs.get("MATLAB_class", b"")
    cls = cls.decode() if isinstance(cls, bytes) else str(cls)
    if obj.attrs.get("MATLAB_empty", 0):
        return np.array([])
    v = obj[()]
    if cls == "char":
        return "".join(chr(c) for c in np.asarray(v).T.ravel())
    if cls == "cell" or (isinstance(v, np.ndarray) and v.dtype == object):
        return [_h5_value(f, f[ref], budget, depth + 1) for ref in np.asarray(v).T.ravel()]
    if isinstance(v, bytes):
        return v.decode()
    a = np.asarray(v)
    return np.squeeze(a.T) if a.ndim else a.item()


def _load_v73(path) -> dict:
    import h5py  # only for v7.3 files (HDF5); ~0.2 s at start-up otherwise

    budget = [float(limits.RECORDING_VALUES)]
    try:
        with h5py.File(path, "r") as f:
            return {k: _h5_value(f, f[k], budget) for k in f.keys() if not k.startswith("#")}
    except RigDataError:
        raise
    except (OSError, KeyError, ValueError, TypeError, RuntimeError) as exc:
        raise RigDataError(path, f"not a readable HDF5/MAT v7.3 file ({str(exc)[:80]})") from None


# -- interpreting the variables ----------------------------------------------------------------------------
def _scalar(path, d, keys):
    for k in keys:
        if k in d:
            try:
                return float(np.asarray(d[k], dtype=float).ravel()[0])
            except (TypeError, ValueError, IndexError):
                raise RigDataError(path, f"variable {k!r} is not a number") from None
    return None


def _strings(v) -> list[str]:
    if isinstance(v, str):
        return [v]
    return [str(x).strip() for x in np.asarray(v, dtype=object).ravel()]


def _interpret(path, d: dict, fmt, base_channel, response_channel, units, g_n, sample_rate) -> Recording:
    if not d:
        raise RigDataError(path, "no variables in the MAT file")
    structs = [k for k, v in d.items() if isinstance(v, dict)]
    if len(d) == 1 and structs:
        d = d[structs[0]]
    lower = {k.lower(): k for k in d}
    units_var = d.get(lower.get("units"))
    if "data" in lower and "channel_names" in lower:
        mat = np.asarray(d[lower["data"]], dtype=float)
        names = _strings(d[lower["channel_names"]])
        if mat.ndim != 2 or len(names) not in mat.shape:
            raise RigDataError(path, f"'data' has shape {mat.shape} but there are {len(names)} channel names")
        if mat.shape[1] != len(names):
            mat = mat.T
        cols = {n: mat[:, i] for i, n in enumerate(names)}
        cu = _strings(d[lower["channel_units"]]) if "channel_units" in lower else [None] * len(names)
        unit_of = dict(zip(names, cu))
    else:
        cols = {k: np.asarray(v, dtype=float).ravel() for k, v in d.items()
                if isinstance(v, np.ndarray) and v.dtype.kind in "fiu" and v.size > 1 and v.squeeze().ndim == 1}
        names = list(cols)
        unit_of = {}
        for n in names:
            u = d.get(lower.get(f"{n.lower()}_unit")) or d.get(lower.get(f"{n.lower()}_units"))
            if isinstance(units_var, dict):
                u = u or units_var.get(n)
            elif isinstance(units_var, str):
                u = u or units_var
            unit_of[n] = u
    if not names:
        raise RigDataError(path, f"no channel vectors in the MAT file (variables: {', '.join(d)})")
    ib, ir = pick_channels(path, names, base_channel, response_channel)
    nb, nr = names[ib], names[ir]
    found = {"base": unit_of.get(nb), "response": unit_of.get(nr)}
    time = None
    if sample_rate is None:
        sample_rate = _scalar(path, d, [lower[k] for k in ("fs", "sample_rate_hz", "sample_rate", "samplerate")
                                        if k in lower])
        if sample_rate is None:
            dt = _scalar(path, d, [lower[k] for k in ("dt", "dt_s") if k in lower])
            if dt:
                sample_rate = 1.0 / dt
        if sample_rate is None:
            tnames = [n for n in names if is_time_name(n)] + [lower[k] for k in ("time", "t") if k in lower]
            if not tnames:
                raise RigDataError(path, "no time base: no 'fs', 'sample_rate_hz', 'dt' or 'time' variable")
            time = np.asarray(cols.get(tnames[0], d.get(tnames[0])), dtype=float).ravel()
    gn = g_n if g_n is not None else _scalar(path, d, [lower["g_n"]] if "g_n" in lower else [])
    meta = {k: v for k, v in d.items() if isinstance(v, (str, int, float)) or (np.ndim(v) == 0 and not isinstance(v, dict))}
    return make_recording(path, fmt, base=cols[nb], response=cols[nr], units=found,
                          channels={"base": nb, "response": nr}, time=time, sample_rate=sample_rate,
                          g_n=gn, units_override=units, meta=meta)


def read_mat(path, *, base_channel=None, response_channel=None, units=None, g_n=None,
             sample_rate=None) -> Recording:
    """Read a .mat recording (v5/v7 or v7.3) into a :class:`Recording` (m/s^2). Overrides as in
    :func:`classifier.rig.csv_io.read_csv`."""
    path = os.fspath(path)
    check_size(path)
    with open(path, "rb") as fh:
        head = fh.read(1024)
    if is_hdf5(head):
        return _interpret(path, _load_v73(path), "mat73", base_channel, response_channel, units, g_n, sample_rate)
    return _interpret(path, _load_v5(path), "mat", base_channel, response_channel, units, g_n, sample_rate)


# -- writing -----------------------------------------------------------------------------------------------
def _variables(rec: Recording, units: str) -> dict:
    k = 1.0 / to_si_factor(units, rec.g_n)
    return {"base": rec.base * k, "response": rec.response * k, "fs": float(rec.sample_rate),
            "t0": float(rec.t0), "g_n": float(rec.g_n), "units": {"base": units, "response": units},
            "description": "clamp rig recording (classifier.rig.mat_io)"}


def _h5_write(g, name, value):
    if isinstance(value, dict):
        sub = g.create_group(name)
        sub.attrs["MATLAB_class"] = np.bytes_("struct")
        for k, v in value.items():
            _h5_write(sub, k, v)
    elif isinstance(value, str):
        ds = g.create_dataset(name, data=np.array([[ord(c)] for c in value], dtype=np.uint16).T
                              if value else np.zeros((1, 0), np.uint16))
        ds.attrs["MATLAB_class"] = np.bytes_("char")
        ds.attrs["MATLAB_int_decode"] = np.int32(2)
    else:
        a = np.atleast_1d(np.asarray(value, dtype=float))
        ds = g.create_dataset(name, data=a.reshape(1, -1))   # MATLAB column vector (n x 1), stored transposed
        ds.attrs["MATLAB_class"] = np.bytes_("double")


def write_mat(rec: Recording, path, *, units: str = "g", version: str = "5") -> None:
    """Write a recording as .mat, layout "named vectors": ``base``, ``response`` (column vectors in
    ``units``), ``fs`` (Hz), ``t0`` (s), ``g_n``, ``units`` (struct), ``description``.

    version : ``"5"`` (scipy.io.savemat) or ``"7.3"`` (HDF5 with the MATLAB header, via h5py).
    """
    v = _variables(rec, units)
    if version == "5":
        from scipy.io import savemat

        savemat(path, {**v, "base": v["base"][:, None], "response": v["response"][:, None]}, do_compression=False)
        return
    if version != "7.3":
        raise InvalidArgumentError("version must be '5' or '7.3'")
    import h5py  # only for v7.3 files (HDF5); ~0.2 s at start-up otherwise

    with h5py.File(path, "w", userblock_size=512) as f:
        for name, value in v.items():
            _h5_write(f, name, value)
    header = (f"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: {_time.strftime('%a %b %d %H:%M:%S %Y')} "
              f"HDF5 schema 1.00 .").encode().ljust(116)
    block = header + b"\x00" * 8 + b"\x00\x02" + b"IM"
    with open(path, "r+b") as fh:
        fh.write(block.ljust(512, b"\x00"))
