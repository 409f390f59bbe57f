"""The former home of :func:`generate`, kept so that existing imports keep working.

The library function is :func:`classifier.generate.run.generate`; the ``clamp generate`` command line
is :mod:`classifier.cli.generate`.
"""
from .run import GenerateError, default_chunk_size, default_workers, generate

__all__ = ["GenerateError", "default_chunk_size", "default_workers", "generate"]
