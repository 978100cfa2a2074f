"""Command-line interface: ``gr1-synth`` / ``python -m synthesis``.

Each subcommand lives in its own module ``<package>.cmd_<name>`` exposing
``add_arguments(parser)`` and ``run(args) -> int`` (the exit code); this module only
dispatches, importing only the selected subcommand so that start-up stays fast.
:func:`dispatch` is generic and also serves ``hri-sim``. The common ``gr1-synth solve`` command
lines (specs and the three options, spelled out) skip argparse altogether
(:func:`synthesis.cmd_solve.simple_args` gives the very namespace argparse would); any other
command line, help and every error go through argparse as before.

Exit codes shared by all subcommands: 0 success / realizable, 2 input error,
3 unrealizable (or, for ``counter``, realizable), 4 strategy refuted by ``verify``. Memory or
recursion exhausted anywhere in a subcommand is an input error too: ``PATH: out of memory while
running `gr1-synth solve``` on stderr, exit 2, never a traceback.
"""

from __future__ import annotations

import importlib
import os
import sys

from synthesis.errors import BackendUnavailable

TYPE_CHECKING = False  # not typing.TYPE_CHECKING: argparse and typing serve annotations only
if TYPE_CHECKING:
    import argparse
    from collections.abc import Mapping, Sequence
    from typing import Any

_COMMANDS: dict[str, str] = {
    "solve": "Decide realizability of one or more specs (structured Slugs or .slugsin).",
    "strategy": "Synthesize a strategy and export it (json, slugs-json or dot).",
    "verify": "Check an explicit strategy against a spec, independently of the solver.",
    "counter": "Explain an unrealizable spec by a counterstrategy and a losing play.",
    "core": "Minimal set of lines the verdict rests on (unrealizable core, --assumptions).",
    "check": "Well-formedness warnings: vacuity, unsatisfiable guarantees, well-separation.",
    "play": "Play against a spec in the terminal: you the inputs, or the outputs (--as sys).",
}


def _selected(argv: Sequence[str], commands: Mapping[str, str]) -> str | None:
    """The subcommand named on the command line (first non-option word), if any."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in commands else None
    return None


DISTRIBUTION = "hri-cell"
"""The installed distribution whose version ``--version`` prints."""


def version() -> str:
    """The installed version of hri-cell (``"unknown"`` when run from a tree never installed)."""
    from importlib import metadata  # imported only for --version: start-up stays lean

    try:
        return metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def _terminal_columns() -> int:
    """``shutil.get_terminal_size().columns``, without importing shutil (and its archivers).

    The same rule: ``$COLUMNS`` when a positive integer, else the width of the terminal on
    ``sys.__stdout__``, else 80.
    """
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns > 0:
        return columns
    try:
        size = os.get_terminal_size(sys.__stdout__.fileno())  # type: ignore[union-attr]
    except (AttributeError, ValueError, OSError):
        return 80
    return size.columns or 80


_ARGPARSE_TYPES: dict[str, Any] = {}
"""``HelpFormatter`` and ``VersionAction`` below, made (with argparse imported) on first use."""


def _argparse_types() -> dict[str, Any]:
    """The formatter and ``--version`` action classes; imports argparse (only then)."""
    if _ARGPARSE_TYPES:
        return _ARGPARSE_TYPES
    import argparse

    class _HelpFormatter(argparse.HelpFormatter):
        """argparse's formatter, told the width: its own look-up imports shutil, and argparse
        makes a formatter for every ``add_argument`` (to check metavars), help or not."""

        def __init__(self, prog: str, indent_increment: int = 2, max_help_position: int = 24,
                     width: int | None = None) -> None:
            if width is None:
                width = _terminal_columns() - 2  # as HelpFormatter computes it
            super().__init__(prog, indent_increment, max_help_position, width)

    class _VersionAction(argparse.Action):
        """``--version``: prints ``PROG VERSION`` and exits 0 (looks the version up only then)."""

        def __init__(self, option_strings: Sequence[str], dest: str = argparse.SUPPRESS,
                     default: str = argparse.SUPPRESS, help: str | None = None) -> None:
            super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

        def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                     values: object, option_string: str | None = None) -> None:
            print(f"{parser.prog} {version()}")
            parser.exit()

    _ARGPARSE_TYPES.update(HelpFormatter=_HelpFormatter, VersionAction=_VersionAction)
    return _ARGPARSE_TYPES


def build_parser(prog: str, description: str, package: str, commands: Mapping[str, str],
                 argv: Sequence[str] = ()) -> argparse.ArgumentParser:
    """Returns the argument parser; only the selected subcommand's module is imported.

    Args:
        prog: Program name shown in usage lines.
        description: One-line description of the program.
        package: Package holding the ``cmd_<name>`` modules.
        commands: Subcommand name -> help text, in display order.
        argv: The command line (without the program name), used to pick which subcommand's
            options to load. With no subcommand only the overview is built.
    """
    import argparse

    classes = _argparse_types()
    formatter = classes["HelpFormatter"]
    parser = argparse.ArgumentParser(prog=prog, description=description,
                                     formatter_class=formatter)
    parser.add_argument("--version", action=classes["VersionAction"],
                        help="print the version and exit")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    chosen = _selected(argv, commands)
    for name, help_text in commands.items():
        p = sub.add_parser(name, help=help_text, description=help_text,
                           formatter_class=formatter)
        p.set_defaults(_module_name=f"{package}.cmd_{name}")
        if name == chosen:
            importlib.import_module(f"{package}.cmd_{name}").add_arguments(p)
    return parser


def dispatch(prog: str, description: str, package: str, commands: Mapping[str, str],
             argv: Sequence[str] | None = None) -> int:
    """Parses `argv` (default: ``sys.argv[1:]``), runs the subcommand, returns its exit code."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(prog, description, package, commands, args_list)
    args = parser.parse_args(args_list)
    return _run(prog, args)


def _run(prog: str, args: argparse.Namespace) -> int:
    """Runs the parsed command line's subcommand; returns its exit code (see the module doc)."""
    try:
        module = importlib.import_module(args._module_name)
        return int(module.run(args))
    except (MemoryError, RecursionError) as exc:  # resources, not a bug: a clean error, exit 2
        print(f"{_inputs_of(args)}: {_exhausted(exc)} while running `{prog} {args.command}`",
              file=sys.stderr)
        return 2
    except BackendUnavailable as exc:  # a broken environment, not a bug: say so, exit 1
        print(f"{prog}: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `... | head`: the reader left; stop quietly, as Unix tools do
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141


def _exhausted(exc: BaseException) -> str:
    return "out of memory" if isinstance(exc, MemoryError) else \
        "recursion limit reached (input nested too deeply)"


def _inputs_of(args: argparse.Namespace) -> str:
    """The input files named on the command line (for the message), else the program."""
    names: list[str] = []
    for key in ("spec", "specs", "scenario", "strategy"):
        value = getattr(args, key, None)
        names.extend(value if isinstance(value, list) else [value] if value else [])
    return ", ".join(str(n) for n in names) or "input"


PROG = "gr1-synth"


def _skip_collection_at_exit() -> None:
    """Lets the interpreter exit without its final garbage collections over every object.

    Registers :func:`gc.freeze` to run at exit, after the ``atexit`` handlers registered later
    (they run last registered first; logging's, loaded with dd, among them): the collections
    Python makes while it shuts down then skip the objects alive at that point (every module,
    class and function loaded), which cost about 5 ms of a small spec's whole-process CPU
    time, more than the solving.
    Nothing is left to collect that matters: the output is written and flushed, the BDD
    managers are gone, and the memory goes back with the process. Only for the process's own
    command line (``main()`` without `argv`): a program calling :func:`main` in-process
    keeps its exit as it was.
    """
    import atexit
    import gc

    atexit.register(gc.freeze)


def main(argv: Sequence[str] | None = None) -> int:
    """Runs ``gr1-synth`` and returns the process exit code."""
    if argv is None:  # the console script or `python -m synthesis`: this process's own exit
        _skip_collection_at_exit()
    args_list = list(sys.argv[1:] if argv is None else argv)
    if args_list[:1] == ["solve"]:  # the common case, parsed without argparse when plain
        from synthesis.cmd_solve import simple_args

        args = simple_args(args_list[1:])
        if args is not None:
            return _run(PROG, args)  # type: ignore[arg-type]
    return dispatch(PROG, "GR(1) reactive synthesis over BDDs (Slugs-compatible).",
                    "synthesis", _COMMANDS, args_list)


if __name__ == "__main__":
    sys.exit(main())
