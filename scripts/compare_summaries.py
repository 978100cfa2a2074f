"""Compares two episode summaries (``hri-sim run SCENARIO --summary FILE.json``) apart from
wall time: a check that a change to the loop's plumbing left the episode as it was.

Usage::

    python scripts/compare_summaries.py BEFORE.json AFTER.json [--ignore KEY ...]

Prints ``identical`` and exits 0 when every key but the wall-time ones (``wall_seconds`` and
any ``--ignore`` key, at any depth) is equal; else prints the first differences (path,
before, after) and exits 1.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

WALL_KEYS = frozenset({"wall_seconds"})
"""Summary keys that measure the machine, not the episode."""


def differences(a: Any, b: Any, ignore: frozenset[str], path: str = "") -> list[str]:
    """Paths where `a` and `b` differ (keys in `ignore` skipped at any depth)."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k in ignore:
                continue
            if k not in a or k not in b:
                out.append(f"{path}/{k}: only in {'after' if k in b else 'before'}")
            else:
                out += differences(a[k], b[k], ignore, f"{path}/{k}")
        return out
    if isinstance(a, list) and isinstance(b, list):
        out = [f"{path}: {len(a)} entries before, {len(b)} after"] if len(a) != len(b) else []
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            out += differences(x, y, ignore, f"{path}[{i}]")
        return out
    return [] if a == b and type(a) is type(b) else [f"{path}: {a!r} before, {b!r} after"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--ignore", action="append", default=[], metavar="KEY",
                        help="a further key to skip (any depth; repeatable)")
    parser.add_argument("--show", type=int, default=20, help="differences to print")
    args = parser.parse_args(argv)
    a, b = (json.loads(p.read_text()) for p in (args.before, args.after))
    diff = differences(a, b, WALL_KEYS | set(args.ignore))
    if not diff:
        print("identical (apart from wall time)")
        return 0
    print(f"{len(diff)} differences:")
    for line in diff[:args.show]:
        print(" ", line)
    return 1


if __name__ == "__main__":
    sys.exit(main())
