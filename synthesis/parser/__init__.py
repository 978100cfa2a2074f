"""Readers for Slugs' structured and ``.slugsin`` GR(1) formats, and a structured-format writer.

Modules: :mod:`~synthesis.parser.source` (text, lines, names), :mod:`~synthesis.parser.reader`
(sections, declarations, clause lines, the format decision), :mod:`~synthesis.parser.infix`
(structured formulas), :mod:`~synthesis.parser.prefix` (Slugs prefix formulas),
:mod:`~synthesis.parser.writer` (structured-format output). This package is their public API.

Both formats share Slugs' section layout: ``[INPUT] [OUTPUT] [ENV_INIT] [SYS_INIT] [ENV_TRANS]
[SYS_TRANS] [ENV_LIVENESS] [SYS_LIVENESS]``; each non-blank, non-comment line of a formula
section is one clause (a conjunct, or one liveness goal). Sections may be empty, missing or
repeated (repeated sections append, in file order).

Structured format (Slugs' ``compiler.py`` / ``grammar.wi``):

- declarations ``a`` (Boolean) and ``x:lo...hi`` / ``x: lo...hi`` (bounded integer);
- infix formulas with ``! ~``, ``& && /\\``, ``| || \\/``, ``^``, ``-> -->``, ``<-> <-->``,
  ``TRUE``, ``FALSE``, ``( )`` (and Slugs' ``[ ]``), primes ``x'``, Slugs' ``next(f)`` / ``X f``
  (primes everything inside), integer terms with ``+`` and comparisons ``= != < <= > >=``.
  Precedence, tightest first: ``+``, comparisons, ``!``, ``&``, ``|``, ``^``, ``->``, ``<->``.
  All binary connectives group from the left, as in Slugs: ``a -> b -> c`` is ``(a -> b) -> c``.
  A comparison is atomic: ``!x = 3`` is ``!(x = 3)`` and ``x + 1 = y`` is ``(x + 1) = y``.
  Integers compare as true numbers; a constant outside a variable's range is kept as it is;
- a line that is a complete Slugs prefix formula over the declared Booleans (``| ! a b'``) is
  read as one, exactly as Slugs' compiler passes such lines through unchanged;
- whole-line ``#`` comments (the comment line directly above a clause becomes its label) and,
  beyond Slugs, trailing ``# ...`` comments.

``.slugsin`` format (Slugs' own reader): Boolean variables only, prefix formulas ``! f``,
``& f g``, ``| f g``, ``^ f g``, ``0``, ``1``, primes ``a'``, and memory buffers
``$ N f0 ... fN-1`` whose value is the last entry, where ``? i`` inside the buffer denotes its
entry ``i`` (the innermost enclosing buffer; only entries already read). Buffer entries are
shared, so the resulting AST is a DAG.

Every problem with the input is reported as :class:`SpecSyntaxError` naming file, line,
column (where one fits) and cause.
"""

from synthesis.errors import SpecSyntaxError
from synthesis.parser.reader import (
    Format,
    detect_format,
    parse_file,
    parse_formula,
    parse_slugsin,
    parse_structured,
)

TYPE_CHECKING = False  # not typing.TYPE_CHECKING
if TYPE_CHECKING:
    from synthesis.parser.writer import format_formula, format_structured, write_structured

__all__ = [
    "Format",
    "SpecSyntaxError",
    "detect_format",
    "format_formula",
    "format_structured",
    "parse_file",
    "parse_formula",
    "parse_slugsin",
    "parse_structured",
    "write_structured",
]

_WRITER_NAMES = frozenset({"format_formula", "format_structured", "write_structured"})


def __getattr__(name: str) -> object:
    """The writer's functions, imported on first use (PEP 562): reading a spec needs none."""
    if name in _WRITER_NAMES:
        from synthesis.parser import writer

        value = getattr(writer, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'synthesis.parser' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_WRITER_NAMES})
