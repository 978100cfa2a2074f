"""People: obstacle people as agents in continuous time, the worker's breaks and her walk."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hri_sim.cell.humans import (
    GAIT_SPEED,
    Person,
    PersonParams,
    ScheduleError,
    WorkerFigure,
    WorkerParams,
    WorkerSchedule,
)
from hri_sim.cell.layout import CellLayout

DT = 0.1
LAYOUT = CellLayout.paper()
FAR = (-10.0, -10.0)  # a robot far away
STILL = (0.0, 0.0)


def _person(seed: int = 0, cell: int = 1, **kw: object) -> Person:
    return Person("person_1", LAYOUT, cell, PersonParams(**kw), np.random.default_rng(seed))


def _track(p: Person, seconds: float, robot=lambda t: FAR) -> list[tuple[float, float, float]]:
    out = []
    for _ in range(round(seconds / DT)):
        p.step(DT, robot(p.t), STILL)
        out.append((p.t, p.x, p.y))
    return out


def _in_cell(track: list[tuple[float, float, float]], cell: int) -> list[float]:
    return [t for t, x, y in track if LAYOUT.cell_of(x, y) == cell]


def test_scripted_walk_stops_in_the_cell_for_its_dwell_and_leaves() -> None:
    p = _person(visits=((20.0, 1, 5.0),), speed=(1.3, 1.3))
    track = _track(p, 60.0)
    inside = _in_cell(track, 1)
    assert inside, "the person never entered cell 1"
    # 3 m from the park spot at 1.3 m/s: in the cell ~2 s after 20 s, out ~5 s later
    assert 20.5 < inside[0] < 23.0 and 25.0 < inside[-1] < 29.0
    assert (track[-1][1], track[-1][2]) == pytest.approx(LAYOUT.home_park_xy("person_1"), abs=0.2)
    assert [r.reason for _, r in p.started] == ["scheduled"]


def test_walking_speed_is_a_human_gait_speed() -> None:
    assert GAIT_SPEED == (1.27, 1.46)
    p = _person(seed=3, visits=((0.0, 1, 4.0),))
    track = _track(p, 2.0)
    steps = [math.hypot(b[1] - a[1], b[2] - a[2]) / DT
             for a, b in zip(track, track[1:], strict=False)]
    moving = [s for s in steps if s > 1e-6]
    assert moving and all(GAIT_SPEED[0] - 1e-9 <= s <= GAIT_SPEED[1] + 1e-9 for s in moving)


def test_people_ignore_spec_steps_and_the_robot_far_away() -> None:
    """A random walker's behaviour depends on its seed only (no boundaries, no plan)."""
    a, b, c = (_track(_person(seed, rate=0.05), 600.0) for seed in (5, 5, 6))
    assert a == b and a != c
    kinds = {r.kind for _, r in _person(7, rate=0.2).started}
    assert kinds == set()  # nothing before stepping
    p = _person(7, rate=0.2)
    _track(p, 900.0)
    assert {r.kind for _, r in p.started} >= {"cross", "stop"}
    assert 90 <= len(p.started) <= 220  # Poisson, rate 0.2/s minus walking time


def test_a_person_keeps_clear_of_the_robot_and_backs_off() -> None:
    """The robot stands in cell 1: the person stops short of it, then steps back out."""
    robot = LAYOUT.station_xy(1)
    p = _person(visits=((0.0, 1, 5.0),), speed=(1.3, 1.3), patience=3.0)
    track = _track(p, 20.0, robot=lambda t: robot)
    dmin = min(math.hypot(x - robot[0], y - robot[1]) for _, x, y in track)
    assert dmin >= p.params.clearance - 1e-9
    assert [r.kind for _, r in p.started] == ["stop"]
    assert p.route is None  # gave up and went back out
    assert abs(track[-1][2]) == pytest.approx(LAYOUT.park_distance, abs=1e-6)


def test_a_standing_person_makes_way_for_the_robot_coming_close() -> None:
    """She stands in cell 1 (a long stop); the robot drives at her along the corridor: once it
    is closer than her clearance she steps out of the corridor, on the side away from it
    (a robot that drives blind into her must not find her standing still, issue 13)."""
    cx, cy = LAYOUT.station_xy(1)
    p = _person(speed=(1.3, 1.3))
    p.begin(p.make_route("stop", 1, "random", 60.0))  # a walk of her own (a long stop)
    for _ in range(50):  # walks in, stands
        p.step(DT, FAR, STILL)
    assert p.route is not None and p.route.kind == "stop" and LAYOUT.cell_of(p.x, p.y) == 1
    rx, ry, v = cx + 2.0, p.y + 0.1, 0.22
    dmin = math.inf
    for _ in range(100):  # 10 s at 0.22 m/s toward her (it would pass through her)
        rx -= v * DT
        p.step(DT, (rx, ry), (-v, 0.0))
        dmin = min(dmin, math.hypot(p.x - rx, p.y - ry))
    assert p.route is None  # out of the corridor, waiting off it
    assert p.started[-1][1].kind == "stop"
    assert p.y < 0 and abs(p.y - LAYOUT.station_xy(0)[1]) == pytest.approx(LAYOUT.park_distance)
    assert dmin > p.params.clearance - 0.22 * DT - 1e-9  # one tick of the robot's approach
    q = _person(speed=(1.3, 1.3))
    q.begin(q.make_route("stop", 1, "random", 60.0))
    for _ in range(50):
        q.step(DT, FAR, STILL)
    rx = q.x + 2.0
    for _ in range(100):  # the robot stopping short of her clearance does not chase her away
        v = 0.22 if rx - q.x > 1.0 else 0.0
        rx -= v * DT
        q.step(DT, (rx, q.y), (-v, 0.0))
    assert q.route is not None and q.route.kind == "stop"
    s = _person(visits=((0.0, 1, 60.0),), speed=(1.3, 1.3))  # a scripted visit blocks the way
    for _ in range(50):
        s.step(DT, FAR, STILL)
    rx = s.x + 2.0
    for _ in range(60):
        rx -= 0.22 * DT
        s.step(DT, (rx, s.y + 0.1), (-0.22, 0.0))
    assert s.route is not None and s.route.kind == "stop"


def test_intrusion_fault_walks_into_the_robots_way() -> None:
    cx, cy = LAYOUT.station_xy(1)
    p = Person("person_1", LAYOUT, 1, PersonParams(intrude_prob=1.0),
               np.random.default_rng(0))
    for _ in range(10):  # the robot drives toward cell 1 from 1.5 m away
        p.step(DT, (cx - 1.5, cy), (0.22, 0.0))
    assert p.started and p.started[0][1].reason.startswith("fault")
    q = Person("person_1", LAYOUT, 1, PersonParams(intrude_prob=1.0),
               np.random.default_rng(0))
    for _ in range(10):  # ... and away from it: no intrusion
        q.step(DT, (cx - 1.5, cy), (-0.22, 0.0))
    assert not q.started


def test_person_parameters_are_validated_and_name_the_key() -> None:
    p = PersonParams.from_mapping({"dwell": [1, 2], "visits": [[10, 1, 3.0]]}, "s.toml [people]")
    assert p.visits == ((10, 1, 3.0),) and p.dwell == (1, 2)
    with pytest.raises(ScheduleError, match=r"s.toml \[people\]: unknown key 'dwel'"):
        PersonParams.from_mapping({"dwel": 5}, "s.toml [people]")
    with pytest.raises(ScheduleError, match="key 'speed'"):
        PersonParams(speed=(0.0, 1.0))
    with pytest.raises(ScheduleError, match="key 'kinds'"):
        PersonParams(kinds=(0.0, 0.0, 0.0))
    with pytest.raises(ScheduleError, match="key 'long_prob'"):
        PersonParams(long_prob=2.0)
    with pytest.raises(ScheduleError, match="not a corridor position"):
        _person(cell=3)


def test_worker_walks_away_and_back_without_jumps() -> None:
    seat = LAYOUT.worker_xy
    fig = WorkerFigure(seat, speed=1.3)
    pts, seated = [(fig.x, fig.y)], []
    for k in range(400):
        fig.step(DT, wants_present=not 50 <= k < 250)
        pts.append((fig.x, fig.y))
        seated.append(fig.seated)
    jumps = max(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:], strict=False))
    assert jumps <= 1.3 * DT + 1e-9
    far = max(math.hypot(x - seat[0], y - seat[1]) for x, y in pts)
    assert far > 2.5  # she really left
    assert seated[:50] == [True] * 50 and not any(seated[60:250]) and seated[-1]
    assert pts[-1] == pytest.approx(seat)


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


def _presence(worker: WorkerSchedule, seed: int, seconds: float, dt: float = 1.0) -> list[bool]:
    rng = np.random.default_rng(seed)
    s = worker.initial(rng)
    out = [s.present]
    for _ in range(round(seconds / dt)):
        s = worker.step(s, dt, rng)
        out.append(s.present)
    return out


def test_worker_random_breaks_fall_within_the_horizon() -> None:
    params = WorkerParams(random_breaks=2, random_break_duration=(60.0, 180.0), horizon=900.0)
    worker = WorkerSchedule(params)
    for seed in range(20):
        drawn = worker.initial(np.random.default_rng(seed)).drawn_breaks
        assert len(drawn) == 2 and list(drawn) == sorted(drawn)
        for a, b in drawn:
            assert 60.0 <= a and b <= 900.0 - 60.0 + 1e-9 and 60.0 <= b - a <= 180.0
    p = _presence(worker, 3, 900.0)
    away = p.count(False)
    drawn = worker.initial(np.random.default_rng(3)).drawn_breaks
    union = len({t for a, b in drawn for t in range(901) if a <= t < b})
    assert away == union > 0
    assert p == _presence(worker, 3, 900.0) and p != _presence(worker, 4, 900.0)
    short = WorkerSchedule(WorkerParams(random_breaks=1, random_break_duration=(100.0, 100.0),
                                        horizon=150.0))
    assert short.initial(np.random.default_rng(0)).drawn_breaks == ((60.0, 160.0),)


def test_worker_random_break_parameters_are_validated() -> None:
    with pytest.raises(ScheduleError, match="key 'horizon'"):
        WorkerParams(random_breaks=1)
    with pytest.raises(ScheduleError, match="key 'random_break_duration'"):
        WorkerParams(random_break_duration=(180.0, 60.0))
    with pytest.raises(ScheduleError, match=r"\[worker\]: key 'random_breaks'"):
        WorkerParams.from_mapping({"random_breaks": 1.5}, "s.toml [worker]")


def test_worker_holds_her_arm_out_for_the_robot_and_stands_to_leave() -> None:
    from hri_sim.cell.humans import ARM_OFFER, ARM_REST, ARM_SPEED

    fig = WorkerFigure(LAYOUT.worker_xy, speed=1.3)
    for _ in range(20):
        t = fig.joint_targets(DT, robot_near=False)
    assert {k: t[k] for k in ARM_REST} == pytest.approx(ARM_REST)  # resting, robot away
    prev = dict(fig.arm)
    t = fig.joint_targets(DT, robot_near=True)
    assert max(abs(t[k] - prev[k]) for k in prev) == pytest.approx(ARM_SPEED * DT)  # no jump
    for _ in range(20):
        t = fig.joint_targets(DT, robot_near=True)
    assert {k: t[k] for k in ARM_OFFER} == pytest.approx(ARM_OFFER)
    assert t["rise"] == 0.0 and t["hip_left"] == pytest.approx(math.pi / 2)  # seated
    fig.step(DT, wants_present=False)  # a break: she stands up over stand_time
    halfway = [fig.joint_targets(DT, True) for _ in range(5) if not fig.step(DT, False)]
    assert halfway and 0.0 < halfway[-1]["rise"] < 0.42
    for _ in range(20):
        fig.step(DT, wants_present=False)
    t = fig.joint_targets(DT, robot_near=True)
    assert t["rise"] == pytest.approx(0.42) and t["knee_left"] == 0.0
    assert {k: t[k] for k in ARM_REST} != pytest.approx(ARM_OFFER)  # on her feet: no offer
