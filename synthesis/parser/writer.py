"""Writing Slugs' structured format: one formula per clause line, Slugs-readable, read back alike.

Formulas are printed by :func:`synthesis.expr.format_expr` in its ``parenthesized`` style (ASCII
spellings, every connective in parentheses, left chains of ``& | ^ +`` flat, which reads back
identically since all group from the left). A purely Boolean formula with shared subformulas (a
DAG, e.g. from ``.slugsin`` memory buffers) is written as a Slugs prefix line with a ``$``
buffer instead, which keeps its size linear.
"""

from __future__ import annotations

from collections.abc import Iterator

from synthesis.expr import Add, BinOp, Bit, BoolConst, Compare, Expr, IntConst, Not, Var, children
from synthesis.expr import format_expr as _format_expr
from synthesis.spec import SECTIONS, SLUGS_HEADER, Clause, Spec

TYPE_CHECKING = False  # not typing.TYPE_CHECKING: this module does not need typing
if TYPE_CHECKING:
    from pathlib import Path

__all__ = ["format_formula", "format_structured", "write_structured"]

_FLAT_OPS = frozenset({"&", "|", "^"})


def _shared(e: Expr) -> tuple[set[int], bool]:
    """Ids of composite nodes reached more than once, and whether `e` is prefix-writable."""
    count: dict[int, int] = {}
    prefix_ok = True
    stack = [e]
    while stack:
        n = stack.pop()
        if isinstance(n, Compare | Add | IntConst) or (isinstance(n, BinOp)
                                                        and n.op not in _FLAT_OPS):
            prefix_ok = False
        if isinstance(n, Not | BinOp | Compare | Add):
            count[id(n)] = count.get(id(n), 0) + 1
            if count[id(n)] == 1:
                stack.extend(children(n))
    return {k for k, c in count.items() if c > 1}, prefix_ok


def _prefix_node(n: Expr, text: dict[int, str]) -> str:
    if isinstance(n, Var | Bit):
        return _format_expr(n, style="parenthesized")
    if isinstance(n, BoolConst):
        return "1" if n.value else "0"
    if isinstance(n, Not):
        return "! " + text[id(n.arg)]
    if not isinstance(n, BinOp):
        raise ValueError(f"not a Boolean formula: {n!r}")
    return f"{n.op} {text[id(n.left)]} {text[id(n.right)]}"


def _format_prefix_dag(e: Expr, shared: set[int]) -> str:
    """A Boolean DAG as one Slugs prefix line with a ``$`` buffer holding the shared nodes."""
    text: dict[int, str] = {}
    entries: list[str] = []
    stack: list[tuple[Expr, bool]] = [(e, False)]
    while stack:
        n, children_done = stack.pop()
        if id(n) in text:
            continue
        if not children_done:
            stack.append((n, True))
            stack.extend((c, False) for c in children(n) if id(c) not in text)
            continue
        t = _prefix_node(n, text)
        if id(n) in shared:
            entries.append(t)
            t = f"? {len(entries) - 1}"
        text[id(n)] = t
    entries.append(text[id(e)])
    return f"$ {len(entries)} " + " ".join(entries)


def format_formula(e: Expr) -> str:
    """One formula in structured syntax (outermost parentheses dropped).

    A purely Boolean formula with shared subformulas is written as a Slugs prefix line with a
    ``$`` buffer (linear size); other formulas are printed as trees.

    Raises:
        ValueError: A variable name or expression that the format cannot express.
    """
    if isinstance(e, IntConst | Add):
        raise ValueError(f"not a formula: {e!r}")
    shared, prefix_ok = _shared(e)
    if shared and prefix_ok:
        return _format_prefix_dag(e, shared)
    text = _format_expr(e, style="parenthesized")
    return text[1:-1] if text.startswith("(") and _outer_parens_match(text) else text


def _outer_parens_match(text: str) -> bool:
    """True if the first '(' closes at the very end."""
    depth = 0
    for k, c in enumerate(text):
        depth += c == "("
        depth -= c == ")"
        if depth == 0:
            return k == len(text) - 1
    return False


def _section_lines(clauses: tuple[Clause, ...]) -> Iterator[str]:
    for c in clauses:
        if c.label.strip():
            yield "# " + " ".join(c.label.split())
        yield format_formula(c.expr)


def format_structured(spec: Spec) -> str:
    """Prints `spec` in Slugs' structured format (readable by Slugs and by this parser).

    Clause labels become ``# label`` comment lines directly above their clause (whitespace runs
    in a label are folded to single spaces).

    Raises:
        ValueError: A variable name or expression that the format cannot express.
    """
    out: list[str] = []
    for header, group in (("[INPUT]", spec.env_vars), ("[OUTPUT]", spec.sys_vars)):
        out.append(header)
        for v in group:
            _format_expr(Var(v.name), style="parenthesized")  # checks the name is writable
            out.append(v.declaration())
        out.append("")
    for section in SECTIONS:
        out.append(f"[{SLUGS_HEADER[section]}]")
        out.extend(_section_lines(spec.section(section)))
        out.append("")
    return "\n".join(out)


def write_structured(spec: Spec, path: str | Path) -> None:
    """Writes :func:`format_structured` output to `path` (UTF-8)."""
    from pathlib import Path  # here only: the parser's import stays light

    Path(path).write_text(format_structured(spec), encoding="utf-8")
