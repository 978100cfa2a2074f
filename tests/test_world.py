"""The composed cell's World API: base motion, grasp and wrist force, laser, camera, people."""

from __future__ import annotations

import ctypes.util
import os

# Headless rendering through EGL when available (as hri_sim.cell.world does), before mujoco loads.
if "MUJOCO_GL" not in os.environ and ctypes.util.find_library("EGL"):
    os.environ["MUJOCO_GL"] = "egl"

import math  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hri_sim.cell import robot  # noqa: E402
from hri_sim.cell.layout import CellLayout, LayoutError  # noqa: E402
from hri_sim.cell.world import World  # noqa: E402

G = 9.81
REACH = {"arm_lift_joint": 0.5, "arm_flex_joint": -1.57, "arm_roll_joint": 0.0,
         "wrist_flex_joint": 0.0, "wrist_roll_joint": 0.0}
JOINT_RANGES = {"arm_lift_joint": (0.0, 0.69), "arm_flex_joint": (-2.62, 0.0),
                "arm_roll_joint": (-2.09, 3.84), "wrist_flex_joint": (-1.92, 1.22),
                "wrist_roll_joint": (-1.92, 3.67), "head_pan_joint": (-3.84, 1.75),
                "head_tilt_joint": (-1.57, 0.52), "hand_motor_joint": (-0.798, 1.24)}


@pytest.fixture()
def world() -> World:
    w = World(CellLayout.paper())
    yield w
    w.close()


def _item_mass(world: World, item: str) -> float:
    return float(world.model.body_subtreemass[world.index.item_body[item]])


def put_in_hand(world: World, item: str) -> None:
    """Set-up: the item between the open fingers, the fingers closed on it (gravity held off
    for 1.5 s so that it does not fall while they close), then held by friction alone."""
    yaw = world.robot.base_pose()[2]
    world.set_item_pose(item, world.robot.hand_position(),
                        (math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)))
    world.robot.set_gripper(robot.GRIPPER_CLOSED)
    gravity = world.model.opt.gravity.copy()
    world.model.opt.gravity[:] = 0.0
    for _ in range(15):  # control ticks of 0.1 s, as the episode runs them
        world.step(50)
    world.model.opt.gravity[:] = gravity
    world.step(50)


def test_base_velocity_is_clipped_to_hsr_speed(world: World) -> None:
    world.robot.set_base_velocity(1.0, 0.0, 0.0)
    world.step(round(5.0 / world.timestep))
    x, y, yaw = world.robot.base_pose()
    top = robot.BASE_COMMAND_MARGIN * robot.MAX_BASE_SPEED
    ramp = top**2 / (2 * robot.MAX_BASE_ACCEL)  # lost to the acceleration limit
    assert x == pytest.approx(5.0 * top - ramp, abs=0.01)
    assert abs(y) < 1e-3 and abs(yaw) < 1e-3
    # one corridor move takes well under the spec step t_d = 10 s
    assert world.layout.spacing / robot.MAX_BASE_SPEED < 7.0


def test_base_diagonal_speed_and_yaw(world: World) -> None:
    world.robot.set_base_velocity(0.3, 0.3, 0.5)
    world.step(round(2.0 / world.timestep))
    vx, vy, wz = world.robot.base_velocity()
    top = robot.BASE_COMMAND_MARGIN * robot.MAX_BASE_SPEED
    assert math.hypot(vx, vy) == pytest.approx(top, rel=0.01)
    assert wz == pytest.approx(0.5, rel=0.02)


def test_base_acceleration_is_limited_in_the_model(world: World) -> None:
    """Even a control written straight into MuJoCo cannot exceed 1 m/s^2 (ctrlrange)."""
    a = world.robot.index.actuator["base_vx"]
    world.data.ctrl[a] = 50.0
    import mujoco
    mujoco.mj_step(world.model, world.data, nstep=50)  # 0.1 s
    vx = world.robot.base_velocity()[0]
    assert 0.05 < vx <= robot.MAX_BASE_ACCEL * 0.1 + 1e-3


def test_limits_hold_under_the_most_aggressive_command(world: World) -> None:
    """Bang-bang targets at every joint and the base for 12 s: velocities and forces stay in."""
    rng = np.random.default_rng(3)
    lo = {j: r[0] for j, r in JOINT_RANGES.items()}
    hi = {j: r[1] for j, r in JOINT_RANGES.items()}
    for k in range(120):
        if k % 5 == 0:
            world.robot.set_joint_targets({j: (hi[j] if rng.random() < 0.5 else lo[j])
                                           for j in robot.ACTUATOR_OF_JOINT})
            world.robot.set_base_velocity(*rng.choice([-5.0, 5.0], size=2), rng.choice([-5.0, 5.0]))
        world.step(50)
    vel, force = world.robot.limit_ratios()
    assert 0.5 < vel <= 1.0, world.robot.max_velocity_ratio_joint
    assert force <= 1.0
    assert world.warnings() == 0


def test_arm_swing_does_not_move_the_base(world: World) -> None:
    world.step(100)
    x0, y0, yaw0 = world.robot.base_pose()
    for target in (-2.6, 0.0, -2.6):
        world.robot.set_arm_targets({**REACH, "arm_flex_joint": target, "arm_lift_joint": 0.6})
        world.step(1500)
    x, y, yaw = world.robot.base_pose()
    assert math.hypot(x - x0, y - y0) < 0.003 and abs(yaw - yaw0) < 0.003
    assert world.robot.limit_ratios()[0] <= 1.0


def test_wrist_force_reads_held_weight_within_5_percent(world: World) -> None:
    world.robot.set_arm_targets(REACH)
    world.robot.set_gripper(robot.GRIPPER_OPEN)
    world.step(1500)
    empty = world.robot.wrist_force_world()
    item = "work_1"
    put_in_hand(world, item)
    assert world.grasp(item)
    assert world.holding() == item
    world.step(500)
    extra = world.robot.wrist_force_world() - empty
    weight = _item_mass(world, item) * G
    assert extra[2] == pytest.approx(weight, rel=0.05)
    # the sensor frame reading has the same magnitude
    force, torque = world.robot.wrist_wrench()
    assert force.shape == (3,) and torque.shape == (3,)
    assert np.linalg.norm(force) == pytest.approx(np.linalg.norm(empty + extra), rel=1e-6)
    # the item moves with the hand (friction alone holds it)
    before = world.item_position(item)
    world.robot.set_arm_targets({**REACH, "arm_lift_joint": 0.3})
    world.step(1500)
    assert world.item_position(item)[2] == pytest.approx(before[2] - 0.2, abs=0.01)
    assert world.holding() == item


def test_a_weak_grip_lets_the_item_slip(world: World) -> None:
    world.robot.set_arm_targets(REACH)
    world.step(1500)
    put_in_hand(world, "work_1")
    assert world.holding() == "work_1"
    a = world.robot.index.actuator["grip"]
    world.model.actuator_forcerange[a] = (-0.02, 0.02)  # 0.02 N m: under the item's weight
    world.step(1000)
    assert world.holding() is None
    assert world.item_position("work_1")[2] < 0.2  # it fell


def test_counter_contact_shows_in_wrist_force(world: World) -> None:
    x0, y0 = world.station_xy(0)
    world.robot.set_base_pose(x0 + 0.35, y0, math.pi)  # face the counter, room for the arm
    world.robot.set_arm_targets(REACH)
    world.step(1500)
    world.robot.set_base_velocity(-0.2, 0.0, 0.0)  # then bring the hand over the counter
    world.step(round(1.5 / world.timestep))
    world.robot.set_base_velocity(0.0, 0.0, 0.0)
    world.step(250)
    assert world.robot.base_pose()[0] == pytest.approx(x0 + 0.05, abs=0.03)
    item = "work_1"
    put_in_hand(world, item)
    assert world.grasp(item)
    world.step(500)
    loaded = world.robot.wrist_force_world()[2]
    weight = _item_mass(world, item) * G
    lift = REACH["arm_lift_joint"]
    touched = False
    for _ in range(150):  # lower 1 mm per 10 ms until the counter carries the item
        lift -= 0.001
        world.robot.set_arm_targets({**REACH, "arm_lift_joint": lift})
        world.step(5)
        if world.robot.wrist_force_world()[2] < loaded - 0.5 * weight:
            touched = True
            break
    assert touched, "lowering onto the counter never unloaded the wrist"
    assert world.release() == item
    world.step(300)
    assert world.holding() is None
    world.robot.set_arm_targets({**REACH, "arm_lift_joint": lift + 0.1})
    world.step(500)
    assert world.item_on_counter(item)
    assert world.item_place(item) == "counter"


def test_grasp_needs_the_fingers_on_the_item_and_a_free_hand(world: World) -> None:
    assert not world.grasp("work_1")  # on her desk, far from the hand
    assert world.holding() is None
    world.robot.set_arm_targets(REACH)
    world.step(1500)
    put_in_hand(world, "work_1")
    assert world.grasp("work_1") and world.item_place("work_1") == "gripper"
    assert not world.grasp("deliverable_0")  # hand full
    with pytest.raises(KeyError, match="unknown item"):
        world.grasp("nothing")


def test_no_grasp_weld_exists_and_pose_writes_are_counted(world: World) -> None:
    import mujoco
    names = {mujoco.mj_id2name(world.model, mujoco.mjtObj.mjOBJ_EQUALITY, i)
             for i in range(world.model.neq)}
    assert not any(n and n.startswith("grasp_") for n in names)
    assert world.teleports == 0  # reset's set-up is not counted
    world.set_item_pose("work_1", (0.0, 1.0, 0.1))
    assert world.teleports == 1 and world.teleport_log == [(0.0, "work_1")]
    world.reset()
    assert world.teleports == 0
    places = world.item_places()
    assert places == {"work_0": "desk", "work_1": "desk",
                      "deliverable_0": "satchel", "deliverable_1": "satchel",
                      "deliverable_2": "stock"}


def test_items_start_in_tray_and_on_her_desk_and_ride_along(world: World) -> None:
    assert world.item_welds("work_0") == () and world.worker_item() is None  # her hands empty
    for k, name in enumerate(world.layout.work_items):
        slot = world.desk_slot_position(k)
        assert np.linalg.norm(world.item_position(name)[:2] - slot[:2]) < 1e-6
        assert world.item_place(name) == "desk"
    assert world.in_satchel("deliverable_0") and world.item_welds("deliverable_0") == ()
    start = world.item_position("deliverable_0")
    world.robot.set_base_velocity(0.22, 0.0, 0.0)  # accelerate, cruise, brake: by contact alone
    world.step(1000)
    world.robot.set_base_velocity(0.0, 0.0, 0.0)
    world.step(500)
    moved = world.item_position("deliverable_0") - start
    assert moved[0] == pytest.approx(world.robot.base_pose()[0], abs=0.01)
    assert world.in_satchel("deliverable_0") and world.in_satchel("deliverable_1")
    assert world.warnings() == 0


def _cells_hit(world: World) -> set[int | None]:
    points = world.robot.laser_points()
    return {world.layout.cell_of(x, y) for x, y, _ in points[np.isfinite(points[:, 0])]}


def test_laser_sees_person_at_position_1_and_not_empty_position_2(world: World) -> None:
    layout = world.layout
    world.set_person_pose("person_1", *layout.station_xy(1), 0.0)
    hits = _cells_hit(world)
    assert 1 in hits and 2 not in hits
    near = world.robot.laser_ranges()[np.abs(world.robot.laser_angles()) < 0.05]
    assert near.min() < layout.spacing  # about 0.8 m ahead: the paper's "within ~1 m"


def test_laser_sees_position_2_when_1_is_empty(world: World) -> None:
    world.set_person_pose("person_2", *world.layout.station_xy(2), 0.0)
    hits = _cells_hit(world)
    assert 2 in hits and 1 not in hits
    world.set_person_present("person_2", False)
    assert 2 not in _cells_hit(world)
    assert world.person_position("person_2")[2] < -1


def test_laser_shape_and_range(world: World) -> None:
    angles, ranges = world.robot.laser_angles(), world.robot.laser_ranges()
    assert angles.shape == ranges.shape == (robot.LASER_BEAMS,)
    assert angles[0] == pytest.approx(-2.1) and angles[-1] == pytest.approx(2.1)
    assert np.all((ranges >= robot.LASER_RANGE_MIN) & (ranges <= robot.LASER_RANGE_MAX))
    x, y, z, yaw = world.robot.laser_pose()
    assert (x, y, z, yaw) == pytest.approx((0.1675, 0.0, 0.1844, 0.0), abs=1e-6)


def test_head_camera_renders_offscreen(world: World) -> None:
    try:
        empty = world.robot.head_image(64, 48)
    except Exception as e:  # noqa: BLE001 - any GL failure means no headless backend here
        pytest.skip(f"no offscreen OpenGL backend (MUJOCO_GL={os.environ.get('MUJOCO_GL')}): "
                    f"{type(e).__name__}: {e}")
    assert empty.shape == (48, 64, 3) and empty.dtype == np.uint8
    assert empty.std() > 1.0
    world.set_person_pose("person_1", *world.station_xy(1), math.pi)
    with_person = world.robot.head_image(64, 48)
    assert np.abs(with_person.astype(int) - empty.astype(int)).mean() > 1.0
    depth = world.robot.head_depth(64, 48)
    assert depth.shape == (48, 64)
    assert 0.5 < float(depth[24, 32]) < world.layout.spacing + 0.2  # the person, ~1 m ahead


def test_worker_presence_and_reachable_hand(world: World) -> None:
    assert world.worker_present
    hand = world.worker_hand_position()
    xn, yn = world.station_xy(world.layout.positions)
    assert 0.45 < hand[0] - xn < 0.75  # within the arm's ~0.7 m horizontal reach
    assert 0.75 < hand[2] < 1.0  # reachable with arm_lift in 0..0.69
    world.set_person_present(world.layout.worker, False)
    assert not world.worker_present
    assert world.item_welds("work_0") == ()  # she put her work down on the desk
    world.step(200)
    assert world.item_position("work_0")[2] > 0.7
    world.set_person_present(world.layout.worker, True)
    assert world.person_position(world.layout.worker)[2] == 0.0


def test_other_cell_sizes_build() -> None:
    layout = CellLayout(positions=5, spacing=1.4)
    world = World(layout)
    assert len(world.people()) == 4
    assert world.station_xy(5) == pytest.approx((7.0, 0.0))
    assert world.desk_drop_position()[0] > 7.0
    assert world.counter_drop_position()[0] < 0.0


def test_body_poses_and_geoms_for_the_recorder(world: World) -> None:
    names, pos, quat = world.body_poses()
    assert len(names) == pos.shape[0] == quat.shape[0] == world.model.nbody - 1
    assert "hsrb/base_footprint" in names
    np.testing.assert_allclose(np.linalg.norm(quat, axis=1), 1.0, atol=1e-9)
    geoms = world.geoms()
    assert {g.kind for g in geoms} >= {"plane", "box", "capsule", "cylinder"}
    assert any(g.name == "counter/top" for g in geoms)


def test_layout_from_mapping_validates() -> None:
    layout = CellLayout.from_mapping({"positions": 4, "spacing": 1.3}, "x.toml [cell]")
    assert layout.people == ("person_1", "person_2", "person_3")
    with pytest.raises(LayoutError, match=r"x.toml \[cell\]: unknown key 'spacin'"):
        CellLayout.from_mapping({"spacin": 1.0}, "x.toml [cell]")
    with pytest.raises(LayoutError, match="key 'spacing'"):
        CellLayout.from_mapping({"spacing": "far"}, "x.toml [cell]")
    with pytest.raises(LayoutError, match="key 'positions'"):
        CellLayout.from_mapping({"positions": 0}, "x.toml [cell]")
    with pytest.raises(LayoutError, match="unique"):
        CellLayout.from_mapping({"work_items": ["a", "a"]}, "x.toml [cell]")
