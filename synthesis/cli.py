"""Command-line interface: ``gr1-synth`` / ``python -m synthesis``.

Each subcommand lives in its own module ``synthesis.cmd_<name>`` exposing
``add_arguments(parser)`` and ``run(args) -> int`` (the exit code); this module only
dispatches, importing the subcommand lazily so that start-up stays fast.

Exit codes shared by all subcommands: 0 success / realizable, 2 input error,
3 unrealizable (or, for ``counter``, realizable), 4 strategy refuted by ``verify``.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

_COMMANDS: dict[str, str] = {
    "solve": "Decide realizability of one or more specs (structured Slugs or .slugsin).",
    "strategy": "Synthesize a strategy and export it (json, slugs-json or dot).",
    "verify": "Check an explicit strategy against a spec, independently of the solver.",
    "counter": "Explain an unrealizable spec by a counterstrategy and a losing play.",
}


def build_parser() -> argparse.ArgumentParser:
    """Returns the top-level argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="gr1-synth",
        description="GR(1) reactive synthesis over BDDs (Slugs-compatible).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, help_text in _COMMANDS.items():
        module = importlib.import_module(f"synthesis.cmd_{name}")
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the CLI and returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args._module.run(args))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
