"""Clamp-pipe FMU tooling, dataset generator and clamp-loosening classifier."""

__version__ = "0.1.0"
