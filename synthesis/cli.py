"""Command-line interface: ``gr1-synth`` / ``python -m synthesis``.

Each subcommand lives in its own module ``synthesis.cmd_<name>`` exposing
``add_arguments(parser)`` and ``run(args) -> int`` (the exit code); this module only
dispatches, importing only the selected subcommand so that start-up stays fast.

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


def _selected(argv: Sequence[str]) -> str | None:
    """The subcommand named on the command line (first non-option word), if any."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in _COMMANDS else None
    return None


def build_parser(argv: Sequence[str] = ()) -> argparse.ArgumentParser:
    """Returns the argument parser; only the selected subcommand's module is imported.

    Args:
        argv: The command line (without the program name), used to pick which subcommand's
            options to load. With no subcommand only the overview is built.
    """
    parser = argparse.ArgumentParser(
        prog="gr1-synth",
        description="GR(1) reactive synthesis over BDDs (Slugs-compatible).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    chosen = _selected(argv)
    for name, help_text in _COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.set_defaults(_module_name=f"synthesis.cmd_{name}")
        if name == chosen:
            importlib.import_module(f"synthesis.cmd_{name}").add_arguments(p)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the CLI and returns the process exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    try:
        module = importlib.import_module(args._module_name)
        return int(module.run(args))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
