"""``gr1-synth core``: which lines of a spec its verdict rests on (see :mod:`synthesis.core`).

Usage: ``python -m synthesis core SPEC [--robotics] [--assumptions] [--json]``.

Without ``--assumptions``: for an unrealizable spec, a minimal unrealizable subset of the system's
lines (SYS_INIT, SYS_TRANS, SYS_LIVENESS), found by delta debugging with the solver as oracle and
checked minimal (removing any one line makes it realizable). Exit code: 0 core found, 3 the spec
is realizable (nothing to explain), 2 input error.

With ``--assumptions``: for a realizable spec, a minimal subset of the environment's lines
(ENV_INIT, ENV_TRANS, ENV_LIVENESS) that keeps it realizable. Exit code: 0 found, 3 the spec is
unrealizable (no assumption core), 2 input error.

``--json`` prints one object: ``realizable``, ``core`` (or ``assumption_core``) as a list of
``{"section", "line", "text", "label"}`` (``line`` 1-based in SPEC; null when there is nothing to
explain), ``checks`` (solver calls made), ``seconds``, and also ``file``, ``candidates`` (lines
searched) and ``minimal`` (the minimality check passed).
"""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers the options of ``core``."""
    parser.add_argument("spec", metavar="SPEC", help="specification (structured Slugs or .slugsin)")
    parser.add_argument("--robotics", action="store_true",
                        help="Slugs' --sysInitRoboticsSemantics for the initial states")
    parser.add_argument("--assumptions", action="store_true",
                        help="for a realizable spec: a minimal set of ENV lines that keeps it "
                             "realizable")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    """Computes the core and prints it; returns the exit code."""
    from synthesis.cmd_strategy import (
        EXIT_INPUT_ERROR,
        EXIT_OK,
        EXIT_UNREALIZABLE,
        InputError,
        load_spec,
    )
    from synthesis.core import assumption_core, unrealizable_core
    from synthesis.errors import at_file
    from synthesis.spec import SpecError

    try:
        spec = load_spec(args.spec)
        find = assumption_core if args.assumptions else unrealizable_core
        try:
            result = find(spec, robotics=args.robotics)
        except SpecError as e:
            raise InputError(at_file(args.spec, e)) from None
    except InputError as e:
        print(e, file=sys.stderr)
        return EXIT_INPUT_ERROR
    if args.json:
        print(json.dumps(result.to_json(args.spec)))
    if result.core is None:
        if not args.json:
            if args.assumptions:
                print(f"{args.spec}: unrealizable; no assumption core (see `gr1-synth core "
                      f"{args.spec}`)")
            else:
                print(f"{args.spec}: realizable; nothing to explain")
        return EXIT_UNREALIZABLE
    if not args.json:
        print(_describe(args.spec, result))
    return EXIT_OK


def _describe(path: str, result: object) -> str:
    from synthesis.core import CoreResult

    assert isinstance(result, CoreResult)
    core = result.core or ()
    if result.kind == "guarantees":
        head = (f"{path}: unrealizable; these {len(core)} of {result.candidates} system lines "
                "are unrealizable together, and removing any one of them makes the spec "
                "realizable:")
        if not core:
            head = (f"{path}: unrealizable even without any system line (the declarations and "
                    "the environment's lines alone)")
    else:
        head = (f"{path}: realizable; the guarantees rest on these {len(core)} of "
                f"{result.candidates} environment lines (removing any one makes the spec "
                "unrealizable; the others can all go):")
        if not core:
            head = (f"{path}: realizable without any environment line (the guarantees rest on "
                    "no assumption)")
    lines = [head, *(f"  {c.describe()}" for c in core)]
    lines.append(f"({result.checks} solver calls, {result.seconds:.3f} s)")
    return "\n".join(lines)
