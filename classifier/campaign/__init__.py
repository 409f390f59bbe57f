"""Calibration of the product to a user's rig from a day of measurements (issue 21).

A campaign manifest (:mod:`.manifest`) lists recordings with clamp, session, level and (where known) torque. Every
clamp session is identified (:mod:`.identified`, the existing identification); from the table of identified
parameters the campaign learns the rig's clamp law, shrunk toward the shipped one (:mod:`.law_fit`), the assembly
scatter at fixed torque (:mod:`.scatter`), the session repeatability per parameter and per feature
(:mod:`.repeatability`) and the fleet's torque prior (:mod:`.prior`); :mod:`.bundle` writes them, with a report
(:mod:`.report`), as a rig bundle. One estimator (:mod:`.random_effects`) serves the three fits.
"""
