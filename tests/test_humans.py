"""Scripted people and the worker's breaks: pure, seeded transition functions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_sim.humans import (
    PersonParams,
    PersonSchedule,
    Phase,
    ScheduleError,
    WorkerParams,
    WorkerSchedule,
)
from hri_sim.layout import CellLayout

DT = 0.05
LAYOUT = CellLayout.paper()


def _walk(schedule: PersonSchedule, seconds: float, seed: int, blocked=lambda t: False) -> list:
    rng = np.random.default_rng(seed)
    s = schedule.initial(rng)
    out = [s]
    for _ in range(round(seconds / DT)):
        s = schedule.step(s, DT, rng, blocked=blocked(s.t))
        out.append(s)
    return out


def _schedule(**kw: object) -> PersonSchedule:
    return PersonSchedule.for_layout(LAYOUT, "person_1", PersonParams(**kw))


def test_person_walks_in_stands_and_leaves() -> None:
    sched = _schedule(visits=(5.0,), dwell=6.0, speed=1.0)
    states = _walk(sched, 30.0, seed=0)
    phases = [s.phase for s in states]
    order = [p for k, p in enumerate(phases) if k == 0 or p is not phases[k - 1]]
    assert order == [Phase.AWAY, Phase.WALKING_IN, Phase.STANDING, Phase.LEAVING, Phase.AWAY]
    standing = [s for s in states if s.in_corridor]
    assert len(standing) * DT == pytest.approx(6.0, abs=2 * DT)
    assert all((s.x, s.y) == pytest.approx(LAYOUT.station_xy(1)) for s in standing)
    first = standing[0].t
    assert first == pytest.approx(5.0 + LAYOUT.park_distance / 1.0, abs=2 * DT)
    assert (states[-1].x, states[-1].y) == pytest.approx(sched.park_xy)
    assert sched.cell == 1


def test_blocked_cell_delays_walking_in() -> None:
    sched = _schedule(visits=(2.0,))
    free = _walk(sched, 20.0, seed=0)
    held = _walk(sched, 20.0, seed=0, blocked=lambda t: t < 8.0)
    t_free = next(s.t for s in free if s.phase is Phase.WALKING_IN)
    t_held = next(s.t for s in held if s.phase is Phase.WALKING_IN)
    assert t_free == pytest.approx(2.0, abs=2 * DT) and t_held >= 8.0


def test_random_visits_respect_the_minimum_gap() -> None:
    sched = _schedule(gap_mean=40.0, gap_min=20.0, dwell=4.0)
    states = _walk(sched, 600.0, seed=11)
    starts = [s.t for a, s in zip(states, states[1:], strict=False)
              if s.phase is Phase.WALKING_IN and a.phase is Phase.AWAY]
    assert len(starts) >= 5
    walk = 2 * LAYOUT.park_distance / sched.params.speed
    assert min(np.diff(starts)) >= 20.0 + 4.0 + walk - 0.2


def test_same_seed_same_people_and_worker_trajectories() -> None:
    sched = _schedule(gap_mean=30.0, gap_min=10.0)
    a, b, c = (_walk(sched, 300.0, seed) for seed in (5, 5, 6))
    assert a == b and a != c
    worker = WorkerSchedule(WorkerParams(break_rate_per_hour=20.0, break_mean=60.0))

    def presence(seed: int) -> list[bool]:
        rng = np.random.default_rng(seed)
        s = worker.initial(rng)
        out = []
        for _ in range(round(1800 / 1.0)):
            s = worker.step(s, 1.0, rng)
            out.append(s.present)
        return out

    p5, p5b, p6 = presence(5), presence(5), presence(6)
    assert p5 == p5b and p5 != p6
    assert 0 < p5.count(False) < len(p5)


def test_worker_scripted_break() -> None:
    worker = WorkerSchedule(WorkerParams.from_mapping({"breaks": [[600, 180]]}, "w"))
    rng = np.random.default_rng(0)
    s = worker.initial(rng)
    absent = []
    while s.t < 1000:
        s = worker.step(s, 1.0, rng)
        if not s.present:
            absent.append(s.t)
    assert absent[0] == pytest.approx(600.0) and absent[-1] == pytest.approx(779.0)
    assert len(absent) == 180


def test_from_mapping_validates_and_names_the_key() -> None:
    p = PersonParams.from_mapping({"dwell": 5, "visits": [10, 40]}, "s.toml [people]")
    assert p.visits == (10, 40)
    with pytest.raises(ScheduleError, match=r"s.toml \[people\]: unknown key 'dwel'"):
        PersonParams.from_mapping({"dwel": 5}, "s.toml [people]")
    with pytest.raises(ScheduleError, match=r"s.toml \[people\]: key 'visits'"):
        PersonParams.from_mapping({"visits": [40, 10]}, "s.toml [people]")
    with pytest.raises(ScheduleError, match="key 'speed'"):
        PersonParams.from_mapping({"speed": 0}, "s.toml [people]")
    with pytest.raises(ScheduleError, match=r"\[worker\]: key 'breaks'"):
        WorkerParams.from_mapping({"breaks": [[1]]}, "s.toml [worker]")
    with pytest.raises(ScheduleError, match="not a corridor position"):
        PersonSchedule.for_layout(LAYOUT, "person_1", PersonParams(), cell=3)


def test_no_visit_after_the_scripted_ones() -> None:
    states = _walk(_schedule(visits=(1.0,), dwell=2.0), 60.0, seed=0)
    assert states[-1].phase is Phase.AWAY and math.isinf(states[-1].timer)
    assert sum(a.phase is Phase.AWAY and b.phase is Phase.WALKING_IN
               for a, b in zip(states, states[1:], strict=False)) == 1
