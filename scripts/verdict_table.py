"""Slugs compatibility table: our verdict and time on every Slugs example against Slugs' own.

Reads ``../shared/benchmarks/slugs-examples/expected.csv`` (Slugs' verdicts and times, measured
on a 2-core machine like ours), solves every listed file with ``synthesis`` in default
semantics, and prints a Markdown table (or writes it with ``--out``). Rows marked ``n/a`` need
Slugs options or sections outside plain GR(1); for them the right answer is a clear error.

Usage:
    python scripts/verdict_table.py [--examples DIR] [--skip-slow] [--out FILE.md]
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

from synthesis.fixpoint import realizable, solve
from synthesis.game import compile_spec
from synthesis.parser import SpecSyntaxError, parse_file
from synthesis.spec import SpecError

_DEFAULT_EXAMPLES = Path(__file__).resolve().parents[1].parent / "shared/benchmarks/slugs-examples"
_SLOW = {"EvasionOnGrid/basicEvasion.structuredslugs"}


def _solve(path: Path) -> tuple[str, float]:
    """Returns (verdict or error text, seconds from reading the file to the verdict)."""
    t0 = time.perf_counter()
    try:
        spec = parse_file(path)
        verdict = "realizable" if realizable(solve(compile_spec(spec))) else "unrealizable"
    except (SpecSyntaxError, SpecError) as e:
        msg = str(e).replace(str(path.parent) + "/", "")
        verdict = f"error: {msg}"
    return verdict, time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    """Prints the table; exit 1 when some supported row disagrees with Slugs."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", type=Path, default=_DEFAULT_EXAMPLES,
                    help="folder with expected.csv and the Slugs examples")
    ap.add_argument("--skip-slow", action="store_true", help="leave out basicEvasion")
    ap.add_argument("--out", type=Path, default=None, help="write the Markdown table here")
    args = ap.parse_args(argv)
    table = args.examples / "expected.csv"
    if not table.is_file():
        print(f"verdict_table: {table}: not found (pass --examples DIR)", file=sys.stderr)
        return 2
    lines = ["| example | Slugs | ours | agree | Slugs s | ours s |",
             "|---|---|---|---|---:|---:|"]
    disagree = 0
    with table.open(newline="") as f:
        for row in csv.DictReader(f):
            name, expected = row["file"], row["realizable"]
            if args.skip_slow and name in _SLOW:
                continue
            ours, seconds = _solve(args.examples / name)
            if expected == "n/a":
                ok = ours.startswith("error:")
            else:
                ok = ours == expected
            disagree += not ok
            lines.append(f"| {name} | {expected} | {ours} | {'yes' if ok else 'NO'} | "
                         f"{float(row['slugs_seconds']):.3f} | {seconds:.3f} |")
            print(lines[-1], file=sys.stderr, flush=True)
    text = "\n".join(lines) + "\n"
    if args.out:
        args.out.write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 1 if disagree else 0


if __name__ == "__main__":
    sys.exit(main())
