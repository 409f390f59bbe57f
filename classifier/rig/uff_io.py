"""Universal File Format dataset 58 (function at nodal DOF) recordings (pyuff): reader and writer.

Layout: one dataset 58 (ASCII or binary 58b) per channel, function type 1 (time response), even abscissa
(``abscissa_min`` = start time, ``abscissa_inc`` = time step, s; uneven: the stored abscissa values are the
times). The channel name is record 1 (``id1``), else ``<rsp_ent_name> <rsp_node><rsp_dir>``. The unit is
the ordinate's units label (record 9, e.g. ``g`` or ``m/s^2``); without a label, an ordinate of
specific data type 12 (acceleration) in a file whose dataset 164 says SI (units code 1) is m/s^2. A text
``g_n = <value>`` in records 2-4 states m/s^2 per g (the writer puts it in ``id2``). Other
records (other function types, other datasets) are ignored; ``id2``..``id5`` go to ``Recording.meta``.

Example
-------
>>> import numpy as np, tempfile, os
>>> from classifier.rig.recording import Recording
>>> t = np.arange(2000) / 5000; rec = Recording(9.80665 * np.sin(2*np.pi*135*t), 2 * np.cos(2*np.pi*135*t), 5000.0)
>>> path = os.path.join(tempfile.mkdtemp(), "sweep.uff"); write_uff58(rec, path)
>>> back = read_uff58(path); back.sample_rate, back.units, back.channels
(5000.0, {'base': 'g', 'response': 'g'}, {'base': 'base', 'response': 'response'})
"""
from __future__ import annotations

import os
import re

import numpy as np

from .. import limits
from .channels import pick_channels
from .errors import RigDataError
from .recording import Recording, make_recording
from .textfile import check_size
from .units import to_si_factor


def _name(s: dict) -> str:
    id1 = str(s.get("id1", "")).strip()
    if id1 and id1.upper() != "NONE":
        return id1
    ent = str(s.get("rsp_ent_name", "")).strip()
    return f"{ent if ent.upper() != 'NONE' else 'node'} {s.get('rsp_node', '?')}{s.get('rsp_dir', '')}".strip()


def _unit(s: dict, si: bool) -> str | None:
    lab = str(s.get("ordinate_axis_units_lab", "")).strip()
    if lab and lab.upper() != "NONE":
        return lab
    if si and int(s.get("ordinate_spec_data_type", 0)) == 12:
        return "m/s^2"
    return None


def read_uff58(path, *, base_channel=None, response_channel=None, units=None, g_n=None,
               sample_rate=None) -> Recording:
    """Read a UFF 58 recording into a :class:`Recording` (m/s^2). Overrides as in
    :func:`classifier.rig.csv_io.read_csv`."""
    import pyuff  # only when a UFF file comes (start-up of every other command)

    path = os.fspath(path)
    check_size(path, limits.RECORDING_TEXT_BYTES)       # pyuff holds the whole file, and more, in memory
    try:
        uff = pyuff.UFF(path)
        types = list(uff.get_set_types())
        sets = [uff.read_sets(i) for i in range(len(types))]
    except Exception as exc:  # pyuff raises bare Exceptions on a broken file
        raise RigDataError(path, f"not a readable UFF file ({type(exc).__name__}: {str(exc)[:80]})") from None
    si = any(int(t) == 164 and int(s.get("units_code", 0)) == 1 for t, s in zip(types, sets))
    records = [s for t, s in zip(types, sets) if int(t) == 58 and int(s.get("func_type", -1)) == 1]
    if not records:
        kinds = sorted({f"58 type {s.get('func_type')}" if int(t) == 58 else str(int(t)) for t, s in zip(types, sets)})
        raise RigDataError(path, f"no dataset 58 of function type 1 (time response); found: {', '.join(kinds) or 'none'}")
    names = [_name(s) for s in records]
    ib, ir = pick_channels(path, names, base_channel, response_channel)
    data, found, t_axes, meta = {}, {}, [], {}
    for role, i in (("base", ib), ("response", ir)):
        s = records[i]
        data[role] = np.asarray(s["data"], dtype=float).ravel()
        found[role] = _unit(s, si)
        if int(s.get("abscissa_spacing", 1)) == 1 and float(s.get("abscissa_inc", 0)) > 0:
            t_axes.append(("even", float(s["abscissa_min"]), float(s["abscissa_inc"])))
        else:
            t_axes.append(("uneven", np.asarray(s["x"], float), None))
        for k in ("id2", "id3", "id4", "id5", "rsp_node", "rsp_dir", "ref_node", "ref_dir", "load_case_id"):
            if k in s:
                meta[f"{role}.{k}"] = s[k] if not isinstance(s[k], np.generic) else s[k].item()
    if g_n is None:
        m = re.search(r"g_n\s*=\s*([0-9.eE+-]+)", " ".join(str(records[ib].get(k, "")) for k in ("id2", "id3", "id4")))
        g_n = float(m.group(1)) if m else None
    time, t0 = None, 0.0
    if sample_rate is None:
        if all(a[0] == "even" for a in t_axes):
            if abs(t_axes[0][2] - t_axes[1][2]) > 1e-6 * t_axes[0][2]:
                raise RigDataError(path, f"base and response have different abscissa increments "
                                         f"({t_axes[0][2]:g} s, {t_axes[1][2]:g} s)")
            sample_rate, t0 = 1.0 / t_axes[0][2], t_axes[0][1]
        else:
            xs = [a[1] if a[0] == "uneven" else a[1] + a[2] * np.arange(data[r].size)
                  for a, r in zip(t_axes, ("base", "response"))]
            if xs[0].size != xs[1].size or not np.allclose(xs[0], xs[1], rtol=0, atol=1e-9 + 1e-6 * np.ptp(xs[0]) / xs[0].size):
                raise RigDataError(path, "base and response records have different abscissas (times)")
            time = xs[0]
    return make_recording(path, "uff58", base=data["base"], response=data["response"], units=found,
                          channels={"base": names[ib], "response": names[ir]}, time=time, sample_rate=sample_rate,
                          t0=t0, g_n=g_n, units_override=units, meta=meta)


def write_uff58(rec: Recording, path, *, units: str = "g", binary: bool = False, single: bool = False) -> None:
    """Write a recording as two UFF 58 time-response records (``id1`` = ``base`` / ``response``, nodes 1 / 2,
    ordinate units label ``units``, abscissa in s). ``binary`` writes 58b; ``single`` stores float32
    (smaller files). Overwrites ``path``. Note: ASCII 58 keeps 6 significant digits of the time step.
    Missing (NaN) samples are left out and the abscissa is written uneven (the times of the samples kept).
    """
    import pyuff  # only when a UFF file comes (start-up of every other command)

    k = 1.0 / to_si_factor(units, rec.g_n)
    if os.path.exists(path):
        os.remove(path)
    sets = []
    present = ~(np.isnan(rec.base) | np.isnan(rec.response))
    even = bool(present.all())
    for node, role in ((1, "base"), (2, "response")):
        y = getattr(rec, role) * k
        x = rec.time
        if not even:           # UFF has no missing value (pyuff writes NaN as 0): leave gaps in the abscissa
            y, x = y[present], x[present]
        sets.append(pyuff.prepare_58(
            binary=int(binary), id1=role, id2=f"clamp rig recording, g_n = {rec.g_n!r} m/s^2",
            id3="classifier.rig.uff_io", func_type=1, rsp_node=node, rsp_dir=1, ref_node=1, ref_dir=1,
            data=y, x=x, abscissa_spacing=int(even),
            abscissa_min=float(rec.t0), abscissa_inc=1.0 / rec.sample_rate, abscissa_spec_data_type=17,
            abscissa_axis_units_lab="s", ordinate_spec_data_type=12, ordinate_axis_units_lab=units,
            orddenom_spec_data_type=0, z_axis_spec_data_type=0))
        if single:
            sets[-1].update(data=y.astype(np.float32), ord_data_type=2)      # real, single precision
    pyuff.UFF(path).write_sets(sets, mode="add", force_double=not single)
