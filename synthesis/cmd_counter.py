"""``gr1-synth counter``: explain an unrealizable spec by a counterstrategy and a losing play.

Usage: ``python -m synthesis counter SPEC [--json] [--robotics]``. Prints the losing play (a table
of steps: inputs, the system's best response, why it loses). With ``--format json|dot [--out
FILE]`` the whole explicit counterstrategy is written instead (:mod:`synthesis.counter_export`;
stdout when no ``--out``). Exit code: 0 a counterstrategy exists, 3 the spec is realizable,
2 input error.
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers the options of ``counter``."""
    parser.add_argument("spec", metavar="SPEC", help="specification (structured Slugs or .slugsin)")
    parser.add_argument("--json", action="store_true",
                        help="print the losing play as one JSON object")
    parser.add_argument("--robotics", action="store_true",
                        help="Slugs' --sysInitRoboticsSemantics for the initial states")
    parser.add_argument("--format", choices=("json", "dot"), default=None,
                        help="write the whole explicit counterstrategy in this format")
    parser.add_argument("--out", metavar="FILE", default=None,
                        help="file for --format (default: stdout)")


def run(args: argparse.Namespace) -> int:
    """Computes the counterstrategy and prints the play; returns the exit code."""
    from synthesis.cmd_strategy import EXIT_INPUT_ERROR, EXIT_UNREALIZABLE, InputError, load_spec
    from synthesis.counter import counterstrategy, play_json
    from synthesis.errors import at_file
    from synthesis.spec import SpecError

    try:
        spec = load_spec(args.spec)
        try:
            cs = counterstrategy(spec, robotics=args.robotics)
        except SpecError as e:
            raise InputError(at_file(args.spec, e)) from None
    except InputError as e:
        print(e, file=sys.stderr)
        return EXIT_INPUT_ERROR
    if cs is None:
        print(f"{args.spec}: realizable; no counterstrategy exists")
        return EXIT_UNREALIZABLE
    if args.format is not None or args.out is not None:
        from synthesis.counter_export import write_counter

        return write_counter(cs, args)
    try:
        size: int | None = len(cs.nodes)
        told = f"a {size}-node counterstrategy"
    except ValueError as e:  # too large to enumerate; the play is computed symbolically
        size, told = None, f"a counterstrategy ({e})"
    if args.json:
        print(play_json(cs, size))
    else:
        print(f"{args.spec}: unrealizable; the environment wins with {told}. "
              "A losing play (the system's best response):")
        print(cs.format_table())
    return 0
