"""The keyframe suite's success predicates, clause by clause (docs/design.md §9).

A state that fulfils every clause succeeds; each test then breaks exactly one clause and the
predicate must fail naming it. States are set directly in the picking scene: the left hand at
Table 5's receiving pose D3 (palm tray up), the blocks resting side by side on the tray, the
trial log saying the right hand closed on each and lifted it.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lfd_bench.evaluation.success import evaluate_success  # noqa: E402
from lfd_bench.geometry import Pose  # noqa: E402
from lfd_bench.planning.ik import robot_ik  # noqa: E402
from lfd_bench.sim.placement import demo_placement  # noqa: E402
from lfd_bench.sim.scene import GraspRecord, Scene, scene_for  # noqa: E402
from lfd_bench.suites import load  # noqa: E402
from lfd_bench.suites.keyframe.predicates import tracked_trajectory  # noqa: E402
from lfd_bench.suites.keyframe.robot import paper_pose  # noqa: E402

PICKING = "keyframe/pick-items-v1"
D3 = ((134.695, -410.274, -360.329), (0.008, -45.414, 89.762))
BLOCKS = ("cube", "cylinder")


def placed_scene() -> Scene:
    load("keyframe")
    scene = scene_for(PICKING)
    scene.reset(demo_placement(scene.task), np.random.default_rng(0))
    robot = scene.robot
    q = scene.arm_q()
    sl = robot.arm_slice("left")
    q[sl] = robot_ik(robot.name, "left").solve(paper_pose("left", *D3), q[sl])
    scene.set_arm(q)
    mujoco.mj_forward(scene.model, scene.data)
    site = scene.model.site(f"{robot.prefix}/tray_centre").id
    rot = scene.data.site_xmat[site].reshape(3, 3)
    for i, name in enumerate(BLOCKS):
        local = np.array([0.0, (i - 0.5) * 0.06, 0.0205])
        scene.set_object_pose(name, Pose(scene.data.site_xpos[site] + rot @ local,
                                         scene.object_pose(name).quat))  # fmt: skip
        scene.peak_height[name] = scene.start_poses[name].pos[2] + 0.3
        scene.tilt_samples[name] = [1.0, 2.0]
        scene.grasps.append(GraspRecord(1, 1.0, scene.tcp_pose(1), (name,)))
    mujoco.mj_forward(scene.model, scene.data)
    return scene


def test_blocks_on_the_tray_succeed() -> None:
    ok, why, metrics = evaluate_success(placed_scene())
    assert ok, why
    assert metrics["grasps"] == 2 and metrics["placements"] == 2


def _no_grasp(s: Scene) -> None:
    s.grasps[:] = [g for g in s.grasps if "cube" not in g.objects]


def _left_hand_grasp(s: Scene) -> None:
    s.grasps[:] = [GraspRecord(0, g.t, g.tcp, g.objects) for g in s.grasps]


def _not_lifted(s: Scene) -> None:
    s.peak_height["cube"] = s.start_poses["cube"].pos[2] + 0.01


def _off_the_desk(s: Scene) -> None:
    s.set_object_pose("cube", Pose(np.array([0.0, -0.5, -1.23]), s.object_pose("cube").quat))


def _back_on_the_desk(s: Scene) -> None:
    s.set_object_pose("cube", s.start_poses["cube"])


def _tilted(s: Scene) -> None:
    s.tilt_samples["cube"].append(45.0)


def _beside_the_tray(s: Scene) -> None:
    p = s.object_pose("cube")
    s.set_object_pose("cube", Pose(p.pos + np.array([0.12, 0.0, 0.0]), p.quat))


def _moving(s: Scene) -> None:
    h = s.objects["cube"]
    s.data.qvel[h.dof : h.dof + 3] = [0.0, 0.0, -0.5]


@pytest.mark.parametrize(
    "breaks, reason",
    [
        (_no_grasp, "cube never grasped by the right hand"),
        (_left_hand_grasp, "cube never grasped by the right hand"),
        (_not_lifted, "cube never picked up"),
        (_off_the_desk, "cube fell off the desk"),
        (_back_on_the_desk, "cube dropped onto the desk"),
        (_tilted, "cube tilted 45 deg"),
        (_beside_the_tray, "cube not on the left tray"),
        (_moving, "cube not at rest on the tray"),
    ],
)
def test_each_picking_clause_fails_alone(breaks, reason) -> None:
    scene = placed_scene()
    breaks(scene)
    ok, why, metrics = evaluate_success(scene)
    assert not ok and why == reason, why
    assert metrics["placements"] <= 1


def _tracking_scene(offset_m: float, with_reference: bool = True) -> Scene:
    scene = scene_for(PICKING)
    scene.reset(demo_placement(scene.task), np.random.default_rng(0))
    t = np.linspace(0.0, 2.0, 51)
    poses = np.array([np.concatenate([scene.tcp_pose(0).pos, scene.tcp_pose(0).quat])] * 51)
    scene.tcp_reference = {0: (t, poses.copy())} if with_reference else {}
    for ti in t:
        scene.sample_times.append(float(ti))
        row = poses[0].copy()
        row[0] += offset_m
        scene.tcp_samples.append(np.array([row, row]))
    return scene


def test_circle_tracking_within_threshold_succeeds() -> None:
    ok, why, metrics = tracked_trajectory(_tracking_scene(0.0015), "left", 5.0)
    assert ok, why
    # eq. 11: |dx| = 1.5 mm on one axis of three -> 0.5 mm
    assert metrics["position_error_mm"] == pytest.approx(0.5, abs=1e-6)
    assert metrics["pose_error_deg"] == pytest.approx(0.0, abs=1e-6)


def test_circle_tracking_error_over_threshold_fails() -> None:
    ok, why, _ = tracked_trajectory(_tracking_scene(0.03), "left", 5.0)
    assert not ok and why.startswith("position error 10.0 mm"), why


def test_circle_without_a_plan_fails() -> None:
    ok, why, _ = tracked_trajectory(_tracking_scene(0.0, with_reference=False), "left", 5.0)
    assert not ok and why == "no planned trajectory to compare with"


def _joint_space_scene(offset_m: float, moves: int = 2) -> Scene:
    """The tracking scene with its reference filed as ``moves`` joint-space moves per arm."""
    from lfd_bench.suites.keyframe.learner.jointspace import JOINT_SPACE_KEY

    scene = _tracking_scene(offset_m)
    t, poses = scene.tcp_reference.pop(0)
    half = len(t) // 2
    spans = [(t[:half], poses[:half]), (t[half:], poses[half:])][:moves]
    for k, (tk, pk) in enumerate(spans):
        for arm in (0, 1):
            scene.tcp_reference[JOINT_SPACE_KEY + 2 * k + arm] = (tk, pk)
    return scene


def test_joint_space_tracking_averages_both_arms_and_moves() -> None:
    from lfd_bench.suites.keyframe.predicates import tracked_joint_space

    ok, why, metrics = tracked_joint_space(_joint_space_scene(0.0015), 2.0)
    assert ok, why
    assert metrics["position_error_mm"] == pytest.approx(0.5, abs=1e-6)
    assert metrics["joint_space_moves"] == 2.0


def test_joint_space_tracking_fails_over_threshold_or_without_moves() -> None:
    from lfd_bench.suites.keyframe.predicates import tracked_joint_space

    ok, why, _ = tracked_joint_space(_joint_space_scene(0.009), 2.0)
    assert not ok and why.startswith("position error 3.00 mm"), why
    ok, why, _ = tracked_joint_space(_joint_space_scene(0.0, moves=0), 2.0)
    assert not ok and why == "no joint-space move to compare with"
