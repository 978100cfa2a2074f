"""The accelerated fixpoint (synthesis.fixpoint) against the GR(1) formula computed plainly.

:func:`plain_solve` evaluates

    Z = nu Z. AND_j mu Y. OR_i nu X. cox((G_j & Z') | Y' | (!A_i & X'))

exactly as written, with :meth:`Game.cpre` and nothing reused: every nu X from TRUE, every
mu Y from FALSE, the whole conjunction over the goals recomputed per Z pass, every iterate
primed from scratch. :func:`synthesis.fixpoint.solve` must give the same winning region and,
for the final Z, the same iterates (``y_layers``, ``x_layers``) BDD for BDD; these tests fail
if one of its shortcuts (incremental targets, warm-started nu X, reusing a previous pass's
steps once the targets agree, chaotic Z updates) changes a value.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from shared_data import EXAMPLES, require, slugs_rows
from test_bruteforce import specs

from synthesis import fixpoint
from synthesis.corridor import corridor
from synthesis.fixpoint import mu_y, solve
from synthesis.game import Game, compile_spec
from synthesis.parser import parse_file, parse_structured
from synthesis.spec import Spec


def _plain_mu_y(game: Game, goal, z) -> tuple[list, list]:
    bdd = game.bdd
    y = bdd.false
    layers: list = []
    xs_per_layer: list = []
    while True:
        xs = []
        for a in game.env_prog:
            x = bdd.true
            while True:
                target = (goal & game.prime(z)) | game.prime(y) | (~a & game.prime(x))
                x_new = game.cpre(target)
                if x_new == x:
                    break
                x = x_new
            xs.append(x)
        y_new = bdd.false
        for x in xs:
            y_new |= x
        if y_new == y:
            return layers, xs_per_layer
        layers.append(y_new)
        xs_per_layer.append(tuple(xs))
        y = y_new


def plain_solve(game: Game):
    """(Z, y_layers, x_layers) by the formula (Jacobi iteration over the goals)."""
    bdd = game.bdd
    z = bdd.true
    while True:
        runs = [_plain_mu_y(game, goal, z) for goal in game.sys_prog]
        z_new = bdd.true
        for layers, _ in runs:
            z_new &= layers[-1] if layers else bdd.false
        if z_new == z:
            return z, [r[0] for r in runs], [r[1] for r in runs]
        z = z_new


def _agree(game: Game) -> None:
    z, y_layers, x_layers = plain_solve(game)
    solution = solve(game)
    assert solution.winning == z
    assert [list(ls) for ls in solution.y_layers] == y_layers
    assert [[tuple(xs) for xs in per_goal] for per_goal in solution.x_layers] == x_layers


@settings(max_examples=150, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(specs())
def test_random_specs_give_the_plain_iterates(spec: Spec) -> None:
    _agree(compile_spec(spec, reorder="never"))


@pytest.mark.parametrize("n", [1, 3, 8])
def test_corridor_gives_the_plain_iterates(n: int) -> None:
    _agree(compile_spec(corridor(n)))


def _example_paths() -> list[Path]:
    rows = [r["file"] for r in slugs_rows()
            if r["file"].endswith(".structuredslugs") and "basicEvasion" not in r["file"]]
    return [EXAMPLES / f for f in rows]


@pytest.mark.parametrize("path", _example_paths(), ids=lambda p: p.stem)
def test_slugs_examples_give_the_plain_iterates(path: Path) -> None:
    _agree(compile_spec(parse_file(require(path))))  # skips without Slugs' examples


# A work-delivery-like game in miniature: a backlog the environment lowers by 0..2 per step, the
# system refilling it only at the far end of a corridor; the last Z pass repeats the previous
# pass's targets from step 0 on, so the solver reuses that pass instead of recomputing it.
BACKLOG = """
[INPUT]
bl:0...15
rs:0...4
[OUTPUT]
go:0...4
[ENV_INIT]
bl >= 3
rs = 0
[ENV_TRANS]
rs' = go
(rs' = 4 & rs != 4) -> bl' = 15
!(rs' = 4 & rs != 4) -> (bl' = bl | bl' + 1 = bl | bl' + 2 = bl | (bl < 2 & bl' = 0))
[SYS_INIT]
go = 0
[SYS_TRANS]
go' = rs' | go' = rs' + 1 | go' + 1 = rs'
bl' > 0
[SYS_LIVENESS]
rs = 0
"""


def test_a_reused_pass_gives_the_plain_iterates() -> None:
    game = compile_spec(parse_structured(BACKLOG))
    reused: list[int] = []
    original = fixpoint._continue_as

    def spy(warm, r, *args):
        reused.append(r)
        return original(warm, r, *args)

    fixpoint._continue_as = spy
    try:
        _agree(game)
    finally:
        fixpoint._continue_as = original
    assert reused  # the shortcut was taken


def _warm_runs(game: Game, seen: list[tuple[bool, bool]] | None = None) -> None:
    """mu Y warm-started from a run with a larger Z has the iterates of a cold run and of the
    plain formula, for Z among TRUE, the legal states and the iterates of a cold run from TRUE
    (any larger Z is allowed, not only nu Z's previous pass; this reaches the reuse of a
    previous run from a later step r > 0 too)."""
    bdd = game.bdd
    original = fixpoint._continue_as

    def spy(warm, r, *args):
        out = original(warm, r, *args)
        if seen is not None:
            seen.append((r > 0 and out.y_layers != warm.y_layers, len(out.reach) > len(warm.reach)))
        return out

    fixpoint._continue_as = spy
    try:
        for goal in game.sys_prog:
            zs = [bdd.true, *mu_y(game, goal, bdd.true).y_layers, game.legal]
            for big in zs:
                warm = mu_y(game, goal, big)
                for small in zs:
                    small = small & big
                    cold = mu_y(game, goal, small)
                    hot = mu_y(game, goal, small, warm)
                    plain_layers, plain_xs = _plain_mu_y(game, goal, small)
                    assert list(cold.y_layers) == plain_layers == list(hot.y_layers)
                    assert list(cold.x_layers) == plain_xs == list(hot.x_layers)
                    assert cold.y == hot.y and cold.x_limit == hot.x_limit
    finally:
        fixpoint._continue_as = original


@settings(max_examples=150, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(specs())
def test_warm_mu_y_equals_cold_for_every_smaller_z(spec: Spec) -> None:
    _warm_runs(compile_spec(spec, reorder="never"))


# found by that search: a reuse from step 1 whose earlier layers differ from the warm run's,
# and one where the warm run's limit becomes a new layer (the loop runs out of warm steps)
LATER_STEP = """
[INPUT]
n0:1...3
[OUTPUT]
n1:0...3
n2:1...3
b3
[ENV_INIT]
(n0 = 1) -> (n0 + 2 > 5)
[SYS_TRANS]
n1 <= 2
b3'
[SYS_LIVENESS]
(n1' < 1) | TRUE
b3 <-> (n1' != n0)
"""
OUT_OF_STEPS = """
[INPUT]
b0
n1:0...3
[OUTPUT]
n2:0...3
[ENV_TRANS]
!b0' & (TRUE -> (n2 + 1 >= 4))
[SYS_TRANS]
(b0 & (n2' < n1')) | b0
(TRUE | b0') ^ b0'
[SYS_LIVENESS]
b0 & (n2' + 1 > n1)
b0'
"""


@pytest.mark.parametrize(("text", "case"), [(LATER_STEP, 0), (OUT_OF_STEPS, 1)],
                         ids=["later-step", "out-of-steps"])
def test_reuse_corner_cases_give_the_plain_iterates(text: str, case: int) -> None:
    seen: list[tuple[bool, bool]] = []
    game = compile_spec(parse_structured(text), reorder="never")
    _warm_runs(game, seen)
    assert any(s[case] for s in seen)
    _agree(game)
