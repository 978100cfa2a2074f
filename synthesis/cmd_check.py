"""``gr1-synth check``: well-formedness warnings (see :mod:`synthesis.wellformed`).

Usage: ``python -m synthesis check SPEC [--json] [--no-blame]``. Checks, without changing the
verdict: assumptions the environment cannot satisfy (the spec is vacuously realizable),
guarantees the system cannot satisfy even with a cooperative environment (and assumptions and
guarantees that cannot hold together), and well-separation (the system must not be able to
force the environment to break its assumptions). ``--json`` prints one object: ``file``,
``vacuous``, ``guarantees_satisfiable``, ``jointly_satisfiable``, ``well_separated``,
``warnings`` (a list of ``{"kind", "message", "lines", "example"}``) and ``seconds``.
Exit code: 0 no warning, 1 warnings, 2 input error.
"""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["EXIT_WARNINGS", "add_arguments", "run"]

EXIT_WARNINGS = 1


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers the options of ``check``."""
    parser.add_argument("spec", metavar="SPEC", help="specification (structured Slugs or .slugsin)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--no-blame", action="store_true",
                        help="do not search for the lines responsible for a warning")


def run(args: argparse.Namespace) -> int:
    """Runs the checks and prints the warnings; returns the exit code."""
    from synthesis.cmd_strategy import EXIT_INPUT_ERROR, EXIT_OK, InputError, load_spec
    from synthesis.errors import at_file
    from synthesis.spec import SpecError
    from synthesis.wellformed import check_spec

    try:
        spec = load_spec(args.spec)
        try:
            report = check_spec(spec, blame=not args.no_blame)
        except SpecError as e:
            raise InputError(at_file(args.spec, e)) from None
    except InputError as e:
        print(e, file=sys.stderr)
        return EXIT_INPUT_ERROR
    if args.json:
        print(json.dumps(report.to_json(args.spec)))
    elif not report.warnings:
        print(f"{args.spec}: no warnings (assumptions satisfiable, guarantees satisfiable, "
              f"well-separated; {report.seconds:.3f} s)")
    else:
        for w in report.warnings:
            print(f"{args.spec}: warning: {w.kind}: {w.message}")
    return EXIT_WARNINGS if report.warnings else EXIT_OK
