"""Model tests in the MuJoCo Menagerie style (``test/model_test.py``), for every task's scene.

Every compiled scene must step 1 s under random control with no MuJoCo warning and a finite state,
carry the scene options of docs/design.md §6, and reset to a calm start state (robot at home,
TCP down, objects resting on the table). The UR5 model is checked against the UR5's DH kinematics.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from model_checks import assert_random_control_is_clean, warnings_raised  # noqa: E402

from lfd_bench._resources import data_dir  # noqa: E402
from lfd_bench.geometry import Pose, yaw_quat  # noqa: E402
from lfd_bench.planning.ik import robot_ik  # noqa: E402
from lfd_bench.sim.placement import BASE_KEY, sample_placement  # noqa: E402
from lfd_bench.sim.scene import scene_for  # noqa: E402
from lfd_bench.tasks import registry  # noqa: E402

TASK_IDS = registry().ids()

REST_S = 0.5
# The arm links are gravity-compensated but the 0.9 kg gripper is not: the servos hold home with a
# steady-state sag of ~2 mrad (elbow), ~1.5 mm at the TCP.
HOME_JOINT_TOL = 5e-3  # rad
HOME_TCP_TOL = 3e-3  # m
TCP_DOWN_TOL_DEG = 1.0
TOOL_DOWN_AT_HOME = {"ur5_2f85", "pr2"}
"""Robots whose home holds every tool straight down over the table (the humanoid's home is the
paper's A1/B1 pose instead, checked in tests/test_keyframe_robot.py)."""
UR5_TASK = "kinesthetic/pick-place-block-v1"
REST_HEIGHT_TOL = 1e-3  # m: the contact's penetration is ~0.1 mm
REST_XY_TOL = 1e-3  # m
REST_SPEED = 5e-3  # m/s
REST_SPIN = 0.05  # rad/s

# UR5 (CB3) DH parameters (Universal Robots); alpha in rad.
UR5_D = (0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823)
UR5_A = (0.0, -0.425, -0.39225, 0.0, 0.0, 0.0)
UR5_ALPHA = (np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0)
# The URDF base_link is the DH base frame turned 180 degrees about z (ur_description's "base").
URDF_FROM_DH = np.diag([-1.0, -1.0, 1.0])
FK_TOL = 1e-6
TCP_FROM_FLANGE = 0.145  # m along the tool axis: the 2F-85's pinch point


def _reset(task_id: str, seed: int):
    scene = scene_for(task_id)
    rng = np.random.default_rng(seed)
    placement = sample_placement(scene.task, rng)
    scene.reset(placement, rng)
    return scene, placement


@pytest.mark.parametrize("task_id", TASK_IDS)
def test_scene_steps_under_random_control(task_id: str) -> None:
    """1 s of uniformly random set-points within every actuator's ctrlrange, redrawn each step."""
    scene, _ = _reset(task_id, seed=0)
    m, d = scene.model, scene.data
    assert_random_control_is_clean(m, d)


@pytest.mark.parametrize("task_id", TASK_IDS)
def test_scene_options(task_id: str) -> None:
    opt = scene_for(task_id).model.opt
    assert opt.timestep == pytest.approx(0.002)
    assert opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert opt.impratio == pytest.approx(10.0)


@pytest.mark.parametrize("task_id", TASK_IDS)
@pytest.mark.parametrize("seed", [0, 1])
def test_reset_is_a_calm_start_state(task_id: str, seed: int) -> None:
    scene, placement = _reset(task_id, seed)
    m, d = scene.model, scene.data
    robot = scene.robot

    home = robot.home_array.copy()
    if BASE_KEY in placement:  # a mobile base starts where the task's [base_start] put it
        start = placement[BASE_KEY]
        heading = start.rotation[:, 0]
        home[:3] = (start.pos[0], start.pos[1], np.arctan2(heading[1], heading[0]))
    np.testing.assert_allclose(scene.arm_q(), home, atol=HOME_JOINT_TOL)
    if len(robot.arms) == 1:
        home_tcp = robot_ik(robot.name).forward(home).pos
        np.testing.assert_allclose(scene.tcp_pose().pos, home_tcp, atol=HOME_TCP_TOL)
    for arm in range(len(robot.arms)):
        tcp_z = scene.tcp_pose(arm).rotation[:, 2]
        tilt = np.degrees(np.arccos(np.clip(-tcp_z[2], -1.0, 1.0)))
        if robot.name in TOOL_DOWN_AT_HOME:
            assert tilt < TCP_DOWN_TOL_DEG, f"TCP axis {tcp_z} is {tilt:.2f} deg off straight down"
        opening = scene.gripper_opening(arm)
        assert opening == pytest.approx(scene.stroke, abs=1e-3), "gripper should start open"
    if hasattr(scene.human, "weld"):
        assert not d.eq_active[scene.human.weld], "the teacher's hand weld is on outside a demo"
    elif getattr(scene.human, "grips", None) is not None:  # a filmed person's grip welds
        grips = list(scene.human.grips.values())
        assert not d.eq_active[grips].any(), "an observed hand's grip weld is on outside a demo"

    mujoco.mj_step(m, d, nstep=int(round(REST_S / m.opt.timestep)))
    assert warnings_raised(d) == {}
    for obj in scene.task.rigid_objects:
        pose = scene.object_pose(obj.name)
        h = scene.objects[obj.name]
        expected = (
            placement[obj.name]
            if obj.rests_in is None
            else scene.nest_pose(scene.object_pose(obj.rests_in), obj.name)
        )
        assert pose.pos[2] == pytest.approx(expected.pos[2], abs=REST_HEIGHT_TOL), obj.name
        np.testing.assert_allclose(
            pose.pos[:2], expected.pos[:2], atol=REST_XY_TOL, err_msg=obj.name
        )
        up = pose.rotation[:, 2]
        assert up[2] > np.cos(np.radians(1.0)), f"{obj.name} is tilted: z axis {up}"
        assert np.linalg.norm(d.qvel[h.dof : h.dof + 3]) < REST_SPEED, f"{obj.name} moves"
        assert np.linalg.norm(d.qvel[h.dof + 3 : h.dof + 6]) < REST_SPIN, f"{obj.name} spins"


# --------------------------------------------------------------------------------------------
# UR5 kinematics
# --------------------------------------------------------------------------------------------


def ur5_dh_flange(q: np.ndarray) -> np.ndarray:
    """4x4 pose of the UR5 flange in the DH base frame (standard DH convention)."""
    T = np.eye(4)
    for theta, d, a, alpha in zip(q, UR5_D, UR5_A, UR5_ALPHA, strict=True):
        ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
        T = T @ np.array(
            [
                [ct, -st * ca, st * sa, a * ct],
                [st, ct * ca, -ct * sa, a * st],
                [0.0, sa, ca, d],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
    return T


def _random_configurations(n: int = 50) -> np.ndarray:
    q = np.random.default_rng(7).uniform(-np.pi, np.pi, size=(n, 6))
    q[0] = 0.0  # the stretched-out zero configuration, where a sign error shows most
    return q


def test_dh_reference_is_the_ur5() -> None:
    """The reference itself: at zero the UR5 lies stretched along -x of its DH base."""
    flange = ur5_dh_flange(np.zeros(6))[:3, 3]
    np.testing.assert_allclose(flange, [-0.425 - 0.39225, -0.10915 - 0.0823, 0.089159 - 0.09465])


def test_ur5_flange_matches_dh_kinematics() -> None:
    """MJCF ``attachment_site`` = Rz(180) DH flange: position to 1e-6 m, fixed tool rotation."""
    model = mujoco.MjModel.from_xml_path(str(data_dir("assets") / "robots" / "ur5.xml"))
    data = mujoco.MjData(model)
    site = model.site("attachment_site").id
    tool_rotation = None
    for q in _random_configurations():
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        dh = ur5_dh_flange(q)
        np.testing.assert_allclose(data.site_xpos[site], URDF_FROM_DH @ dh[:3, 3], atol=FK_TOL)
        # Site frame expressed in the DH flange frame: must be one fixed tool transform.
        rel = (URDF_FROM_DH @ dh[:3, :3]).T @ data.site_xmat[site].reshape(3, 3)
        if tool_rotation is None:
            tool_rotation = rel
        np.testing.assert_allclose(rel, tool_rotation, atol=FK_TOL)


def test_tcp_of_scene_and_ik_model_follow_the_dh_flange() -> None:
    """Scene and IK model put the TCP 0.145 m out along the flange's tool axis, for any q."""
    scene = scene_for(UR5_TASK)
    robot = scene.robot
    ik = robot_ik(robot.name)
    mount = Pose(np.asarray(robot.base_pos, dtype=float), yaw_quat(robot.base_yaw))
    saved = scene.arm_q()
    try:
        for q in _random_configurations():
            dh = ur5_dh_flange(q)
            flange_R = URDF_FROM_DH @ dh[:3, :3]
            flange_p = URDF_FROM_DH @ dh[:3, 3]
            expected = mount.transform_point(flange_p + flange_R @ [0.0, 0.0, TCP_FROM_FLANGE])
            np.testing.assert_allclose(ik.forward(q).pos, expected, atol=FK_TOL)
            scene.set_arm(q)
            mujoco.mj_kinematics(scene.model, scene.data)
            np.testing.assert_allclose(scene.tcp_pose().pos, expected, atol=FK_TOL)
            # Same tool orientation in both models too.
            ik_quat = ik.forward(q).quat
            assert abs(abs(np.dot(ik_quat, scene.tcp_pose().quat)) - 1.0) < 1e-9
    finally:
        scene.set_arm(saved)
        mujoco.mj_forward(scene.model, scene.data)


def test_mount_yaw_points_the_arm_over_the_table() -> None:
    """At shoulder_pan = 0 the URDF-style base makes the stretched arm reach along +x."""
    robot = scene_for(UR5_TASK).robot
    q = np.zeros(6)
    tcp = robot_ik(robot.name).forward(q).pos
    assert tcp[0] > 0.8, f"stretched arm's TCP at {tcp}"
