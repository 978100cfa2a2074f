"""``gr1-synth play``: play against a spec in the terminal (see :mod:`synthesis.play`).

Usage: ``python -m synthesis play SPEC [--as env|sys] [--script FILE] [--robotics]``.
``--as env`` (the default for a realizable spec): you choose the inputs, the synthesized
strategy answers. ``--as sys`` (the default for an unrealizable one): the environment's
counterstrategy chooses the inputs, you choose the outputs. Moves are ``name=value ...`` lines;
a move that breaks the mover's INIT/TRANS lines is refused naming the line. ``--script FILE``
reads the moves from FILE (echoed in the transcript) instead of the terminal.

Exit code: 0 the play ended (``quit``, or a side has no legal move), 2 bad input (spec, script,
an unknown move or variable, end of input before ``quit``), 3 the side asked for has nothing to
play against (``--as env`` on an unrealizable spec, ``--as sys`` on a realizable one).
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers the options of ``play``."""
    parser.add_argument("spec", metavar="SPEC", help="specification (structured Slugs or .slugsin)")
    parser.add_argument("--as", dest="side", choices=("env", "sys"), default=None,
                        help="the side you play (default: env if realizable, else sys)")
    parser.add_argument("--script", metavar="FILE", default=None,
                        help="read the moves from FILE instead of the terminal")
    parser.add_argument("--robotics", action="store_true",
                        help="Slugs' --sysInitRoboticsSemantics for the initial states")


def run(args: argparse.Namespace) -> int:
    """Runs the session; returns the exit code."""
    from synthesis.cmd_strategy import EXIT_INPUT_ERROR, EXIT_UNREALIZABLE, InputError, load_spec
    from synthesis.errors import at_file
    from synthesis.fixpoint import realizable, solve
    from synthesis.game import compile_spec
    from synthesis.play import PlayError, play
    from synthesis.spec import SpecError

    try:
        spec = load_spec(args.spec)
        try:
            verdict = realizable(solve(compile_spec(spec)), robotics=args.robotics)
        except SpecError as e:
            raise InputError(at_file(args.spec, e)) from None
        script = None
        if args.script is not None:
            try:
                script = open(args.script, encoding="utf-8")  # noqa: SIM115 - closed below
            except OSError as e:
                raise InputError(f"{args.script}:0: cannot read file: {e.strerror or e}"
                                 ) from None
    except InputError as e:
        print(e, file=sys.stderr)
        return EXIT_INPUT_ERROR
    side = args.side or ("env" if verdict else "sys")
    if side == "env" and not verdict:
        print(f"{args.spec}: unrealizable: there is no strategy to play against; "
              "use --as sys to play the system against the counterstrategy", file=sys.stderr)
        return EXIT_UNREALIZABLE
    if side == "sys" and verdict:
        print(f"{args.spec}: realizable: there is no counterstrategy to play against; "
              "use --as env to play the environment against the strategy", file=sys.stderr)
        return EXIT_UNREALIZABLE
    source = script if script is not None else sys.stdin
    name = args.script if script is not None else "<stdin>"
    try:
        echo = script is not None or not sys.stdin.isatty()  # a transcript shows the moves
        return play(spec, side, source, sys.stdout, name=name, echo=echo,
                    robotics=args.robotics)
    except PlayError as e:
        print(e, file=sys.stderr)
        return EXIT_INPUT_ERROR
    finally:
        if script is not None:
            script.close()
