"""Keyframe suite robot: the humanoid dual-arm model, its desk scene, and the paper's poses.

Cui et al. (2024), "Research on LFD System of Humanoid Dual-Arm Robot". The scene is
``keyframe_table`` + ``dual_arm_humanoid`` with a ``kf_gripper`` on each wrist, composed through
:func:`lfd_bench.sim.scene.attach_robot` from the registered spec, plus the cube and cylinder of
Table 6 and one scene-level ``home`` keyframe built after composition.

Checks: the base frame is the world; actuators map to joints; home is collision-free and held
still under gravity; random control stays clean and inside the joint limits; every tabulated pose
of Tables 2, 5, 6 and 7 is reachable by IK with its orientation; the right gripper holds the cube
through a shake (an open one lifts nothing); the left palm tray carries the cube; the head
RGB-D camera sees the table and both blocks.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from functools import cache  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from dm_control import mjcf  # noqa: E402
from model_checks import (  # noqa: E402
    ServoRunner,
    assert_random_control_is_clean,
    data_at_home,
    warnings_raised,
)

from lfd_bench.geometry import Pose, rotation_angle  # noqa: E402
from lfd_bench.planning.ik import SiteIK, robot_ik  # noqa: E402
from lfd_bench.sim.bodies import subtree_mask  # noqa: E402
from lfd_bench.sim.scene import asset_path, attach_robot  # noqa: E402
from lfd_bench.suites.keyframe.paper_tables import (  # noqa: E402
    TABLE_2,
    TABLE_6,
    points_of,
    table5,
)
from lfd_bench.suites.keyframe.robot import (  # noqa: E402
    DUAL_ARM_HUMANOID,
    TABLE_TOP_Z,
    paper_pose,
)

ROBOT = DUAL_ARM_HUMANOID
ARMS = ("left", "right")

# The paper's tabulated poses: position (mm, base frame), ZYX Euler angles (deg).
CIRCLE = points_of((TABLE_2,))  # Table 2, left arm: start A, mid B, end C.
PICKING_LEFT = points_of(table5("left"))  # Table 5, left arm: A, D, E, H, I.
PICKING_RIGHT = points_of(table5("right"))  # Table 5, right arm: B, C, F, G, J.
# Table 6: the blocks; Table 7 moves the gripper-closing points B3 and F3 onto them (the
# orientation is B3's and F3's).
CUBE_MM = TABLE_6["cube"]
CYLINDER_MM = TABLE_6["cylinder"]
PICKING_RIGHT["cube"] = (CUBE_MM, PICKING_RIGHT["B3"][1])
PICKING_RIGHT["cylinder"] = (CYLINDER_MM, PICKING_RIGHT["F3"][1])

PAPER_POINTS = [("left", n, *v) for n, v in {**CIRCLE, **PICKING_LEFT}.items()] + [
    ("right", n, *v) for n, v in PICKING_RIGHT.items()
]
MAX_POS_ERR = 1e-3  # m
MAX_ROT_ERR = np.radians(0.5)

# Home: the paper's start (and end, I3/J3) poses of the picking task, A1 and B1 (IK solutions,
# rounded): the left palm up in front, the right gripper 0.2 m above and beside the cube.
HOME = {"left": "A1", "right": "B1"}
HOME_SEED = {
    "left": (-0.09, 0.15, 1.43, -0.08, 0.23, -1.64),
    "right": (0.27, 0.51, 1.61, 2.01, 1.37, -0.67),
}

BLOCK_HALF = 0.02
SHAKE_AMPLITUDE_M = 0.04
SHAKE_HZ = 2.0
SHAKE_S = 1.0
LIFT_M = 0.12
PRE_GRASP_M = 0.08
MAX_SLIP_M = 0.005


# --------------------------------------------------------------------------------------------
# Composition (the scene code's own attach_robot, the spec as registered)
# --------------------------------------------------------------------------------------------


def _yaw_quat(yaw: float) -> np.ndarray:
    return np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])


def grasp_yaw() -> float:
    """Block yaw that puts two faces square to the right jaws at the cube pose (B3's)."""
    jaws = paper_pose("right", CUBE_MM, PICKING_RIGHT["B3"][1]).rotation[:, 0]
    return float(np.arctan2(jaws[1], jaws[0]))


def compose() -> mjcf.RootElement:
    arena = mjcf.from_path(str(asset_path("scenes", "keyframe_table")))
    attach_robot(arena, ROBOT)
    for stem, name, pos in (("kf_cube", "cube", CUBE_MM), ("kf_cylinder", "cylinder",
                                                           CYLINDER_MM)):  # fmt: skip
        obj = mjcf.from_path(str(asset_path("objects", stem)))
        obj.model = name
        frame = arena.worldbody.attach(obj)
        frame.pos = (pos[0] / 1000, pos[1] / 1000, TABLE_TOP_Z + BLOCK_HALF)
        frame.quat = _yaw_quat(grasp_yaw())
        frame.add("freejoint")
    return arena


def _compile(root: mjcf.RootElement) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), assets=root.get_assets())


def ik(arm: str) -> SiteIK:
    return robot_ik(ROBOT.name, arm)


def solve_paper(arm: str, position_mm, euler_deg, seed) -> tuple[np.ndarray, float, float]:
    """IK of a tabulated pose from ``seed``; (joints, position error m, orientation error rad)."""
    target = paper_pose(arm, position_mm, euler_deg)
    solver = ik(arm)
    q, _, _ = solver._solve(target, np.asarray(seed, dtype=float), 300)
    reached = solver.forward(q)
    return (
        q,
        float(np.linalg.norm(reached.pos - target.pos)),
        rotation_angle(reached.quat, target.quat),
    )


@cache
def home_q() -> dict[str, np.ndarray]:
    out = {}
    for arm in ARMS:
        pos, euler = PICKING_LEFT[HOME[arm]] if arm == "left" else PICKING_RIGHT[HOME[arm]]
        q, pos_err, _ = solve_paper(arm, pos, euler, HOME_SEED[arm])
        assert pos_err < 1e-4
        out[arm] = q
    return out


@cache
def scene_model() -> mujoco.MjModel:
    root = compose()
    model = _compile(root)
    qpos, ctrl = model.qpos0.copy(), np.zeros(model.nu)
    for arm in ARMS:
        for joint, q in zip(ROBOT.arm(arm).joints, home_q()[arm], strict=True):
            name = f"{ROBOT.prefix}/{joint}"
            qpos[model.jnt_qposadr[model.joint(name).id]] = q
            ctrl[model.actuator(name).id] = q
    root.keyframe.add("key", name="home", qpos=qpos, ctrl=ctrl)
    return _compile(root)


home_data = data_at_home


def robot_geoms(m: mujoco.MjModel) -> np.ndarray:
    root = m.body(f"{ROBOT.prefix}/base_link").id
    return subtree_mask(m, root)[m.geom_bodyid]


def robot_contacts(m: mujoco.MjModel, d: mujoco.MjData) -> list[tuple[str, str]]:
    """Contacts with a robot geom on either side (the robot's own or against the table)."""
    mask = robot_geoms(m)
    out = []
    for c in d.contact[: d.ncon]:
        if mask[c.geom1] or mask[c.geom2]:
            out.append((m.geom(c.geom1).name or str(c.geom1), m.geom(c.geom2).name or str(c.geom2)))
    return out


def block_pos(m: mujoco.MjModel, d: mujoco.MjData, name: str) -> np.ndarray:
    return d.xpos[m.body(f"{name}/body").id].copy()


# --------------------------------------------------------------------------------------------
# Model
# --------------------------------------------------------------------------------------------


def test_base_frame_is_the_world_frame() -> None:
    """``keyframe_base`` (the shoulder midpoint, the paper's base frame) is the world frame."""
    m = scene_model()
    d = home_data(m)
    site = m.site(f"{ROBOT.prefix}/keyframe_base").id
    np.testing.assert_allclose(d.site_xpos[site], 0.0, atol=1e-9)
    np.testing.assert_allclose(d.site_xmat[site].reshape(3, 3), np.eye(3), atol=1e-9)
    # Left is +x, forward -y: the left shoulder is at +x.
    left = d.xpos[m.body(f"{ROBOT.prefix}/l_shoulder_link").id]
    np.testing.assert_allclose(left, [0.2, 0.0, 0.0], atol=1e-9)


def test_scene_composition_and_actuators() -> None:
    m = scene_model()
    assert m.opt.timestep == pytest.approx(0.002)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.nu == 12 + 2, "2 x 6 arm servos, 2 grippers"
    for joint, act in zip(ROBOT.joint_names, ROBOT.actuator_names, strict=True):
        a, j = m.actuator(act), m.joint(joint)
        assert m.actuator_trntype[a.id] == mujoco.mjtTrn.mjTRN_JOINT
        assert m.actuator_trnid[a.id, 0] == j.id, act
        np.testing.assert_allclose(m.actuator_ctrlrange[a.id], m.jnt_range[j.id])
        assert m.jnt_limited[j.id] and m.dof_armature[m.jnt_dofadr[j.id]] > 0, joint
        assert m.actuator_forcelimited[a.id], act
    for arm in ARMS:
        assert m.actuator(f"{ROBOT.gripper_prefix(arm)}fingers").id >= 0
        assert m.site(ROBOT.tcp_site(arm)).id >= 0
    assert m.camera(f"{ROBOT.prefix}/head_rgbd").id >= 0


def test_home_has_no_contacts_and_holds_still() -> None:
    """At home nothing of the robot touches anything; 0.5 s under gravity moves no hand 1 mm."""
    m = scene_model()
    d = home_data(m)
    assert robot_contacts(m, d) == []
    tcp = {a: d.site_xpos[m.site(ROBOT.tcp_site(a)).id].copy() for a in ARMS}
    blocks = {b: block_pos(m, d, b) for b in ("cube", "cylinder")}
    mujoco.mj_step(m, d, nstep=int(0.5 / m.opt.timestep))
    assert warnings_raised(d) == {}
    for arm in ARMS:
        drift = np.linalg.norm(d.site_xpos[m.site(ROBOT.tcp_site(arm)).id] - tcp[arm])
        assert drift < 1e-3, f"{arm} hand drifted {drift * 1e3:.2f} mm at home"
    for name, pos in blocks.items():
        np.testing.assert_allclose(block_pos(m, d, name), pos, atol=1e-3, err_msg=name)


def test_spec_home_is_the_paper_start_pose() -> None:
    """The registered home (rounded) puts the hands at Table 5's A1 and B1 within 2 mm, 0.5 deg."""
    for arm in ARMS:
        pos, euler = PICKING_LEFT[HOME[arm]] if arm == "left" else PICKING_RIGHT[HOME[arm]]
        target = paper_pose(arm, pos, euler)
        reached = ik(arm).forward(ROBOT.home_array[ROBOT.arm_slice(arm)])
        assert np.linalg.norm(reached.pos - target.pos) < 2e-3, arm
        assert rotation_angle(reached.quat, target.quat) < MAX_ROT_ERR, arm


def test_random_control_is_clean_and_within_joint_limits() -> None:
    m = scene_model()
    d = home_data(m)
    assert_random_control_is_clean(m, d)
    joints = [m.joint(n).id for n in ROBOT.joint_names]
    q = d.qpos[m.jnt_qposadr[joints]]
    lo, hi = m.jnt_range[joints].T
    assert np.all(q > lo - 0.02) and np.all(q < hi + 0.02)


# --------------------------------------------------------------------------------------------
# The paper's points
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("arm", "name", "position_mm", "euler_deg"), PAPER_POINTS,
                         ids=[f"{a}-{n}" for a, n, *_ in PAPER_POINTS])  # fmt: skip
def test_paper_pose_is_reachable(arm: str, name: str, position_mm, euler_deg) -> None:
    """IK from home reaches the tabulated pose within 1 mm and 0.5 deg, inside the joint limits
    (one branch serves the whole task), and the arm there touches no other part of the robot."""
    q, pos_err, rot_err = solve_paper(arm, position_mm, euler_deg, home_q()[arm])
    assert pos_err < MAX_POS_ERR, f"{arm} {name}: {pos_err * 1e3:.3f} mm"
    assert rot_err < MAX_ROT_ERR, f"{arm} {name}: {np.degrees(rot_err):.3f} deg"
    solver = ik(arm)
    lo, hi = solver.model.jnt_range[[solver.model.joint(n).id for n in solver.joint_names]].T
    assert np.all(q >= lo - 1e-6) and np.all(q <= hi + 1e-6), f"{arm} {name} outside limits"
    m = scene_model()
    d = home_data(m)
    for joint, value in zip(ROBOT.arm(arm).joints, q, strict=True):
        d.qpos[m.jnt_qposadr[m.joint(f"{ROBOT.prefix}/{joint}").id]] = value
    mujoco.mj_forward(m, d)
    mask = robot_geoms(m)
    self_contacts = [
        (m.geom(c.geom1).name, m.geom(c.geom2).name)
        for c in d.contact[: d.ncon]
        if mask[c.geom1] and mask[c.geom2]
    ]
    assert self_contacts == [], f"{arm} {name}: {self_contacts}"


# --------------------------------------------------------------------------------------------
# Hands: the right gripper's grasp under a shake, the left palm tray
# --------------------------------------------------------------------------------------------


def servo_runner(arm: str) -> ServoRunner:
    """One arm of the humanoid at home and its gripper, ready to play paths."""
    m = scene_model()
    names = [f"{ROBOT.prefix}/{j}" for j in ROBOT.arm(arm).joints]
    gripper = m.actuator(f"{ROBOT.gripper_prefix(arm)}fingers").id
    return ServoRunner(m, home_data(m), names, [gripper])


def _line(a: Pose, b: Pose, n: int) -> list[Pose]:
    return [Pose(a.pos + s * (b.pos - a.pos), a.quat) for s in np.linspace(0.0, 1.0, n)]


@cache
def grasp_plan() -> dict[str, np.ndarray]:
    """Right arm: pre-grasp 8 cm back along the approach, a straight approach onto the cube
    (Table 7's B3 moved onto Table 6's cube), a 12 cm lift, then a 2 Hz shake of +-4 cm up and
    down, then sideways (IK at 100 Hz)."""
    m = scene_model()
    d = home_data(m)
    solver = ik("right")
    grasp = paper_pose("right", CUBE_MM, PICKING_RIGHT["B3"][1])
    grasp = Pose(block_pos(m, d, "cube"), grasp.quat)
    pre = Pose(grasp.pos - PRE_GRASP_M * grasp.rotation[:, 2], grasp.quat)
    lift = Pose(grasp.pos + [0.0, 0.0, LIFT_M], grasp.quat)
    plan = {"pre": solver.solve(pre, home_q()["right"])}
    plan["approach"] = solver.solve_path(_line(pre, grasp, 20), plan["pre"])
    plan["lift"] = solver.solve_path(_line(grasp, lift, 30), plan["approach"][-1])
    t = np.arange(0, int(2 * SHAKE_S * 100) + 1) / 100.0
    wave = SHAKE_AMPLITUDE_M * np.sin(2 * np.pi * SHAKE_HZ * t)
    up_down = t < SHAKE_S
    offsets = np.stack([np.where(up_down, 0.0, wave), 0 * t, np.where(up_down, wave, 0.0)], 1)
    plan["shake_t"] = t
    plan["shake_q"] = solver.solve_path([Pose(lift.pos + o, lift.quat) for o in offsets],
                                        plan["lift"][-1])  # fmt: skip
    return plan


def grasp_lift_shake(close: float, shake: bool) -> dict[str, float]:
    plan = grasp_plan()
    run = servo_runner("right")
    m, d = run.m, run.d
    tcp = m.site(ROBOT.tcp_site("right")).id
    run.teleport(plan["pre"])
    run.move(plan["pre"], plan["pre"], 0.2, grip=0.0)
    run.play(np.linspace(0, 0.8, len(plan["approach"])), plan["approach"], grip=0.0)
    run.move(plan["approach"][-1], plan["approach"][-1], 0.6, grip=close)

    def in_hand() -> np.ndarray:
        rot = d.site_xmat[tcp].reshape(3, 3)
        return rot.T @ (block_pos(m, d, "cube") - d.site_xpos[tcp])

    held = in_hand()
    start_z = block_pos(m, d, "cube")[2]
    out = {"slip": 0.0, "span_x": 0.0, "span_z": 0.0}
    lo, hi = d.site_xpos[tcp].copy(), d.site_xpos[tcp].copy()

    def record() -> None:
        out["slip"] = max(out["slip"], float(np.linalg.norm(in_hand() - held)))
        lo[:] = np.minimum(lo, d.site_xpos[tcp])
        hi[:] = np.maximum(hi, d.site_xpos[tcp])

    run.on_step = record
    run.play(np.linspace(0, 1.0, len(plan["lift"])), plan["lift"], grip=close, hold=0.2)
    out["lifted"] = float(block_pos(m, d, "cube")[2] - start_z)
    if shake:
        lo[:] = hi[:] = d.site_xpos[tcp]
        run.play(plan["shake_t"], plan["shake_q"], grip=close, hold=0.2)
        out["span_x"], out["span_z"] = float(hi[0] - lo[0]), float(hi[2] - lo[2])
    assert warnings_raised(d) == {}
    return out


def test_right_gripper_holds_the_cube_through_a_shake() -> None:
    run = grasp_lift_shake(close=1.0, shake=True)
    assert run["lifted"] > LIFT_M - 0.01, "the cube was not lifted"
    # The shake happened: the hand swept most of +-4 cm up/down and sideways.
    assert run["span_z"] > 1.5 * SHAKE_AMPLITUDE_M and run["span_x"] > 1.5 * SHAKE_AMPLITUDE_M
    assert run["slip"] < MAX_SLIP_M, f"the cube moved {run['slip'] * 1e3:.1f} mm in the hand"


def test_open_gripper_lifts_nothing() -> None:
    """Negative control: with the jaws open the same motion leaves the cube on the table."""
    run = grasp_lift_shake(close=0.0, shake=False)
    assert abs(run["lifted"]) < 3e-3


def test_left_palm_carries_the_cube() -> None:
    """Palm up at D3 (the container's receiving pose, Table 5), a cube on the tray stays on it
    while the arm moves slowly to A1 and back (2 s each way)."""
    run = servo_runner("left")
    m, d = run.m, run.d
    q_d3, pos_err, _ = solve_paper("left", *PICKING_LEFT["D3"], home_q()["left"])
    assert pos_err < 1e-4
    q_a1 = home_q()["left"]
    run.teleport(q_d3)
    tray = m.site(f"{ROBOT.prefix}/tray_centre").id
    normal = d.site_xmat[tray].reshape(3, 3)[:, 2]
    assert normal[2] > np.cos(np.radians(2.0)), f"the tray faces {normal}, not up"
    cube = m.body("cube/body").id
    qadr = m.jnt_qposadr[m.body_jntadr[m.body_parentid[cube]]]
    d.qpos[qadr : qadr + 3] = d.site_xpos[tray] + (BLOCK_HALF + 1e-3) * normal
    d.qpos[qadr + 3 : qadr + 7] = [1.0, 0.0, 0.0, 0.0]
    mujoco.mj_forward(m, d)
    run.move(q_d3, q_d3, 0.3, grip=0.0)

    def on_tray() -> np.ndarray:
        rot = d.site_xmat[tray].reshape(3, 3)
        return rot.T @ (d.xpos[cube] - d.site_xpos[tray])

    rest = on_tray()
    worst = [0.0]

    def record() -> None:
        worst[0] = max(worst[0], float(np.linalg.norm(on_tray() - rest)))

    run.on_step = record
    run.move(q_d3, q_a1, 2.0, grip=0.0)
    run.move(q_a1, q_d3, 2.0, grip=0.0, hold=0.2)
    assert warnings_raised(d) == {}
    assert abs(rest[2] - BLOCK_HALF) < 2e-3, f"the cube does not rest on the tray: {rest}"
    assert worst[0] < 0.01, f"the cube slid {worst[0] * 1e3:.1f} mm on the tray"


# --------------------------------------------------------------------------------------------
# Head RGB-D camera
# --------------------------------------------------------------------------------------------


def test_head_camera_sees_the_table_and_both_blocks() -> None:
    m = scene_model()
    d = home_data(m)
    cam = m.camera(f"{ROBOT.prefix}/head_rgbd").id
    width, height = m.cam_resolution[cam]
    with mujoco.Renderer(m, height=int(height), width=int(width)) as renderer:
        renderer.enable_depth_rendering()
        renderer.update_scene(d, camera=cam)
        depth = renderer.render()
        renderer.disable_depth_rendering()
        renderer.enable_segmentation_rendering()
        renderer.update_scene(d, camera=cam)
        seg = renderer.render()
    geom_ids = np.where(seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM), seg[..., 0], -1)
    table = (geom_ids == m.geom("table_top").id).mean()
    assert table > 0.4, f"the table fills only {table:.0%} of the image"
    for name in ("cube", "cylinder"):
        # The block and its printed label (its top face, lfd_bench/perception/features.py).
        pixels = np.isin(geom_ids, [m.geom(f"{name}/shell").id, m.geom(f"{name}/label").id])
        assert pixels.sum() > 200, f"the {name} shows on {pixels.sum()} pixels"
        # Depth there is the block's distance along the optical axis (MuJoCo depth is z-depth).
        axis = -d.cam_xmat[cam].reshape(3, 3)[:, 2]
        along = float(axis @ (block_pos(m, d, name) - d.cam_xpos[cam]))
        assert abs(float(np.median(depth[pixels])) - along) < 0.03, name
