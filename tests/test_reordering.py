"""BDD reordering policies: same verdicts and winning regions under every policy; the adaptive
policy switches dynamic reordering back on exactly when the live nodes outgrow the game."""

from __future__ import annotations

import pytest
from shared_data import EXAMPLES, REFERENCE, require, slugs_rows

from synthesis.bdd import REORDER_POLICIES, Reordering, make_manager, reorder_policy
from synthesis.fixpoint import realizable, solve
from synthesis.game import compile_spec
from synthesis.parser import parse_file, parse_structured

SMALL = [
    "two_customer_waiter.txt",
    "unrealizable_waiter.txt",
    "water_reservoir.structuredslugs",
    "networks.slugsin",
    "specification_debugging_examples/multi_robot_scenario.structuredslugs",
]


def _expected() -> dict[str, str]:
    return {row["file"]: row["realizable"] for row in slugs_rows()}


def _verdict_and_count(path, policy: str) -> tuple[bool, int]:
    game = compile_spec(parse_file(path), reorder=policy)
    solution = solve(game)
    return realizable(solution), game.count_states(solution.winning & game.legal)


@pytest.mark.parametrize("name", SMALL)
def test_every_policy_same_answer(name: str) -> None:
    expected = _expected()[name]
    answers = {p: _verdict_and_count(require(EXAMPLES / name), p) for p in REORDER_POLICIES}
    assert len(set(answers.values())) == 1, answers
    assert answers["adaptive"][0] == (expected == "realizable")


def test_paper_game_every_policy() -> None:
    answers = {p: _verdict_and_count(require(REFERENCE), p) for p in REORDER_POLICIES}
    assert len(set(answers.values())) == 1, answers


def test_policy_names() -> None:
    assert reorder_policy(True) == "adaptive"
    assert reorder_policy(False) == "never"
    assert reorder_policy("always") == "always"
    with pytest.raises(ValueError, match="unknown reordering policy"):
        reorder_policy("sometimes")


def test_policy_settings_after_compile() -> None:
    spec = parse_structured("[INPUT]\nx:0...30\n\n[OUTPUT]\ny:0...30\n\n[SYS_TRANS]\ny' = x'\n")
    for policy, on in (("always", True), ("compile", False), ("adaptive", False),
                       ("never", False)):
        game = compile_spec(spec, reorder=policy)
        assert game.bdd.configure()["reordering"] is on, policy
        assert (game.reordering.limit is not None) == (policy == "adaptive")


def test_adaptive_enables_when_outgrown() -> None:
    bdd = make_manager(reorder="adaptive")
    bdd.declare(*[f"v{i}" for i in range(40)])
    policy = Reordering(bdd, "adaptive", growth=2.0, floor=10, payback=0.0, rising=0.0)
    policy.after_compile()
    assert bdd.configure()["reordering"] is False
    limit = policy.limit
    assert limit is not None
    policy.checkpoint()
    assert policy.limit == limit and bdd.configure()["reordering"] is False
    # build more live nodes than the limit: a function with many distinct cofactors
    keep = []
    u = bdd.false
    for i in range(0, 40, 2):
        u = u | (bdd.var(f"v{i}") & bdd.var(f"v{39 - i}"))
        keep.append(u)
    assert len(bdd) > limit
    policy.checkpoint()  # one reading above the limit is not enough: it may be a passing peak
    assert not policy.enabled and bdd.configure()["reordering"] is False
    policy.checkpoint()
    assert policy.enabled and policy.enabled_at is not None
    assert bdd.configure()["reordering"] is True


def _outgrown(payback: float, budget: float = 0.2, rising: float = 0.0,
              payback_flat: float = 5.0) -> tuple[Reordering, object, list]:
    """A manager whose live nodes exceed the adaptive limit after one checkpoint."""
    bdd = make_manager(reorder="adaptive")
    bdd.declare(*[f"v{i}" for i in range(40)])
    policy = Reordering(bdd, "adaptive", growth=2.0, floor=10, payback=payback, budget=budget,
                        rising=rising, payback_flat=payback_flat)
    policy.after_compile()
    keep = []
    u = bdd.false
    for i in range(0, 40, 2):
        u = u | (bdd.var(f"v{i}") & bdd.var(f"v{39 - i}"))
        keep.append(u)
    assert policy.limit is not None and len(bdd) > policy.limit
    return policy, bdd, keep


def test_adaptive_waits_until_the_work_pays_for_a_sift() -> None:
    # the few look-ups spent building the function are far below a sift's cost estimate
    policy, bdd, _keep = _outgrown(payback=1e6, payback_flat=1e6)
    for _ in range(6):
        policy.checkpoint()
    assert not policy.enabled and policy.enabled_at is None
    assert bdd.configure()["reordering"] is False
    assert policy.readings == 6


def test_adaptive_switches_off_when_reordering_exceeds_its_budget() -> None:
    policy, bdd, _keep = _outgrown(payback=0.0, budget=1e-9)
    policy.checkpoint()
    policy.checkpoint()
    assert policy.enabled and bdd.configure()["reordering"] is True
    bdd.reorder()  # a reordering while enabled is charged at the next reading
    policy.checkpoint()
    assert not policy.enabled and policy.switches == 2
    assert bdd.configure()["reordering"] is False
    assert policy.limit is not None and policy.limit >= 2 * 10


def test_adaptive_wants_the_live_nodes_still_rising() -> None:
    # over the limit at two readings with the work paid for, but not growing between them (the
    # iterates have stopped expanding: cinderella-stepmother n6c2_13 at 52-68 k live nodes, where
    # a late sift costs more than the rest of the solve)
    policy, bdd, keep = _outgrown(payback=0.0, rising=1.25, payback_flat=1e9)
    policy.checkpoint()
    policy.checkpoint()
    assert not policy.enabled and bdd.configure()["reordering"] is False
    # a quarter more live nodes than at the previous reading: still expanding, switch on
    u = keep[-1]
    for i in range(1, 39, 2):
        for j in range(0, 38, 3):
            u = u | (bdd.var(f"v{i}") & bdd.var(f"v{j}") & ~bdd.var(f"v{39 - j}"))
            keep.append(u)
    assert len(bdd) >= 1.25 * policy._last
    policy.checkpoint()
    assert policy.enabled and bdd.configure()["reordering"] is True


def test_adaptive_switches_on_without_growth_once_the_work_is_large() -> None:
    # not rising, but the work since the last switch exceeds payback_flat sifts (a long solve
    # at a steady size, as basicEvasion's 47-74 k live nodes): rent-or-buy with a wide margin
    policy, bdd, _keep = _outgrown(payback=1e9, rising=1e9, payback_flat=0.0)
    policy.checkpoint()
    policy.checkpoint()
    assert policy.enabled and bdd.configure()["reordering"] is True
