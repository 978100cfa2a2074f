"""Every exception the synthesis package raises on purpose, under one base: :class:`SynthesisError`.

``except SynthesisError`` catches them all. Each keeps the base classes it had before this
module existed (a :class:`SpecError` is still a ``ValueError``), so code that catches the old
bases keeps working. The classes are also importable from the modules that raise them
(``synthesis.parser.SpecSyntaxError``, ``synthesis.strategy.Unrealizable``, ...).

This module imports nothing from the package, so importing it is cheap. :func:`at_file` (not in
``__all__``, which lists the exceptions only) formats an error's message with its file.
"""

from __future__ import annotations

TYPE_CHECKING = False  # not typing.TYPE_CHECKING: importing typing would cost ~15 ms here
if TYPE_CHECKING:
    from collections.abc import Mapping
    from typing import Any

    from synthesis.spec import Clause

__all__ = [
    "AssumptionViolation",
    "BackendUnavailable",
    "InputError",
    "SpecError",
    "SpecSyntaxError",
    "StrategyFormatError",
    "SynthesisError",
    "Unrealizable",
]


class SynthesisError(Exception):
    """Base of every exception raised on purpose by the synthesis package."""


class SpecError(SynthesisError, ValueError):
    """A specification is ill-formed (a semantic error found after parsing)."""


class SpecSyntaxError(SynthesisError):
    """Bad specification input, located by file, line and column.

    Attributes:
        path: The file (or a pseudo name such as ``<string>``).
        line: 1-based line number.
        col: 1-based column, or None where no column fits.
        message: The cause.
    """

    def __init__(self, path: str, line: int, col: int | None, message: str) -> None:
        self.path = str(path)
        self.line = line
        self.col = col
        self.message = message
        super().__init__(str(self))

    def __str__(self) -> str:
        if self.col is None:
            return f"{self.path}:{self.line}: {self.message}"
        return f"{self.path}:{self.line}:{self.col}: {self.message}"

    def __reduce__(self) -> tuple[type, tuple[str, int, int | None, str]]:
        return (SpecSyntaxError, (self.path, self.line, self.col, self.message))


class BackendUnavailable(SynthesisError, ImportError):
    """No BDD backend can be imported (``dd`` missing or broken in this environment)."""


class Unrealizable(SynthesisError):
    """The specification is unrealizable; no strategy exists."""


class AssumptionViolation(SynthesisError):
    """The environment's inputs break its assumptions (ENV_INIT or ENV_TRANS).

    Attributes:
        clause: The violated spec line.
        state: The current full valuation (empty for an initial violation).
        inputs: The offending inputs.
        section: ``ENV_INIT`` or ``ENV_TRANS``.
    """

    def __init__(self, clause: Clause, state: Mapping[str, Any], inputs: Mapping[str, Any],
                 section: str = "ENV_TRANS") -> None:
        self.clause = clause
        self.state = dict(state)
        self.inputs = dict(inputs)
        self.section = section
        shown = ", ".join(f"{k}={v}" for k, v in self.inputs.items())
        super().__init__(f"inputs ({shown}) break {section} {clause.describe()}")

    def __reduce__(self) -> tuple[type, tuple[Any, ...]]:
        return (AssumptionViolation, (self.clause, self.state, self.inputs, self.section))


class StrategyFormatError(SynthesisError, ValueError):
    """A strategy file cannot be read as a strategy for the spec."""


class InputError(SynthesisError):
    """Bad command-line input, already formatted as ``PATH:LINE[:COL]: message``."""


def at_file(path: str, error: BaseException | str) -> str:
    """The message of an input error with its file: ``PATH: message``.

    For errors found after parsing (a :class:`SpecError` of the whole spec: no line applies,
    so none is printed, not a line 0). A message that already names its location
    (``PATH:...`` or ``FILE:LINE[:COL]: ...``, e.g. a :class:`SpecSyntaxError` or a
    SpecError naming a clause's line) is returned unchanged.
    """
    text = str(error)
    if text.startswith(f"{path}:") or _has_location(text):
        return text
    return f"{path}: {text}"


def _has_location(text: str) -> bool:
    head = text.split(" ", 1)[0]
    parts = head.rstrip(":").split(":")
    return len(parts) >= 2 and parts[1].isdigit()
