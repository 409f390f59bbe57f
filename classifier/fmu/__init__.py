"""Build, find and run the FMUs. This subpackage is the one place that calls fmpy.

- :mod:`.build` builds the ClampPipe and EngineCasing FMUs (CMake) and finds them
  (:func:`fmu_path`, :func:`casing_fmu_path`: the engine-casing vibration source that drives
  ClampPipe's ``a_base_in`` in co-simulations); :func:`~.build.run_cmake` is the one CMake run;
- :mod:`.defaults_build` builds a ClampPipe FMU whose compiled-in defaults are given values (the
  calibrated FMU of ``clamp identify --out``);
- :mod:`.session` holds :class:`FmuSession`, one instance of any FMU (FMI 2 or 3, Co-Simulation or
  Model Exchange): the one place that tells the FMI versions apart; :func:`simulate` runs a
  Co-Simulation FMU on a fixed step;
- :mod:`.runner` holds :class:`ClampPipe`, the ClampPipe FMU loaded once for many runs;
- :mod:`.rig_protocol` runs the rig's protocol through it: a sine sweep (:func:`run_sweep`) or a
  stepped sine (:func:`run_stepped`), each giving a transmissibility curve.
- :mod:`.ssp_fmpy` runs an SSP package with fmpy's SSP support (:func:`simulate_ssp_with_set`);
- :mod:`.model_variables` lists the ClampPipe variables from the model-description template (no build,
  no fmpy).

Example
-------
>>> from classifier.fmu import ClampPipe
>>> with ClampPipe(fmi_version=2) as fmu:                        # doctest: +SKIP
...     r = fmu.run({"excitation": 3, "f_exc": 136.0}, stop_time=0.3, output_interval=1e-4)
>>> r.values["x"].max()                                           # doctest: +SKIP
0.000644...
"""
from ..lazy import lazy_exports

#: public name -> the module of this package that defines it; imported on first use (PEP 562), so that
#: :mod:`.model_variables` (the template's variables, for ``clamp simulate --help``) costs no fmpy import
_EXPORTS = {
    "FmuBuildError": "build", "build_fmus": "build", "casing_fmu_path": "build", "fmu_path": "build",
    "fmu_identity": "build", "source_dir": "build",
    "run_sweep": "rig_protocol", "run_stepped": "rig_protocol",
    "ClampPipe": "runner", "RunResult": "runner",
    "FmuCallError": "session", "FmuFileError": "session", "FmuSession": "session", "simulate": "session",
}

__all__ = ["FmuBuildError", "build_fmus", "casing_fmu_path", "fmu_path", "fmu_identity", "source_dir", "ClampPipe",
           "FmuCallError", "FmuFileError", "FmuSession", "RunResult", "simulate", "run_sweep",
           "run_stepped"]

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
