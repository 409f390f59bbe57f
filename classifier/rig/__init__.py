"""Rig recordings in, transmissibility curves out.

Read a recording of one sweep (CSV, NI TDMS, UFF 58, MATLAB .mat v5/v7.3), get a
:class:`~classifier.curves.TransmissibilityCurve`:

>>> from classifier.rig import load_curves                                     # doctest: +SKIP
>>> [curve] = load_curves("datasets/rig_samples/sweep_1g.tdms")               # doctest: +SKIP
>>> curve.peak(), curve.level_g, curve.direction                               # doctest: +SKIP

Modules: :mod:`.recording` (the :class:`Recording`, unit conversion), :mod:`.dispatch` (format detection),
one reader/writer module per format (:mod:`.csv_io`, :mod:`.tdms_io`, :mod:`.uff_io`, :mod:`.mat_io`,
:mod:`.curve_table`), :mod:`.sweep` (tracking :mod:`.tracking` + window fits :mod:`.window_fits`; how the recording
was swept, ``curve.meta["protocol"]``: :mod:`.sweep_law`), :mod:`.rate_sensitivity` (how far the features
move with sweep rate, direction and level),
:mod:`.synthesize` (FMU recordings), :mod:`.samples` (the example files). Layouts:
``datasets/rig_samples/README.md``. Every problem with a file is a :class:`RigDataError` (a ValueError)
whose one-line message starts with the file name.
"""
from .csv_io import read_csv, write_csv
from .curve_table import read_curve_table, write_curve_table
from .dispatch import detect_format, load_curves, read_recording
from .errors import RigDataError
from .mat_io import read_mat, write_mat
from .recording import Recording, make_recording
from .sweep import sweep_to_curve
from .synthesize import (add_sensor_effects, fmu_reference_peak, synthesize_recording,
                         synthesize_stepped_recording)
from .tdms_io import read_tdms, write_tdms
from .uff_io import read_uff58, write_uff58
from .units import G_N

__all__ = ["G_N", "Recording", "RigDataError", "add_sensor_effects", "detect_format", "fmu_reference_peak",
           "load_curves", "make_recording", "read_csv", "read_curve_table", "read_mat", "read_recording",
           "read_tdms", "read_uff58", "sweep_to_curve", "synthesize_recording", "synthesize_stepped_recording",
           "write_csv", "write_curve_table", "write_mat", "write_tdms", "write_uff58"]
