"""Vacuity of the assumptions (check 1 of :mod:`synthesis.wellformed`), small enough for ``solve``.

``gr1-synth solve`` warns when no play satisfies the assumptions; that needs only the
Emerson-Lei fixpoint below, so it lives here and ``solve`` does not import the rest of the
well-formedness checks (:mod:`synthesis.wellformed`, with delta debugging from
:mod:`synthesis.core`), which re-exports these names. Notation as in
:mod:`synthesis.wellformed`.
"""

from __future__ import annotations

TYPE_CHECKING = False  # not typing.TYPE_CHECKING: no import of typing for annotations only
if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from synthesis.encoding import BDD
    from synthesis.game import Game

__all__ = ["buchi_fixpoint", "env_satisfiable", "fair_states", "vacuity_warning"]


def fair_states(game: Game, step: BDD, fairness: Sequence[BDD]) -> BDD:
    """States with an infinite `step` path meeting each fairness set infinitely often.

    Args:
        game: The game (for its manager and bit names).
        step: A transition predicate (unprimed and primed bits).
        fairness: Transition predicates; none means plain existence of an infinite path.

    Returns:
        ``nu Z. AND_i mu Y. EX((F_i & Z') | Y')`` over unprimed bits.
    """
    bdd, kit = game.bdd, game.encoding.kit
    primed = (*game.input_bits_primed, *game.output_bits_primed)

    def ex(target: BDD) -> BDD:
        return kit.and_exists(step, target, primed)

    return buchi_fixpoint(game, ex, tuple(fairness) or (bdd.true,))


def buchi_fixpoint(game: Game, pre: Callable[[BDD], BDD], targets: Sequence[BDD]) -> BDD:
    """``nu Z. AND_i mu Y. pre((T_i & Z') | Y')`` over unprimed bits, for a pre-image `pre`
    (an existential one here; a game's controllable one in :mod:`synthesis.wellformed`)."""
    bdd = game.bdd
    z = bdd.true
    while True:
        new = z
        zp = game.prime(z)
        for f in targets:
            reach = f & zp
            y = bdd.false
            while True:
                y_new = pre(reach | game.prime(y))
                if y_new == y:
                    break
                y = y_new
            new &= y
        if new == z:
            return z
        z = new


def env_satisfiable(game: Game) -> bool:
    """Whether some play satisfies ENV_INIT, ENV_TRANS and every ENV_LIVENESS line (check 1),
    the outputs moving freely within their ranges."""
    free_outputs = game.encoding.legal(game.spec.sys_vars, primed=True)
    step = game.env_trans & free_outputs
    fair = fair_states(game, step, game.env_prog)
    init = game.env_init & game.encoding.legal(game.spec.sys_vars)
    return (init & fair) != game.bdd.false


def vacuity_warning(path: str) -> str | None:
    """The one-line warning ``gr1-synth solve`` prints when the spec's assumptions are vacuous.

    Only the environment's lines are compiled (the check does not depend on the system's).
    Input errors return None: ``solve`` has reported them already.
    """
    from synthesis.game import compile_spec
    from synthesis.parser import SpecSyntaxError, parse_file
    from synthesis.spec import SpecError

    try:
        spec = parse_file(path)
        env_only = spec.replace(sys_init=(), sys_safety=(), sys_prog=())
        if env_satisfiable(compile_spec(env_only, reorder=False)):
            return None
    except (SpecSyntaxError, SpecError, OSError, UnicodeDecodeError, RecursionError):
        return None
    return (f"{path}: warning: vacuous: no infinite play satisfies ENV_INIT, ENV_TRANS and every "
            f"ENV_LIVENESS line (see `gr1-synth check {path}`)")
