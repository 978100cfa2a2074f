"""The GR(1) specification data model: typed variables, clauses, the six parts.

A :class:`Spec` is frozen data. It is produced by :mod:`synthesis.parser` (Slugs' structured
format or ``.slugsin``) or by a generator (``hri_sim.game.generate``), compiled to BDDs
by :mod:`synthesis.encoding`, and evaluated explicitly (no BDDs) by :func:`evaluate`, which the
independent verifier, the brute-force test solver and the runtime monitors share.

Values: a Boolean variable takes ``False``/``True``; an integer variable ``x:lo...hi`` takes
Python ``int`` values in ``[lo, hi]``. An assignment (``Valuation``) maps variable names to
values; primed references read from a second valuation, the next state.

Clauses hold formulas of the expression AST of :mod:`synthesis.expr` (Boolean formulas and
exact integer terms); its node classes, walkers and evaluator are re-exported here, next to
the data model they are part of.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Literal

from synthesis.errors import SpecError
from synthesis.expr import (
    Add,
    BinOp,
    Bit,
    BoolConst,
    BoolOp,
    CmpOp,
    Compare,
    Expr,
    IntConst,
    Not,
    Valuation,
    Var,
    children,
    conjoin,
    evaluate,
    primed_vars,
    variables_of,
)
from synthesis.record import Record, field

__all__ = [
    "SLUGS_HEADER",
    "Add",
    "BinOp",
    "Bit",
    "BoolConst",
    "BoolOp",
    "Clause",
    "CmpOp",
    "Compare",
    "Expr",
    "IntConst",
    "Not",
    "Section",
    "SECTIONS",
    "Spec",
    "SpecError",
    "Valuation",
    "Var",
    "Variable",
    "children",
    "conjunction",
    "evaluate",
    "primed_vars",
    "variables_of",
]

# --------------------------------------------------------------------------- variables


class Variable(Record, frozen=True):
    """A declared variable.

    Attributes:
        name: The variable name as written in the spec.
        lo: Lowest value (0 for Booleans).
        hi: Highest value (1 for Booleans).
        is_bool: True for a Boolean variable, False for an integer ``name:lo...hi``.
    """

    name: str
    lo: int = 0
    hi: int = 1
    is_bool: bool = True

    def __post_init__(self) -> None:
        if self.lo > self.hi:
            raise SpecError(f"variable {self.name}: empty range {self.lo}...{self.hi}")
        if self.is_bool and (self.lo, self.hi) != (0, 1):
            raise SpecError(f"variable {self.name}: a Boolean has range 0...1")

    @staticmethod
    def boolean(name: str) -> Variable:
        """Returns a Boolean variable."""
        return Variable(name, 0, 1, True)

    @staticmethod
    def integer(name: str, lo: int, hi: int) -> Variable:
        """Returns an integer variable with values lo..hi (inclusive)."""
        return Variable(name, lo, hi, False)

    @property
    def size(self) -> int:
        """Number of values."""
        return self.hi - self.lo + 1

    def values(self) -> range | tuple[bool, bool]:
        """All values, in order."""
        return (False, True) if self.is_bool else range(self.lo, self.hi + 1)

    def declaration(self) -> str:
        """Structured-format declaration (``x`` or ``x:lo...hi``)."""
        return self.name if self.is_bool else f"{self.name}:{self.lo}...{self.hi}"


# --------------------------------------------------------------------------- sections

Section = Literal["env_init", "sys_init", "env_safety", "sys_safety", "env_prog", "sys_prog"]
SECTIONS: tuple[Section, ...] = (
    "env_init",
    "sys_init",
    "env_safety",
    "sys_safety",
    "env_prog",
    "sys_prog",
)
"""The six GR(1) parts, in tulip's names. Slugs' headers: ENV_INIT, SYS_INIT, ENV_TRANS,
SYS_TRANS, ENV_LIVENESS, SYS_LIVENESS."""

SLUGS_HEADER: dict[Section, str] = {
    "env_init": "ENV_INIT",
    "sys_init": "SYS_INIT",
    "env_safety": "ENV_TRANS",
    "sys_safety": "SYS_TRANS",
    "env_prog": "ENV_LIVENESS",
    "sys_prog": "SYS_LIVENESS",
}


class Clause(Record, frozen=True):
    """One line of a section: a conjunct (INIT/TRANS) or one goal (LIVENESS).

    Attributes:
        expr: The Boolean formula.
        line: 1-based line number in the source file (0 when generated).
        label: A human label, e.g. the comment above the line or a paper label ("Phi_d1").
        text: The source text of the line, as written (for error messages).
    """

    expr: Expr
    line: int = 0
    label: str = ""
    text: str = ""

    def describe(self) -> str:
        """Short human description: label, line and text where known."""
        parts = []
        if self.label:
            parts.append(self.label)
        if self.line:
            parts.append(f"line {self.line}")
        where = " ".join(parts)
        body = self.text or ""
        return f"{where}: {body}" if where and body else (where or body)


class Spec(Record, frozen=True):
    """A GR(1) specification.

    Attributes:
        env_vars: Inputs (the environment's variables), in declaration order.
        sys_vars: Outputs (the system's variables), in declaration order.
        env_init, sys_init: Initial conditions (conjunctions of clauses).
        env_safety, sys_safety: Transition constraints (ENV_TRANS, SYS_TRANS).
        env_prog, sys_prog: Liveness lines (ENV_LIVENESS, SYS_LIVENESS); each one a goal,
            which may use primed variables (transition-based, as in Slugs).
        source: Path of the file it was read from, if any.
    """

    env_vars: tuple[Variable, ...] = ()
    sys_vars: tuple[Variable, ...] = ()
    env_init: tuple[Clause, ...] = ()
    sys_init: tuple[Clause, ...] = ()
    env_safety: tuple[Clause, ...] = ()
    sys_safety: tuple[Clause, ...] = ()
    env_prog: tuple[Clause, ...] = ()
    sys_prog: tuple[Clause, ...] = ()
    source: str | None = None
    _by_name: dict[str, Variable] = field(default_factory=dict, init=False, repr=False,
                                          compare=False, hash=False)

    def __post_init__(self) -> None:
        table: dict[str, Variable] = {}
        for v in (*self.env_vars, *self.sys_vars):
            if v.name in table:
                raise SpecError(f"variable {v.name} declared twice")
            table[v.name] = v
        object.__setattr__(self, "_by_name", table)

    @property
    def variables(self) -> tuple[Variable, ...]:
        """All variables: inputs then outputs."""
        return (*self.env_vars, *self.sys_vars)

    def var(self, name: str) -> Variable:
        """The declared variable called `name` (KeyError if undeclared)."""
        return self._by_name[name]

    def is_input(self, name: str) -> bool:
        """True when `name` is an environment variable."""
        return any(v.name == name for v in self.env_vars)

    @property
    def input_names(self) -> tuple[str, ...]:
        """Names of the inputs, in order."""
        return tuple(v.name for v in self.env_vars)

    @property
    def output_names(self) -> tuple[str, ...]:
        """Names of the outputs, in order."""
        return tuple(v.name for v in self.sys_vars)

    def section(self, name: Section) -> tuple[Clause, ...]:
        """The clauses of one section by its tulip name."""
        return getattr(self, name)

    def replace(self, **changes: object) -> Spec:
        """A copy with some fields replaced (e.g. ``env_init=(...)``)."""
        fields = {
            "env_vars": self.env_vars,
            "sys_vars": self.sys_vars,
            **{s: self.section(s) for s in SECTIONS},
            "source": self.source,
        }
        fields.update(changes)
        return Spec(**fields)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- helpers


def conjunction(clauses: Iterable[Clause]) -> Expr:
    """The conjunction of the clauses' formulas (TRUE when empty)."""
    return conjoin([c.expr for c in clauses])
