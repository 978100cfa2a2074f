"""Reading spec files: section layout, declarations, clause lines, the format decision.

Both formats share Slugs' section layout; structured clause lines go to the prefix parser when
they are complete prefix formulas and to the infix parser otherwise; ``.slugsin`` lines are
prefix only. See :mod:`synthesis.parser` for the formats.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import TYPE_CHECKING, Literal

from synthesis.errors import SpecSyntaxError
from synthesis.expr import Expr
from synthesis.parser.infix import parse_infix
from synthesis.parser.prefix import (
    PREFIX_WORDS,
    NotPrefix,
    lenient_prefix_ok,
    parse_prefix,
    prefix_resolver,
    prefix_tokens,
)
from synthesis.parser.source import (
    KEYWORDS,
    MAX_DIGITS,
    NAME_RE,
    Line,
    Ref,
    comment_label,
    decode_utf8,
    split_lines,
    strip_bom,
)
from synthesis.record import Record, field
from synthesis.spec import SECTIONS, SLUGS_HEADER, Clause, Section, Spec, Variable

if TYPE_CHECKING:
    from pathlib import Path

__all__ = ["Format", "detect_format", "parse_file", "parse_formula", "parse_slugsin",
           "parse_structured"]

Format = Literal["structured", "slugsin"]

_STRUCTURED_SUFFIXES = (".structuredslugs", ".structureslugs")
_SLUGSIN_SUFFIXES = (".slugsin",)
HEADER_TO_SECTION: dict[str, Section] = {f"[{h}]": s for s, h in SLUGS_HEADER.items()}
_DECL_HEADERS = ("[INPUT]", "[OUTPUT]")
_KNOWN_HEADERS = (*_DECL_HEADERS, *HEADER_TO_SECTION)


class _Layout(Record):
    """Lines of a file sorted into sections (before any formula is parsed)."""

    decls: dict[str, list[Line]] = field(default_factory=lambda: {h: [] for h in _DECL_HEADERS})
    clauses: dict[Section, list[tuple[Line, str]]] = field(
        default_factory=lambda: {s: [] for s in SECTIONS})


def header_of(content: str) -> str:
    """A section header line without a trailing comment."""
    return content.split("#", 1)[0].strip()


def _layout(lines: list[Line], path: str, *, structured: bool) -> _Layout:
    """Sorts lines into sections; checks headers; records each clause's comment label.

    Text before the first section header is skipped in the structured format, as Slugs'
    compiler skips it; Slugs' ``.slugsin`` reader rejects it, and so does this one.
    """
    out = _Layout()
    current: str | None = None
    previous_comment: str | None = None
    for ln in lines:
        content = ln.content
        if not content:
            previous_comment = None
            continue
        if content.startswith("#"):
            previous_comment = comment_label(content)
            continue
        label, previous_comment = previous_comment or "", None
        if content.startswith("["):
            header = header_of(content)
            if header not in _KNOWN_HEADERS:
                raise SpecSyntaxError(path, ln.number, ln.offset + 1,
                                      f"unsupported section {header}")
            current = header
            continue
        if current is None:
            if structured:
                continue
            raise SpecSyntaxError(path, ln.number, ln.offset + 1,
                                  "line outside any section (expected a header such as [INPUT]; "
                                  "Slugs rejects it in .slugsin files too)")
        if current in _DECL_HEADERS:
            out.decls[current].append(ln)
        else:
            out.clauses[HEADER_TO_SECTION[current]].append((ln, label))
    return out


def _strip_trailing_comment(ln: Line) -> str:
    """Content of a structured-format line with a trailing ``# ...`` comment removed."""
    return ln.content.split("#", 1)[0].rstrip()


def _check_name(name: str, ln: Line, col: int, path: str, *, structured: bool) -> None:
    """Rejects names that cannot be referenced in formulas."""
    if not name:
        raise SpecSyntaxError(path, ln.number, col, "empty variable name")
    if structured:
        for bad in ("@", "'"):
            if bad in name:
                why = ("it marks the bits of integer variables (x@0.lo.hi, x@1, ...)"
                       if bad == "@" else "it marks next-state references")
                raise SpecSyntaxError(path, ln.number, col + name.index(bad),
                                      f"invalid variable name {name!r}: Slugs does not allow "
                                      f"{bad!r} in names ({why})")
        if not NAME_RE.fullmatch(name):
            raise SpecSyntaxError(path, ln.number, col,
                                  f"invalid variable name {name!r} (letters, digits, _ and .; "
                                  "not starting with a digit)")
        if name in KEYWORDS:
            raise SpecSyntaxError(path, ln.number, col, f"{name} is a keyword, not a name")
        return
    if any(c.isspace() for c in name):
        raise SpecSyntaxError(path, ln.number, col, f"invalid variable name {name!r} (spaces)")
    if ":" in name:
        raise SpecSyntaxError(path, ln.number, col, "integer variables (x:lo...hi) need the "
                              "structured format, not .slugsin")
    if "'" in name or name in PREFIX_WORDS:
        raise SpecSyntaxError(path, ln.number, col, f"invalid variable name {name!r}")


def _to_int(text: str, ln: Line, col: int, path: str, decl: str) -> int:
    """A bound of ``x:lo...hi``, read as Slugs' compiler reads it: Python's ``int()``.

    So surrounding spaces, a sign and ``_`` between digits (``1_000``) are accepted, as Slugs
    does; the error for anything else, or an absurdly long number, names the column.
    """
    if len(text) > MAX_DIGITS:
        raise SpecSyntaxError(path, ln.number, col, f"number too long ({len(text)} digits)")
    try:
        return int(text)
    except ValueError:
        raise SpecSyntaxError(path, ln.number, ln.offset + 1,
                              f"bad integer declaration {decl!r}: the bound {text.strip()!r} is "
                              "not an integer") from None


def _declaration(ln: Line, path: str, *, structured: bool) -> tuple[Variable, int]:
    """One declaration line -> (variable, column of its name)."""
    content = _strip_trailing_comment(ln) if structured else ln.content
    col = ln.offset + 1
    if structured and ":" in content:
        # Slugs' compiler: name and range split at ':' (exactly two parts), the range at '...'
        name_part, _, rest = content.partition(":")
        bounds = rest.split("...")
        if ":" in rest or len(bounds) != 2:
            raise SpecSyntaxError(path, ln.number, col,
                                  f"bad integer declaration {content!r}: expected name:lo...hi")
        name = name_part.strip()
        lo_col = col + len(name_part) + 1
        hi_col = lo_col + len(bounds[0]) + 3
        _check_name(name, ln, col, path, structured=True)
        lo = _to_int(bounds[0], ln, lo_col + _lead(bounds[0]), path, content)
        hi = _to_int(bounds[1], ln, hi_col + _lead(bounds[1]), path, content)
        if lo > hi:
            raise SpecSyntaxError(path, ln.number, lo_col + _lead(bounds[0]),
                                  f"empty range {name}:{lo}...{hi} (lo > hi)")
        return Variable.integer(name, lo, hi), col
    _check_name(content, ln, col, path, structured=structured)
    return Variable.boolean(content), col


def _lead(text: str) -> int:
    """Number of leading whitespace characters."""
    return len(text) - len(text.lstrip())


def _declarations(layout: _Layout, path: str, *, structured: bool
                  ) -> tuple[tuple[Variable, ...], tuple[Variable, ...]]:
    """Inputs and outputs, checked for duplicates."""
    seen: dict[str, int] = {}
    groups: list[tuple[Variable, ...]] = []
    for header in _DECL_HEADERS:
        group = []
        for ln in layout.decls[header]:
            var, col = _declaration(ln, path, structured=structured)
            if var.name in seen:
                raise SpecSyntaxError(path, ln.number, col, f"variable {var.name} declared "
                                      f"twice (first declared on line {seen[var.name]})")
            seen[var.name] = ln.number
            group.append(var)
        groups.append(tuple(group))
    return groups[0], groups[1]


def _check_refs(refs: list[Ref], section: Section | None, spec: Spec, ln: Line,
                path: str) -> None:
    """Enforces which variables a section may use (as Slugs does)."""
    if section is None:
        return
    header = f"[{SLUGS_HEADER[section]}]"
    for r in refs:
        is_input = spec.is_input(r.name)
        if section in ("env_init", "sys_init") and r.primed:
            raise SpecSyntaxError(path, ln.number, r.col, f"primed variable {r.name}' is not "
                                  f"allowed in {header} (initial conditions are unprimed)")
        if section == "env_init" and not is_input:
            raise SpecSyntaxError(path, ln.number, r.col, f"output {r.name} is not allowed in "
                                  f"{header} (only inputs)")
        if section == "env_safety" and r.primed and not is_input:
            raise SpecSyntaxError(path, ln.number, r.col, f"primed output {r.name}' is not "
                                  f"allowed in {header} (the environment moves first)")


def _parse_structured_line(ln: Line, spec: Spec, path: str) -> tuple[Expr, list[Ref]]:
    """A clause line: Slugs prefix notation if it is a valid one, infix otherwise."""
    refs: list[Ref] = []
    tokens = prefix_tokens(ln, cut_comment=True)
    try:
        return parse_prefix(tokens, len(ln.raw) + 1,
                             prefix_resolver(spec, refs, strict=False)), refs
    except NotPrefix as e:
        if any(t == "$" for t, _ in tokens):  # Slugs passes '$' lines on as prefix formulas
            raise SpecSyntaxError(path, ln.number, e.col, e.message) from None
        return parse_infix(ln, spec, path)


def _parse_slugsin_line(ln: Line, spec: Spec, path: str) -> tuple[Expr, list[Ref]]:
    """A ``.slugsin`` clause line (prefix notation only)."""
    refs: list[Ref] = []
    try:
        expr = parse_prefix(prefix_tokens(ln), len(ln.raw) + 1,
                             prefix_resolver(spec, refs, strict=True))
    except NotPrefix as e:
        raise SpecSyntaxError(path, ln.number, e.col, e.message) from None
    return expr, refs



_LineParser = Callable[[Line, Spec, str], tuple[Expr, list[Ref]]]


def _assemble(text: str, path: str, *, structured: bool) -> Spec:
    """Layout, declarations, then every clause with its section's variable checks."""
    layout = _layout(split_lines(text, path), path, structured=structured)
    env_vars, sys_vars = _declarations(layout, path, structured=structured)
    table = Spec(env_vars=env_vars, sys_vars=sys_vars, source=path)
    parse_line: _LineParser = _parse_structured_line if structured else _parse_slugsin_line
    sections: dict[str, tuple[Clause, ...]] = {}
    for section in SECTIONS:
        clauses = []
        for ln, label in layout.clauses[section]:
            expr, refs = parse_line(ln, table, path)
            _check_refs(refs, section, table, ln, path)
            clauses.append(Clause(expr, ln.number, label, ln.content))
        sections[section] = tuple(clauses)
    return table.replace(**sections)


def parse_structured(text: str, path: str = "<string>") -> Spec:
    """Parses Slugs' structured format (see the module docstring).

    Args:
        text: The file contents.
        path: Name used in error messages and stored as ``Spec.source``.

    Returns:
        The specification.

    Raises:
        SpecSyntaxError: Any problem with the input, located by line and column.
    """
    return _assemble(strip_bom(text), str(path), structured=True)


def parse_slugsin(text: str, path: str = "<string>") -> Spec:
    """Parses Slugs' ``.slugsin`` format (Boolean variables, prefix formulas, ``$``/``?``).

    Args:
        text: The file contents.
        path: Name used in error messages and stored as ``Spec.source``.

    Returns:
        The specification; memory-buffer entries are shared subtrees (a DAG).

    Raises:
        SpecSyntaxError: Any problem with the input, located by line and column.
    """
    return _assemble(strip_bom(text), str(path), structured=False)


def parse_formula(text: str, spec: Spec, *, path: str = "<expr>") -> Expr:
    """Parses one structured-format formula over `spec`'s variables (e.g. ``--prefer``).

    Any variable may be used, primed or not. A Slugs prefix formula is accepted too.

    Raises:
        SpecSyntaxError: The text is not one Boolean formula over the declared variables.
    """
    if "\n" in text.strip():
        raise SpecSyntaxError(path, 1, None, "expected a single-line formula")
    ln = split_lines(text.strip(), path)[0]
    if not ln.content or ln.content.startswith("#"):
        raise SpecSyntaxError(path, 1, 1, "empty formula")
    return _parse_structured_line(ln, spec, path)[0]



def _suffix(path: str | Path) -> str:
    """``pathlib.PurePath(path).suffix`` (pathlib itself costs start-up time)."""
    parts = [p for p in os.fspath(path).split(os.sep) if p not in ("", ".")]
    name = parts[-1] if parts else ""
    dot = name.rfind(".")
    return name[dot:] if 0 < dot < len(name) - 1 else ""


def detect_format(text: str, path: str | Path = "") -> Format:
    """Tells the formats apart: by extension, else by content.

    Content rule: a file is ``.slugsin`` when it has no text before its first section, declares
    no integer and every clause line is syntactically a prefix formula; otherwise it is
    structured.
    """
    suffix = _suffix(path).lower()
    if suffix in _SLUGSIN_SUFFIXES:
        return "slugsin"
    if suffix in _STRUCTURED_SUFFIXES:
        return "structured"
    in_formulas = False
    seen_header = False
    for raw in strip_bom(text).split("\n"):
        ln = Line(0, raw)
        content = ln.content
        if not content or content.startswith("#"):
            continue
        if content.startswith("["):
            in_formulas = header_of(content) in HEADER_TO_SECTION
            seen_header = True
        elif not seen_header:
            return "structured"  # only Slugs' structured compiler skips text before a section
        elif (":" in content) if not in_formulas else not lenient_prefix_ok(ln):
            return "structured"
    return "slugsin"


def parse_file(path: str | Path) -> Spec:
    """Reads a structured or ``.slugsin`` spec file (format from extension or content).

    Raises:
        SpecSyntaxError: Unreadable file, not UTF-8 text, or any syntax/semantic problem.
    """
    name = str(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise SpecSyntaxError(name, 1, None, f"cannot read file: {e.strerror or e}") from None
    text = decode_utf8(data, name)
    if detect_format(text, path) == "slugsin":
        return parse_slugsin(text, name)
    return parse_structured(text, name)
