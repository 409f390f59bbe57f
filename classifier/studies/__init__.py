"""Studies that write documents: each module with a ``main`` is one command, ``python -m classifier.studies.X``.

- :mod:`~classifier.studies.protocol_study` (issue 17): which rig protocol carries the most information per
  minute of rig time (``docs/protocol-study.md``; its parts ``protocol_study_*``);
- :mod:`~classifier.studies.ceiling_study`: the ceiling against the generator's scatter (``docs/ceiling.md``);
- :mod:`~classifier.studies.baseline_study`: every view of the baseline model trained and compared;
- :mod:`~classifier.studies.baseline_drift` (issue 22): the change detectors against session drift
  (``docs/baseline-drift.md``);
- :mod:`~classifier.studies.rate_sensitivity`: how the features and a model's answers move with the sweep
  rate and direction (the tolerances of :mod:`classifier.model.protocol_domain`).

They use the model, the generator and the FMUs; nothing of the package imports them.
"""
