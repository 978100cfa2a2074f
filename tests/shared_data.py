"""Where the tests find the read-only reference material (``../shared`` beside the repo)."""

from __future__ import annotations

from pathlib import Path

import pytest

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
EXAMPLES = SHARED / "benchmarks" / "slugs-examples"
"""Slugs' examples and ``expected.csv`` (Slugs' own verdicts)."""
REFERENCE = SHARED / "reference" / "work_delivery_n3.structuredslugs"
"""The paper's game, formalized (realizable exactly for BL_init 9..26)."""


def require(path: Path) -> Path:
    """Returns `path`, or skips the test with a reason when the shared folder lacks it."""
    if not path.exists():
        pytest.skip(f"{path} not available (the shared reference folder is absent)")
    return path
