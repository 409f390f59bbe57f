"""The dataset generator: clamps sampled from a spec, run through the FMU on the rig protocol."""
