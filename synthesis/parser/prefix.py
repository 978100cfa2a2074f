"""Slugs' prefix formulas (``.slugsin`` lines, and prefix lines inside structured files).

``! f``, ``& f g``, ``| f g``, ``^ f g``, ``0``, ``1``, primes ``a'``, and memory buffers
``$ N f0 ... fN-1`` whose value is the last entry, where ``? i`` denotes entry ``i`` of the
innermost enclosing buffer (only entries already read). Parsed iteratively (any depth); buffer
entries are shared, so the result is a DAG.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from synthesis.errors import SynthesisError
from synthesis.expr import BinOp, BoolConst, Expr, Not, Var
from synthesis.parser.source import INT_RE, MAX_DIGITS, Line, Ref, slugs_bit
from synthesis.record import Record, field
from synthesis.spec import Spec

__all__ = ["PREFIX_WORDS", "NotPrefix", "lenient_prefix_ok", "parse_prefix", "prefix_resolver",
           "prefix_tokens"]

PREFIX_WORDS = frozenset({"|", "&", "^", "!", "0", "1", "$", "?"})


class NotPrefix(SynthesisError):
    """Internal: a line is not a valid prefix formula (carries the located error)."""

    def __init__(self, col: int, message: str) -> None:
        super().__init__(message)
        self.col = col
        self.message = message


class _Frame(Record):
    """A prefix operator waiting for its arguments (``$`` frames are memory buffers)."""

    op: str
    arity: int
    col: int
    args: list[Expr] = field(default_factory=list)


def prefix_tokens(ln: Line, *, cut_comment: bool = False) -> list[tuple[str, int]]:
    """Whitespace-separated tokens with 1-based columns (optionally up to a ``#``)."""
    raw = ln.raw.split("#", 1)[0] if cut_comment else ln.raw
    return [(m.group(0), m.start() + 1) for m in re.finditer(r"\S+", raw)]


def _build(f: _Frame) -> Expr:
    """The expression a completed frame stands for."""
    if f.op == "!":
        return Not(f.args[0])
    if f.op == "$":
        return f.args[-1]
    return BinOp(f.op, f.args[0], f.args[1])  # type: ignore[arg-type]


def _count(tokens: list[tuple[str, int]], i: int, what: str, end: int) -> int:
    """The non-negative decimal number at tokens[i]."""
    if i >= len(tokens) or not INT_RE.fullmatch(tokens[i][0]):
        col = tokens[i][1] if i < len(tokens) else end
        raise NotPrefix(col, f"expected a number after {what}")
    if len(tokens[i][0]) > MAX_DIGITS:
        raise NotPrefix(tokens[i][1], "number too long")
    return int(tokens[i][0])


def _recall(stack: list[_Frame], index: int, col: int) -> Expr:
    """``? index``: entry `index` of the innermost memory buffer."""
    for f in reversed(stack):
        if f.op == "$":
            if index >= len(f.args):
                raise NotPrefix(col, f"? {index} recalls a memory entry that has not been "
                                 f"stored yet (buffer has {len(f.args)} so far)")
            return f.args[index]
    raise NotPrefix(col, f"? {index} used outside a $ memory buffer")


def parse_prefix(tokens: list[tuple[str, int]], end: int,
                  resolve: Callable[[str, int], Expr]) -> Expr:
    """Parses one complete prefix formula (iteratively, so deep formulas are fine).

    Raises:
        NotPrefix: Not a valid prefix formula (with the column of the problem).
    """
    stack: list[_Frame] = []
    i = 0
    while True:
        if i >= len(tokens):
            raise NotPrefix(end, "premature end of formula (an operator lacks arguments)")
        tok, col = tokens[i]
        i += 1
        value: Expr
        if tok in ("|", "&", "^"):
            stack.append(_Frame(tok, 2, col))
            continue
        if tok == "!":
            stack.append(_Frame(tok, 1, col))
            continue
        if tok == "$":
            n = _count(tokens, i, "$", end)
            i += 1
            if n == 0:
                raise NotPrefix(col, "a $ memory buffer needs at least one entry")
            stack.append(_Frame("$", n, col))
            continue
        if tok == "?":
            value = _recall(stack, _count(tokens, i, "?", end), col)
            i += 1
        elif tok in ("0", "1"):
            value = BoolConst(tok == "1")
        else:
            value = resolve(tok, col)
        while stack:
            top = stack[-1]
            top.args.append(value)
            if len(top.args) < top.arity:
                break
            stack.pop()
            value = _build(top)
        if not stack:
            if i < len(tokens):
                raise NotPrefix(tokens[i][1], f"stray text after the formula: {tokens[i][0]!r}")
            return value


def prefix_resolver(spec: Spec, refs: list[Ref], *, strict: bool
                     ) -> Callable[[str, int], Expr]:
    """Name lookup for prefix formulas: declared Booleans, optionally primed.

    Outside ``.slugsin`` (`strict` False) Slugs' bit names of integers (``x@0.0.3``, ``x@1``)
    are Booleans too, as in Slugs' compiler.
    """

    def resolve(tok: str, col: int) -> Expr:
        primed = tok.endswith("'")
        name = tok[:-1] if primed else tok
        try:
            var = spec.var(name)
        except KeyError:
            bit = None if strict else slugs_bit(spec, name, primed)
            if bit is not None:
                refs.append(Ref(bit.name, primed, col))
                return bit
            hint = " (did you mean '&'?)" if strict and tok == "&&" else ""
            raise NotPrefix(col, f"undeclared variable {name}{hint}") from None
        if not var.is_bool:
            raise NotPrefix(col, f"integer variable {name} in a prefix formula")
        refs.append(Ref(name, primed, col))
        return Var(name, primed)

    return resolve


def lenient_prefix_ok(ln: Line) -> bool:
    """True if the line is syntactically a prefix formula (any word counts as a variable)."""

    def resolve(tok: str, col: int) -> Expr:
        if "(" in tok or ")" in tok or tok.startswith("?"):
            raise NotPrefix(col, "not a name")
        return Var(tok.rstrip("'"), tok.endswith("'"))

    try:
        parse_prefix(prefix_tokens(ln), len(ln.raw) + 1, resolve)
    except NotPrefix:
        return False
    return True
