"""Perception from the robot's sensors only: laser, head-camera segmentation, the worker check."""

from __future__ import annotations

import ast
import hashlib
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from hri_sim.cell import perception, propositions
from hri_sim.cell.perception import PerceptionParams, PerceptionStats, Sensors, WorkerZone
from hri_sim.cell.propositions import CellBoxes, percepts, spec_inputs
from hri_sim.loop.episode import run_episode
from hri_sim.loop.scenario import loads

ROOT = Path(__file__).resolve().parents[1]
TRUTH = {"person_position", "set_person_pose", "people", "_person_pose", "mocap_pos",
         "mocap_quat", "xpos", "geom_xpos", "body_poses", "worker_present", "person_present",
         "worker_hand_position"}
"""World queries that tell where a person truly is (or whether the worker is there)."""
SENSOR_API = {"model", "data", "robot", "base_pose", "laser_ranges", "laser_angles",
              "laser_pose", "holding", "laser_max_range"}
"""What Sensors may touch on the world: the robot's sensors, odometry, gripper, the renderer."""


def _attributes(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    return {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)} | {
        n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}


def test_no_proposition_can_read_where_a_person_is() -> None:
    """Structural: neither module names a ground-truth query of the world."""
    for module in (propositions, perception):
        used = _attributes(Path(module.__file__))
        assert not used & TRUTH, f"{module.__name__} reads ground truth: {used & TRUTH}"


class _Recorder:
    """A world proxy that records every attribute the code under test touches."""

    def __init__(self, world: Any, touched: set[str] | None = None) -> None:
        object.__setattr__(self, "_world", world)
        object.__setattr__(self, "touched", set() if touched is None else touched)

    def __getattr__(self, name: str) -> Any:
        self.touched.add(name)
        value = getattr(self._world, name)
        return _Recorder(value, self.touched) if name == "robot" else value


def _world_facing_counter(person_xy: dict[str, tuple[float, float]]) -> Any:
    """The robot at station 0 facing the counter (laser blind along the corridor), head turned
    toward the workstation; people placed for the test (set-up writes, not an episode)."""
    from hri_sim.cell.world import World

    w = World()
    w.robot.set_base_pose(0.0, 0.0, math.pi)
    w.robot.set_joint_positions({"head_pan_joint": -math.pi + 1e-3, "head_tilt_joint": 0.0})
    for name in w.people():
        w.set_person_pose(name, *person_xy.get(name, w.layout.home_park_xy(name)), 0.0)
    w.forward()
    return w


_OPEN: list[Sensors] = []


@pytest.fixture(autouse=True)
def _close_sensors() -> Any:
    """Frees every camera a test opened (a live GL context must not be forked)."""
    yield
    while _OPEN:
        _OPEN.pop().close()
    assert perception.live_gl_contexts() == 0


def _sensors(world: Any, proxy: Any = None, **kw: Any) -> Sensors:
    boxes = CellBoxes.from_stations([world.station_xy(j) for j in range(4)],
                                    half_width=world.layout.corridor_half_width)
    s = Sensors(proxy or world, PerceptionParams(**kw), np.random.default_rng(0),
                boxes=boxes, worker_zone=WorkerZone(world.layout.worker_xy),
                figures=(*world.people(), world.layout.worker))
    _OPEN.append(s)
    return s


def test_camera_sees_a_person_where_the_laser_cannot_and_not_one_hidden_behind() -> None:
    w = _world_facing_counter({"person_1": (1.2, 0.0)})
    rec = _Recorder(w)
    s = _sensors(w, rec)
    assert propositions.laser_coverage(s.base_pose(), s.boxes) == (False, False)
    assert s.camera_cells() == (True, False)
    assert s.frames == 1 and s.last_frame is not None and s.last_frame.person.sum() > 50
    assert rec.touched <= SENSOR_API, rec.touched - SENSOR_API  # world and robot queries
    p = percepts(s, s.boxes, completed_items=frozenset(), backlog_units=10,
                 dropoff_success=None, try_number=0, previous_backlog=None)
    x = spec_inputs(p, s.boxes, 2)
    assert (x["O1"], x["O2"]) == (True, False)
    w.close()
    # person_2 in cell 2, right behind person_1: occluded, so not seen
    w = _world_facing_counter({"person_1": (1.2, 0.0), "person_2": (2.4, 0.0)})
    assert _sensors(w).camera_cells() == (True, False)
    w.close()
    w = _world_facing_counter({"person_2": (2.4, 0.1)})
    assert _sensors(w).camera_cells() == (False, True)
    assert _sensors(w, camera_miss_prob=1.0).camera_cells() == (False, False)
    w.close()


def test_an_occluded_worker_counts_as_absent() -> None:
    from hri_sim.cell.world import World

    w = World()
    w.robot.set_base_pose(*w.station_xy(2), math.pi / 2)  # waiting pose, facing +y
    w.robot.set_joint_positions({"head_pan_joint": -math.pi / 2, "head_tilt_joint": 0.0})
    w.forward()
    s = _sensors(w)
    seen = s.worker_pixels()
    assert seen >= s.params.worker_min_pixels and s.worker_present()
    w.set_person_pose("person_2", 3.2, 0.0, 0.0)  # someone stands between robot and worker
    w.forward()
    assert s.worker_pixels() < s.params.worker_min_pixels <= seen
    assert not s.worker_present()
    w.close()


def test_perception_stats_count_against_ground_truth() -> None:
    st = PerceptionStats(("O1",))
    for said, truth in ((True, True), (True, False), (False, False), (False, True),
                        (True, True)):
        st.add("O1", said, truth)
    d = st.to_dict()["O1"]
    assert (d["tp"], d["fp"], d["tn"], d["fn"]) == (2, 1, 1, 1)
    assert d["precision"] == pytest.approx(2 / 3) and d["recall"] == pytest.approx(2 / 3)
    assert PerceptionStats(("O2",)).to_dict()["O2"]["precision"] is None


def test_perception_parameters_are_validated() -> None:
    with pytest.raises(perception.PerceptionError, match="key 'camera_miss_prob'"):
        PerceptionParams(camera_miss_prob=1.5)
    with pytest.raises(ValueError, match=r"s.toml:1: \[perception\]: unknown key 'noise'"):
        loads("[perception]\nnoise = 0.1\n", "s.toml")
    sc = loads("[perception]\nlaser_range_noise = 0.02\ncamera_false_prob = 0.01\n", "s.toml")
    assert sc.perception.laser_range_noise == 0.02


class _Watch:
    """Observer: closest robot-person distance, and whether the robot stood while one was near."""

    def __init__(self) -> None:
        self.closest = math.inf
        self.waited = 0.0
        self.last: tuple[float, float] | None = None
        self.frames: list[str] = []

    def on_physics(self, world: Any, t: float) -> None:
        x, y, _ = world.robot.base_pose()
        d = min(math.hypot(px - x, py - y) for px, py, _ in
                (world.person_position(n) for n in world.people()))
        self.closest = min(self.closest, d)
        if self.last is not None and math.hypot(x - self.last[0], y - self.last[1]) < 1e-3 \
                and d < 1.2:
            self.waited += 0.1
        self.last = (x, y)

    def on_perception(self, t: float, name: str, frame: Any) -> None:
        self.frames.append(f"{t:.3f} {name} "
                           + hashlib.sha1(frame.person.tobytes()).hexdigest()[:12])


CROSSING = ("[worker]\ninitial_backlog_percent = 40.0\n"
            "[people]\ncrossings = [{ cell = 1, time = 2.0, dwell = 8.0 }]\n")


def test_a_person_crossing_between_spec_steps_is_seen_and_waited_for() -> None:
    """person_1 walks into cell 1 while the robot drives 0 -> 1 (mid-step, not at a boundary):
    the laser sees her, the robot stops and waits, nobody is touched, the walk goes on."""
    watch = _Watch()
    s = run_episode(loads(CROSSING, "crossing.toml"), seed=0, duration=40.0,
                    observers=[watch])
    assert s.robot_person_contacts == 0
    assert watch.waited >= 1.0, "the robot never stopped for the person"
    assert watch.closest > 0.5
    assert s.pickups + s.deliveries >= 1 or s.spec_steps >= 2  # the episode went on
    assert s.guarantee_violations == ()


def test_same_seed_same_episode_with_the_camera_on() -> None:
    text = CROSSING + ("[perception]\nlaser_range_noise = 0.02\nlaser_miss_prob = 0.05\n"
                       "camera_miss_prob = 0.1\ncamera_false_prob = 0.05\n")
    a, b = _Watch(), _Watch()
    sa = run_episode(loads(text, "n.toml"), seed=3, duration=30.0, observers=[a])
    sb = run_episode(loads(text, "n.toml"), seed=3, duration=30.0, observers=[b])
    assert sa.camera_frames >= 5 and a.frames and a.frames == b.frames
    assert sa.deterministic() == sb.deterministic()
    assert set(sa.perception) == {"O1", "O2", "worker"}


def test_the_detectors_view_goes_to_perception_in_the_recording(tmp_path: Path) -> None:
    import warnings

    rr = pytest.importorskip("rerun")
    from hri_sim.loop.recorder import Recorder

    path = tmp_path / "p.rrd"
    s = run_episode(loads(CROSSING, "crossing.toml"), seed=0, duration=20.0,
                    observers=[Recorder(path)])
    rows: dict[str, int] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for chunk in rr.chunk.RrdReader(path).stream():
            rows[chunk.entity_path] = rows.get(chunk.entity_path, 0) + chunk.num_rows
    frames = rows.get("/perception/worker", 0) + rows.get("/perception/cells", 0)
    assert frames == s.camera_frames > 0
    assert rows.get("/plots/perception/worker", 0) >= rows["/perception/worker"]


def test_the_workers_arm_really_moves() -> None:
    from hri_sim.cell.humans import ARM_REST
    from hri_sim.cell.world import WORKER_SEATED, World

    w = World()
    assert w.worker_item() is None, "she starts with empty hands (her work lies on the desk)"
    hand0 = w.worker_hand_position()
    w.set_worker_joint_targets({**WORKER_SEATED, **ARM_REST})
    w.step(1000)  # 2 s
    moved = w.worker_hand_position() - hand0
    assert np.linalg.norm(moved) > 0.2  # the arm pulled back toward her
    w.set_worker_joint_targets(WORKER_SEATED)
    w.step(1000)
    assert np.linalg.norm(w.worker_hand_position() - hand0) < 0.01  # and out again
    w.close()


def test_no_forked_campaign_workers_once_the_camera_rendered() -> None:
    """EGL does not survive a fork: forked workers hung in their first render."""
    from hri_sim.loop import campaign

    w = _world_facing_counter({})
    _sensors(w).camera_cells()
    assert perception.gl_used() and not campaign._forks()
    w.close()
