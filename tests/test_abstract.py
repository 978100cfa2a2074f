"""Abstract episodes: exact environment moves, faithful controllers and determinism.

Their speed is measured in `scripts/bench_campaign.py` (warm in-process rates), not here.
"""

from __future__ import annotations

import itertools
import pickle

import numpy as np
import pytest

from hri_sim.game.abstract import (
    AbstractGame,
    ExplicitController,
    Faults,
    iter_legal_inputs,
    run_abstract_episode,
    synthesized_controller,
)
from hri_sim.game.generate import generate
from hri_sim.game.naive import NaiveController
from hri_sim.game.params import WorkCellParams
from synthesis.spec import Add, Clause, Compare, IntConst, Spec, Var, Variable, evaluate


@pytest.fixture(scope="module")
def spec() -> Spec:
    return generate(WorkCellParams(initial_backlog=(9, 26)))


@pytest.fixture(scope="module")
def synthesized(spec):
    return synthesized_controller(spec)


@pytest.fixture(scope="module")
def game(spec, synthesized) -> AbstractGame:
    return AbstractGame(spec, synthesized[0], response_bound=38)


@pytest.fixture(scope="module")
def naive_game(spec) -> AbstractGame:
    return AbstractGame(spec, NaiveController.for_spec(spec))


def _all_inputs(spec: Spec):
    names = spec.input_names
    for values in itertools.product(*(tuple(v.values()) for v in spec.env_vars)):
        yield dict(zip(names, values, strict=True))


def _sample_states(spec: Spec, n: int, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield {v.name: bool(rng.integers(2)) if v.is_bool else int(rng.integers(v.lo, v.hi + 1))
               for v in spec.variables}


def test_legal_inputs_match_brute_force(spec, naive_game):
    for state in _sample_states(spec, 12, seed=3):
        want = sorted(tuple(x.values()) for x in _all_inputs(spec)
                      if all(evaluate(c.expr, state, x) for c in spec.env_safety))
        got = sorted(tuple(x.values()) for x in iter_legal_inputs(naive_game, state))
        assert got == want


def test_legal_inputs_match_the_solvers_bdds(spec, naive_game):
    from synthesis.game import compile_spec

    g = compile_spec(spec)
    primed = set(g.input_bits_primed)
    rng_states = list(_sample_states(spec, 40, seed=11))
    rng_states.append({"RS": 1, "BL": 12, "O1": False, "O2": True, "S": False, "c": True,
                       "HF": True, "tries": 0, "Go": 0})
    for state in rng_states:
        u = g.bdd.let(g.encode_state(state), g.env_trans)
        want = set()
        for a in g.bdd.pick_iter(u, care_vars=primed):
            d = g.decode(a)
            want.add(tuple(d[f"{n}'"] for n in spec.input_names))
        got = {tuple(x.values()) for x in iter_legal_inputs(naive_game, state)}
        assert got == want


def test_fault_inputs_break_exactly_the_chosen_clause(spec, naive_game):
    state = {"RS": 0, "BL": 20, "O1": True, "O2": False, "S": False, "c": False, "HF": False,
             "tries": 0, "Go": 0}
    sid = naive_game.state_id(tuple(state[n] for n in naive_game.names))
    d2 = next(i for i, c in enumerate(spec.env_safety) if c.label.startswith("Φd2")
              and "O1" in c.text)
    moves = naive_game.fault_inputs(sid, d2)
    assert moves
    for m in moves:
        nxt = dict(zip(spec.input_names, m, strict=True))
        failed = [i for i, c in enumerate(spec.env_safety) if not evaluate(c.expr, state, nxt)]
        assert failed == [d2]


def test_synthesized_episodes_keep_every_guarantee(game):
    gaps = []
    for seed in range(300):
        ep = run_abstract_episode(game, seed=seed, steps=200)
        assert ep.end == "completed"
        assert ep.guarantee_violations == 0, ep.records
        assert 1 <= ep.track_min and ep.track_max <= 26
        gaps.append(ep.max_goal_gap)
    assert max(gaps) < 38  # the solver's attractor depth bounds the wait for the goal
    assert sum(run_abstract_episode(game, seed=s, steps=200).goal_hits for s in range(5)) > 0


def test_naive_episodes_overload_the_worker(naive_game):
    ep = run_abstract_episode(naive_game, seed=1, steps=200)
    assert ep.guarantee_violations > 0
    keys = dict(ep.by_clause)
    assert keys["guarantee: Φ1 [paper]: G BL'<=26"] > 0
    first = ep.first_guarantee_violation()
    assert first is not None and first.formula == "BL' <= 26"
    assert dict(first.values)["BL'"] > 26
    assert ep.track_max > 26


def test_episodes_are_deterministic(game, naive_game):
    for g in (game, naive_game):
        a = run_abstract_episode(g, seed=42, steps=150)
        b = run_abstract_episode(g, seed=42, steps=150)
        c = run_abstract_episode(g, seed=43, steps=150)
        assert a == b
        assert (a.goal_hits, a.track_min, a.max_goal_gap, a.by_clause) != \
               (c.goal_hits, c.track_min, c.max_goal_gap, c.by_clause) or a.records != c.records


def test_explicit_controller_agrees_with_the_symbolic_strategy(spec, synthesized, game):
    from synthesis.strategy import synthesize

    strategy = synthesize(spec)
    ctl = synthesized[0]
    rng = np.random.default_rng(5)
    for _ in range(10):
        nid, _, _ = game.initial_nodes()[int(rng.integers(len(game.initial_nodes())))]
        state = dict(game.state(game.nodes[nid].sid))
        inputs = {n: state[n] for n in spec.input_names}
        strategy.reset()
        out, memory = ctl.start(inputs)
        assert strategy.initial(inputs) == out
        for _ in range(40):
            legal = list(iter_legal_inputs(game, state))
            inputs = legal[int(rng.integers(len(legal)))]
            out, memory = ctl.react(memory, state, inputs)
            assert strategy.move(inputs) == out
            state = {**inputs, **out}


def test_faults_are_reported_and_do_not_crash(spec, synthesized, naive_game):
    faults = Faults((("d2", 0.3), ("d1", 0.1)))
    g = AbstractGame(spec, synthesized[0])
    eps = [run_abstract_episode(g, seed=s, steps=100, faults=faults) for s in range(30)]
    assert sum(e.assumption_violations for e in eps) > 0
    keys = {k for e in eps for k, _ in e.by_clause}
    assert any("Φd2" in k for k in keys)
    for e in eps:
        for r in e.records:
            if r.kind == "guarantee":
                assert r.after_assumption_violation
    naive_eps = [run_abstract_episode(naive_game, seed=s, steps=100, faults=faults)
                 for s in range(10)]
    assert all(e.end == "completed" for e in naive_eps)
    assert all(e.assumption_violations > 0 for e in naive_eps)


def test_faulty_episodes_recover_as_physics_episodes_do(spec, synthesized):
    """Issue 17: with every assumption faulted, the strategy answers with Strategy.recover (and
    a fallback outside its winning region) instead of stopping after a few steps."""
    faults = Faults((("", 0.3),))
    g = AbstractGame(spec, synthesized[0], response_bound=38)
    eps = [run_abstract_episode(g, seed=s, steps=100, faults=faults) for s in range(20)]
    assert not any(e.end.startswith("controller stopped") for e in eps), [e.end for e in eps]
    assert sum(e.steps for e in eps) >= 20 * 50
    assert sum(e.goal_hits for e in eps) > 0
    assert all(r.after_assumption_violation for e in eps for r in e.records
               if r.kind == "guarantee")
    old = AbstractGame(spec, ExplicitController(synthesized[0].machine), response_bound=38)
    before = [run_abstract_episode(old, seed=s, steps=100, faults=faults) for s in range(20)]
    assert sum(e.steps for e in before) < sum(e.steps for e in eps)
    assert pickle.loads(pickle.dumps(synthesized[0]))._strategy is None  # BDDs stay behind


def test_a_strict_strategy_stops_cleanly_on_a_fault(spec, synthesized):
    strict = ExplicitController(synthesized[0].machine, recover=False)
    g = AbstractGame(spec, strict)
    ep = run_abstract_episode(g, seed=0, steps=100, faults=Faults((("", 1.0),)))
    assert ep.end.startswith("controller stopped")
    assert ep.assumption_violations >= 1 and ep.steps < 100


def test_environment_deadlock_ends_the_episode():
    x = Variable.integer("x", 0, 3)
    y = Variable.boolean("y")
    grow = Clause(Compare("=", Var("x", True), Add(Var("x"), IntConst(1))), 1, "grow")
    spec = Spec(env_vars=(x,), sys_vars=(y,),
                env_init=(Clause(Compare("=", Var("x"), IntConst(0)), 1, "x=0"),),
                env_safety=(grow,))
    g = AbstractGame(spec, lambda inputs: {"y": True})
    ep = run_abstract_episode(g, seed=0, steps=10)
    assert ep.end == "environment deadlock" and ep.steps == 3


def test_a_game_pickles_and_rebuilds(spec, naive_game):
    clone = pickle.loads(pickle.dumps(naive_game))
    assert run_abstract_episode(clone, seed=9, steps=80) == \
        run_abstract_episode(naive_game, seed=9, steps=80)
    ep = run_abstract_episode(naive_game, seed=9, steps=80)
    assert pickle.loads(pickle.dumps(ep)) == ep


def test_spec_entry_point_caches_the_game(spec):
    ctl = NaiveController.for_spec(spec)
    a = run_abstract_episode(spec, ctl, seed=4, steps=50)
    assert a == run_abstract_episode(spec, ctl, seed=4, steps=50)
    with pytest.raises(ValueError, match="controller"):
        run_abstract_episode(spec, None, seed=4, steps=50)


def test_naive_controller_moves_like_a_person():
    n = NaiveController(positions=3)
    assert n.decide({"RS": 0, "HF": False, "O1": False, "O2": False}) == {"Go": 1}
    assert n.decide({"RS": 0, "HF": False, "O1": True, "O2": False}) == {"Go": 0}
    assert n.decide({"RS": 2, "HF": False, "O1": False, "O2": False}) == {"Go": 3}
    assert n.decide({"RS": 3, "HF": False, "O1": False, "O2": False}) == {"Go": 3}
    assert n.decide({"RS": 3, "HF": True, "O1": False, "O2": False}) == {"Go": 2}
    assert n.decide({"RS": 3, "HF": True, "O1": False, "O2": True}) == {"Go": 3}
    assert n.decide({"RS": 2, "HF": True, "O1": True, "O2": False}) == {"Go": 2}
    assert n.decide({"RS": 0, "HF": True, "O1": False, "O2": False}) == {"Go": 0}
    assert n.initial({"RS": 0, "HF": False, "O1": False, "O2": False}) == {"Go": 1}
    assert n.state["Go"] == 1 and n.input_names == ("RS", "HF", "O1", "O2")
    with pytest.raises(ValueError):
        NaiveController(positions=0)

