"""Rig recordings in, transmissibility curves out.

Read a recording of one sweep (CSV, NI TDMS, UFF 58, MATLAB .mat v5/v7.3), get a
:class:`~classifier.curves.TransmissibilityCurve`:

>>> from classifier.rig import load_curves                                     # doctest: +SKIP
>>> [curve] = load_curves("datasets/rig_samples/sweep_1g.tdms")               # doctest: +SKIP
>>> curve.peak(), curve.level_g, curve.direction                               # doctest: +SKIP

Modules: :mod:`.recording` (the :class:`Recording`, unit conversion), :mod:`.dispatch` (format detection),
one reader/writer module per format (:mod:`.csv_io`, :mod:`.tdms_io`, :mod:`.uff_io`, :mod:`.mat_io`,
:mod:`.curve_table`), :mod:`.sweep` (tracking :mod:`.tracking` + window fits :mod:`.window_fits`; how the recording
was swept, ``curve.protocol``: :mod:`.sweep_law`),
:mod:`.synthesize` (FMU recordings), :mod:`.samples` (the example files). Layouts:
``datasets/rig_samples/README.md``. Every problem with a file is a :class:`RigDataError` (a ValueError)
whose one-line message starts with the file name.

The names below are imported on first use (PEP 562), not with the package: a TDMS recording then costs the
TDMS reader's imports only, not pandas' (about 0.3 s of ``clamp predict``'s start-up;
``benchmarks/bench_startup.py``).
"""
from __future__ import annotations

from ..lazy import lazy_exports

#: public name -> the module of this package that defines it
_EXPORTS = {
    "read_csv": "csv_io", "write_csv": "csv_io",
    "read_curve_table": "curve_table", "write_curve_table": "curve_table",
    "detect_format": "dispatch", "load_curves": "dispatch", "read_recording": "dispatch",
    "RigDataError": "errors",
    "read_mat": "mat_io", "write_mat": "mat_io",
    "Recording": "recording", "make_recording": "recording",
    "sweep_to_curve": "sweep",
    "add_sensor_effects": "synthesize", "fmu_reference_peak": "synthesize",
    "synthesize_recording": "synthesize", "synthesize_stepped_recording": "synthesize",
    "read_tdms": "tdms_io", "write_tdms": "tdms_io",
    "read_uff58": "uff_io", "write_uff58": "uff_io",
    "G_N": "units",
}

__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
