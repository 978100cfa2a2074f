"""Names the command line offers before anything heavy is imported (``hri-sim run --help``)."""

from __future__ import annotations

__all__ = ["CONTROLLERS"]

CONTROLLERS = ("synthesized", "naive")
"""The controllers a scenario, ``hri-sim run`` and ``hri-sim campaign`` can name."""
