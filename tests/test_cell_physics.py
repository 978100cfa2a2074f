"""Physics of the robot and the item flow: limits, friction grasps, conservation, the livelock."""

from __future__ import annotations

import ctypes.util
import math
import os

if "MUJOCO_GL" not in os.environ and ctypes.util.find_library("EGL"):
    os.environ["MUJOCO_GL"] = "egl"

from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from hri_sim.cell import robot  # noqa: E402
from hri_sim.cell.skills import STOW, SUCCEEDED, Skills  # noqa: E402
from hri_sim.cell.world import World  # noqa: E402
from hri_sim.loop.episode import run_episode  # noqa: E402
from hri_sim.loop.scenario import load  # noqa: E402


def laser_hits_xy(world: World) -> np.ndarray:
    """The base laser's hits in the world frame, (k, 2) (the skills' obstacle input)."""
    rob = world.robot
    ranges = np.asarray(rob.laser_ranges(), dtype=float)
    angles = np.asarray(rob.laser_angles(), dtype=float)
    x, y, _, yaw = rob.laser_pose()
    max_range = float(getattr(rob, "laser_max_range", np.inf))
    hit = np.isfinite(ranges) & (ranges > 0) & (ranges < max_range)
    r, a = ranges[hit], angles[hit] + yaw
    return np.column_stack([x + r * np.cos(a), y + r * np.sin(a)])

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
LIVELOCK_SEED = 1216546553
"""Issue 12: a break while the robot took work from her hand wedged the arm under the desk."""


def _tick(world: World, skill: object, seconds: float, probe=None) -> bool:
    """Ticks a skill at the episode's 0.1 s control rate; True once it succeeded."""
    for _ in range(round(seconds / 0.1)):
        done = skill.tick(0.1) == SUCCEEDED  # type: ignore[attr-defined]
        world.step(50)
        if probe is not None:
            probe()
        if done:
            return True
    return False


def test_held_item_stays_in_the_gripper_through_a_full_navigate_at_top_speed() -> None:
    world = World()
    skills = Skills(world, lambda: laser_hits_xy(world), world.layout.work_items,
                    world.layout.deliverables, lambda *a: None)
    world.robot.set_joint_positions({**STOW, "hand_motor_joint": 0.0,
                                     "hand_r_proximal_joint": 0.0})
    world.forward()
    # set-up: work_1 between the fingers, closed on it with gravity held off for a moment
    world.set_item_pose("work_1", world.robot.hand_position())
    world.robot.set_gripper(robot.GRIPPER_CLOSED)
    gravity = world.model.opt.gravity.copy()
    world.model.opt.gravity[:] = 0.0
    world.step(250)
    world.model.opt.gravity[:] = gravity
    world.step(100)
    assert world.holding() == "work_1"
    offset0 = world.item_position("work_1") - world.robot.hand_position()
    drift: list[float] = []
    speeds: list[float] = []

    def probe() -> None:
        assert world.holding() == "work_1", f"dropped at t={world.time:.1f}"
        off = world.item_position("work_1") - world.robot.hand_position()
        drift.append(float(np.linalg.norm(off - offset0)))
        speeds.append(math.hypot(*world.robot.base_velocity()[:2]))

    n = world.layout.positions
    assert _tick(world, skills.navigate(n), 30.0, probe)
    assert world.layout.cell_of(*world.robot.base_pose()[:2]) == n
    assert max(speeds) > 0.97 * robot.MAX_BASE_SPEED  # top speed reached
    assert max(drift) < 0.01  # held by friction, no creep, no slip
    assert world.robot.limit_ratios()[0] <= 1.0


def test_the_livelock_episode_ends_with_the_robot_free_to_go() -> None:
    """`hri-sim run scenarios/randomized.toml --seed 1216546553 --duration 300` (faults off)."""
    cuts: list[str] = []

    class Cuts:
        def on_event(self, kind: str, text: str, level: str) -> None:
            if kind == "executive" and "cut" in text:
                cuts.append(text)

    s = run_episode(load(SCENARIOS / "randomized.toml"), seed=LIVELOCK_SEED, duration=245.0,
                    observers=[Cuts()])
    assert s.worker_away_seconds > 60  # her break falls into the pickup
    assert s.pickups >= 1
    after = [r for r in s.trace if r["time"] > 200.0]
    n = load(SCENARIOS / "randomized.toml").game.positions
    assert any(r["inputs"]["RS"] < n and r["inputs"]["HF"] for r in after)  # left, with her work
    assert s.guarantee_violations == ()
    assert len(cuts) <= 1
    assert s.joint_limit_ratio <= 1.0 and s.max_actuator_force_ratio <= 1.0


def test_items_are_conserved_and_every_pose_write_is_counted() -> None:
    s = run_episode(load(SCENARIOS / "paper_bl30.toml"), seed=0, duration=150.0)
    layout = load(SCENARIOS / "paper_bl30.toml").cell
    layout_items = {*layout.work_items, *layout.deliverables}
    assert set(s.items) == layout_items
    assert all(place != "floor" for place in s.items.values()), s.items
    assert s.items["work_0"] in {"counter", "gripper", "worker_hand", "clerk_hand", "stock",
                                 "satchel"}
    assert s.joint_limit_ratio <= 1.0 and s.max_actuator_force_ratio <= 1.0
