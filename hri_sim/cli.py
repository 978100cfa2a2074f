"""Command-line interface: ``hri-sim`` / ``python -m hri_sim``.

Each subcommand lives in its own module ``hri_sim.cmd_<name>`` exposing
``add_arguments(parser)`` and ``run(args) -> int`` (the exit code); this module only
dispatches. Subcommand modules are imported lazily: ``hri-sim analyze`` never loads MuJoCo.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

_COMMANDS: dict[str, str] = {
    "spec": "Write the work-delivery GR(1) game for a cell as a structured Slugs file.",
    "analyze": "Compute the realizable initial backlogs of the work-delivery game.",
    "model": "Build the MuJoCo cell; optionally write its MJCF and check it steps cleanly.",
    "run": "Run one episode of a scenario in physics.",
    "campaign": "Run many seeded episodes (abstract or physics) and tabulate monitor findings.",
}


def build_parser() -> argparse.ArgumentParser:
    """Returns the top-level argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="hri-sim",
        description="Human-aware work-delivery cell: synthesis, physics episodes, campaigns.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, help_text in _COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        p.set_defaults(_module_name=f"hri_sim.cmd_{name}")
        module = importlib.import_module(f"hri_sim.cmd_{name}")
        module.add_arguments(p)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the CLI and returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        module = importlib.import_module(args._module_name)
        return int(module.run(args))
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
