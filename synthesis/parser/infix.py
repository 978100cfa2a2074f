"""Slugs' structured-format infix formulas: tokenizer and recursive-descent parser.

Precedence, tightest first: ``+``, comparisons, ``!``, ``&``, ``|``, ``^``, ``->``, ``<->``;
all binary connectives group from the left, as in Slugs. See :mod:`synthesis.parser`.
"""

from __future__ import annotations

from synthesis.errors import SpecSyntaxError
from synthesis.expr import Add, BinOp, BoolConst, Compare, Expr, IntConst, Not, Var
from synthesis.parser.source import INT_RE, KEYWORDS, MAX_DIGITS, NAME_RE, Line, Ref, slugs_bit
from synthesis.record import Record
from synthesis.spec import Spec

__all__ = ["parse_infix", "tokenize"]

_NEXT_WORDS = frozenset({"next", "X"})
_TEMPORAL_WORDS = frozenset({"F", "G", "U", "W"})

_OPERATORS = (
    ("<-->", "<->"), ("-->", "->"), ("<->", "<->"), ("->", "->"), ("&&", "&"), ("||", "|"),
    ("/\\", "&"), ("\\/", "|"), ("!=", "!="), ("<=", "<="), (">=", ">="), ("()", "next"),
    ("[]", "G"), ("<>", "F"), ("!", "!"),
    ("~", "!"), ("&", "&"), ("|", "|"), ("^", "^"), ("(", "("), (")", ")"), ("[", "["),
    ("]", "]"), ("+", "+"), ("=", "="), ("<", "<"), (">", ">"), ("-", "-"), ("*", "*"),
)
"""Spellings (longest first) and the token kind each stands for. As in Slugs' grammar, whose
tokens are single characters, a multi-character operator may have spaces inside: ``x < = 3``,
``a - > b``, ``a & & b``, ``x ! = 3``. ``( )`` is Slugs' spelling of next; ``[ ]`` (G) and
``< >`` (F) are its temporal operators, which GR(1) clauses cannot use."""
_OPERATORS_BY_FIRST: dict[str, tuple[tuple[str, str], ...]] = {}
"""First character -> the spellings starting with it, in the order of :data:`_OPERATORS`."""
for _spelling, _kind in _OPERATORS:
    _OPERATORS_BY_FIRST[_spelling[0]] = (*_OPERATORS_BY_FIRST.get(_spelling[0], ()),
                                         (_spelling, _kind))
del _spelling, _kind


def _match_operator(s: str, i: int) -> tuple[str, int] | None:
    """(kind, end) of the first spelling of :data:`_OPERATORS` at ``s[i]``, whitespace
    (``str.isspace``, what ``\\s`` matches) allowed between its characters; None if none.

    What matching each spelling as the regular expression ``c1\\s*c2\\s*...`` in turn gives
    (no spelling has a space in it), without compiling 29 expressions at import.
    """
    for spelling, kind in _OPERATORS_BY_FIRST.get(s[i], ()):
        j = i + 1
        for c in spelling[1:]:
            while j < len(s) and s[j].isspace():
                j += 1
            if j == len(s) or s[j] != c:
                break
            j += 1
        else:
            return kind, j
    return None


_CMP_OPS = frozenset({"=", "!=", "<", "<=", ">", ">="})
_BINARY_LEVELS = (("<->",), ("->",), ("^",), ("|",), ("&",))


class _Tok(Record, frozen=True):
    """An infix token: kind (``name``, ``int``, ``end`` or the canonical operator)."""

    kind: str
    text: str
    col: int
    primed: bool = False


def tokenize(ln: Line, path: str, stop_at_comment: bool = True) -> list[_Tok]:
    """Tokens of one structured-format formula line (columns are 1-based)."""
    s = ln.raw
    toks: list[_Tok] = []
    i = 0
    while i < len(s):
        c = s[i]
        if c.isspace():
            i += 1
            continue
        if c == "#" and stop_at_comment:
            break
        m = NAME_RE.match(s, i)
        if m:
            j = m.end()
            primed = j < len(s) and s[j] == "'"
            if primed and j + 1 < len(s) and s[j + 1] == "'":
                raise SpecSyntaxError(path, ln.number, j + 2, "double prime")
            if m.group(0) == "LEASTSIGNIFICANTBITOVERWRITES":  # a keyword in Slugs' lexer
                raise SpecSyntaxError(path, ln.number, i + 1, "Slugs' bit-splicing operator "
                                      "LEASTSIGNIFICANTBITOVERWRITES is not supported")
            toks.append(_Tok("name", m.group(0), i + 1, primed))
            i = j + (1 if primed else 0)
            continue
        m = INT_RE.match(s, i)
        if m:
            if len(m.group(0)) > MAX_DIGITS:
                raise SpecSyntaxError(path, ln.number, i + 1, "number too long")
            toks.append(_Tok("int", m.group(0), i + 1))
            i = m.end()
            continue
        op = _match_operator(s, i)
        if op is not None:
            kind, j = op
            toks.append(_Tok(kind, s[i:j], i + 1))
            i = j
        else:
            what = repr(c) if c.isprintable() else f"U+{ord(c):04X}"
            raise SpecSyntaxError(path, ln.number, i + 1, f"unexpected character {what}")
    toks.append(_Tok("end", "", len(s.rstrip()) + 1))
    return toks


class _Node(Record, frozen=True):
    """A parsed subexpression with its type and first column."""

    expr: Expr
    is_bool: bool
    col: int


class _InfixParser:
    """Recursive-descent parser for one structured-format formula (Slugs' grammar)."""

    def __init__(self, toks: list[_Tok], spec: Spec, ln: Line, path: str) -> None:
        self.toks = toks
        self.pos = 0
        self.spec = spec
        self.ln = ln
        self.path = path
        self.in_next = False
        self.refs: list[Ref] = []

    # ----------------------------------------------------------------- helpers
    def error(self, col: int, message: str) -> SpecSyntaxError:
        """A located error on the current line."""
        return SpecSyntaxError(self.path, self.ln.number, col, message)

    @property
    def tok(self) -> _Tok:
        """The current token."""
        return self.toks[self.pos]

    def advance(self) -> _Tok:
        """Consumes and returns the current token."""
        t = self.toks[self.pos]
        self.pos += 1
        return t

    def want_bool(self, n: _Node, where: str) -> Expr:
        """The node's expression, which must be a formula."""
        if not n.is_bool:
            raise self.error(n.col, f"integer expression used as a formula {where}")
        return n.expr

    def want_int(self, n: _Node, where: str) -> Expr:
        """The node's expression, which must be an integer term."""
        if n.is_bool:
            what = (f"Boolean variable {n.expr.name}" if isinstance(n.expr, Var)
                    else "a Boolean formula")
            raise self.error(n.col, f"{what} used as a number {where} (Booleans cannot be "
                             "compared or added; use <-> for Booleans)")
        return n.expr

    # ----------------------------------------------------------------- grammar
    def formula(self) -> Expr:
        """The whole line: one Boolean formula and nothing after it."""
        n = self.binary(0)
        if self.tok.kind != "end":
            t = self.tok
            msg = "unbalanced parentheses: ')' without '('" if t.kind in (")", "]") \
                else f"unexpected {t.text!r} after a complete formula"
            raise self.error(t.col, msg)
        return self.want_bool(n, "(the line must be a Boolean formula)")

    def binary(self, level: int) -> _Node:
        """Binary connectives by precedence level, all grouping from the left."""
        if level == len(_BINARY_LEVELS):
            return self.unary()
        ops = _BINARY_LEVELS[level]
        left = self.binary(level + 1)
        while self.tok.kind in ops:
            op = self.advance()
            right = self.binary(level + 1)
            where = f"with {op.text!r}"
            expr = BinOp(op.kind, self.want_bool(left, where),  # type: ignore[arg-type]
                         self.want_bool(right, where))
            left = _Node(expr, True, left.col)
        return left

    def unary(self) -> _Node:
        """Negation and Slugs' next operator; otherwise a comparison."""
        t = self.tok
        if t.kind == "!":
            self.advance()
            arg = self.unary()
            return _Node(Not(self.want_bool(arg, f"after {t.text!r}")), True, t.col)
        if t.kind in ("G", "F"):
            raise self.error(t.col, f"temporal operator {t.kind} ({t.text!r}) is not supported "
                             "in GR(1) clauses")
        if t.kind == "next" or (t.kind == "name" and t.text in _NEXT_WORDS and not t.primed
                                and not _declared(self.spec, t.text)):
            self.advance()
            if self.in_next:
                raise self.error(t.col, "nested next operators are not allowed")
            self.in_next = True
            arg = self.unary()
            self.in_next = False
            return _Node(self.want_bool(arg, f"after {t.text!r}"), True, t.col)
        return self.comparison()

    def comparison(self) -> _Node:
        """``term cmp term`` (non-associative) or a lone term/atom."""
        left = self.sum()
        if self.tok.kind not in _CMP_OPS:
            return left
        op = self.advance()
        right = self.sum()
        where = f"in comparison {op.text!r}"
        expr = Compare(op.kind, self.want_int(left, where),  # type: ignore[arg-type]
                       self.want_int(right, where))
        if self.tok.kind in _CMP_OPS:
            raise self.error(self.tok.col, "comparisons cannot be chained; use &")
        return _Node(expr, True, left.col)

    def sum(self) -> _Node:
        """Integer addition (left-grouped); ``-`` and ``*`` are rejected as Slugs does."""
        left = self.primary()
        while self.tok.kind in ("+", "-", "*"):
            op = self.advance()
            if op.kind != "+":
                word = "subtraction" if op.kind == "-" else "multiplication"
                raise self.error(op.col, f"{word} is not supported (Slugs has only +)")
            right = self.primary()
            expr = Add(self.want_int(left, "with '+'"), self.want_int(right, "with '+'"))
            left = _Node(expr, False, left.col)
        return left

    def primary(self) -> _Node:
        """Parentheses, constants, numbers and variable references."""
        t = self.advance()
        if t.kind in ("(", "["):
            inner = self.binary(0)
            close = ")" if t.kind == "(" else "]"
            if self.tok.kind != close:
                raise self.error(t.col, f"unbalanced parentheses: {t.text!r} is never closed"
                                 if self.tok.kind == "end" else
                                 f"expected {close!r} (to close {t.text!r} at column {t.col}), "
                                 f"found {self.tok.text!r}")
            self.advance()
            return _Node(inner.expr, inner.is_bool, t.col)
        if t.kind == "int":
            return _Node(IntConst(int(t.text)), False, t.col)
        if t.kind == "-" and self.tok.kind == "int":
            return _Node(IntConst(-int(self.advance().text)), False, t.col)
        if t.kind == "name":
            return self.reference(t)
        if t.kind == "end":
            raise self.error(t.col, "premature end of formula")
        raise self.error(t.col, f"unexpected {t.text!r}")

    def reference(self, t: _Tok) -> _Node:
        """A keyword or a declared variable (primed by ``'`` or by an enclosing next)."""
        if t.text in KEYWORDS:
            if t.primed:
                raise self.error(t.col, f"the constant {t.text} cannot be primed")
            return _Node(BoolConst(t.text == "TRUE"), True, t.col)
        if t.primed and self.in_next:
            raise self.error(t.col, f"{t.text}' is primed inside next(...)")
        primed = t.primed or self.in_next
        try:
            var = self.spec.var(t.text)
        except KeyError:
            bit = slugs_bit(self.spec, t.text, primed)
            if bit is not None:  # Slugs' name of an integer's bit: a Boolean
                self.refs.append(Ref(bit.name, primed, t.col))
                return _Node(bit, True, t.col)
            if t.text in _TEMPORAL_WORDS:
                raise self.error(t.col, f"temporal operator {t.text} is not supported in GR(1) "
                                 "clauses") from None
            raise self.error(t.col, f"undeclared variable {t.text}") from None
        self.refs.append(Ref(t.text, primed, t.col))
        return _Node(Var(t.text, primed), var.is_bool, t.col)


def _declared(spec: Spec, name: str) -> bool:
    """True if `name` is a declared variable of `spec`."""
    try:
        spec.var(name)
    except KeyError:
        return False
    return True


def parse_infix(ln: Line, spec: Spec, path: str) -> tuple[Expr, list[Ref]]:
    """One structured-format infix formula line."""
    p = _InfixParser(tokenize(ln, path), spec, ln, path)
    try:
        expr = p.formula()
    except RecursionError:
        raise SpecSyntaxError(path, ln.number, ln.offset + 1,
                              "formula nested too deeply") from None
    return expr, p.refs
