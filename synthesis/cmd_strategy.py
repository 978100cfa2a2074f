"""``gr1-synth strategy``: synthesize a strategy and export it (json, slugs-json or dot).

Usage: ``python -m synthesis strategy SPEC [--robotics] [--prefer EXPR ...]
--format json|slugs-json|dot --out FILE``. Exit code: 0 written, 2 input error
(``PATH:LINE:COL: message`` on stderr), 3 unrealizable.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Any

from synthesis.errors import InputError

__all__ = ["EXIT_INPUT_ERROR", "EXIT_OK", "EXIT_UNREALIZABLE", "InputError", "add_arguments",
           "load_spec", "run"]

EXIT_OK = 0
EXIT_INPUT_ERROR = 2
EXIT_UNREALIZABLE = 3


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Registers the options of ``strategy``."""
    parser.add_argument("spec", metavar="SPEC", help="specification (structured Slugs or .slugsin)")
    parser.add_argument("--robotics", action="store_true",
                        help="Slugs' --sysInitRoboticsSemantics for the initial states")
    parser.add_argument("--prefer", action="append", default=[], metavar="EXPR",
                        help="preference over the next state, e.g. \"Go' = RS'\" (repeatable; "
                             "applied in order whenever some winning move satisfies it)")
    parser.add_argument("--format", choices=("json", "slugs-json", "dot"), default="json",
                        help="export format (default: json)")
    parser.add_argument("--out", metavar="FILE", default="-", help="output file (default: stdout)")
    parser.add_argument("--initial", choices=("all", "chosen"), default="all",
                        help="initial nodes: every winning initial state (default, as Slugs) or "
                             "the controller's one choice per initial input")


def load_spec(path: str) -> Any:
    """Parses and checks a spec file.

    Raises:
        InputError: Any input problem, formatted with file and line.
    """
    from synthesis.cmd_solve import format_error
    from synthesis.game import check_sections
    from synthesis.parser import SpecSyntaxError, parse_file
    from synthesis.spec import SpecError

    try:
        spec = parse_file(path)
        check_sections(spec)
    except (SpecSyntaxError, SpecError, OSError, UnicodeDecodeError, RecursionError) as e:
        raise InputError(format_error(path, e)) from None
    return spec


def _preferences(spec: Any, texts: list[str]) -> list[Any]:
    from synthesis.parser import SpecSyntaxError, parse_formula
    from synthesis.spec import SpecError

    out = []
    for k, text in enumerate(texts, 1):
        try:
            out.append(parse_formula(text, spec, path=f"--prefer #{k}"))
        except (SpecSyntaxError, SpecError) as e:
            raise InputError(str(e)) from None
    return out


def _write(text: str, out: str) -> None:
    if out == "-":
        sys.stdout.write(text)
        return
    try:
        with open(out, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as e:
        raise InputError(f"{out}:0: cannot write: {e.strerror or e}") from None


def _stream(machine_walk: Any, fmt: str, out: str) -> tuple[int, int, int]:
    """Writes the machine node by node (see :func:`synthesis.explicit.write_stream`).

    A file is written under a temporary name beside it and renamed when complete, so an
    interrupted export never leaves a truncated strategy (nor destroys an older one).
    """
    from synthesis.explicit import write_stream

    if out == "-":
        nodes, edges = write_stream(machine_walk, fmt, sys.stdout)
        return nodes, edges, len(machine_walk.initial)
    tmp = f"{out}.partial"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            nodes, edges = write_stream(machine_walk, fmt, f)
        os.replace(tmp, out)
    except OSError as e:
        raise InputError(f"{out}:0: cannot write: {e.strerror or e}") from None
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return nodes, edges, len(machine_walk.initial)


def run(args: argparse.Namespace) -> int:
    """Synthesizes and exports; returns the exit code."""
    from synthesis.errors import at_file
    from synthesis.spec import SpecError
    from synthesis.strategy import Unrealizable, explicit, synthesize, walk

    start = time.perf_counter()
    try:
        spec = load_spec(args.spec)
        prefs = _preferences(spec, args.prefer)
        try:
            controller = synthesize(spec, robotics=args.robotics, preferences=prefs)
        except SpecError as e:
            raise InputError(at_file(args.spec, e)) from None
        if args.format == "dot":
            machine = explicit(controller, all_initial=args.initial == "all")
            try:
                text = machine.to_dot()
            except ValueError as e:
                raise InputError(f"{args.spec}:0: {e}; use --format json") from None
            _write(text, args.out)
            counts = (len(machine), machine.n_edges, len(machine.initial))
        else:
            counts = _stream(walk(controller, all_initial=args.initial == "all"), args.format,
                             args.out)
    except InputError as e:
        print(e, file=sys.stderr)
        return EXIT_INPUT_ERROR
    except Unrealizable as e:
        print(f"{e}; no strategy written (see `gr1-synth counter {args.spec}`)", file=sys.stderr)
        return EXIT_UNREALIZABLE
    seconds = time.perf_counter() - start
    where = "stdout" if args.out == "-" else args.out
    nodes, edges, initial = counts
    print(f"{args.spec}: strategy with {nodes} nodes, {edges} transitions, "
          f"{initial} initial; {args.format} written to {where} in {seconds:.3f} s",
          file=sys.stderr)
    return EXIT_OK
