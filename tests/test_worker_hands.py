"""The worker's hands in physics: no weld, no teleport; she takes deliverables out of the satchel,
holds completed work out for the robot and puts down what she holds before a break (issue 13)."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
import pytest

from hri_sim.cell.humans import WorkerFigure, WorkerHands
from hri_sim.cell.skills import Skills
from hri_sim.cell.world import World

DT = 0.1


class Cell:
    """A world, the robot's skills and the worker's body and hands, ticked as an episode does."""

    def __init__(self) -> None:
        self.world = World()
        self.events: list[tuple[float, str, str]] = []
        self.delivered: list[float] = []
        w = self.world
        self.skills = Skills(w, lambda: np.zeros((0, 2)), w.layout.work_items,
                             w.layout.deliverables, self._emit,
                             on_deliver=lambda: self.delivered.append(w.time))
        self.figure = WorkerFigure(w.layout.worker_xy)
        self.figure.hands = WorkerHands(w, self._emit)
        self.contacts = 0
        self.places: list[dict[str, str]] = []

    def _emit(self, kind: str, text: str, level: str = "info") -> None:
        self.events.append((round(self.world.time, 1), kind, text))

    def tick(self, wants_present: bool = True) -> None:
        w, fig = self.world, self.figure
        if fig.step(DT, wants_present):
            w.set_person_pose(w.layout.worker, fig.x, fig.y, fig.yaw)
        w.set_worker_joint_targets(fig.joint_targets(DT, False))
        w.step(round(DT / w.timestep))
        self.contacts += w.robot_touches_people()
        self.places.append(w.item_places())

    def run(self, skill: object, wants: Callable[[float], bool] = lambda t: True,
            limit: float = 120.0) -> None:
        t0 = self.world.time
        while skill.tick(DT) != "succeeded":  # type: ignore[attr-defined]
            assert self.world.time - t0 < limit, "the skill never finished"
            self.tick(wants(self.world.time))


def _no_item_weld(world: World) -> None:
    welds = [i for i in range(world.model.neq)
             if world.model.eq_type[i] == mujoco.mjtEq.mjEQ_WELD]
    names = [mujoco.mj_id2name(world.model, mujoco.mjtObj.mjOBJ_EQUALITY, i) or ""
             for i in range(world.model.neq)]
    assert welds == [] and not any(n.startswith("hold_") for n in names)


def test_a_hand_over_moves_an_item_from_the_satchel_to_her_desk_by_physics() -> None:
    cell = Cell()
    w = cell.world
    _no_item_weld(w)
    cell.run(cell.skills.navigate(w.layout.positions))
    cell.run(cell.skills.hand_over())
    for _ in range(100):  # she lays it down
        cell.tick()
    places = w.item_places()
    assert len(cell.delivered) == 1 and cell.skills.counts["deliveries"] == 1
    moved = [i for i in w.layout.deliverables if places[i] == "desk"]
    assert len(moved) == 1, places  # exactly one left the satchel, and lies on her desk
    assert sum(p == "satchel" for p in places.values()) == 1
    seen = {p[moved[0]] for p in cell.places}
    assert {"satchel", "worker_hand", "desk"} <= seen  # carried by her pads, not moved for her
    assert w.teleports == 0 and cell.contacts == 0
    # the third deliverable waits on the Inventory's stock shelf throughout
    assert all(p in ("satchel", "desk", "worker_hand", "stock")
               for ps in cell.places for p in ps.values())


def _set_up(world: World, fn: Callable[[], None]) -> None:
    """Runs set-up teleports (before the episode: not counted)."""
    world._resetting = True
    fn()
    world._resetting = False
    world.forward()


@pytest.mark.parametrize("kind", ["box", "folder"])
def test_she_holds_out_work_from_her_desk_and_the_robot_takes_it(kind: str) -> None:
    cell = Cell()
    w = cell.world
    if kind == "folder":  # one circulating kind: a delivered folder comes back as work
        def only_a_folder() -> None:
            for k, name in enumerate(w.layout.work_items):
                w.place_item_on_counter(name, slot=k)
            w.place_item_on_desk("deliverable_0", slot=2)
        _set_up(w, only_a_folder)
        cell.figure.hands.desk_order[:] = ["deliverable_0"]
    oldest = cell.figure.hands.desk_order[0]
    cell.run(cell.skills.navigate(w.layout.positions))
    cell.run(cell.skills.take_work())
    assert w.holding() == oldest and w.item_place(oldest) == "gripper"
    assert w.worker_item() is None  # she let go
    assert cell.skills.counts["pickups"] == 1
    assert any(p[oldest] == "worker_hand" for p in cell.places)
    assert w.teleports == 0 and cell.contacts == 0
    _no_item_weld(w)


def test_no_offer_no_pickup_and_the_robot_is_free() -> None:
    cell = Cell()
    w = cell.world
    def nothing_on_her_desk() -> None:
        for k, name in enumerate(w.layout.work_items):
            w.place_item_on_counter(name, slot=k)
    _set_up(w, nothing_on_her_desk)
    cell.figure.hands.desk_order.clear()
    cell.run(cell.skills.navigate(w.layout.positions))
    cell.run(cell.skills.take_work(), limit=40.0)
    assert w.holding() is None and cell.skills.counts["pickups"] == 0
    assert any("could not grasp" in text for _, _, text in cell.events)


def test_a_break_during_the_hand_over_leaves_every_item_accounted_for() -> None:
    cell = Cell()
    w = cell.world
    cell.run(cell.skills.navigate(w.layout.positions))
    skill = cell.skills.hand_over()
    start: list[float] = []

    def wants(t: float) -> bool:  # she decides to leave once she pinches the deliverable
        if not start and w.worker_item() is not None:
            start.append(t)
        return not start

    cell.run(skill, wants)
    for _ in range(150):
        cell.tick(False)
    assert start, "she never took hold of a deliverable"
    assert cell.figure.phase in ("walking_out", "away")  # she left ...
    assert w.worker_item() is None  # ... with empty hands
    places = w.item_places()
    assert set(places.values()) <= {"satchel", "desk", "stock"}, places  # nothing dropped or lost
    assert sum(p == "desk" for p in places.values()) == 3
    assert w.teleports == 0 and cell.contacts == 0
    # the robot is free: the hand-over ended and it stands back on its station
    x, y, _ = w.robot.base_pose()
    assert (x, y) == pytest.approx(w.station_xy(w.layout.positions), abs=0.05)


def test_paper_bl30_moves_no_item_by_a_pose_write() -> None:
    from hri_sim.loop.episode import run_episode
    from hri_sim.loop.scenario import load
    from hri_sim.resources import resolve_scenario

    s = run_episode(load(resolve_scenario("paper_bl30")), seed=0, duration=150.0)
    assert s.deliveries >= 1 and s.pickups >= 1 and s.dropoffs >= 1
    assert s.guarantee_violations == ()
    assert s.teleports == 0  # neither the worker's side nor the Inventory's restock
    assert s.robot_person_contacts == 0
    assert all(p != "floor" for p in s.items.values()), s.items


def _reach_for_her_work(cell: Cell) -> str:
    """The robot at her workstation, arm out, until she holds the oldest work item out."""
    from hri_sim.cell import skills as S

    w, sk = cell.world, cell.skills
    cell.run(sk.navigate(w.layout.positions))
    xn, yn = w.station_xy(w.layout.positions)
    raised = {**S.STOW, "arm_lift_joint": S.REACH_LIFT}
    cell.run(S.Seq("reach_out", [  # take_work's first steps
        S.Call("raise", lambda: w.robot.set_arm_targets(raised)),
        S.DriveTo("make_room", w, (xn - S.MAKE_ROOM, yn), S.FACE_DESK_YAW,
                  lambda: np.zeros((0, 2))),
        S.Call("open", lambda: w.robot.set_gripper(1.0)),
        S.ArmTo("raised", w, raised),
        S.ArmTo("reach_out", w, {**S.REACH, "arm_lift_joint": S.REACH_LIFT}),
    ]))
    for _ in range(300):
        if sk._offered() is not None:
            return str(sk._offered())
        cell.tick()
    raise AssertionError("she never held work out")


def test_she_lets_go_when_the_fingers_pinch_the_work_not_when_they_touch_it() -> None:
    """Both (open) fingers touching what she holds out is no grasp: she keeps hold of it until
    their pinch would carry it (issue 13: she let go into an open hand, the item fell on her
    desk and her hand, coming back for it, ran into the fingers)."""
    cell = Cell()
    w = cell.world
    item = _reach_for_her_work(cell)
    touching = w.gripper_holds
    w.gripper_holds = lambda name: True  # type: ignore[method-assign]  # fingers on both sides
    for _ in range(30):
        cell.tick()
    assert w.worker_item() == item and w.gripper_squeeze(item) == 0.0  # no pinch: she holds on
    w.gripper_holds = touching  # type: ignore[method-assign]
    cell.run(cell.skills.take_work())
    assert w.holding() == item and w.worker_item() is None and w.gripper_squeeze(item) > 2.5
    assert w.teleports == 0 and cell.contacts == 0


def test_the_robot_stops_short_when_she_takes_the_work_back() -> None:
    """She holds work out, then (a break) lays it back on her desk as the robot reaches for it:
    the robot's hand stops instead of following it onto her desk and closing on it there."""
    cell = Cell()
    w = cell.world
    _reach_for_her_work(cell)
    skill = cell.skills.take_work()
    start = w.robot.hand_position()[0]
    leaves: list[float] = []

    def wants(t: float) -> bool:  # she decides to go once the robot's hand comes for the work
        if not leaves and w.robot.hand_position()[0] > start + 0.05:
            leaves.append(t)
        return not leaves
    cell.run(skill, wants=wants, limit=60.0)
    assert leaves
    for _ in range(100):
        cell.tick(False)
    places = w.item_places()
    assert w.holding() is None and cell.skills.counts["pickups"] == 0
    assert any("took" in text and "back" in text for _, _, text in cell.events)
    assert set(places.values()) <= {"desk", "satchel", "stock"}, places  # nothing dropped
    assert w.teleports == 0 and cell.contacts == 0


def test_she_takes_an_item_standing_against_the_satchels_torso_wall_clear_of_the_torso() -> None:
    """The robot's torso stands 5 mm behind the satchel's front wall; an item standing against
    that wall: her palm (above the pinch) stays clear of the torso (issue 13)."""
    cell = Cell()
    w = cell.world
    cell.run(cell.skills.navigate(w.layout.positions))

    def one_item_at_the_front_wall() -> None:
        pos, rot = w.satchel_frame()
        w.place_item_on_stock("deliverable_1", slot=1)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, rot.flatten())
        w.set_item_pose("deliverable_0", pos + rot @ np.array(
            [0.024, 0.0, w._half_height("deliverable_0") + 0.001]), quat)  # 4 mm off the wall
    _set_up(w, one_item_at_the_front_wall)
    palm = w.model.geom("worker/palm_right").id
    torso = w.model.geom("hsrb/torso_collision").id
    gap = [1.0]
    tick = cell.tick

    def watched(wants_present: bool = True) -> None:
        tick(wants_present)
        gap[0] = min(gap[0], mujoco.mj_geomDistance(w.model, w.data, palm, torso, 0.2, None))
    cell.tick = watched  # type: ignore[method-assign]
    cell.run(cell.skills.hand_over())
    assert cell.skills.counts["deliveries"] == 1 and w.item_place("deliverable_0") in (
        "worker_hand", "desk")
    assert cell.contacts == 0 and gap[0] > 0.003, gap
