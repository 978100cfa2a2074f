"""Physics of the robot and the item flow: limits, friction grasps, conservation, the livelock."""

from __future__ import annotations

import ctypes.util
import math
import os

if "MUJOCO_GL" not in os.environ and ctypes.util.find_library("EGL"):
    os.environ["MUJOCO_GL"] = "egl"

from pathlib import Path  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hri_sim.cell import robot  # noqa: E402
from hri_sim.cell.primitives import REACH  # noqa: E402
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


def _sampled_steps(world: World, seconds: float, joint: str, before_step=None) -> float:
    """Runs `seconds` as `World.step` does (the command layer every 0.1 s), but samples
    |velocity| / limit of `joint` after every 2 ms physics step; returns the largest."""
    dof = world.robot.index.dof[joint]
    limit = robot.JOINT_VELOCITY_LIMITS[joint]
    worst = 0.0
    for _ in range(round(seconds / 0.1)):
        world.robot.apply_commands(0.1)
        for _ in range(round(0.1 / world.timestep)):
            if before_step is not None:
                before_step()
            mujoco.mj_step(world.model, world.data)
            worst = max(worst, abs(float(world.data.qvel[dof])) / limit)
        world.robot.record_limits()
        world.update_held()
    return worst


def test_fingers_closing_freely_stay_under_their_velocity_limit() -> None:
    """Issue 12: the item slips out of the squeezing fingers, or they close on nothing: the
    grip's full 1 N m must not drive hand_motor_joint past its 1.0 rad/s (URDF)."""
    world = World()
    rob = world.robot
    rob.set_joint_positions({**STOW, "hand_motor_joint": 0.6, "hand_r_proximal_joint": 0.6})
    world.forward()
    # squeezing an item (the grip saturated at 1 N m, the set-point ahead of the fingers) ...
    world.set_item_pose("work_1", rob.hand_position())
    rob.set_gripper(robot.GRIPPER_CLOSED)
    gravity = world.model.opt.gravity.copy()
    world.model.opt.gravity[:] = 0.0
    world.step(500)
    world.model.opt.gravity[:] = gravity
    assert world.holding() == "work_1"
    grip = rob.index.actuator["grip"]
    assert abs(world.data.actuator_force[grip]) == pytest.approx(1.0)
    squeezed = rob.gripper_opening()
    # ... it is gone (slipped out): the fingers snap shut
    world.set_item_pose("work_1", world.item_position("work_1") + np.array([0.0, 0.0, 1.0]))
    assert _sampled_steps(world, 2.0, "hand_motor_joint") <= 1.0
    assert rob.gripper_opening() < squeezed - 0.5  # they did close
    # the most aggressive command straight into the model: the set-point at the far end of its
    # range (the grip at full torque from the first step), open -> closed and back
    for start, end in ((1.24, -0.798), (-0.798, 1.24)):
        rob.set_joint_positions({"hand_motor_joint": start, "hand_r_proximal_joint": start})
        world.forward()
        act = rob.index.act["grip"]
        worst = 0.0
        for _ in range(1500):
            world.data.act[act] = end
            world.data.ctrl[grip] = 0.0
            mujoco.mj_step(world.model, world.data)
            worst = max(worst, abs(float(world.data.qvel[rob.index.dof["hand_motor_joint"]])))
        assert worst <= robot.JOINT_VELOCITY_LIMITS["hand_motor_joint"], (start, worst)
        assert rob.gripper_opening() == pytest.approx(end, abs=0.05)  # and it got there
    assert world.warnings() == 0


@pytest.mark.parametrize(("body", "force"), [("torso_lift_link", 300.0),
                                             ("arm_lift_link", 150.0)])
def test_a_push_on_the_lift_does_not_drive_it_past_its_velocity_limit(body: str,
                                                                      force: float) -> None:
    """Issue 12: a person's arm pushed the torso while the lift ran down at full speed; the
    lift (a ball-screw axis, 0.2 m/s) must not be back-driven past its limit. Pushes with and
    against the motion, the arm at full commanded speed, and holding still."""
    world = World()
    rob = world.robot
    pushed = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, f"{robot.PREFIX}/{body}")
    for lift0, lift1, sign in ((0.6, 0.0, -1.0), (0.05, 0.65, 1.0), (0.6, 0.0, 1.0),
                               (0.05, 0.65, -1.0), (0.35, 0.35, -1.0), (0.35, 0.35, 1.0)):
        rob.set_joint_positions({**REACH, "arm_lift_joint": lift0,
                                 "torso_lift_joint": lift0 / 2})
        world.forward()
        world.step(100)
        rob.set_arm_targets({**REACH, "arm_lift_joint": lift1})

        def push(f: float = sign * force) -> None:
            world.data.xfrc_applied[pushed, 2] = f

        worst = _sampled_steps(world, 0.3, "arm_lift_joint")  # up to speed, then the push
        worst = max(worst, _sampled_steps(world, 1.5, "arm_lift_joint", push))
        world.data.xfrc_applied[pushed] = 0.0
        worst = max(worst, _sampled_steps(world, 1.0, "arm_lift_joint"))  # and let go
        assert worst <= 1.0, (lift0, lift1, sign, worst)
        if lift0 == lift1:  # held: the push moves it by no more than the servo's give
            assert abs(rob.arm_joint_positions()["arm_lift_joint"] - lift0) < 0.03
    assert world.warnings() == 0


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
