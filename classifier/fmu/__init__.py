"""Build, find and run the ClampPipe FMU. This subpackage is the one place that calls fmpy.

The same build makes the EngineCasing FMU (the engine-casing vibration source that drives
ClampPipe's ``a_base_in`` in co-simulations): :func:`casing_fmu_path`.

Example
-------
>>> from classifier.fmu import ClampPipe
>>> with ClampPipe(fmi_version=2) as fmu:                        # doctest: +SKIP
...     r = fmu.run({"excitation": 3, "f_exc": 136.0}, stop_time=0.3, output_interval=1e-4)
>>> r.values["x"].max()                                           # doctest: +SKIP
0.000644...
"""
from .build import FmuBuildError, build_fmus, casing_fmu_path, fmu_path, fmu_identity, source_dir
from .runner import ClampPipe, FmuCallError, RunResult

__all__ = ["FmuBuildError", "build_fmus", "casing_fmu_path", "fmu_path", "fmu_identity", "source_dir", "ClampPipe",
           "FmuCallError", "RunResult"]
