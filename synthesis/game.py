"""The symbolic GR(1) game of a Spec: BDDs of the six parts and the controllable predecessor.

A :class:`Game` is built by :func:`compile_spec`. It follows Slugs' reading of a specification:
``theta_e`` (ENV_INIT), ``theta_s`` (SYS_INIT), ``rho_e`` (ENV_TRANS), ``rho_s`` (SYS_TRANS),
the assumptions ``A_i`` (ENV_LIVENESS; TRUE when none) and the goals ``G_j`` (SYS_LIVENESS;
TRUE when none), with the range constraints of non-power-of-two integers added to the owner's
INIT and TRANS exactly as Slugs' compiler adds them. ``rho_e`` and ``rho_s`` are kept apart, so
the controllable predecessor is two relational products (Mealy semantics: the environment
moves first, the system answers having seen the move):

    cox(T) = forall x'. (rho_e -> exists y'. rho_s & T)

This is the operator written ``cox`` in Piterman, Pnueli and Sa'ar, "Synthesis of Reactive(1)
Designs" (VMCAI 2006) and in Bloem, Jobstmann, Piterman, Pnueli and Sa'ar, "Synthesis of
Reactive(1) designs" (JCSS 78(3), 2012), here taking a transition predicate ``T`` (primed and
unprimed bits) as in Slugs' transition-based fixpoint.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from synthesis.bdd import BDDManager, Reordering
from synthesis.encoding import BDD, Encoding
from synthesis.record import Record
from synthesis.spec import (
    SLUGS_HEADER,
    Clause,
    Section,
    Spec,
    SpecError,
    Valuation,
    variables_of,
)

__all__ = ["Game", "GameStats", "check_sections", "compile_spec"]

_SECTION_TITLES = SLUGS_HEADER  # section -> Slugs header, e.g. env_safety -> ENV_TRANS


class GameStats(Record, frozen=True):
    """Sizes of a compiled game.

    Attributes:
        bits: Unprimed state bits (inputs + outputs).
        input_bits, output_bits: Their split.
        nodes_env_trans, nodes_sys_trans: BDD nodes of rho_e and rho_s.
        nodes_env_init, nodes_sys_init: BDD nodes of theta_e and theta_s.
        legal_states: States within every variable's declared range.
        backend: ``"cudd"`` or ``"autoref"``.
    """

    bits: int
    input_bits: int
    output_bits: int
    nodes_env_trans: int
    nodes_sys_trans: int
    nodes_env_init: int
    nodes_sys_init: int
    legal_states: int
    backend: str


class Game(Record, frozen=True, eq=False):
    """A GR(1) game over BDDs (see the module docstring for the meaning of each part).

    Attributes:
        spec: The source specification.
        encoding: Bit names, expression compiler and the BDD manager.
        env_init, sys_init: theta_e and theta_s (unprimed bits).
        env_trans, sys_trans: rho_e and rho_s (unprimed and primed bits).
        env_prog: The assumptions A_i (transition predicates), at least one.
        sys_prog: The goals G_j (transition predicates), at least one.
        legal: All variables within their declared ranges (unprimed bits).
        reordering: The variable reordering policy in force (None: leave the manager as is).
    """

    spec: Spec
    encoding: Encoding
    env_init: BDD
    sys_init: BDD
    env_trans: BDD
    sys_trans: BDD
    env_prog: tuple[BDD, ...]
    sys_prog: tuple[BDD, ...]
    legal: BDD
    reordering: Reordering | None = None

    # ------------------------------------------------------------------ delegation

    @property
    def bdd(self) -> BDDManager:
        """The dd BDD manager."""
        return self.encoding.bdd

    @property
    def input_bits(self) -> tuple[str, ...]:
        """Unprimed input bit names (x)."""
        return self.encoding.input_bits

    @property
    def output_bits(self) -> tuple[str, ...]:
        """Unprimed output bit names (y)."""
        return self.encoding.output_bits

    @property
    def input_bits_primed(self) -> tuple[str, ...]:
        """Primed input bit names (x')."""
        return self.encoding.input_bits_primed

    @property
    def output_bits_primed(self) -> tuple[str, ...]:
        """Primed output bit names (y')."""
        return self.encoding.output_bits_primed

    @property
    def state_bits(self) -> tuple[str, ...]:
        """All unprimed bits, inputs then outputs."""
        return self.encoding.unprimed_bits

    def prime(self, u: BDD) -> BDD:
        """`u` over primed bits (u must be over unprimed bits)."""
        return self._swap(u, self._pairs)

    def unprime(self, u: BDD) -> BDD:
        """`u` over unprimed bits (u must be over primed bits)."""
        return self._swap(u, self._pairs)

    def expr_to_bdd(self, expr: Any) -> BDD:
        """Compiles a formula of the spec's variables (see :class:`Encoding`)."""
        return self.encoding.expr_to_bdd(expr)

    def encode_state(self, valuation: Valuation, *, primed: bool = False) -> dict[str, bool]:
        """Bit assignment of a valuation (see :meth:`Encoding.encode_state`)."""
        return self.encoding.encode_state(valuation, primed=primed)

    def decode(self, assignment: Mapping[str, bool]) -> dict[str, int | bool]:
        """Variable values of a bit assignment (see :meth:`Encoding.decode`)."""
        return self.encoding.decode(assignment)

    def count_states(self, u: BDD) -> int:
        """Number of states (assignments to unprimed bits) in `u`."""
        return self.encoding.count_states(u)

    # ------------------------------------------------------------------ the game operators

    def cpre(self, target: BDD) -> BDD:
        """cox(target) = forall x'. rho_e -> exists y'. rho_s & target (Mealy).

        Args:
            target: A transition predicate (unprimed and primed bits), e.g. ``prime(Z)``.

        Returns:
            The states (unprimed bits) from which the system can force `target` in one step
            or the environment must break rho_e.
        """
        return self.env_forall(self.sys_exists(target))

    cox = cpre
    """The paper's name for :meth:`cpre`."""

    def sys_exists(self, target: BDD) -> BDD:
        """exists y'. rho_s & target (the system half of :meth:`cpre`)."""
        return self._and_exists(self.sys_trans, target, self._yp)

    def env_forall(self, sys_moves: BDD) -> BDD:
        """forall x'. rho_e -> sys_moves (the environment half of :meth:`cpre`)."""
        return self._or_forall(self._not_env_trans, sys_moves, self._xp)

    def checkpoint(self) -> None:
        """Lets the reordering policy look at the manager (called between fixpoint steps)."""
        if self.reordering is not None:
            self.reordering.checkpoint()

    def __post_init__(self) -> None:
        kit = self.encoding.kit
        object.__setattr__(self, "_swap", kit.swap)
        object.__setattr__(self, "_pairs", dict(self.encoding.prime_pairs))
        object.__setattr__(self, "_and_exists", kit.and_exists)
        object.__setattr__(self, "_or_forall", kit.or_forall)
        object.__setattr__(self, "_not_env_trans", ~self.env_trans)
        object.__setattr__(self, "_yp", self.encoding.output_bits_primed)
        object.__setattr__(self, "_xp", self.encoding.input_bits_primed)

    def stats(self) -> GameStats:
        """Sizes of the compiled BDDs."""
        kit = self.encoding.kit
        return GameStats(
            bits=len(self.state_bits),
            input_bits=len(self.input_bits),
            output_bits=len(self.output_bits),
            nodes_env_trans=kit.dag_size(self.env_trans),
            nodes_sys_trans=kit.dag_size(self.sys_trans),
            nodes_env_init=kit.dag_size(self.env_init),
            nodes_sys_init=kit.dag_size(self.sys_init),
            legal_states=self.count_states(self.legal),
            backend=kit.backend,
        )


def compile_spec(spec: Spec, *, reorder: bool | str = True,
                 bdd: BDDManager | None = None) -> Game:
    """Builds the BDDs of a specification.

    Args:
        spec: The specification (not modified).
        reorder: The variable reordering policy (:class:`synthesis.bdd.Reordering`): a name
            from :data:`synthesis.bdd.REORDER_POLICIES`, True for the default (``adaptive``:
            dynamic reordering while compiling, one sift of the compiled game, then again
            only when the fixpoint outgrows the game and its BDD work pays for a sift) or
            False (``never``).
        bdd: A manager to declare the bits in (a new one when None); it must not yet have
            any of the spec's bit names.

    Returns:
        The game.

    Raises:
        SpecError: A section uses variables Slugs does not allow there, an undeclared
            variable, or a Boolean/integer mix-up; the message names the file and line.
    """
    check_sections(spec)
    enc = Encoding(spec, reorder=reorder, bdd=bdd)
    reordering = Reordering(enc.bdd, reorder)
    env_init = _section(enc, spec, "env_init") & enc.legal(spec.env_vars)
    sys_init = _section(enc, spec, "sys_init") & enc.legal(spec.sys_vars)
    env_trans = _section(enc, spec, "env_safety") & enc.legal(spec.env_vars, primed=True)
    sys_trans = _section(enc, spec, "sys_safety") & enc.legal(spec.sys_vars, primed=True)
    env_prog = tuple(_clause(enc, spec, c, "env_prog") for c in spec.env_prog) or (enc.bdd.true,)
    sys_prog = tuple(_clause(enc, spec, c, "sys_prog") for c in spec.sys_prog) or (enc.bdd.true,)
    legal = enc.legal(spec.variables)
    reordering.after_compile()  # one sifting pass on the compiled game before any fixpoint
    return Game(spec, enc, env_init, sys_init, env_trans, sys_trans, env_prog, sys_prog, legal,
                reordering)


def _where(spec: Spec, clause: Clause) -> str:
    path = spec.source or "<spec>"
    return f"{path}:{clause.line}:" if clause.line else f"{path}:"


def _clause(enc: Encoding, spec: Spec, clause: Clause, section: Section) -> BDD:
    try:
        return enc.expr_to_bdd(clause.expr)
    except SpecError as e:
        raise SpecError(f"{_where(spec, clause)} {_SECTION_TITLES[section]}: {e}") from None


def _section(enc: Encoding, spec: Spec, section: Section) -> BDD:
    u = enc.bdd.true
    for clause in spec.section(section):
        u &= _clause(enc, spec, clause, section)
    return u


def check_sections(spec: Spec) -> None:
    """Rejects variables a section may not use, as Slugs does.

    ENV_INIT: unprimed inputs only; SYS_INIT: unprimed variables; ENV_TRANS: no primed
    outputs; every section: declared variables only.

    Raises:
        SpecError: Naming the file, line, section and variable.
    """
    inputs = set(spec.input_names)
    outputs = set(spec.output_names)
    for section in _SECTION_TITLES:
        title = _SECTION_TITLES[section]
        for clause in spec.section(section):
            used = variables_of(clause.expr)
            for name, _ in sorted(used):
                if name not in inputs and name not in outputs:
                    raise SpecError(f"{_where(spec, clause)} {title}: undeclared variable {name!r}")
            bad = _forbidden(section, used, outputs)
            if bad:
                raise SpecError(f"{_where(spec, clause)} {title}: {bad}")


def _forbidden(section: Section, used: set[tuple[str, bool]], outputs: set[str]) -> str:
    primed = sorted(n for n, p in used if p)
    if section == "env_init":
        outs = sorted(n for n, _ in used if n in outputs)
        if outs:
            return f"output {outs[0]!r} not allowed in ENV_INIT"
    if section in ("env_init", "sys_init") and primed:
        return f"primed variable {primed[0]}' not allowed in an INIT section"
    if section == "env_safety":
        bad = sorted(n for n in primed if n in outputs)
        if bad:
            return f"primed output {bad[0]}' not allowed in ENV_TRANS"
    return ""

