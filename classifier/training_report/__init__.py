"""The training report that ``clamp train`` writes beside its model: metrics JSON, a Markdown summary and the
pictures (:func:`~classifier.training_report.report.write_report`), the baseline mode's section
(:mod:`~classifier.training_report.baseline_report`) and which inputs travel between clamp laws
(:mod:`~classifier.training_report.law_shift`). It reads the model; the model does not import it.
"""
