"""The worker's inverse kinematics on its scratch model, and item places judged once per state."""

from __future__ import annotations

import ctypes.util
import os

# Headless rendering through EGL when available (as hri_sim.cell.world does), before mujoco loads.
if "MUJOCO_GL" not in os.environ and ctypes.util.find_library("EGL"):
    os.environ["MUJOCO_GL"] = "egl"

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hri_sim.cell.world import WORKER_ARM, World  # noqa: E402


@pytest.fixture(scope="module")
def world() -> World:
    w = World()
    yield w
    w.close()


def _arm_pose(world: World, rng: np.random.Generator) -> dict[str, float]:
    lo, hi = world._worker_range[:, 0], world._worker_range[:, 1]
    return dict(zip(WORKER_ARM, (lo + (hi - lo) * rng.random(len(WORKER_ARM))).tolist(),
                    strict=True))


def _cell_grip(world: World, pose: dict[str, float], frame: tuple[float, float]
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Her grip site's position, hand rotation and Jacobian over her arm, by the whole cell."""
    m, d = world.model, mujoco.MjData(world.model)
    d.qpos[:] = world.data.qpos
    d.mocap_pos[:] = world.data.mocap_pos
    d.mocap_quat[:] = world.data.mocap_quat
    d.mocap_pos[world._mocap(world.layout.worker)] = (*frame, 0.0)
    for j, v in pose.items():
        d.qpos[world._worker_qpos[j]] = v
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    site = world.index.worker_grip_site
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, site)
    rot = d.xmat[m.site_bodyid[site]].reshape(3, 3).copy()
    return (d.site_xpos[site].copy(), rot, jacp[:, world._worker_dof],
            jacr[:, world._worker_dof])


def test_scratch_model_has_the_cells_kinematics_to_the_bit(world: World) -> None:
    arm = world._arm
    m, d = arm.model, arm.data
    rng = np.random.default_rng(0)
    frame = world.layout.worker_xy
    quat = world.data.mocap_quat[world._mocap(world.layout.worker)]
    for _ in range(20):
        pose = _arm_pose(world, rng)
        pos, rot, jp, jr = _cell_grip(world, pose, frame)
        d.qpos[arm._mine_qadr] = world.data.qpos[arm._full_qadr]
        d.mocap_pos[arm._mocap] = (*frame, 0.0)
        d.mocap_quat[arm._mocap] = quat
        for j, v in pose.items():
            d.qpos[arm._qadr_of[j]] = v
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jacp, jacr, arm._site)
        assert np.array_equal(d.site_xpos[arm._site], pos)
        assert np.array_equal(d.xmat[arm._body].reshape(3, 3), rot)
        assert np.array_equal(jacp[:, arm._arm_cols], jp)
        assert np.array_equal(jacr[:, arm._arm_cols], jr)


def test_ik_reaches_a_reachable_pose_and_moves_nothing(world: World) -> None:
    rng = np.random.default_rng(1)
    frame = (world.layout.worker_xy[0] - 0.1, world.layout.worker_xy[1])
    qpos = world.data.qpos.copy()
    solved = 0
    for _ in range(10):
        pose = _arm_pose(world, rng)
        pos, rot, _, _ = _cell_grip(world, pose, frame)
        seed = {j: v + 0.05 for j, v in pose.items()}
        q, err = world.worker_arm_ik(pos, -rot[:, 0], rot[:, 2], {}, seed=seed, frame=frame)
        reached, _, _, _ = _cell_grip(world, q, frame)
        assert set(q) == set(WORKER_ARM)
        if err < 0.002:
            solved += 1
            assert np.linalg.norm(reached - pos) < 0.002
    assert solved >= 8
    assert np.array_equal(world.data.qpos, qpos)


def test_ik_out_of_reach_stays_in_her_joint_ranges(world: World) -> None:
    frame = world.layout.worker_xy
    far = np.array([frame[0] - 3.0, frame[1], 1.0])  # 3 m in front of her
    q, err = world.worker_arm_ik(far, (0.0, 0.0, -1.0), (0.0, 1.0, 0.0), {}, frame=frame)
    lo, hi = world._worker_range[:, 0], world._worker_range[:, 1]
    assert err > 2.0
    assert all(lo[k] <= q[j] <= hi[k] for k, j in enumerate(WORKER_ARM))
    assert 3.0 - 1.2 < err < 3.0 + 1.2  # her arm is not 1.2 m long


def test_item_places_follow_the_state(world: World) -> None:
    world.reset()
    item = world.layout.work_items[0]
    assert world.item_place(item) == "desk"
    world.place_item_on_counter(item)
    world.forward()
    assert world.item_place(item) == "counter"
    assert world.item_places()[item] == "counter"
    places = world.item_places()
    places[item] = "floor"  # a caller's copy: the remembered places stay
    assert world.item_place(item) == "counter"
    world.reset()
    assert world.item_place(item) == "desk"
