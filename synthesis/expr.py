"""Spec expressions: the AST, builders, the printer and the evaluator (one module for all four).

Expressions are Boolean formulas (:class:`BoolConst`, :class:`Var` of a Boolean variable,
:class:`Not`, :class:`BinOp`, :class:`Compare`) and integer terms (:class:`IntConst`,
:class:`Var` of an integer variable, :class:`Add`). Integer arithmetic is exact (no
wrap-around), as in Slugs. Nodes are frozen records (:mod:`synthesis.record`: frozen dataclass
semantics) compared structurally; ``.slugsin`` memory buffers make an AST a DAG (shared
subtrees), so everything here walks it iteratively, memoised on node identity: any depth, shared
sub-DAGs visited once.

- builders: :func:`fold`, :func:`conjoin`, :func:`disjoin` (left-nested, as Slugs groups);
- walking: :func:`children`, :func:`variables_of`, :func:`primed_vars`;
- printing: :func:`format_expr` in three styles (compact for messages, parenthesized for the
  file writer, reference for generated clause texts);
- evaluating: :func:`evaluate`, explicit over values (no BDDs), short-circuiting.

:mod:`synthesis.spec` re-exports the node classes with the Spec data model.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Literal

from synthesis.record import Record

__all__ = [
    "Add",
    "BinOp",
    "Bit",
    "BoolConst",
    "BoolOp",
    "CmpOp",
    "Compare",
    "Expr",
    "IntConst",
    "Not",
    "Style",
    "Valuation",
    "Var",
    "children",
    "conjoin",
    "disjoin",
    "evaluate",
    "fold",
    "format_expr",
    "primed_vars",
    "variables_of",
]

Valuation = Mapping[str, int | bool]
"""Variable name -> value (bool for Boolean variables, int for integer variables)."""

BoolOp = Literal["&", "|", "->", "<->", "^"]
CmpOp = Literal["=", "!=", "<", "<=", ">", ">="]


# --------------------------------------------------------------------------- the AST


class BoolConst(Record, frozen=True):
    """TRUE or FALSE."""

    value: bool


class IntConst(Record, frozen=True):
    """An integer literal."""

    value: int


class Var(Record, frozen=True):
    """A reference to a declared variable, current (``x``) or next-state (``x'``)."""

    name: str
    primed: bool = False


class Bit(Record, frozen=True):
    """One bit of an integer variable's Slugs encoding, as a Boolean (Slugs' bit names).

    Bit `index` of the unsigned number ``v - lo`` of ``v:lo...hi``, named ``v@0.lo.hi`` (index
    0) or ``v@index`` as Slugs' structured compiler names it; a spec may use these names in
    formulas, as Slugs allows.
    """

    name: str
    index: int
    lo: int
    hi: int
    primed: bool = False

    @property
    def bit_name(self) -> str:
        """Slugs' name of the bit (unprimed)."""
        if self.index == 0:
            return f"{self.name}@0.{self.lo}.{self.hi}"
        return f"{self.name}@{self.index}"


class Not(Record, frozen=True):
    """Boolean negation."""

    arg: Expr


class BinOp(Record, frozen=True):
    """A binary Boolean connective: ``&``, ``|``, ``->``, ``<->`` or ``^`` (xor)."""

    op: BoolOp
    left: Expr
    right: Expr


class Compare(Record, frozen=True):
    """An integer comparison ``left op right``; both sides are integer terms."""

    op: CmpOp
    left: Expr
    right: Expr


class Add(Record, frozen=True):
    """Exact integer addition of two integer terms."""

    left: Expr
    right: Expr


Expr = BoolConst | IntConst | Var | Bit | Not | BinOp | Compare | Add


# --------------------------------------------------------------------------- builders


def fold(op: BoolOp, items: Sequence[Expr]) -> Expr:
    """``((a op b) op c) ...``, left-nested as Slugs groups a chain (`items` non-empty)."""
    if not items:
        raise ValueError(f"fold({op!r}) needs at least one operand")
    out = items[0]
    for x in items[1:]:
        out = BinOp(op, out, x)
    return out


def conjoin(exprs: Sequence[Expr]) -> Expr:
    """The left-nested conjunction of `exprs` (TRUE when empty)."""
    return fold("&", exprs) if exprs else BoolConst(True)


def disjoin(exprs: Sequence[Expr]) -> Expr:
    """The left-nested disjunction of `exprs` (FALSE when empty)."""
    return fold("|", exprs) if exprs else BoolConst(False)


# --------------------------------------------------------------------------- walking


def children(e: Expr) -> tuple[Expr, ...]:
    """The direct subexpressions of `e` (operands), left to right."""
    if isinstance(e, Not):
        return (e.arg,)
    if isinstance(e, BinOp | Compare | Add):
        return (e.left, e.right)
    return ()


def variables_of(e: Expr) -> set[tuple[str, bool]]:
    """The set of (name, primed) pairs referenced by `e` (DAG-safe)."""
    out: set[tuple[str, bool]] = set()
    seen: set[int] = set()
    stack = [e]
    while stack:
        n = stack.pop()
        if id(n) in seen:
            continue
        seen.add(id(n))
        if isinstance(n, Var | Bit):
            out.add((n.name, n.primed))
        stack.extend(children(n))
    return out


def primed_vars(e: Expr) -> set[str]:
    """Names of the variables `e` references primed."""
    return {name for name, p in variables_of(e) if p}


# --------------------------------------------------------------------------- evaluation

_COMPARE = {
    "=": lambda a, b: a == b, "!=": lambda a, b: a != b, "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b,
}
_SHORT = {"&": False, "|": True, "->": False}
"""For the short-circuiting connectives: the left value that decides the result alone."""


def evaluate(e: Expr, cur: Valuation, nxt: Valuation | None = None) -> bool | int:
    """Evaluates `e` explicitly over integer/Boolean values (no BDDs).

    Iterative (any depth), each shared sub-DAG evaluated once; ``&``, ``|`` and ``->`` read
    their right operand only when the left one does not decide, so a variable on an unread
    side needs no value.

    Args:
        e: The expression.
        cur: Values of the current state (unprimed references).
        nxt: Values of the next state (primed references); required if `e` reads any.

    Returns:
        A bool for formulas, an int for integer terms.

    Raises:
        KeyError: A referenced variable has no value (or `nxt` is None for a primed one).
    """
    memo: dict[int, bool | int] = {}
    stack: list[tuple[Expr, int]] = [(e, 0)]
    while stack:
        n, stage = stack.pop()
        k = id(n)
        if k in memo:
            continue
        if isinstance(n, BoolConst | IntConst):
            memo[k] = n.value
        elif isinstance(n, Var):
            src = nxt if n.primed else cur
            if src is None:
                raise KeyError(f"{n.name}' (no next state given)")
            memo[k] = src[n.name]
        elif isinstance(n, Bit):
            src = nxt if n.primed else cur
            if src is None:
                raise KeyError(f"{n.bit_name}' (no next state given)")
            memo[k] = (int(src[n.name]) - n.lo) >> n.index & 1 == 1
        elif isinstance(n, Not):
            if stage == 0:
                stack += ((n, 1), (n.arg, 0))
            else:
                memo[k] = not memo[id(n.arg)]
        elif isinstance(n, BinOp) and n.op in _SHORT:
            if stage == 0:
                stack += ((n, 1), (n.left, 0))
            elif stage == 1:
                a = bool(memo[id(n.left)])
                if a == _SHORT[n.op]:
                    memo[k] = a if n.op != "->" else True
                else:
                    stack += ((n, 2), (n.right, 0))
            else:
                memo[k] = bool(memo[id(n.right)])
        elif stage == 0:
            stack += ((n, 1), (n.right, 0), (n.left, 0))  # type: ignore[union-attr]
        else:
            a, b = memo[id(n.left)], memo[id(n.right)]  # type: ignore[union-attr]
            if isinstance(n, Add):
                memo[k] = int(a) + int(b)
            elif isinstance(n, Compare):
                memo[k] = _COMPARE[n.op](int(a), int(b))
            else:
                memo[k] = bool(a) == bool(b) if n.op == "<->" else bool(a) != bool(b)
    return memo[id(e)]


# --------------------------------------------------------------------------- printing

Style = Literal["compact", "parenthesized", "reference"]

_NAME_RE = re.compile(r"[A-Za-z_.@][A-Za-z0-9_.@]*", re.ASCII)
_KEYWORDS = frozenset({"TRUE", "FALSE"})
_PREC = {"<->": 1, "->": 2, "^": 3, "|": 4, "&": 5}
"""Binding strength of the connectives, as in the structured-format parser."""
_CMP_PREC, _ADD_PREC, _NOT_PREC, _ATOM_PREC = 6, 7, 9, 10
_FLAT_OPS = frozenset({"&", "|", "^"})


def format_expr(e: Expr, *, style: Style = "compact") -> str:
    """Structured-Slugs text of an expression; Slugs and our parser read it back as `e`.

    Styles:

    - ``compact`` (default; messages, monitors): as few parentheses as precedence allows.
      Binary connectives group from the left, so a right operand of the same precedence is
      parenthesized: ``a | b -> c' & !d``.
    - ``parenthesized`` (the file writer, :func:`synthesis.parser.format_formula`): every
      connective and comparison in parentheses, chains of one of ``& | ^ +`` printed flat,
      names checked to be writable: ``((a | b) -> (c' & !d))``.
    - ``reference`` (generated clause texts, as in the paper game's reference file): binary
      connectives in parentheses, negation as ``!(...)``, comparisons and sums bare:
      ``((a | b) -> (c' & !(d)))``.

    Iterative and linear in the output: any depth. Shared sub-DAGs print expanded (the file
    writer has a linear form for Boolean DAGs).

    Raises:
        ValueError: (``parenthesized``) a name the format cannot express, or an integer term
            where a formula belongs or the other way round.
    """
    expand = _EXPAND[style]
    out: list[str] = []
    work: list[str | tuple[Expr, int]] = [(e, _ANY)]
    while work:
        item = work.pop()
        if isinstance(item, str):
            out.append(item)
        else:
            work.extend(reversed(expand(*item)))
    return "".join(out)


_Piece = str | tuple[Expr, int]
_ANY, _FORMULA, _TERM = -1, 1, 0
"""Expected kinds of the parenthesized style (which rejects terms used as formulas and back)."""


def _compact(n: Expr, need: int) -> list[_Piece]:
    """Pieces of `n` where the context needs binding strength `need` (else parentheses)."""
    if isinstance(n, Bit):
        return [n.bit_name + ("'" if n.primed else "")]
    if isinstance(n, BoolConst):
        return ["TRUE" if n.value else "FALSE"]
    if isinstance(n, IntConst):
        return [str(n.value)]
    if isinstance(n, Var):
        return [n.name + ("'" if n.primed else "")]
    pieces: list[_Piece]
    if isinstance(n, Not):
        prec, pieces = _NOT_PREC, ["!", (n.arg, _NOT_PREC)]
    elif isinstance(n, Add):
        prec, pieces = _ADD_PREC, [(n.left, _ADD_PREC), " + ", (n.right, _ADD_PREC + 1)]
    elif isinstance(n, Compare):
        prec, pieces = _CMP_PREC, [(n.left, _ADD_PREC), f" {n.op} ", (n.right, _ADD_PREC)]
    else:
        prec = _PREC[n.op]
        pieces = [(n.left, prec), f" {n.op} ", (n.right, prec + 1)]
    return ["(", *pieces, ")"] if prec < need else pieces


def _parenthesized(n: Expr, kind: int) -> list[_Piece]:
    if isinstance(n, Var):
        if not _NAME_RE.fullmatch(n.name) or n.name in _KEYWORDS or "@" in n.name:
            raise ValueError(f"variable name {n.name!r} cannot be written in structured format"
                             + (" ('@' marks Slugs' bit names)" if "@" in n.name else ""))
        return [n.name + ("'" if n.primed else "")]
    if isinstance(n, Bit):
        if kind == _TERM:
            raise ValueError(f"not an integer term: {n!r}")
        return [n.bit_name + ("'" if n.primed else "")]
    is_term = isinstance(n, IntConst | Add)
    if kind != _ANY and is_term != (kind == _TERM):
        raise ValueError(f"not {'an integer term' if kind == _TERM else 'a formula'}: {n!r}")
    if isinstance(n, BoolConst):
        return ["TRUE" if n.value else "FALSE"]
    if isinstance(n, IntConst):
        return [str(n.value)]
    if isinstance(n, Not):
        return ["!", (n.arg, _FORMULA)]
    if isinstance(n, Compare):
        return ["(", (n.left, _TERM), f" {n.op} ", (n.right, _TERM), ")"]
    parts = _chain(n)
    pieces: list[_Piece] = []
    for k, p in enumerate(parts):
        if k:
            pieces.append(" + " if isinstance(n, Add) else f" {n.op} ")  # type: ignore[union-attr]
        if isinstance(n, Add):  # sums print flat, never starting with a parenthesis (Slugs)
            pieces.extend(["(", (p, _TERM), ")"] if isinstance(p, Add) else [(p, _TERM)])
        else:
            pieces.append((p, _FORMULA))
    return pieces if isinstance(n, Add) else ["(", *pieces, ")"]


def _chain(n: Expr) -> list[Expr]:
    """Operands of the left-nested chain of `n`'s operator (``+`` or one of ``& | ^``)."""
    if not (isinstance(n, Add) or (isinstance(n, BinOp) and n.op in _FLAT_OPS)):
        return list(children(n))
    parts: list[Expr] = []
    node: Expr = n
    while type(node) is type(n) and getattr(node, "op", None) == getattr(n, "op", None):
        parts.append(node.right)  # type: ignore[union-attr]
        node = node.left  # type: ignore[union-attr]
    parts.append(node)
    return parts[::-1]


def _reference(n: Expr, _: int) -> list[_Piece]:
    if isinstance(n, Bit):
        return [n.bit_name + ("'" if n.primed else "")]
    if isinstance(n, BoolConst):
        return ["TRUE" if n.value else "FALSE"]
    if isinstance(n, IntConst):
        return [str(n.value)]
    if isinstance(n, Var):
        return [n.name + ("'" if n.primed else "")]
    if isinstance(n, Not):
        return ["!(", (n.arg, 0), ")"]
    if isinstance(n, Add):
        return [(n.left, 0), " + ", (n.right, 0)]
    if isinstance(n, Compare):
        return [(n.left, 0), f" {n.op} ", (n.right, 0)]
    return ["(", (n.left, 0), f" {n.op} ", (n.right, 0), ")"]  # type: ignore[union-attr]


_EXPAND = {"compact": _compact, "parenthesized": _parenthesized, "reference": _reference}
