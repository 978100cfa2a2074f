"""CUDD manager sizing (:func:`synthesis.bdd.memory_estimate`): cheap for small games, dd's
defaults for large ones, and the same answers either way."""

from __future__ import annotations

import pytest

from synthesis import bdd as bdd_module
from synthesis.game import compile_spec
from synthesis.parser import parse_structured

pytest.importorskip("dd.cudd")

# CUDD's table-growth limit is maxMemory / sizeof(DdNode) / DD_MAX_LOOSE_FRACTION (32 and 5 on
# 64-bit builds): it tells which memory target a manager was made with.
LOOSE = 32 * 5


def test_small_games_get_the_small_memory_target() -> None:
    small = bdd_module.make_manager(backend="cudd", variables=bdd_module.SMALL_GAME_VARIABLES)
    assert small.configure()["loose_up_to"] == bdd_module.SMALL_GAME_MEMORY // LOOSE
    large = bdd_module.make_manager(backend="cudd",
                                    variables=bdd_module.SMALL_GAME_VARIABLES + 1)
    default = bdd_module.make_manager(backend="cudd")
    assert large.configure()["loose_up_to"] == default.configure()["loose_up_to"]
    assert default.configure()["loose_up_to"] > 8 * bdd_module.SMALL_GAME_MEMORY // LOOSE


def test_encoding_sizes_its_manager_by_its_bits() -> None:
    spec = parse_structured("[INPUT]\nx:0...30\n\n[OUTPUT]\ny:0...30\n\n[SYS_TRANS]\ny' = x'\n",
                            "t.structuredslugs")
    game = compile_spec(spec)  # 10 bits, 20 BDD variables: small
    assert len(game.bdd.vars) == 20
    assert game.bdd.configure()["loose_up_to"] == bdd_module.SMALL_GAME_MEMORY // LOOSE


def test_memory_target_changes_no_answer(monkeypatch) -> None:
    """The same game solved with both targets: same winning region, same node counts."""
    from synthesis.fixpoint import realizable, solve

    text = ("[INPUT]\nx:0...7\n\n[OUTPUT]\ny:0...7\n\n[SYS_TRANS]\ny' = x\n\n"
            "[ENV_LIVENESS]\nx = 3\n\n[SYS_LIVENESS]\ny = 3\n")
    results = []
    for target in (bdd_module.SMALL_GAME_MEMORY, None):
        monkeypatch.setattr(bdd_module, "memory_estimate", lambda _v, t=target: t)
        game = compile_spec(parse_structured(text, "t.structuredslugs"))
        solution = solve(game)
        results.append((realizable(solution), game.count_states(solution.winning),
                        solution.winning.dag_size))
    assert results[0] == results[1]
    assert results[0][0] is True


@pytest.mark.parametrize("policy", ["adaptive", "always", "compile"])
def test_compile_sifts_with_the_tighter_growth_bound(policy: str) -> None:
    """Sifting while compiling (and the one sift after) uses COMPILE_MAX_GROWTH; the fixpoint
    gets CUDD's own bound back."""
    manager = bdd_module.make_manager(backend="cudd", reorder=policy)
    default = manager.configure()["max_growth"]
    assert default != pytest.approx(bdd_module.COMPILE_MAX_GROWTH)
    policy_obj = bdd_module.Reordering(manager, policy)
    assert manager.configure()["max_growth"] == pytest.approx(bdd_module.COMPILE_MAX_GROWTH)
    manager.declare("a", "b")
    policy_obj.after_compile()
    assert manager.configure()["max_growth"] == pytest.approx(default)
    spec = parse_structured("[INPUT]\nx:0...30\n\n[OUTPUT]\ny:0...30\n\n[SYS_TRANS]\ny' = x'\n",
                            "t.structuredslugs")
    game = compile_spec(spec, reorder=policy)
    assert game.bdd.configure()["max_growth"] == pytest.approx(default)


def test_never_leaves_the_growth_bound_alone() -> None:
    manager = bdd_module.make_manager(backend="cudd", reorder="never")
    default = manager.configure()["max_growth"]
    bdd_module.Reordering(manager, "never")
    assert manager.configure()["max_growth"] == default
