"""The clamp laws' calibration against the paper's Tables 3-5 (scripts; the laws themselves are formulas in
classifier/physics/).

Modules
-------
rig_rows       the six rig rows of a clamp: HB1 steady state (classifier.physics.hb1_friction) and the
               time-domain rig protocol (RK4)
least_squares  the calibration shared by every law: objective, ordering penalties, sweep-lag rounds
default_law    ``python -m classifier.calibration.default_law [--fit]``: the default law (physics/clamp_law.py)
alt_law        ``python -m classifier.calibration.alt_law [--fit|--profile]``: the alternative law, rows
               through the ClampPipe FMU
"""
