"""The dataset generator: clamps sampled from a spec, run through the FMU on the rig protocol.

Modules, one job each:

- :mod:`.spec` reads and validates a spec (TOML, ``datasets/specs/README.md``);
- :mod:`.sampling` draws one assembly per sample index (labels, preload and parameter scatter);
- :mod:`.simulate` turns one sample into one row (curves on the grid, peaks, features, status);
- :mod:`.execute` runs chunks of samples here, on local processes or on a Dask cluster;
- :mod:`.storage` writes part files, merges them into one Parquet file with its metadata;
- :mod:`.run` holds the library function :func:`.run.generate`; ``clamp generate`` is :mod:`classifier.cli.generate`.

The sweeps and stepped sines themselves run through :mod:`classifier.fmu.rig_protocol`.
"""
