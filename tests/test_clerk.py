"""The Inventory's clerk (issue 12): a physical return route, conserved items, no teleports."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from hri_sim.cell.clerk import Clerk, ClerkParams
from hri_sim.cell.layout import CellLayout
from hri_sim.cell.skills import Skills
from hri_sim.cell.world import World
from hri_sim.errors import ScenarioError
from hri_sim.loop.episode import run_episode
from hri_sim.loop.scenario import load, loads
from hri_sim.resources import resolve_scenario

KNOWN = {"gripper", "worker_hand", "clerk_hand", "satchel", "counter", "stock", "desk"}


def _tilt(world: World, item: str) -> float:
    g = min(world.index.item_geoms[item])
    return float(np.degrees(np.arccos(min(1.0, abs(world.data.geom_xmat[g][8])))))


def _work_on_counter(world: World, item: str = "work_1") -> None:
    """Set-up: `item` (it starts on her desk) stands on the counter, as after a drop-off."""
    world.place_item_on_counter(item)
    world.forward()
    world.teleports, world.teleport_log = 0, []  # set-up, not a pose write of the episode


def _tick(world: World, clerk: Clerk, skill: object | None, seconds: float) -> None:
    for _ in range(round(seconds / 0.1)):
        if skill is not None and skill.tick(0.1) == "succeeded":  # type: ignore[attr-defined]
            skill = None
        clerk.tick(0.1)
        world.step(50)


def test_clerk_clears_the_counter_and_loads_the_docked_satchel_by_physics() -> None:
    # an empty satchel, work_1 (a 4 cm box) on the counter
    world = World(CellLayout(deliverables=()))
    _work_on_counter(world)
    try:
        clerk = Clerk(world, np.random.default_rng(3), ClerkParams(delay=(0.5, 1.0)))
        skills = Skills(world, lambda: np.zeros((0, 2)), world.layout.work_items,
                        world.layout.deliverables, lambda *a: None)
        assert world.item_place("work_1") == "counter"
        restock = skills.restock()
        seen: set[str] = set()
        for _ in range(300):  # 30 s: the robot presents its satchel, the clerk fills it
            if restock.tick(0.1) == "succeeded":
                break
            clerk.tick(0.1)
            world.step(50)
            seen.add(world.item_place("work_1"))
        assert {"counter", "clerk_hand", "satchel"} <= seen
        _tick(world, clerk, None, 2.0)  # the clerk's hand rises and its job ends
        assert world.in_satchel("work_1")
        assert _tilt(world, "work_1") < 35.0  # standing (it may lean on its neighbour)
        assert clerk.loaded == 1 and skills.counts.get("restocks") == 1
        assert world.teleports == 0
        assert set(world.item_places().values()) <= KNOWN
        # the robot drives off: the item rides along in the satchel, by contact
        _tick(world, clerk, skills.navigate(1), 10.0)
        assert world.robot.base_pose()[0] > 1.0
        assert world.in_satchel("work_1")
        assert world.teleports == 0
    finally:
        world.close()


def test_clerk_puts_counter_items_on_the_stock_standing() -> None:
    world = World(CellLayout.paper())
    _work_on_counter(world)
    try:
        clerk = Clerk(world, np.random.default_rng(0))
        _tick(world, clerk, None, 12.0)
        assert world.item_place("work_1") == "stock"
        assert world.item_upright("work_1")
        assert clerk.cleared == 1 and world.teleports == 0
        assert any("counter -> stock" in text for _, text in clerk.log)
    finally:
        world.close()


def test_a_slow_clerk_leaves_the_satchel_empty_and_the_robot_goes_on() -> None:
    world = World(CellLayout(deliverables=("deliverable_0",)))
    try:
        clerk = Clerk(world, np.random.default_rng(0), ClerkParams(delay=(60.0, 60.0)))
        events: list[str] = []
        skills = Skills(world, lambda: np.zeros((0, 2)), world.layout.work_items,
                        world.layout.deliverables, lambda k, t, lvl: events.append(t))
        restock = skills.restock()
        for _ in range(300):
            if restock.tick(0.1) == "succeeded":
                break
            clerk.tick(0.1)
            world.step(50)
        else:
            pytest.fail("the restock never ended")
        assert not world.in_satchel("work_1")
        assert any("not loaded" in e for e in events)
    finally:
        world.close()


def test_the_clerk_leaves_room_between_items_for_the_workers_pads() -> None:
    world = World(CellLayout(deliverables=("deliverable_0",)))  # a folder at local x -0.02
    try:
        clerk = Clerk(world, np.random.default_rng(0))
        x = clerk._satchel_slot(0.012)  # a second folder fits beside it, 16 mm apart at least
        assert x is not None and x - 0.012 - (-0.02 + 0.012) >= 0.016 - 1e-9
        assert clerk._satchel_slot(0.02) is None  # a 4 cm box does not
    finally:
        world.close()


def test_clerk_table_is_read_and_checked() -> None:
    s = loads("[clerk]\ndelay = [2, 5]\nspeed = 0.3\nbusy_prob = 0.1\nbusy = [10, 20]\n")
    assert s.clerk == ClerkParams(delay=(2.0, 5.0), speed=0.3, busy_prob=0.1, busy=(10.0, 20.0))
    assert load(resolve_scenario("paper_bl30")).clerk == ClerkParams()
    with pytest.raises(ScenarioError, match=r"\[clerk\].*speed"):
        loads("[clerk]\nspeed = 5.0\n")
    with pytest.raises(ScenarioError, match=r"\[clerk\].*nope"):
        loads("[clerk]\nnope = 1\n")


class _Ledger:
    """Samples where every item is, and which code wrote an item pose."""

    def __init__(self) -> None:
        self.samples: list[dict[str, str]] = []
        self.writers: list[str] = []

    def on_start(self, world: World) -> None:
        original = world.set_item_pose

        def spy(name, pos, quat=(1.0, 0.0, 0.0, 0.0)):  # type: ignore[no-untyped-def]
            callers = [f.function for f in inspect.stack()[1:4]]
            self.writers.append("/".join(callers))
            original(name, pos, quat)

        world.set_item_pose = spy  # type: ignore[method-assign]

    def on_physics(self, world: World, t: float) -> None:
        if round(t * 10) % 10 == 0:  # once a simulated second
            self.samples.append(world.item_places())


@pytest.mark.slow
def test_items_are_conserved_over_a_long_episode_and_the_inventory_never_teleports() -> None:
    ledger = _Ledger()
    s = run_episode(load(resolve_scenario("paper_bl30")), seed=0, duration=600.0,
                    observers=[ledger])
    assert len(ledger.samples) >= 500
    names = set(s.items)
    dropped = {d["item"] for d in s.item_drops}
    in_flight: dict[str, int] = {}
    for k, places in enumerate(ledger.samples):
        assert set(places) == names  # each item is in exactly one place, at every instant
        for item, place in places.items():
            # "elsewhere": in the air between two places (falling, tipping), for a moment only
            in_flight[item] = in_flight.get(item, 0) + 1 if place == "elsewhere" else 0
            assert in_flight[item] <= 2, (k, item, "in the air for more than 2 s")
            assert place in KNOWN | {"elsewhere"} or (place == "floor" and item in dropped), \
                (k, item, place)
    inventory = ("restock", "place_item_in_tray", "_put", "_pick", "_stage_and_load",
                 "_clutter", "_put_down_here", "_clear")
    assert not [w for w in ledger.writers if any(k in w for k in inventory)], ledger.writers
    # the satchel was restocked at the Inventory by the clerk, several times
    seen = [p for p in ledger.samples if "clerk_hand" in p.values()]
    assert len(seen) >= 10
    assert s.deliveries >= 3 and s.guarantee_violations == ()
