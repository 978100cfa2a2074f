"""The GR(1) triple fixpoint (transition-based, as in Slugs) and realizability checks.

The winning region is (Piterman, Pnueli and Sa'ar, VMCAI 2006; Bloem, Jobstmann, Piterman,
Pnueli and Sa'ar, JCSS 78(3), 2012, section 5, with goals and assumptions taken as transition
predicates, as Slugs takes them):

    Z = nu Z. AND_j mu Y. OR_i nu X. cox((rho_s & G_j & Z') | (rho_s & Y') | (rho_s & !A_i & X'))

with ``cox`` from :meth:`synthesis.game.Game.cpre`. One function per fixpoint level:
:func:`nu_z` (outer, over the goals), :func:`mu_y` (the attractor to ``G_j & Z'``, layer by
layer) and :func:`nu_x` (the states that can stay while assumption ``A_i`` is never met).
Because ``exists y'`` distributes over ``|``, the part of the target that does not depend on X
is quantified once per Y iterate.

Exact accelerations (each keeps the fixpoint's value and its iterates;
``tests/test_fixpoint_plain.py`` compares them with the formula evaluated plainly):

* Z is updated after each goal (``Z := Z & Y_j``, chaotic iteration); it stops when every
  goal's ``mu Y`` last ran with the current Z (a goal whose Z did not change since its last
  run is not recomputed: ``mu Y`` is a function of Z). So every kept iterate belongs to the
  final Z.
* ``nu X`` for goal j, Y-iterate r and assumption i starts from its value in the previous pass
  instead of TRUE: Z and every Y-iterate only shrink from pass to pass, so that value is a
  pre-fixpoint above the new greatest fixpoint and the descending iteration reaches it.
* Step r of ``mu Y`` depends on its target ``reach_r = exists y'. rho_s & ((G_j & Z') | Y_r')``
  alone. When ``reach_r`` equals the previous pass's ``reach_r`` (Z smaller, so ``G_j & Z'``
  smaller, yet the same target), every later target is equal too, and the previous pass's
  remaining iterates are taken over instead of recomputed (:func:`_continue_as`). On the
  work-delivery games the last nu Z pass (the one confirming Z) is taken over from step 0.
* Without assumptions (no ENV_LIVENESS: ``nu X`` is one ``cox``) the target grows as
  ``reach_{r+1} = reach_r | exists y'. rho_s & (Y_{r+1} & !Y_r)'``: priming a BDD costs in
  proportion to its size (CUDD's permutation has no cache across calls) and the new states of
  a layer are a much smaller BDD than the layer.

The iterates of the last pass are kept in :class:`Solution` for strategy extraction:
``y_layers[j][r]`` is the r-th iterate of ``mu Y`` for goal j (strictly increasing; the last one
equals Z; empty when Z is empty) and ``x_layers[j][r][i]`` the ``nu X`` fixpoint for
assumption i in that iterate (``OR_i x_layers[j][r][i] == y_layers[j][r]``). Inside ``nu X``
the first step from TRUE reuses ``exists y'. rho_s & !A_i`` and the last X' computed serves as
the next Y', so priming happens once per X step.
"""

from __future__ import annotations

from collections.abc import Sequence

from synthesis.encoding import BDD
from synthesis.game import Game
from synthesis.record import Record

__all__ = [
    "Solution",
    "losing_initial_inputs",
    "mu_y",
    "nu_x",
    "nu_z",
    "realizable",
    "solve",
    "winning_initial_states",
]


class Solution(Record, frozen=True, eq=False):
    """The winning region and the fixpoint iterates of a solved game.

    Attributes:
        game: The game.
        winning: Z, the system's winning region (unprimed bits).
        y_layers: ``y_layers[j][r]``: r-th iterate of mu Y for goal j, r = 0 first.
        x_layers: ``x_layers[j][r][i]``: nu X fixpoint for goal j, iterate r, assumption i.
        iterations: Passes of the outer nu Z loop.
        y_iterations: Total mu Y iterations over all passes.
    """

    game: Game
    winning: BDD
    y_layers: tuple[tuple[BDD, ...], ...]
    x_layers: tuple[tuple[tuple[BDD, ...], ...], ...]
    iterations: int
    y_iterations: int = 0


class _Attractor(Record, frozen=True, eq=False):
    """Result of one mu Y: its value, iterates, the nu X values at the limit, and its targets.

    ``reach[r]`` is the target ``exists y'. rho_s & ((G_j & Z') | Y_r')`` of step r (``Y_0`` =
    FALSE), kept at steps 0, 1, 2, 4, 8, ... only (None elsewhere; :func:`_kept`), one entry
    per step including the last (``len(reach) == len(y_layers) + 1``). Keeping every target
    would add thousands of live nodes, which the reordering policy reads as growth; once the
    targets of two runs agree they agree at every later step, so comparing at these steps
    finds an agreement at step r by step 2r.
    """

    y: BDD
    y_layers: tuple[BDD, ...]
    x_layers: tuple[tuple[BDD, ...], ...]
    x_limit: tuple[BDD, ...]
    reach: tuple[BDD | None, ...] = ()


def nu_x(game: Game, reach: BDD, assumption: BDD, start: BDD | None = None,
         stay: BDD | None = None) -> tuple[BDD, BDD]:
    """nu X. cox(reach | (rho_s & !A_i & X')), where `reach` is already ``exists y'. rho_s & T``.

    Args:
        game: The game.
        reach: ``exists y'. rho_s & ((G_j & Z') | Y')`` (unprimed bits and primed inputs).
        assumption: A_i (a transition predicate).
        start: A pre-fixpoint above the greatest fixpoint (TRUE when None).
        stay: ``exists y'. rho_s & !A_i`` if already known (the first step from TRUE).

    Returns:
        The greatest fixpoint X (unprimed bits) and X' (its primed copy).
    """
    if assumption == game.bdd.true:
        x = game.env_forall(reach)
        return x, game.prime(x)
    return _nu_x(game, reach, assumption, start, stay)


def _nu_x(game: Game, reach: BDD, assumption: BDD, start: BDD | None,
          stay: BDD | None) -> tuple[BDD, BDD]:
    bdd = game.bdd
    env_forall, sys_exists, prime = game.env_forall, game.sys_exists, game.prime
    checkpoint = game.checkpoint
    not_a = ~assumption
    if start is None or start == bdd.true:
        # X = TRUE: the target is reach | (rho_s & !A_i), independent of X
        x = env_forall(reach | (sys_exists(not_a) if stay is None else stay))
    else:
        x = start
    while True:
        checkpoint()
        x_primed = prime(x)
        x_new = env_forall(reach | sys_exists(not_a & x_primed))
        if x_new == x:
            return x, x_primed
        x = x_new


def mu_y(game: Game, goal: BDD, z: BDD, warm: _Attractor | None = None) -> _Attractor:
    """mu Y. OR_i nu X. cox((rho_s & G_j & Z') | (rho_s & Y') | (rho_s & !A_i & X')).

    Args:
        game: The game.
        goal: G_j (a transition predicate).
        z: The current Z (unprimed bits).
        warm: This goal's result for a Z' containing `z` (in :func:`nu_z`: the previous pass),
            for warm-starting nu X and for reusing its steps once the targets agree.

    Returns:
        The least fixpoint with its iterates.
    """
    bdd = game.bdd
    false, true = bdd.false, bdd.true
    sys_exists, prime, env_forall = game.sys_exists, game.prime, game.env_forall
    checkpoint = game.checkpoint
    to_goal = reach = sys_exists(goal & prime(z))  # step 0 (Y = FALSE): G_j & Z' alone
    old = warm.reach if warm is not None else ()
    # no assumption but TRUE (no ENV_LIVENESS): nu X is one cox, and no X' is needed
    trivial = all(a == true for a in game.env_prog)
    if not trivial:
        stays = tuple(sys_exists(~a) for a in game.env_prog)
        assumptions = tuple(enumerate(game.env_prog))
    n_assumptions = len(game.env_prog)
    y = false
    layers: list[BDD] = []
    xs_per_layer: list[tuple[BDD, ...]] = []
    reaches: list[BDD | None] = []
    while True:
        checkpoint()
        r = len(layers)
        kept = _kept(r)
        if kept and r < len(old) and old[r] == reach:
            assert warm is not None
            return _continue_as(warm, r, y, layers, xs_per_layer, reaches)
        reaches.append(reach if kept else None)
        if trivial:
            y_new = env_forall(reach)
            xs = (y_new,) * n_assumptions
        else:
            pairs = [_nu_x(game, reach, a, _warm_start(warm, r, i), stays[i]) if a != true
                     else nu_x(game, reach, a) for i, a in assumptions]
            xs = tuple(x for x, _ in pairs)
            y_new = _disjoin(xs)
        if y_new == y:
            return _Attractor(y, tuple(layers), tuple(xs_per_layer), xs, tuple(reaches))
        layers.append(y_new)
        xs_per_layer.append(xs)
        if trivial:
            # reach_{r+1} = reach_r | exists y'. rho_s & (Y_{r+1} & !Y_r)': exists and priming
            # distribute over |, and the new states are a smaller BDD to prime than Y_{r+1}
            reach = reach | sys_exists(prime(y_new & ~y))
        else:
            y_primed = _disjoin([xp for _, xp in pairs])
            reach = to_goal | sys_exists(y_primed)
        y = y_new


def _continue_as(warm: _Attractor, r: int, y: BDD, layers: list[BDD],
                 xs_per_layer: list[tuple[BDD, ...]], reaches: list[BDD | None]) -> _Attractor:
    """The rest of a mu Y whose step-r target equals that of `warm`'s step r.

    Every later step is a function of its target alone (nu X has a unique value), and the
    targets stay equal: with Z smaller than for `warm`, ``G_j & Z'`` only shrinks, and
    ``reach_r`` already contains ``warm``'s (they are equal), so
    ``reach_{k+1} = (G_j & Z')-part | exists y'. rho_s & Y_{k+1}'`` is the same BDD in both runs.
    So the remaining iterates are `warm`'s from step r on (stopping where this run's would).
    """
    steps = len(warm.reach)
    for k in range(r, steps):
        y_k = warm.y_layers[k] if k < len(warm.y_layers) else warm.y
        xs_k = warm.x_layers[k] if k < len(warm.x_layers) else warm.x_limit
        reaches.append(warm.reach[k])  # kept at the same steps
        if y_k == y:
            return _Attractor(y, tuple(layers), tuple(xs_per_layer), xs_k, tuple(reaches))
        layers.append(y_k)
        xs_per_layer.append(xs_k)
        y = y_k
    # the last step of `warm` (its limit) became a new layer here: the next step is stationary
    # with the same target (kept only if its step number is)
    last = warm.reach[-1] if warm.reach[-1] is not None and _kept(steps) else None
    return _Attractor(y, tuple(layers), tuple(xs_per_layer), warm.x_limit, (*reaches, last))


def _kept(r: int) -> bool:
    """Whether step r's target is kept for comparing with a later run: r = 0 or a power of 2."""
    return r & (r - 1) == 0


def _warm_start(warm: _Attractor | None, r: int, i: int) -> BDD | None:
    if warm is None:
        return None
    if r < len(warm.x_layers):
        return warm.x_layers[r][i]
    return warm.x_limit[i]


def _disjoin(us: Sequence[BDD]) -> BDD:
    out = us[0]
    for u in us[1:]:
        out = out | u
    return out


def nu_z(game: Game) -> Solution:
    """nu Z. AND_j mu Y ... (chaotic iteration; see the module docstring)."""
    bdd = game.bdd
    z = bdd.true
    m = len(game.sys_prog)
    results: list[_Attractor | None] = [None] * m
    used_z: list[BDD | None] = [None] * m  # the Z each goal's mu Y last ran with
    passes = 0
    y_iterations = 0
    while not all(u is not None and u == z for u in used_z):
        passes += 1
        for j, goal in enumerate(game.sys_prog):
            if used_z[j] is not None and used_z[j] == z:
                continue  # mu Y is a function of Z: same Z, same result
            att = mu_y(game, goal, z, results[j])
            results[j] = att
            used_z[j] = z
            y_iterations += len(att.y_layers) + 1
            z = z & att.y
    final = [a for a in results if a is not None]
    return Solution(
        game=game,
        winning=z,
        y_layers=tuple(a.y_layers for a in final),
        x_layers=tuple(a.x_layers for a in final),
        iterations=passes,
        y_iterations=y_iterations,
    )


def solve(game: Game) -> Solution:
    """Solves the game: the winning region Z and the iterates for strategy extraction."""
    return nu_z(game)


def realizable(solution: Solution, robotics: bool = False) -> bool:
    """Whether the spec is realizable.

    Args:
        solution: A solved game.
        robotics: Slugs' ``--sysInitRoboticsSemantics``: every state satisfying
            theta_e & theta_s must be winning. Otherwise (Slugs' default): for every input
            satisfying theta_e some output satisfies theta_s and is winning.
    """
    game = solution.game
    bdd = game.bdd
    if robotics:
        return (game.env_init & game.sys_init & ~solution.winning) == bdd.false
    return losing_initial_inputs(solution) == bdd.false


def losing_initial_inputs(solution: Solution) -> BDD:
    """Inputs satisfying theta_e for which no output satisfies theta_s inside Z (default)."""
    game = solution.game
    kit = game.encoding.kit
    answerable = kit.and_exists(game.sys_init, solution.winning, game.output_bits)
    return game.env_init & ~answerable


def winning_initial_states(solution: Solution, robotics: bool = False) -> BDD:
    """Initial states the strategy may start from: theta_e & theta_s & Z.

    In the default semantics the strategy, given initial inputs, picks one such state; in the
    robotics semantics all states of theta_e & theta_s must be among them. The argument
    `robotics` is accepted for symmetry; the set is the same.
    """
    del robotics
    game = solution.game
    return game.env_init & game.sys_init & solution.winning
