"""Cartesian planner (straight line, follow) on the PR2 scene, right arm.

The scene is composed here from the asset files (pr2_table + pr2 + a pr2_gripper on each wrist
attachment site, plus a free box so the model has DoFs that are not joints of the arm).
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from functools import cache  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from dm_control import mjcf  # noqa: E402

from lfd_bench._resources import data_dir  # noqa: E402
from lfd_bench.exceptions import PlanningError  # noqa: E402
from lfd_bench.geometry import Pose, rotation_angle  # noqa: E402
from lfd_bench.planning.cartesian import CartesianPlanner, resample  # noqa: E402

ARM = (
    "shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex",
    "forearm_roll", "wrist_flex", "wrist_roll",
)  # fmt: skip
RIGHT = [f"pr2/r_{j}" for j in ARM]
LEFT = [f"pr2/l_{j}" for j in ARM]
SITE = "pr2/r_gripper/pinch"
# Right hand 0.3 m above the table's near half, pointing down (an IK solution, rounded).
R_HOME = np.array([-0.819, -0.287, -1.125, -1.64, -1.226, -1.975, -2.184])
L_HOME = -R_HOME * np.array([1, -1, 1, -1, 1, -1, 1])
TORSO = 0.2


@cache
def _model() -> mujoco.MjModel:
    assets = data_dir("assets")
    arena = mjcf.from_path(str(assets / "scenes" / "pr2_table.xml"))
    robot = mjcf.from_path(str(assets / "robots" / "pr2.xml"))
    robot.model = "pr2"
    for side, name in (("l", "left"), ("r", "right")):
        gripper = mjcf.from_path(str(assets / "robots" / "pr2_gripper.xml"))
        gripper.model = f"{side}_gripper"
        robot.find("site", f"{name}_attachment_site").attach(gripper)
    arena.worldbody.attach(robot)
    box = mjcf.RootElement(model="box")
    box.worldbody.add("body", name="body").add("geom", type="box", size=(0.02, 0.02, 0.02))
    frame = arena.worldbody.attach(box)
    frame.pos = (0.6, 0.2, 0.8)
    frame.add("freejoint")
    return mujoco.MjModel.from_xml_string(arena.to_xml_string(), assets=arena.get_assets())


def _qadr(model: mujoco.MjModel, names: list[str]) -> np.ndarray:
    return np.array([model.jnt_qposadr[model.joint(n).id] for n in names])


@cache
def _setup() -> tuple[CartesianPlanner, np.ndarray]:
    model = _model()
    qpos = model.qpos0.copy()
    qpos[_qadr(model, RIGHT)] = R_HOME
    qpos[_qadr(model, LEFT)] = L_HOME
    qpos[_qadr(model, ["pr2/torso_lift"])] = TORSO
    planner = CartesianPlanner(model, SITE, RIGHT)
    planner.set_reference(qpos)
    return planner, qpos


def _distance_to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * (b - a))))


def test_straight_line_is_tracked_without_jumps() -> None:
    planner, _ = _setup()
    start = planner.forward(R_HOME)
    goal = Pose(start.pos + np.array([0.1, 0.0, -0.05]) * (0.2 / np.hypot(0.1, 0.05)), start.quat)
    assert goal.pos[2] > 0.85  # above the table top (0.75 m)
    path = planner.straight_line(start, goal, R_HOME)
    assert len(path) >= 11  # 20 cm at <= 2 cm
    assert np.max(np.abs(np.diff(path, axis=0))) <= 0.3
    for q in path:
        pose = planner.forward(q)
        assert _distance_to_segment(pose.pos, start.pos, goal.pos) < 1e-3
        assert rotation_angle(pose.quat, start.quat) < 0.01
    assert np.linalg.norm(planner.forward(path[-1]).pos - goal.pos) < 1e-3
    gaps = np.linalg.norm(np.diff([planner.forward(q).pos for q in path], axis=0), axis=1)
    assert gaps.max() <= 0.02 + 1e-3


def test_unreachable_goal_raises_readable_error() -> None:
    planner, _ = _setup()
    start = planner.forward(R_HOME)
    goal = Pose(start.pos + np.array([2.0, 0.0, 0.0]), start.quat)
    with pytest.raises(PlanningError, match=r"fails at waypoint \d+/100 .*residual [\d.]+ mm"):
        planner.straight_line(start, goal, R_HOME)
    with pytest.raises(PlanningError, match=r"did not reach .*residual"):
        planner.solve(goal, R_HOME)


def test_follow_drops_waypoints_closer_than_spacing() -> None:
    planner, _ = _setup()
    start = planner.forward(R_HOME)
    poses = [
        Pose(start.pos + np.array([0.005 * i, 0.0, 0.0]), start.quat) for i in range(31)
    ]  # 15 cm every 5 mm
    kept = resample(poses, 0.02)
    assert len(kept) == 8 and kept[0] is poses[0] and kept[-1] is poses[-1]
    assert (
        min(np.linalg.norm(b.pos - a.pos) for a, b in zip(kept[:-1], kept[1:], strict=True))
        >= 0.02 - 1e-9
    )
    path = planner.follow(poses, R_HOME)
    assert len(path) == len(kept)
    reached = np.array([planner.forward(q).pos for q in path])
    assert np.max(np.linalg.norm(reached - [p.pos for p in kept], axis=1)) < 1e-3


def test_only_the_right_arm_moves() -> None:
    planner, qpos = _setup()
    model = planner.model
    start = planner.forward(R_HOME)
    goal = Pose(start.pos + np.array([0.0, 0.1, 0.0]), start.quat)
    path = planner.straight_line(start, goal, qpos)  # a full qpos as q_init
    right = _qadr(model, RIGHT)
    others = np.setdiff1d(np.arange(model.nq), right)
    assert np.any(np.abs(path[-1] - R_HOME) > 1e-3)
    np.testing.assert_array_equal(planner.configuration.q[others], qpos[others])
    np.testing.assert_array_equal(planner.full(path[-1])[others], qpos[others])
    # The solution is the same pose in a fresh forward pass of the full model.
    data = mujoco.MjData(model)
    data.qpos[:] = planner.full(path[-1])
    mujoco.mj_kinematics(model, data)
    assert np.linalg.norm(data.site(SITE).xpos - goal.pos) < 1e-3


def test_follow_passes_a_via_point_just_out_of_reach_but_not_a_goal() -> None:
    """A copied trajectory's intermediate waypoints may be missed by up to ``via_pos``; its
    last waypoint is held to the IK tolerance."""
    planner, _ = _setup()
    start = planner.forward(R_HOME)
    out = np.array([1.0, 0.0, 0.0])

    def residual(d: float) -> float:
        _, pos_err, _ = planner._solve(Pose(start.pos + d * out, start.quat), R_HOME, 200)
        return pos_err

    lo, hi = 0.0, 1.0  # bisect for the edge of the reach along +x, hand pointing down
    assert residual(hi) > 0.05
    for _ in range(30):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if residual(mid) < 2e-4 else (lo, mid)
    beyond = Pose(start.pos + (hi + 0.004) * out, start.quat)
    assert 0.001 < residual(hi + 0.004) < 0.01
    back = Pose(start.pos + 0.5 * hi * out, start.quat)
    poses = [start, Pose(start.pos + 0.75 * hi * out, start.quat), beyond, back]
    with pytest.raises(PlanningError, match="residual"):
        planner.follow(poses, R_HOME)
    path = planner.follow(poses, R_HOME, via_pos=0.01)
    assert np.linalg.norm(planner.forward(path[-1]).pos - back.pos) < 1e-3
    nearest = min(np.linalg.norm(planner.forward(q).pos - beyond.pos) for q in path)
    assert 0.001 < nearest < 0.01  # the via point was passed, as near as the arm gets
    with pytest.raises(PlanningError, match="residual"):
        planner.follow(poses[:3], R_HOME, via_pos=0.01)  # the goal itself out of reach
