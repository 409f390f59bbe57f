"""The one base class of the errors a user's input can cause.

Library code raises a subclass of :class:`ClampError` (a bad spec, rig file, model file, FMU build,
argument of a library function); the message is one line naming the file, variable or value.
Only the command line (``classifier.cli``) turns it into exit status 2; the library never exits.

Two general subclasses live here: :class:`InvalidArgumentError` (an argument of a library function outside
its domain) and :class:`UnusableDataError` (data the user gave cannot give what was asked); both are also
``ValueError`` s, as the plain raises they replaced were. Parts add their own: ``classifier.generate.spec.SpecError``,
``classifier.generate.run.GenerateError``, ``classifier.rig.errors.RigDataError``,
``classifier.model.persistence.ModelFileError``, ``classifier.model.dataset.DatasetError``,
``classifier.model.train.TrainingError``, ``classifier.fmu.build.FmuBuildError``,
``classifier.fmu.session.FmuFileError``, ``classifier.cli.errors.UserError`` (a bad command-line argument).

A raise that guards an internal invariant (a state the package's own code should never reach) stays a plain
``ValueError`` / ``RuntimeError`` / ``AssertionError``: the command line reports it as an internal failure
(exit status 3), not as the user's mistake (2).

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


class InvalidArgumentError(ClampError, ValueError):
    """An argument of a library function outside its domain: a value out of range, an unknown name or
    choice. The message names the argument and the value."""


class UnusableDataError(ClampError, ValueError):
    """Data the user gave (curves, a recording's observation, a data frame) cannot give what was asked: a
    column or component missing, nothing finite, too few points. The message names the data."""
