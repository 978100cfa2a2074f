"""The corridor benchmark family: a robot shuttling along N cells past a blocking person.

Spec (built as :class:`~synthesis.spec.Spec` objects, no parsing):

* output ``pos:0...N-1`` (the robot's cell), input ``blocked`` (a person stands in the robot's
  way this step);
* SYS_INIT ``pos = 0``; SYS_TRANS ``pos' <= pos + 1``, ``pos <= pos' + 1`` (at most one cell per
  step) and ``blocked' -> pos' = pos`` (the robot waits while blocked);
* ENV_LIVENESS ``!blocked`` (the person steps aside infinitely often);
* SYS_LIVENESS ``pos = 0`` and ``pos = N-1`` (serve both ends forever).

It is realizable for every N >= 1 and every state is winning. The position is one integer, so
every BDD has O(log N) nodes while the attractor needs N layers per goal: the family measures
the per-iteration cost of a solver. Liveness is state-based, so state-based GR(1) solvers
(omega) and Slugs' transition-based fixpoint have the same winning region on it.
"""

from __future__ import annotations

from synthesis.spec import Add, BinOp, Clause, Compare, IntConst, Not, Spec, Var, Variable

__all__ = ["SIZES", "corridor"]

SIZES: tuple[int, ...] = (64, 256, 1024, 4096, 16384)
"""The corridor lengths of the benchmark."""


def corridor(n: int) -> Spec:
    """The corridor game with `n` cells.

    Args:
        n: Number of cells (>= 1).

    Raises:
        ValueError: `n` < 1.
    """
    if n < 1:
        raise ValueError(f"corridor needs at least one cell, got {n}")
    pos, pos_next = Var("pos"), Var("pos", True)
    blocked_next = Var("blocked", True)
    sys_safety = (
        Clause(Compare("<=", pos_next, Add(pos, IntConst(1))), label="step forward"),
        Clause(Compare("<=", pos, Add(pos_next, IntConst(1))), label="step back"),
        Clause(BinOp("->", blocked_next, Compare("=", pos_next, pos)), label="wait if blocked"),
    )
    return Spec(
        env_vars=(Variable.boolean("blocked"),),
        sys_vars=(Variable.integer("pos", 0, n - 1),),
        sys_init=(Clause(Compare("=", pos, IntConst(0)), label="start at 0"),),
        sys_safety=sys_safety,
        env_prog=(Clause(Not(Var("blocked")), label="person steps aside"),),
        sys_prog=(
            Clause(Compare("=", pos, IntConst(0)), label="visit cell 0"),
            Clause(Compare("=", pos, IntConst(n - 1)), label=f"visit cell {n - 1}"),
        ),
        source=f"<corridor N={n}>",
    )
