"""The vectorised verifier (synthesis.check_fast) against the reference verifier (synthesis.check)
and the brute-force checker of test_check: same verdicts on strategies and on their mutants."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shared_data import EXAMPLES, require
from test_check import (
    _TOGGLE,
    _node,
    _strategy_doc,
    _toggle_doc,
    brute_verify,
    mutations,
    random_specs,
)

from synthesis import strategy_file
from synthesis.check import load_machine, verify
from synthesis.check_fast import MachineArrays, read_arrays, verify_fast
from synthesis.errors import StrategyFormatError
from synthesis.explicit import ExplicitStrategy
from synthesis.parser import parse_file, parse_structured
from synthesis.spec import Spec
from synthesis.strategy import explicit, synthesize
from synthesis.strategy_file import read_json


def _both(spec: Spec, doc: dict, robotics: bool = False) -> tuple[bool, bool]:
    return (verify(spec, doc, robotics=robotics).ok,
            verify_fast(spec, doc, robotics=robotics).ok)


def test_hand_made_cases() -> None:
    live = parse_structured(_TOGGLE + "[ENV_LIVENESS]\nreq\n")
    assert verify_fast(live, _toggle_doc()).ok
    no_env = parse_structured(_TOGGLE)
    stuck = _toggle_doc()
    stuck["nodes"]["0"] = _node({"req": False, "grant": False}, [0, 1])
    stuck["nodes"]["1"] = _node({"req": True, "grant": True}, [0])  # no successor for req'
    res = verify_fast(live, stuck)
    assert not res.ok and res.node == 1 and "no successor" in res.reason
    unsafe = _toggle_doc()
    unsafe["nodes"]["1"]["state"] = {"req": True, "grant": False}
    res = verify_fast(live, unsafe)
    assert not res.ok and "SYS_TRANS" in res.reason
    lazy = {"format": "hri-cell-strategy", "initial": [0],
            "nodes": {"0": _node({"req": False, "grant": False}, [0, 1]),
                      "1": _node({"req": True, "grant": True}, [0, 1])}}
    # without ENV_LIVENESS the environment may keep req low forever: 0 -> 0 never grants
    res = verify_fast(no_env, lazy)
    assert res.ok == verify(no_env, lazy).ok
    assert not res.ok and "SYS_LIVENESS" in res.reason


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_specs(), st.integers(0, 2**32 - 1), st.booleans())
def test_agrees_with_reference_and_brute_force(spec: Spec, seed: int, robotics: bool) -> None:
    doc = _strategy_doc(spec)
    if doc is None or len(doc["nodes"]) > 60:
        return
    assert _both(spec, doc) == (True, True)
    rng = np.random.default_rng(seed)
    for what, mutant in mutations(doc, spec, rng, 6):
        ref, fast = _both(spec, mutant, robotics)
        assert ref == fast, what
        if not robotics:
            assert fast == brute_verify(spec, load_machine(spec, mutant)), what


@pytest.mark.parametrize("name", [
    "simple_safety_example.slugsin",
    "twoDimensionalCost/simple1.slugsin",
    "specification_debugging_examples/single_robot_scenario.structuredslugs",
    "networks.slugsin",
])
def test_examples_and_mutants(name: str) -> None:
    spec = parse_file(require(EXAMPLES / name))
    doc = _strategy_doc(spec)
    assert doc is not None
    assert _both(spec, doc) == (True, True)
    rng = np.random.default_rng(11)
    caught = 0
    for what, mutant in mutations(doc, spec, rng, 20):
        ref, fast = _both(spec, mutant)
        assert ref == fast, what
        caught += not fast
    assert caught > 0


def test_arrays_from_machine_round_trip() -> None:
    spec = parse_structured(_TOGGLE + "[ENV_LIVENESS]\nreq\n")
    m = load_machine(spec, _toggle_doc())
    a = MachineArrays.of_machine(spec, m)
    assert a.n_nodes == 2 and a.n_edges == 4
    assert a.names == ("req", "grant")
    assert a.values.tolist() == [[0, 0], [1, 1]]
    assert a.indptr.tolist() == [0, 2, 4] and a.indices.tolist() == [0, 1, 0, 1]
    assert verify_fast(spec, a).ok
    bad = MachineArrays(a.names, a.values, a.indptr, np.array([0, 1, 0, 5]), a.initial)
    assert not verify_fast(spec, bad).ok


# --------------------------------------------------------------------------- streaming reader


def _same_arrays(a: MachineArrays, b: MachineArrays) -> bool:
    return (a.names == b.names and a.values.tolist() == b.values.tolist()
            and a.indptr.tolist() == b.indptr.tolist()
            and a.indices.tolist() == b.indices.tolist()
            and a.initial.tolist() == b.initial.tolist())


def _layouts(doc: dict) -> dict[str, str]:
    """The same document as our compact writer, Slugs' spaced layout, and reordered keys."""
    reordered = {**doc, "nodes": {k: {"trans": n["trans"], "state": n["state"],
                                      **({"rank": n["rank"]} if "rank" in n else {})}
                                  for k, n in doc["nodes"].items()}}
    nodes_first = {"nodes": doc["nodes"], **{k: v for k, v in doc.items() if k != "nodes"}}
    return {"compact": json.dumps(doc, separators=(",", ":")) + "\n",
            "spaced": json.dumps(doc, indent="\t"),
            "reordered": json.dumps(reordered),
            "nodes_first": json.dumps(nodes_first)}


@pytest.mark.parametrize("name", ["networks.slugsin", "twoDimensionalCost/simple1.slugsin"])
@pytest.mark.parametrize("fmt", ["json", "slugs-json"])
def test_streaming_reader_equals_full_reader(tmp_path: Path, name: str, fmt: str,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    spec = parse_file(require(EXAMPLES / name))
    machine = explicit(synthesize(spec))
    doc = machine.to_json() if fmt == "json" else machine.to_slugs_json()
    want = MachineArrays.of_machine(spec, load_machine(spec, doc))
    for layout, text in _layouts(doc).items():
        path = tmp_path / f"{layout}.json"
        path.write_text(text)
        for chunk in (5, 97, 1 << 20):
            got, goals = read_arrays(spec, path, chunk=chunk)
            assert _same_arrays(got, want), (layout, chunk)
            assert goals == max(1, len(spec.sys_prog))
        if layout != "nodes_first":  # these are read node by node, never as a whole document
            with monkeypatch.context() as m:
                m.setattr(strategy_file, "read_json", _no_full_read)
                assert _same_arrays(read_arrays(spec, path, chunk=64)[0], want), layout
        assert verify_fast(spec, path).ok and verify_fast(spec, str(path)).ok
    # plain Slugs output has no 'initial': every node meeting ENV_INIT and SYS_INIT is initial
    if fmt == "slugs-json":
        bare = {k: v for k, v in doc.items() if k != "initial"}
        path = tmp_path / "bare.json"
        path.write_text(json.dumps(bare, indent="\t"))
        want_bare = MachineArrays.of_machine(spec, load_machine(spec, bare))
        assert _same_arrays(read_arrays(spec, path)[0], want_bare)


def _no_full_read(path: object) -> None:
    raise AssertionError("the streaming reader fell back to reading the whole document")


def test_streaming_reader_verdicts_and_errors(tmp_path: Path) -> None:
    spec = parse_file(require(EXAMPLES / "networks.slugsin"))
    doc = explicit(synthesize(spec)).to_json()
    rng = np.random.default_rng(5)
    path = tmp_path / "m.json"
    for what, mutant in mutations(doc, spec, rng, 12):
        path.write_text(json.dumps(mutant, separators=(",", ":")))
        assert verify_fast(spec, path).ok == verify(spec, mutant).ok, what
    text = json.dumps(doc, separators=(",", ":"))
    bad_id = json.loads(text)
    bad_id["nodes"]["0"]["trans"] = [len(doc["nodes"]) + 3]
    bad_state = json.loads(text)
    bad_state["nodes"]["1"]["state"] = {"nope": 1}
    for broken in (text[:len(text) // 2], json.dumps(bad_id), json.dumps(bad_state),
                   text.replace('"rank":0', '"rank":-1', 1), text + "x"):
        path.write_text(broken)
        with pytest.raises(StrategyFormatError) as full:
            load_machine(spec, read_json(path))
        with pytest.raises(StrategyFormatError) as streamed:
            read_arrays(spec, path, chunk=50)
        assert str(streamed.value) == str(full.value)


def test_explicit_strategy_is_compact() -> None:
    spec = parse_file(require(EXAMPLES / "networks.slugsin"))
    m = explicit(synthesize(spec))
    assert m.indices.typecode == "i" and m.ranks.typecode == "i"
    assert m.values.itemsize <= 2 and len(m.values) == len(m) * len(spec.variables)
    assert m.n_edges == len(m.indices) == sum(len(s) for s in m.succ)
    s0 = m.states[0]
    for v in spec.variables:
        assert isinstance(s0[v.name], bool) == v.is_bool
    assert all(type(t) is int for t in m.succ[0]) and type(m.ranks[0]) is int
    assert m.states[-1] == m.states[len(m) - 1] and m.succ[-1] == m.succ[len(m) - 1]
    with pytest.raises(IndexError):
        m.states[len(m)]
    rebuilt = ExplicitStrategy(spec=spec, states=list(m.states), ranks=list(m.ranks),
                               succ=list(m.succ), initial=m.initial, robotics=m.robotics)
    assert rebuilt == m and rebuilt.to_json() == m.to_json()
    with pytest.raises(AttributeError):
        m.initial = ()  # type: ignore[misc]
    assert pickle.loads(pickle.dumps(m)) == m
