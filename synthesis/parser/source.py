"""Source text of a spec file: decoding, physical lines, names and numbers shared by the readers."""

from __future__ import annotations

import re

from synthesis.coder import bit_names
from synthesis.errors import SpecSyntaxError
from synthesis.expr import Bit
from synthesis.record import Record
from synthesis.spec import Spec

__all__ = ["INT_RE", "KEYWORDS", "MAX_DIGITS", "NAME_RE", "Line", "Ref", "comment_label",
           "decode_utf8", "slugs_bit", "split_lines", "strip_bom"]

KEYWORDS = frozenset({"TRUE", "FALSE"})
NAME_RE = re.compile(r"[A-Za-z_.@][A-Za-z0-9_.@]*", re.ASCII)
INT_RE = re.compile(r"[0-9]+", re.ASCII)
MAX_DIGITS = 1000
"""Longest integer literal accepted (Python refuses to convert much longer ones by default)."""


class Line(Record, frozen=True):
    """One physical source line: number, raw text and the offset of its stripped content."""

    number: int
    raw: str

    @property
    def content(self) -> str:
        """The line without surrounding whitespace."""
        return self.raw.strip()

    @property
    def offset(self) -> int:
        """Index in `raw` where `content` starts."""
        return len(self.raw) - len(self.raw.lstrip())


def split_lines(text: str, path: str) -> list[Line]:
    """Splits text at newlines (only ``\\n``; a trailing ``\\r`` is dropped)."""
    lines = []
    for k, raw in enumerate(text.split("\n"), start=1):
        if "\x00" in raw:
            raise SpecSyntaxError(path, k, raw.index("\x00") + 1,
                                  "binary data (NUL byte): not a specification text file")
        lines.append(Line(k, raw[:-1] if raw.endswith("\r") else raw))
    return lines


def comment_label(content: str) -> str:
    """The label carried by a whole-line comment: text after the leading ``#`` marks."""
    return content.lstrip("#").strip()


class Ref(Record, frozen=True):
    """A variable reference as written: name, primed, column."""

    name: str
    primed: bool
    col: int


def strip_bom(text: str) -> str:
    return text[1:] if text.startswith("\ufeff") else text


def decode_utf8(data: bytes, path: str) -> str:
    """UTF-8 text, or an error located at the first undecodable byte."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        before = data[: e.start]
        line = before.count(b"\n") + 1
        col = len(before) - (before.rfind(b"\n") + 1) + 1
        raise SpecSyntaxError(path, line, col, f"not UTF-8 text (byte 0x{data[e.start]:02x}); "
                              "a binary file?") from None


def slugs_bit(spec: Spec, name: str, primed: bool) -> Bit | None:
    """The bit of an integer variable that Slugs' bit name `name` denotes, or None.

    Slugs' compiler declares the bits of ``x:lo...hi`` as Booleans ``x@0.lo.hi``, ``x@1``, ...
    and lets formulas use them; declared names never contain ``@`` in the structured format, so
    these names cannot clash with a variable.
    """
    base, at, _ = name.partition("@")
    if not at:
        return None
    try:
        var = spec.var(base)
    except KeyError:
        return None
    if var.is_bool:
        return None
    names = bit_names(var)
    if name not in names:
        return None
    return Bit(var.name, names.index(name), var.lo, var.hi, primed)

