"""The model part's errors about the user's data (each also a ``ValueError``, as the plain raises they
replaced were): :class:`DatasetError` for a data file or frame that cannot be trained or evaluated on,
:class:`TrainingError` for data that load but give no model. A model file that cannot be read is
:class:`classifier.model.persistence.ModelFileError`.

Example
-------
>>> from classifier.errors import ClampError
>>> issubclass(DatasetError, ClampError) and issubclass(TrainingError, ValueError)
True
"""
from __future__ import annotations

from ..errors import ClampError


class DatasetError(ClampError, ValueError):
    """A dataset (a generator's Parquet file, a paired file, a frame given to a function) that cannot be used:
    unreadable, a column missing, no usable row, labels that disagree with the torques, or assemblies
    shared between a training and a test set. The message names the file or the set."""


class TrainingError(ClampError, ValueError):
    """Data that load but give no model: too few usable rows or pairs, or every feature set or family failed
    on them. The message says how many rows there are and how many are needed."""
