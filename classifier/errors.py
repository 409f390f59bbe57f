"""The one base class of the errors a user's input can cause.

Library code raises a subclass of :class:`ClampError` (a bad spec, rig file, model file, FMU build,
argument of a library function); the message is one line naming the file, variable or value.
Only the command line (``classifier.cli``) turns it into exit status 2; the library never exits.

Subclasses: ``classifier.generate.spec.SpecError``, ``classifier.generate.run.GenerateError``,
``classifier.rig.errors.RigDataError``, ``classifier.model.persistence.ModelFileError``,
``classifier.fmu.build.FmuBuildError``, ``classifier.cli.errors.UserError`` (a bad command-line argument).

Example
-------
>>> issubclass(ClampError, Exception)
True
>>> str(ClampError("spec.toml: dataset.samples: -3 must be >= 1"))
'spec.toml: dataset.samples: -3 must be >= 1'
"""
from __future__ import annotations


class ClampError(Exception):
    """A problem with the user's input: one-line message."""
