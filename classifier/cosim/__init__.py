"""Co-simulation of the ClampPipe FMU driven by the EngineCasing FMU (issue 7).

casing      the EngineCasing model in Python (the same formulas as fmu_src/EngineCasing/)
master      a co-simulation master on fmpy: fixed, variable and error-controlled steps (rollback)
container   the two FMUs as one container FMU (fmucontainer), simulated by fmpy
reference   the monolithic reference: the coupled equations solved with scipy
orders      order tracking: amplitude and phase of an engine order along a run-up
studies     convergence to the reference, and the run-up scenario at several torques
figures     their pictures
ssp         the pair as an SSP package (one parameter set per torque) and an OSP system structure

The examples under ``examples/`` run each of these; docs/cosim.md shows the results.
"""
