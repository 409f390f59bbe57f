"""NI TDMS recordings (npTDMS): reader and writer.

Layout: any group(s); one channel per accelerometer. From each channel's properties the reader takes
``unit_string`` (NI's standard; also ``NI_UnitDescription``, ``unit``, ``units``) and ``wf_increment`` (the
time step, s; ``wf_start_offset`` the start time). A file without ``wf_increment`` needs a channel named
``time`` / ``Time`` (s) or a file/group property ``sample_rate_hz`` (or ``sample_rate``). A file or group
property ``g_n`` states m/s^2 per g. Channels are chosen by name (see :mod:`classifier.rig.channels`); names
may be given as ``"group/channel"`` or ``"channel"``. All other properties go to ``Recording.meta``.

Example
-------
>>> import numpy as np, tempfile, os
>>> from classifier.rig.recording import Recording
>>> t = np.arange(4000) / 5000; rec = Recording(9.80665 * np.sin(2*np.pi*135*t), 2 * np.cos(2*np.pi*135*t), 5000.0)
>>> path = os.path.join(tempfile.mkdtemp(), "sweep.tdms"); write_tdms(rec, path)
>>> back = read_tdms(path); back.sample_rate, back.units, back.channels["response"]
(5000.0, {'base': 'g', 'response': 'g'}, 'rig/response')
"""
from __future__ import annotations

import logging
import os

import numpy as np

from .. import limits
from .channels import is_time_name, pick_channels
from .errors import RigDataError
from .recording import Recording, make_recording
from .textfile import check_claim, check_size
from .units import to_si_factor

UNIT_KEYS = ("unit_string", "NI_UnitDescription", "unit", "units", "Unit")


def _plain(props) -> dict:
    out = {}
    for k, v in dict(props).items():
        out[str(k)] = v.item() if isinstance(v, np.generic) else (str(v) if not isinstance(v, (int, float, str)) else v)
    return out


LOGGERS = ("nptdms.reader", "nptdms.tdms_segment", "nptdms.base_segment", "nptdms.types")
#: npTDMS's loggers whose warnings are silenced but not refused (a string property not in UTF-8)
TOLERATED = ("nptdms.types",)


class _Caught(logging.Handler):
    """npTDMS's warnings while reading (a segment with less data than it claims, data not a multiple of the
    chunk size, cropped data): each one is a segment that lies, refused as a RigDataError."""

    def __init__(self):
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record):
        if record.name not in TOLERATED:
            self.messages.append(" ".join(record.getMessage().split()))

    def refuse(self, path) -> None:
        if self.messages:
            raise RigDataError(path, f"not a readable TDMS file: its segments disagree with their data (npTDMS: "
                                     f"{self.messages[0][:120]})")


def _check_claims(path, tdms, size: int) -> None:
    """RigDataError when a channel's metadata claims more samples than :data:`classifier.limits.RECORDING_SAMPLES`
    or more bytes of data than the file holds (a segment that lies)."""
    for group in tdms.groups():
        for ch in group.channels():
            n = len(ch)
            check_claim(path, n, limits.RECORDING_SAMPLES, f"channel {group.name}/{ch.name}")
            width = getattr(getattr(ch, "dtype", None), "itemsize", 0) or 0
            if n * width > size:
                raise RigDataError(path, f"channel {group.name}/{ch.name} claims {n} samples "
                                         f"({limits.human(n * width)}), more than the file's {limits.human(size)}")


def read_tdms(path, *, base_channel=None, response_channel=None, units=None, g_n=None,
              sample_rate=None) -> Recording:
    """Read a TDMS recording into a :class:`Recording` (m/s^2). Overrides as in
    :func:`classifier.rig.csv_io.read_csv`."""
    from nptdms import TdmsFile  # only when a TDMS file comes (start-up of every other command)

    path = os.fspath(path)
    size = check_size(path)
    logs = [logging.getLogger(n) for n in LOGGERS]
    saved = [(log.level, log.handlers, log.propagate) for log in logs]
    caught = _Caught()
    for log in logs:                         # npTDMS's warnings are the file's inconsistencies: caught, refused
        log.setLevel(logging.WARNING)
        log.handlers, log.propagate = [caught], False
    try:
        with TdmsFile.open(path) as lazy:    # metadata only: the claimed sizes are checked before any data
            caught.refuse(path)
            _check_claims(path, lazy, size)
        tdms = TdmsFile.read(path)
        caught.refuse(path)
    except RigDataError:
        raise
    except Exception as exc:  # npTDMS raises ValueError, KeyError, struct errors... on a broken file
        raise RigDataError(path, f"not a readable TDMS file ({type(exc).__name__}: {str(exc)[:80]})") from None
    finally:
        for log, (level, handlers, propagate) in zip(logs, saved):
            log.setLevel(level)
            log.handlers, log.propagate = handlers, propagate
    chans, names, short = [], [], []
    for group in tdms.groups():
        for ch in group.channels():
            chans.append((group, ch))
            names.append(f"{group.name}/{ch.name}")
            short.append(ch.name)
    if not chans:
        raise RigDataError(path, "no channels in the TDMS file (empty or broken)")
    # match on the bare channel name unless the override names a group
    use_full = any(isinstance(x, str) and "/" in x for x in (base_channel, response_channel))
    ib, ir = pick_channels(path, names if use_full else short, base_channel, response_channel)
    props_file = _plain(tdms.properties)
    meta = dict(props_file)
    found, data, dt, t0, gn = {}, {}, [], [], g_n
    for role, i in (("base", ib), ("response", ir)):
        group, ch = chans[i]
        p = {**_plain(group.properties), **_plain(ch.properties)}
        found[role] = next((str(p[k]) for k in UNIT_KEYS if k in p and str(p[k]).strip()), None)
        data[role] = np.asarray(ch[:], dtype=float)
        if "wf_increment" in p and float(p["wf_increment"]) > 0:
            dt.append(float(p["wf_increment"]))
            t0.append(float(p.get("wf_start_offset", 0.0)))
        if gn is None and "g_n" in p:
            gn = float(p["g_n"])
        meta.update({f"{role}.{k}": v for k, v in p.items() if not k.startswith("wf_")})
    if gn is None and "g_n" in props_file:
        gn = float(props_file["g_n"])
    time = None
    if sample_rate is None:
        if len(dt) == 2:
            if abs(dt[0] - dt[1]) > 1e-9 * dt[0]:
                raise RigDataError(path, f"base and response have different time steps ({dt[0]:g} s, {dt[1]:g} s)")
            sample_rate = 1.0 / dt[0]
        else:
            tcols = [i for i, n in enumerate(short) if is_time_name(n)]
            group_props = {k: v for g in tdms.groups() for k, v in _plain(g.properties).items()}
            rate_prop = next((k for k in ("sample_rate_hz", "sample_rate") if k in props_file or k in group_props), None)
            if tcols:
                time = np.asarray(chans[tcols[0]][1][:], dtype=float)
            elif rate_prop:
                sample_rate = float(props_file.get(rate_prop, group_props.get(rate_prop)))
            else:
                raise RigDataError(path, "no time step: channels lack the 'wf_increment' property and there is no "
                                         "time channel or 'sample_rate_hz' property")
    return make_recording(path, "tdms", base=data["base"], response=data["response"], units=found,
                          channels={"base": names[ib], "response": names[ir]}, time=time, sample_rate=sample_rate,
                          t0=t0[0] if t0 else 0.0, g_n=gn, units_override=units, meta=meta)


def write_tdms(rec: Recording, path, *, units: str = "g", group: str = "rig") -> None:
    """Write a recording as TDMS: group ``group``, channels ``base`` and ``response`` with ``unit_string``,
    ``wf_increment``, ``wf_start_offset``; file properties ``g_n`` and ``description``.

    units : ``"g"`` (with the recording's g_n) or ``"m/s^2"``.
    """
    from nptdms import ChannelObject, GroupObject, RootObject, TdmsWriter  # as above

    k = 1.0 / to_si_factor(units, rec.g_n)
    root = RootObject({"description": "clamp rig recording (classifier.rig.tdms_io)", "g_n": float(rec.g_n)})
    objs = [root, GroupObject(group, {"level_g": float(rec.meta.get("level_g", np.nan))})]
    for role in ("base", "response"):
        props = {"unit_string": units, "wf_increment": 1.0 / rec.sample_rate, "wf_start_offset": float(rec.t0),
                 "wf_samples": rec.n, "wf_xname": "Time", "wf_xunit_string": "s",
                 "NI_ChannelName": role, "description": f"{role} acceleration"}
        objs.append(ChannelObject(group, role, getattr(rec, role) * k, properties=props))
    with TdmsWriter(path) as w:
        w.write_segment(objs)
