"""Closed-loop physics episodes: the paper's experiments, determinism, naive controller, dm_env."""

from __future__ import annotations

import math
import pickle
from pathlib import Path
from typing import Any

import dm_env
import numpy as np
import pytest

from hri_sim.loop.episode import EpisodeSummary, SpecStepRecord, run_episode
from hri_sim.loop.scenario import load, loads

ROOT = Path(__file__).resolve().parents[1]


def scenario(name: str) -> Any:
    return load(ROOT / "scenarios" / f"{name}.toml")


class Tape:
    """An observer that keeps everything it is told."""

    def __init__(self) -> None:
        self.calls: list[str] = []
        self.records: list[SpecStepRecord] = []
        self.events: list[tuple[str, str, str]] = []
        self.items: dict[str, dict[str, np.ndarray]] = {}
        self.world: Any = None

    def _items(self, world: Any) -> dict[str, np.ndarray]:
        return {name: world.item_position(name) for name in world.items()}

    def on_start(self, world: Any) -> None:
        self.calls.append("start")
        self.world = world
        self.items["start"] = self._items(world)

    def on_physics(self, world: Any, t: float) -> None:
        if not self.calls or self.calls[-1] != "physics":
            self.calls.append("physics")

    def on_spec_step(self, record: SpecStepRecord) -> None:
        self.calls.append("spec_step")
        self.records.append(record)

    def on_event(self, kind: str, text: str, level: str) -> None:
        self.events.append((kind, text, level))

    def on_end(self, summary: EpisodeSummary) -> None:
        self.calls.append("end")
        self.items["end"] = self._items(self.world)


def test_bl30_first_dropoff_fails_and_is_retried_in_physics() -> None:
    tape = Tape()
    s = run_episode(scenario("paper_bl30"), seed=0, duration=150.0, observers=[tape])
    assert s.guarantee_violations == () and s.assumption_violations == ()
    assert s.deliveries >= 1 and s.pickups >= 1 and s.dropoffs >= 1
    assert s.failed_tries == 1 and s.dropoff_tries == 2
    steps = [r.inputs for r in tape.records]
    failed = [k for k, x in enumerate(steps) if x["RS"] == 0 and x["HF"] and x["tries"] == 1
              and not x["S"]]
    assert failed, "the first try should be reported as tries=1, !S"
    retry = steps[failed[0] + 1]
    assert retry["tries"] == 2 and retry["S"] and retry["HF"]
    assert not steps[failed[0] + 2]["HF"]  # released after the successful retry
    # The items really moved: the completed work from the worker's hand to the counter.
    start, end = tape.items["start"]["work_0"], tape.items["end"]["work_0"]
    assert start[0] > 4.0 and end[0] < -0.4 and abs(end[2] - 0.79) < 0.02
    kinds = {k for k, _, _ in tape.events}
    assert {"delivery", "pickup", "dropoff", "action"} <= kinds
    # Time sync: every step lasts at least t_d; moving steps at most 2 t_d, a try at most 35 s.
    for prev, rec in zip(tape.records, tape.records[1:], strict=False):
        assert rec.duration >= 10.0 - 1e-6
        limit = 35.0 if "dropoff try" in prev.action else (2 * 10.0 if prev.outputs["Go"] != 3
                                                           else 120.0)
        assert rec.duration <= limit + 1e-6, (prev.action, rec.duration)
    assert tape.calls[0] == "start" and tape.calls[-1] == "end"
    assert len(tape.records) == s.spec_steps + 1
    assert s.backlog_min_percent > 0 and s.backlog_max_percent <= 100 * 26 / 30 + 1e-9


def test_summary_is_picklable_and_json_ready() -> None:
    import json

    s = run_episode(scenario("paper_bl87"), seed=0, duration=25.0)
    assert pickle.loads(pickle.dumps(s)) == s
    d = json.loads(json.dumps(s.to_dict()))
    for key in ("sim_seconds", "wall_seconds", "physics_steps", "spec_steps", "deliveries",
                "dropoffs", "backlog_min_percent", "backlog_max_percent",
                "guarantee_violations", "assumption_violations"):
        assert key in d
    assert d["physics_steps"] == round(25.0 / 0.002)
    assert d["trace"][0]["inputs"]["BL"] == 26


def test_same_seed_same_episode_bit_for_bit() -> None:
    sc = scenario("randomized")
    a = run_episode(sc, seed=7, duration=60.0)
    b = run_episode(sc, seed=7, duration=60.0)
    c = run_episode(sc, seed=8, duration=60.0)
    assert a.deterministic() == b.deterministic()
    assert a.deterministic() != c.deterministic()


def test_naive_controller_is_caught_by_the_monitors() -> None:
    s = run_episode(scenario("paper_bl30"), seed=0, duration=200.0, controller="naive")
    labels = {v["label"] for v in s.guarantee_violations}
    assert any("BL'<=26" in label for label in labels), labels
    assert all(not v["after_assumption_violation"] for v in s.guarantee_violations)


def test_faults_are_reported_as_assumption_violations() -> None:
    sc = loads("[worker]\ninitial_backlog_percent = 60.0\n[faults]\nenabled = true\n"
               "worker_speedup = 3.0\n", "fast_worker.toml")
    s = run_episode(sc, seed=0, duration=40.0)
    assert any("Φd6" in v["label"] or "Φd8" in v["label"] for v in s.assumption_violations)
    assert s.spec_steps >= 3  # the run goes on after the violation (fallback)


def test_strategy_recovers_from_a_person_blocking_two_steps() -> None:
    sc = loads("[worker]\ninitial_backlog_percent = 50.0\n[people]\nrate_per_step = 0.5\n"
               "[faults]\nenabled = true\nlong_block_prob = 1.0\n", "long_block.toml")
    tape = Tape()
    s = run_episode(sc, seed=1, duration=300.0, observers=[tape])
    assert any("Φd2" in v["label"] for v in s.assumption_violations)  # the fault happened
    assert s.recovered_steps > 0  # and the strategy answered it from its winning region
    recovered = [r for r in tape.records if r.mode == "recovered"]
    assert len(recovered) == s.recovered_steps
    assert any(k == "controller" and "continues from its winning region" in text
               for k, text, _ in tape.events)
    assert s.guarantee_violations == ()  # Φd2 broken alone never costs a guarantee here


def test_break_during_the_pickup_waits_and_resumes() -> None:
    sc = loads("[worker]\ninitial_backlog_percent = 30.0\n"
               "breaks = [{ start = 52.0, duration = 60.0 }]\n", "break_at_pickup.toml")
    tape = Tape()  # the pickup runs from about 49 s to 64 s without the break
    s = run_episode(sc, seed=0, duration=150.0, observers=[tape])
    assert s.guarantee_violations == ()
    # Her pickup after the break takes her own time (sit, stand, pick from the desk, hold out):
    # the step may run past its limit, which the monitors report as the world's fault.
    stretched = {"RS'=Go", "pickup", "v4", "HF frame"}
    assert all(any(k in v["label"] for k in stretched) for v in s.assumption_violations)
    # away from her desk for the 60 s break plus standing up, walking back and sitting down,
    # less the seconds she first spends laying down the deliverable she was taking (she
    # leaves with empty hands)
    assert 45.0 < s.worker_away_seconds < 66.0
    assert s.teleports == 0 and "floor" not in s.items.values()
    # the robot is free to go: it leaves the workstation after the break
    after = [r for r in tape.records if r.time > 100.0]
    assert any(r.inputs["RS"] != 3 for r in after), [r.inputs["RS"] for r in after]
    paused = [r for r in tape.records if r.paused > 40.0]
    assert len(paused) == 1  # one step waited out her break
    # she took the work she was holding out back to leave: the robot's hand stopped short of
    # it (it does not follow it onto her desk) and that visit's pickup ended without it
    assert any(k == "pickup" and "took" in t and "back" in t for k, t, _ in tape.events)
    texts = [t for k, t, _ in tape.events if k == "worker"]
    assert "worker absent: waiting" in texts and "worker present: resuming" in texts


@pytest.mark.xfail(strict=True, reason="known weakness (issue 12 note): after a break that "
                   "interrupts her offer, she takes the work back to leave and the robot's "
                   "hand stops short of it; the pickup of that visit ends without it (the "
                   "robot is free to go; the monitors report the world)")
def test_the_pickup_interrupted_by_a_break_completes_after_it() -> None:
    sc = loads("[worker]\ninitial_backlog_percent = 30.0\n"
               "breaks = [{ start = 52.0, duration = 60.0 }]\n", "break_at_pickup.toml")
    assert run_episode(sc, seed=0, duration=150.0).pickups == 1


def test_strategy_with_motion_preferences_runs_in_physics() -> None:
    sc = loads("[worker]\ninitial_backlog_percent = 60.0\n[episode]\nstrategy = 'motion-aware'\n",
               "motion.toml")
    s = run_episode(sc, seed=0, duration=60.0)
    assert s.spec_steps >= 5 and s.guarantee_violations == () and s.assumption_violations == ()


def test_unknown_controller() -> None:
    with pytest.raises(ValueError, match="controller"):
        run_episode(scenario("paper_bl30"), seed=0, duration=1.0, controller="clever")


def test_dm_env_environment_drives_the_cell() -> None:
    from hri_sim.loop.dm_env_adapter import HriCellEnvironment

    env = HriCellEnvironment(scenario("paper_bl87"), seed=3, duration=35.0)
    obs_spec, act_spec = env.observation_spec(), env.action_spec()
    assert set(obs_spec) == {"RS", "BL", "O1", "O2", "S", "c", "HF", "tries"}
    assert (act_spec.minimum, act_spec.maximum) == (0, 3)
    ts = env.reset()
    assert ts.step_type == dm_env.StepType.FIRST and int(ts.observation["BL"]) == 26
    for name, spec in obs_spec.items():
        spec.validate(ts.observation[name])
    steps = 0
    while not ts.last():
        ts = env.step(int(ts.observation["RS"]))  # an agent that stays put
        steps += 1
    assert steps == 4 and ts.step_type == dm_env.StepType.LAST  # the 4th is cut at 35 s
    assert env.summary is not None and env.summary.spec_steps == 3
    assert env.summary.guarantee_violations == ()


@pytest.mark.parametrize("name", ["paper_bl30", "paper_bl40_break", "paper_bl87"])
def test_paper_experiments_keep_the_guarantees(name: str) -> None:
    s = run_episode(scenario(name), seed=0)
    assert s.guarantee_violations == () and s.assumption_violations == ()
    assert 0 < s.backlog_min_percent and s.backlog_max_percent <= 87.0
    assert s.deliveries >= 2 and s.dropoffs >= 2
    if name == "paper_bl40_break":
        assert s.sim_seconds >= 1800 and s.deliveries >= 5 and s.dropoffs >= 5
        assert 180.0 < s.worker_away_seconds < 186.0  # + standing up, walking, sitting down
        assert any(r["inputs"]["O1"] for r in s.trace) and any(r["inputs"]["O2"] for r in s.trace)
    assert s.robot_person_contacts == 0
    if name == "paper_bl30":
        assert s.failed_tries == 1


@pytest.mark.parametrize("name", ["paper_bl30", "paper_bl40_break", "paper_bl87"])
def test_naive_fails_in_the_paper_experiments(name: str) -> None:
    s = run_episode(scenario(name), seed=0, duration=600.0, controller="naive")
    assert s.guarantee_violations


class Clearance:
    """Observer: the least distance between the robot's base and any person in the corridor."""

    def __init__(self) -> None:
        self.least = np.inf

    def on_physics(self, world: Any, t: float) -> None:
        x, y, _ = world.robot.base_pose()
        for name in world.people():
            px, py, pz = world.person_position(name)
            if pz > -1.0 and abs(py) < 0.6:
                self.least = min(self.least, float(np.hypot(px - x, py - y)))


def test_robot_stops_for_a_person_in_its_target_cell() -> None:
    sc = loads("[worker]\ninitial_backlog_percent = 50.0\n[faults]\nenabled = true\n"
               "intrude_target_prob = 1.0\n", "intruder.toml")
    clearance = Clearance()
    tape = Tape()
    s = run_episode(sc, seed=0, duration=60.0, observers=[clearance, tape])
    assert any(k == "people" and "fault" in text for k, text, _ in tape.events)
    labels = {v["label"] for v in s.assumption_violations}
    # the robot waits for the intruder: its step runs long, so the backlog falls further than
    # a step allows (Φd6), or it cannot arrive in time (RS'=Go), or she is there at arrival (Φd1)
    assert any(k in label for k in ("RS'=Go", "Φd1", "Φd6") for label in labels), labels
    assert clearance.least > 0.215 + 0.25  # base rim never within 25 cm of a person's centre
    assert s.robot_person_contacts == 0


def test_cli_run_writes_the_summary(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from hri_sim.cli import main

    out = tmp_path / "s.json"
    rc = main(["run", str(ROOT / "scenarios/paper_bl30.toml"), "--seed", "1", "--duration",
               "15", "--summary", str(out)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "paper_bl30 seed 1" in text and "guarantee violations 0" in text
    d = json.loads(out.read_text())
    assert d["seed"] == 1 and d["spec_steps"] == 1 and d["physics_steps"] == 7500
    assert isinstance(d["guarantee_violations"], list) and isinstance(d["trace"], list)


def test_cli_run_rejects_broken_input(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                      monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from hri_sim.cli import main

    bad = tmp_path / "bad.toml"
    bad.write_text("[worker]\nrate = 'fast'\n")
    assert main(["run", str(bad)]) == 2
    assert "bad.toml:2: [worker] rate" in capsys.readouterr().err
    monkeypatch.setitem(sys.modules, "hri_sim.loop.recorder", None)  # recorder not installed
    rc = main(["run", str(ROOT / "scenarios/paper_bl30.toml"), "--duration", "1", "--rrd",
               str(tmp_path / "x.rrd")])
    assert rc == 2 and "--rrd needs hri_sim.loop.recorder" in capsys.readouterr().err


def test_person_and_worker_params_map_the_scenario() -> None:
    from hri_sim.loop.episode import person_params, worker_params

    sc = scenario("paper_bl40_break")
    people = person_params(sc)
    got = {n: (c, tuple((t, cell) for t, cell, _ in p.visits)) for n, (c, p) in people.items()}
    assert got == {"person_1": (1, ((40.0, 1), (420.0, 1), (1420.0, 1))),
                   "person_2": (2, ((130.0, 2), (610.0, 2), (1100.0, 2)))}
    dwells = {n: tuple(d for *_, d in p.visits) for n, (_, p) in people.items()}
    # the scenario's own stops (10 s: each spans a spec step)
    assert dwells == {"person_1": (10.0, 10.0, 10.0), "person_2": (10.0, 10.0, 10.0)}
    unset = person_params(loads("[people]\ncrossings = [{cell = 1, time = 5.0}]\n", "u.toml"))
    assert math.isnan(unset["person_1"][1].visits[0][2])  # drawn from [people] dwell
    assert all(p.long_prob == 0 == p.intrude_prob and p.rate == 0 for _, p in people.values())
    assert worker_params(sc, 1800.0).breaks == ((780.0, 180.0),)
    shared = loads("[cell]\npeople = ['a', 'b', 'c']\n[people]\nrate_per_step = 0.1\n"
                   "crossings = [{cell = 1, time = 5.0, dwell = 3.0}, {cell = 1, time = 9.0}, "
                   "{cell = 1, time = 7.0}]\n[faults]\nenabled = true\nlong_block_prob = 0.2\n",
                   "shared.toml")
    people = person_params(shared)
    got = {n: (c, tuple((t, d) for t, _, d in p.visits)) for n, (c, p) in people.items()}
    assert got["a"][0] == 1 and got["a"][1][0] == (5.0, 3.0) and got["a"][1][1][0] == 9.0
    assert got["b"] == (2, ()) and got["c"][1][0][0] == 7.0  # cell 1's crossings in turn
    assert all(p.rate == pytest.approx(0.1 / shared.timing.t_d) and p.long_prob == 0.2
               for _, p in people.values())
    w = worker_params(load(ROOT / "scenarios" / "randomized.toml"), 600.0)
    assert (w.random_breaks, w.random_break_duration, w.horizon) == (1, (60.0, 180.0), 600.0)


class Humans:
    """Observer: every figure's floor position and the robot's base after each tick."""

    def __init__(self) -> None:
        self.ticks: list[tuple[dict[str, tuple[float, float]], tuple[float, float]]] = []

    def on_physics(self, world: Any, t: float) -> None:
        names = (*world.people(), world.layout.worker)
        pos = {n: tuple(float(v) for v in world.person_position(n)[:2]) for n in names}
        x, y, _ = world.robot.base_pose()
        self.ticks.append((pos, (float(x), float(y))))


def test_people_and_worker_are_the_agents_of_humans() -> None:
    """Replaying hri_sim.cell.humans with the episode's seeds and the robot's path gives its
    people: they depend on their seeds and what they see of the robot, never on spec steps."""
    from hri_sim.cell.humans import GAIT_SPEED, Person, WorkerFigure, WorkerSchedule
    from hri_sim.loop.episode import person_params, worker_params

    sc = loads("[worker]\ninitial_backlog_percent = 40.0\nrandom_breaks = 1\n"
               "random_break_duration = [20.0, 40.0]\n[people]\nrate_per_step = 0.3\n"
               "crossings = [{cell = 1, time = 30.0}, {cell = 2, time = 30.0}]\n",
               "humans.toml")
    duration, seed = 160.0, 2
    seen, tape = Humans(), Tape()
    run_episode(sc, seed=seed, duration=duration, observers=[seen, tape])
    r_init, r_people, r_breaks, *_ = np.random.default_rng(seed).spawn(6)  # documented order
    params = person_params(sc)
    people = [Person(n, sc.cell, c, p, r)
              for (n, (c, p)), r in zip(params.items(), r_people.spawn(len(params)), strict=True)]
    worker = WorkerSchedule(worker_params(sc, duration))
    w = worker.initial(r_breaks)
    # fixed initial backlog and rate draw nothing; the next draw is her walking speed
    fig = WorkerFigure(sc.cell.worker_xy, speed=float(r_init.uniform(*GAIT_SPEED)))
    dt = sc.timing.control_dt
    robot = sc.cell.station_xy(0)
    last = robot
    assert len(seen.ticks) == round(duration / dt)
    walked = 0
    worker_last: tuple[float, float] | None = None
    far = 0.0
    for got, base in seen.ticks:
        v = ((robot[0] - last[0]) / dt, (robot[1] - last[1]) / dt)
        wants = w.present
        w = worker.step(w, dt, r_breaks)
        fig.step(dt, wants)
        for p in people:
            p.step(dt, robot, v)
            assert got[p.name] == pytest.approx((p.x, p.y), abs=1e-9)
        # her own walk (she leaves once her hands are empty, so later than the replica may),
        # never a jump: at most a walking step or her small step toward the desk per tick
        gx, gy = got[sc.cell.worker]
        if worker_last is not None:
            assert math.hypot(gx - worker_last[0], gy - worker_last[1]) <= (
                max(fig.speed, 0.3) * dt + 1e-9)
        worker_last = (gx, gy)
        far = max(far, math.hypot(gx - sc.cell.worker_xy[0], gy - sc.cell.worker_xy[1]))
        walked += not fig.seated
        last, robot = robot, base
    starts = [t for k, t, _ in tape.events if k == "people" and "begins a walk" in t]
    assert len(starts) == sum(len(p.started) for p in people) >= 3
    assert 0 < walked < len(seen.ticks)  # a break happened, and she walked
    assert far > 2.0  # ... really away from her desk
    assert any(r.inputs["O1"] or r.inputs["O2"] for r in tape.records)


class Backlog:
    """Observer: the continuous backlog samples and the spec-step records."""

    def __init__(self) -> None:
        self.samples: list[tuple[float, float]] = []
        self.records: list[SpecStepRecord] = []

    def on_backlog(self, t: float, percent: float) -> None:
        self.samples.append((t, percent))

    def on_spec_step(self, record: SpecStepRecord) -> None:
        self.records.append(record)


def test_on_backlog_samples_the_continuous_backlog() -> None:
    sc = loads("[worker]\ninitial_backlog_percent = 30.0\n"
               "breaks = [{ start = 39.0, duration = 60.0 }]\n", "break_at_pickup.toml")
    seen = Backlog()
    s = run_episode(sc, seed=0, duration=125.0, observers=[seen])
    t = np.array([a for a, _ in seen.samples])
    v = np.array([b for _, b in seen.samples])
    unit = 100.0 / sc.game.levels
    assert t[0] == 0.0 and len(seen.records) == s.spec_steps + 1 >= 4
    for rec in seen.records:  # the latest sample at each boundary, against what the spec saw
        k = int(np.searchsorted(t, rec.time + 1e-9)) - 1
        assert rec.time - t[k] < sc.timing.observer_dt + 1e-9
        assert v[k] == pytest.approx(rec.backlog_percent, abs=unit)
    assert (np.diff(t) >= 0).all() and np.diff(t).max() <= sc.timing.observer_dt + 1e-9
    step = np.diff(v)
    rises = np.flatnonzero(step > 0)
    assert len(rises) == s.deliveries >= 1
    delta = 100.0 * sc.game.delta / sc.game.levels
    for k in rises:  # the level just before and right after the refill, at one time
        assert t[k + 1] == t[k] and v[k + 1] == pytest.approx(min(100.0, v[k] + delta))
    assert (np.delete(step, rises) <= 0).all()  # never up between deliveries
    assert (step[t[1:] <= 20.0] < 0).all()  # down while she works (robot on its way)
    away = v[(t > 39.0 + 15.0) & (t < 99.0 - 0.2)]  # once she has laid down what she held
    assert len(away) > 400 and away.min() == away.max()  # flat during her break
