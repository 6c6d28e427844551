"""Household suite models: ALBERT in the room, its laser, its Barrett hand holding each object.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002), §6. The scene is ``household_room`` +
``albert`` + ``barrett_hand`` as composed for ``household/lay-table-v1`` (the table and the
robot's start drawn per trial).

Checks: the composed robot has its actuators and sensors; home is held still under gravity,
clear of the furniture; every hand posture is reached in free air; the table and the base move
per trial; the laser's 61 ranges are the room's geometry (room.py's boxes, ray-cast in 2-D);
room.py's surface heights are the scene file's; and each object, grasped the way
:data:`OBJECT_GRASPS` says (hand on a mocap weld, the pose from ``object_grasp_pose``), is lifted
10 cm and stays within 1 cm of where it hung in the hand through a +-2 cm, 2 Hz shake for 1 s,
while an open hand lifts nothing.
"""

from __future__ import annotations

import copy
import os

os.environ.setdefault("MUJOCO_GL", "egl")

from functools import cache  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from dm_control import mjcf  # noqa: E402

from lfd_bench.geometry import Pose, yaw_quat  # noqa: E402
from lfd_bench.sim.placement import BASE_KEY, fixture_key, sample_placement  # noqa: E402
from lfd_bench.sim.scene import _load, scene_for  # noqa: E402
from lfd_bench.suites.household import room  # noqa: E402
from lfd_bench.suites.household.learner.force_rules import CLOSE_SPEED_RAD_S  # noqa: E402
from lfd_bench.suites.household.robot import (  # noqa: E402
    ALBERT,
    HAND_ACTUATORS,
    HAND_POSTURES,
    LASER_ANGLES,
    LASER_POS,
    LASER_SITES,
    OBJECT_GRASPS,
    POSTURE_FORCE_LIMITS,
    TOUCH_SENSORS,
    laser_ranges,
    object_grasp_pose,
    rim_approach_pose,
)

TASK = "household/lay-table-v1"
HOLD_S = 1.0
HOME_JOINT_TOL = 2e-3  # rad
HOME_TCP_TOL = 2e-3  # m
POSTURE_TOL = 0.05  # rad
LASER_TOL = 0.01  # m
LIFT = 0.10  # m
SHAKE_AMPLITUDE = 0.02  # m
SHAKE_HZ = 2.0
SHAKE_S = 1.0
HELD_TOL = 0.01  # m: how far the object may move in the hand during the shake
SUPPORT_TOP = 0.75  # m: the rig's table top


def _scene(seed: int = 0):
    scene = scene_for(TASK)
    rng = np.random.default_rng(seed)
    placement = sample_placement(scene.task, rng)
    scene.reset(placement, rng)
    return scene, placement


def test_robot_composes_with_its_sensors() -> None:
    scene, _ = _scene()
    m = scene.model
    for name in ALBERT.actuator_names:
        assert m.actuator(name).id >= 0
    for act in HAND_ACTUATORS:
        assert m.actuator(f"albert/hand/{act}").id >= 0
    # Wrist F/T, four touch pads, 61 laser beams: each readable under its spec name.
    assert scene.sensor("wrist_force").shape == (3,) and scene.sensor("wrist_torque").shape == (3,)
    for name in TOUCH_SENSORS:
        assert scene.sensor(name).shape == (1,)
    assert len(LASER_SITES) == 61 and all(scene.sensor(s).shape == (1,) for s in LASER_SITES)
    for cam in ("stereo_left", "stereo_right"):
        assert m.camera(f"albert/{cam}").id >= 0


def test_home_is_held_still_and_clear_of_the_room() -> None:
    scene, placement = _scene(seed=0)
    m, d = scene.model, scene.data
    q0, tcp0 = scene.arm_q(), scene.tcp_pose().pos
    for _ in range(int(round(HOLD_S / m.opt.timestep))):
        mujoco.mj_step(m, d)
    np.testing.assert_allclose(scene.arm_q(), q0, atol=HOME_JOINT_TOL)
    assert np.linalg.norm(scene.tcp_pose().pos - tcp0) < HOME_TCP_TOL
    scene.sample()
    assert scene.robot_touched == set(), scene.robot_touched
    # The wrist sensor carries the hand's weight (~1.2 kg incl. the F/T disk) and nothing else.
    force = scene.sensor_frame("wrist_force") @ scene.sensor("wrist_force")
    assert 9.0 < np.linalg.norm(force) < 14.0


def test_table_and_base_move_per_trial() -> None:
    scene_a, placement_a = _scene(seed=1)
    table_a, base_a = scene_a.fixture_pose("table").pos.copy(), scene_a.arm_q()[:3].copy()
    scene_b, placement_b = _scene(seed=2)
    table_b, base_b = scene_b.fixture_pose("table").pos.copy(), scene_b.arm_q()[:3].copy()
    assert np.linalg.norm(table_a - table_b) > 0.01
    assert np.linalg.norm(base_a - base_b) > 0.01
    # The fixture offset is the placement's, applied about the scene file's pose.
    expected = room.table_pose(placement_b[fixture_key("table")]).pos
    np.testing.assert_allclose(table_b, expected, atol=1e-9)
    np.testing.assert_allclose(base_b[:2], placement_b[BASE_KEY].pos[:2], atol=1e-3)


@pytest.mark.parametrize("task_id", ["household/lay-table-v1", "household/unpack-groceries-v1"])
def test_every_start_is_clear_of_the_furniture(task_id: str) -> None:
    """20 trial starts: the robot (its platform 5 cm clear of every footprint) touches nothing,
    the moved table keeps its chairs inside the room."""
    scene = scene_for(task_id)
    for seed in range(20):
        rng = np.random.default_rng(seed)
        scene.reset(sample_placement(scene.task, rng), rng)
        scene.sample()
        assert scene.robot_touched == set(), (seed, scene.robot_touched)
        x, y, _ = scene.arm_q()[:3]
        table = scene.fixture_pose("table") if scene.fixture_bodies else room.table_pose()
        near = [b.name for b in room.obstacles(table) if b.contains(np.array([x, y]), 0.35)]
        assert near == [], (seed, near)
        for box in room.table_boxes(table):
            assert np.all(np.abs(box.corners()) < np.asarray(room.ROOM_HALF)), (seed, box.name)


def test_room_data_matches_the_scene_file() -> None:
    scene, _ = _scene()
    m = scene.model

    def top(body: str) -> float:
        b = m.body(body).id
        return max(
            float(m.geom_pos[g][2] + m.geom_size[g][2]) for g in range(m.ngeom)
            if m.geom_bodyid[g] == b
        )  # fmt: skip

    assert scene.table_z == pytest.approx(room.TABLE_TOP, abs=1e-6)
    assert m.geom("counter_top").pos[2] + m.geom("counter_top").size[2] == pytest.approx(
        room.COUNTER_TOP, abs=1e-6
    )
    assert m.geom("shelf").pos[2] + m.geom("shelf").size[2] == pytest.approx(
        room.SHELF_TOP, abs=1e-6
    )
    assert top("cupboard") == pytest.approx(room.CUPBOARD.top, abs=1e-6)


def _ray_box(origin: np.ndarray, direction: np.ndarray, box: room.Box) -> float:
    """Distance along a 2-D ray to a box's footprint (inf if missed), slab method."""
    c, s = np.cos(box.yaw), np.sin(box.yaw)
    rot = np.array([[c, s], [-s, c]])
    o = rot @ (origin - np.asarray(box.center))
    v = rot @ direction
    lo, hi = -np.inf, np.inf
    for k in range(2):
        if abs(v[k]) < 1e-12:
            if abs(o[k]) > box.half[k]:
                return np.inf
            continue
        t1, t2 = (-box.half[k] - o[k]) / v[k], (box.half[k] - o[k]) / v[k]
        lo, hi = max(lo, min(t1, t2)), min(hi, max(t1, t2))
    return lo if hi >= max(lo, 0.0) and lo > 0 else np.inf


@pytest.mark.parametrize("seed", [0, 3])
def test_laser_reads_the_room(seed: int) -> None:
    scene, placement = _scene(seed)
    mujoco.mj_forward(scene.model, scene.data)
    ranges = laser_ranges(scene)
    x, y, yaw = scene.arm_q()[:3]
    c, s = np.cos(yaw), np.sin(yaw)
    lx, ly = LASER_POS[0], LASER_POS[1]
    origin = np.array([x + c * lx - s * ly, y + s * lx + c * ly])
    boxes = room.laser_boxes(room.table_pose(placement[fixture_key("table")]), LASER_POS[2])
    expected = np.array([
        min(_ray_box(origin, np.array([np.cos(yaw + a), np.sin(yaw + a)]), b) for b in boxes)
        for a in LASER_ANGLES
    ])  # fmt: skip
    assert np.isfinite(expected).all() and np.isfinite(ranges).all()
    np.testing.assert_allclose(ranges, expected, atol=LASER_TOL)
    # A beam that meets nothing reads NaN (the scanner's no-return), never a negative range.
    scene.data.sensordata[scene.sensors[LASER_SITES[0]][1]] = -1.0
    assert np.isnan(laser_ranges(scene)[0])


# -- the hand alone: postures and grasps ---------------------------------------------------------


@cache
def _rig(asset: str | None) -> tuple[mujoco.MjModel, dict[str, int]]:
    """The hand on a free body welded to a mocap body (a soft weld, so the hand moves with real
    velocities and friction acts), over a table top at z = 0.75, with one object."""
    root = mjcf.RootElement(model="hand_rig")
    root.compiler.angle = "radian"
    root.option.timestep = 0.002
    root.option.integrator = "implicitfast"
    root.option.cone = "elliptic"
    root.option.impratio = 10
    root.worldbody.add("geom", name="floor", type="plane", size=[2, 2, 0.1])
    root.worldbody.add("geom", name="table", type="box", size=[0.4, 0.4, 0.02],
                       pos=[0, 0, SUPPORT_TOP - 0.02], friction=[0.8, 0.005, 0.0001])  # fmt: skip
    root.worldbody.add("body", name="mocap", mocap=True, pos=[0, 0, 1.2])
    hand = _load("robots", "barrett_hand")
    hand.model = "hand"
    frame = root.worldbody.add("site", name="mount", pos=[0, 0, 1.2]).attach(hand)
    frame.add("freejoint", name="free")
    root.equality.add("weld", body1="mocap", body2="hand/", solref=[0.01, 1],
                      solimp=[0.95, 0.99, 0.001])  # fmt: skip
    if asset is not None:
        obj = _load("objects", asset)
        obj.model = "obj"
        root.worldbody.attach(obj).add("freejoint")
    m = mujoco.MjModel.from_xml_string(root.to_xml_string(), assets=root.get_assets())
    ids = {
        "mocap": int(m.body_mocapid[m.body("mocap").id]),
        "hand": m.body("hand/hand").id,
        "free": int(m.jnt_qposadr[m.joint("hand/free/").id]),
    }
    if asset is not None:
        ids["obj"] = m.body("obj/body").id
        ids["obj_q"] = int(m.jnt_qposadr[m.body_jntadr[m.body_parentid[ids["obj"]]]])
    return m, ids


class Rig:
    def __init__(self, asset: str | None) -> None:
        model, self.ids = _rig(asset)
        self.m = copy.copy(model)  # close() sets force ranges: never on the cached model
        self.d = mujoco.MjData(self.m)
        self.acts = [self.m.actuator(f"hand/{a}").id for a in HAND_ACTUATORS]

    def start(self, hand: Pose, posture: str, obj: Pose | None = None) -> None:
        m, d, ids = self.m, self.d, self.ids
        mujoco.mj_resetData(m, d)
        d.mocap_pos[ids["mocap"]], d.mocap_quat[ids["mocap"]] = hand.pos, hand.quat
        d.qpos[ids["free"] : ids["free"] + 3], d.qpos[ids["free"] + 3 : ids["free"] + 7] = (
            hand.pos, hand.quat)  # fmt: skip
        if obj is not None:
            d.qpos[ids["obj_q"] : ids["obj_q"] + 3] = obj.pos
            d.qpos[ids["obj_q"] + 3 : ids["obj_q"] + 7] = obj.quat
        values = HAND_POSTURES[posture]
        d.ctrl[self.acts] = values
        for act, v in zip(self.acts, values, strict=True):  # start in the pre-shape, at rest
            d.qpos[m.jnt_qposadr[m.actuator_trnid[act, 0]]] = v
        d.qpos[m.jnt_qposadr[m.joint("hand/f2_spread").id]] = values[0]
        mujoco.mj_forward(m, d)

    def close(self, posture: str, limits: bool = True, speed: float = 0.0) -> None:
        """Command a posture with its finger torque limits, as the scene's ``set_hand`` does;
        with ``speed`` (rad/s) the set-points travel there at that rate, as the executor's
        speed-limited close (stepping the physics until they arrive)."""
        m = self.m
        for act, limit in zip(self.acts, POSTURE_FORCE_LIMITS.get(posture, ()), strict=False):
            if limits and np.isfinite(limit):
                m.actuator_forcerange[act] = (-limit, limit)
        goal = np.asarray(HAND_POSTURES[posture], dtype=float)
        if speed > 0:
            step = speed * m.opt.timestep
            while np.any(np.abs(goal - self.d.ctrl[self.acts]) > 1e-9):
                ctrl = self.d.ctrl[self.acts]
                self.d.ctrl[self.acts] = ctrl + np.clip(goal - ctrl, -step, step)
                mujoco.mj_step(m, self.d)
        self.d.ctrl[self.acts] = goal

    def hand_contacts(self) -> set[str]:
        m, d = self.m, self.d
        out = set()
        for c in d.contact[: d.ncon]:
            b1, b2 = m.body(m.geom_bodyid[c.geom1]).name, m.body(m.geom_bodyid[c.geom2]).name
            if b1.startswith("hand/") != b2.startswith("hand/"):
                out.add(b2 if b1.startswith("hand/") else b1)
        return out

    def run(self, seconds: float, offset=None) -> None:  # noqa: ANN001 - t -> (3,) offset
        m, d = self.m, self.d
        start = d.mocap_pos[self.ids["mocap"]].copy()
        for i in range(int(round(seconds / m.opt.timestep))):
            if offset is not None:
                d.mocap_pos[self.ids["mocap"]] = start + offset((i + 1) * m.opt.timestep)
            mujoco.mj_step(m, d)

    def in_hand(self) -> np.ndarray:
        d, ids = self.d, self.ids
        rot = d.xmat[ids["hand"]].reshape(3, 3)
        return rot.T @ (d.xpos[ids["obj"]] - d.xpos[ids["hand"]])


def _smooth(t: float, duration: float) -> float:
    u = min(t / duration, 1.0)
    return u * u * (3.0 - 2.0 * u)


def _grasp_lift_shake(rig: Rig, close: str) -> tuple[float, float]:
    """Close (1 s), lift 10 cm (1 s), shake +-2 cm at 2 Hz for 1 s in x and z (phase-shifted):
    how far the object rose, and the most it moved in the hand during the shake."""
    z0 = float(rig.d.xpos[rig.ids["obj"]][2])
    rig.close(close)
    rig.run(1.0)
    rig.run(1.0, lambda t: np.array([0.0, 0.0, LIFT * _smooth(t, 1.0)]))
    lifted = float(rig.d.xpos[rig.ids["obj"]][2]) - z0
    held = rig.in_hand()
    worst = 0.0
    m, d = rig.m, rig.d
    start = d.mocap_pos[rig.ids["mocap"]].copy()
    w = 2.0 * np.pi * SHAKE_HZ
    for i in range(int(round(SHAKE_S / m.opt.timestep))):
        t = (i + 1) * m.opt.timestep
        d.mocap_pos[rig.ids["mocap"]] = start + SHAKE_AMPLITUDE * np.array(
            [np.sin(w * t), 0.0, np.sin(w * t + 1.0)]
        )
        mujoco.mj_step(m, d)
        worst = max(worst, float(np.linalg.norm(rig.in_hand() - held)))
    return lifted, worst


@pytest.mark.parametrize("posture", sorted(HAND_POSTURES))
def test_each_posture_is_reached_in_free_air(posture: str) -> None:
    """From its pre-shape (a close) or from open (a pre-shape, open, closed), as a planner
    commands them."""
    rig = Rig(None)
    start = f"{posture}_pre" if f"{posture}_pre" in HAND_POSTURES else "open"
    rig.start(Pose(np.array([0.0, 0.0, 1.2]), np.array([0.0, 1.0, 0.0, 0.0])), start)
    rig.d.ctrl[rig.acts] = HAND_POSTURES[posture]
    rig.run(1.5)
    m, d = rig.m, rig.d
    joints = ("f1_spread", "f1_prox", "f2_prox", "f3_prox")
    q = np.array([d.qpos[m.jnt_qposadr[m.joint(f"hand/{j}").id]] for j in joints])
    target = np.asarray(HAND_POSTURES[posture])
    touching = {b for b in rig.hand_contacts()} | {
        m.body(m.geom_bodyid[c.geom1]).name for c in d.contact[: d.ncon]
    }
    # A full close (2.44 rad) stops where the fingers meet each other: then it must be in contact.
    reached = np.abs(q - target) < POSTURE_TOL
    assert reached[0], f"spread {q[0]:.3f} for {target[0]:.3f}"
    assert reached.all() or touching, f"{posture}: {q.round(3)} for {target}"
    # The spread is one motor: F2 follows F1 (equality), the distal joints 0.344 x proximal.
    f2 = d.qpos[m.jnt_qposadr[m.joint("hand/f2_spread").id]]
    assert f2 == pytest.approx(q[0], abs=0.01)
    for f in ("f1", "f2", "f3"):
        dist = d.qpos[m.jnt_qposadr[m.joint(f"hand/{f}_dist").id]]
        prox = d.qpos[m.jnt_qposadr[m.joint(f"hand/{f}_prox").id]]
        assert dist == pytest.approx(0.344 * prox, abs=0.01)


def _object_start(asset: str) -> Pose:
    return Pose(np.array([0.0, 0.0, SUPPORT_TOP]), yaw_quat(0.0))


@pytest.mark.parametrize("asset", sorted(OBJECT_GRASPS))
def test_each_object_is_held_through_a_shake(asset: str) -> None:
    spec = OBJECT_GRASPS[asset]
    rig = Rig(asset)
    obj = _object_start(asset)
    hand = object_grasp_pose(asset, obj)
    rig.start(hand, f"{spec.grasp}_pre", obj)
    assert rig.hand_contacts() == set(), "the open hand must not start in contact"
    lifted, worst = _grasp_lift_shake(rig, spec.grasp)
    # Lifted with the hand (a rim-pinched plate hangs tilted, so its centre rises a little less).
    assert lifted > 0.8 * LIFT, f"{asset} rose {lifted * 100:.1f} cm"
    assert worst < HELD_TOL, f"{asset} moved {worst * 100:.2f} cm in the hand"
    # The hand spec's "released" rule does not mistake the grasp for an open hand.
    m, d = rig.m, rig.d
    closed = sum(d.qpos[m.jnt_qposadr[m.joint(f"hand/{j}").id]] for j in ALBERT.hand.opening_joints)
    opening = 3 * 2.44 - closed
    assert opening < ALBERT.hand.released_opening, f"opening {opening:.2f} rad counts as let go"


SWAY_M = 0.5  # m: the hand swayed 1 m back and forth ...
SWAY_PERIOD_S = 8.0  # ... over 8 s: 0.31 m/s² at the ends, a drive's starts and stops
SWAY_S = 12.0


@pytest.mark.parametrize("asset", ["hh_cup", "hh_jar", "hh_plate", "hh_saucer"])
@pytest.mark.parametrize("limits", [True, False], ids=["posture torques", "full torques"])
def test_a_wrap_or_pinch_holds_while_the_base_drives(asset: str, limits: bool) -> None:
    """Carried while the base drives: lifted, then swayed gently for 12 s. The short shake
    above is passed either way; the long sway only at the posture's own finger torques
    (robot.OPPOSED_FINGER_TORQUE, RIM_FINGER_TORQUE): at full torque F3 pushes the cup out
    between F1 and F2, and F1 and F2 push F3 open until the plate or saucer turns out."""
    spec = OBJECT_GRASPS[asset]
    rig = Rig(asset)
    obj = _object_start(asset)
    rig.start(object_grasp_pose(asset, obj), f"{spec.grasp}_pre", obj)
    rig.close(spec.grasp, limits=limits, speed=CLOSE_SPEED_RAD_S)  # as the grasp rule closes
    rig.run(1.0)
    rig.run(1.0, lambda t: np.array([0.0, 0.0, LIFT * _smooth(t, 1.0)]))
    held = rig.in_hand()
    sway = lambda t: np.array([SWAY_M * (1 - np.cos(2 * np.pi * t / SWAY_PERIOD_S)), 0, 0])  # noqa: E731
    rig.run(SWAY_S, sway)
    moved = float(np.linalg.norm(rig.in_hand() - held))
    if limits:
        assert moved < HELD_TOL, f"{asset} moved {moved * 100:.2f} cm in the hand"
    else:
        assert moved > HELD_TOL, f"{asset} held at full torques: the test shows nothing"


@pytest.mark.parametrize("asset", ["hh_glass", "hh_saucer"])
def test_an_open_hand_lifts_nothing(asset: str) -> None:
    """The check can fail: the same moves with the hand left open leave the object behind."""
    spec = OBJECT_GRASPS[asset]
    rig = Rig(asset)
    obj = _object_start(asset)
    rig.start(object_grasp_pose(asset, obj), f"{spec.grasp}_pre", obj)
    lifted, _ = _grasp_lift_shake(rig, f"{spec.grasp}_pre")
    assert lifted < 0.01


def test_a_cup_turned_with_its_handle_under_a_finger_is_refused_by_the_open_hand() -> None:
    """The cup's grasp puts its handle in the wide gap between F1 and F2: turned a quarter turn,
    the open hand would come down on the handle."""
    rig = Rig("hh_cup")
    obj = _object_start("hh_cup")
    spec = OBJECT_GRASPS["hh_cup"]
    turned = Pose(obj.pos, yaw_quat(np.pi / 2))
    rig.start(object_grasp_pose("hh_cup", obj), f"{spec.grasp}_pre", turned)
    assert rig.hand_contacts() != set()


# -- the arm: reach over the room's surfaces, a 1 kg load held ----------------------------------


@cache
def _arm_ik():
    """IK of the pinch site over the arm's seven joints, the base fixed at the origin (the
    robot alone, composed as the scene composes it)."""
    from lfd_bench.planning.ik import SiteIK
    from lfd_bench.sim.scene import attach_robot

    root = mjcf.RootElement(model="albert_alone")
    root.compiler.angle = "radian"
    attach_robot(root, ALBERT)
    m = mujoco.MjModel.from_xml_string(root.to_xml_string(), assets=root.get_assets())
    joints = [f"{ALBERT.prefix}/{j}" for j in ALBERT.arms[0].joints]
    return m, SiteIK(m, ALBERT.tcp_site("arm"), joints, freeze_others=True, max_iters=300)


PINCH_IN_HAND = Pose(np.array([0.0, 0.0, 0.19]), np.array([1.0, 0.0, 0.0, 0.0]))
REACH_CASES = {
    # (asset, object base (x, y, z) in the base frame): the base's front rim is at x = 0.30.
    "glass on the counter, near": ("hh_glass", (0.50, 0.0, room.COUNTER_TOP)),
    "glass on the counter, far": ("hh_glass", (0.65, 0.0, room.COUNTER_TOP)),
    "cup on the table, to the side": ("hh_cup", (0.55, -0.2, room.TABLE_TOP)),
    "jar onto the shelf": ("hh_jar", (0.55, 0.0, room.SHELF_TOP)),
    # A rim grasp holds the flange 0.18 m back from the fingertips: the wrist must stay 0.4 m
    # from the shoulder (the elbow bends 120 deg at most), so the plate is picked from further.
    "plate rim on the counter": ("hh_plate", (0.85, 0.0, room.COUNTER_TOP)),
    "plate rim on the table": ("hh_plate", (0.90, 0.0, room.TABLE_TOP)),
}
PICK_DISTANCE = {"hh_glass": 0.62, "hh_plate": 0.85}
"""How far from the item the base parks for the pick test (m, base centre to item centre)."""


@pytest.mark.parametrize("case", list(REACH_CASES))
def test_the_arm_reaches_the_rooms_surfaces(case: str) -> None:
    asset, base = REACH_CASES[case]
    m, ik = _arm_ik()
    flange = object_grasp_pose(asset, Pose(np.array(base), yaw_quat(0.0)))
    q = ik.solve(flange @ PINCH_IN_HAND, np.asarray(ALBERT.home[3:]))
    low, high = m.jnt_range[[m.joint(f"albert/{j}").id for j in ALBERT.arms[0].joints]].T
    assert np.all(q >= low - 1e-6) and np.all(q <= high + 1e-6)
    # The arm clears its own platform and column there.
    d = mujoco.MjData(m)
    d.qpos[:] = ik.full(q)
    mujoco.mj_forward(m, d)
    assert d.ncon == 0, [(m.geom(c.geom1).name, m.geom(c.geom2).name) for c in d.contact[: d.ncon]]


def test_a_one_kilogram_load_is_held_steady() -> None:
    """1 kg hanging from the hand (9.81 N at the palm) at a reach over the counter: the arm
    sags a few millimetres and holds still."""
    scene, _ = _scene(seed=0)
    m, d = scene.model, scene.data
    _, ik = _arm_ik()
    reach = Pose(np.array([0.6, 0.0, room.COUNTER_TOP]), yaw_quat(0.0))
    flange = object_grasp_pose("hh_glass", reach)
    q = ik.solve(flange @ PINCH_IN_HAND, np.asarray(ALBERT.home[3:]))
    base = scene.arm_q()[:3]
    scene.set_arm(np.concatenate([base, q]))
    mujoco.mj_forward(m, d)
    tcp0 = scene.tcp_pose().pos.copy()
    hand = m.body("albert/hand/hand").id
    d.xfrc_applied[hand, 2] = -9.81
    for _ in range(int(round(1.5 / m.opt.timestep))):
        mujoco.mj_step(m, d)
    sag = np.linalg.norm(scene.tcp_pose().pos - tcp0)
    d.xfrc_applied[hand] = 0.0
    speed = np.linalg.norm(d.qvel[scene.arm_dof])
    assert sag < 0.006, f"sagged {sag * 1000:.1f} mm"
    assert speed < 1e-2


def test_the_base_follows_a_drive_within_a_centimetre() -> None:
    """1 m straight back along the heading at the platform's limits (0.5 m/s, 0.5 m/s^2: a
    trapezoid of 1 s each), the servos fed forward as the executor feeds them."""
    scene, _ = _scene(seed=0)
    m, d = scene.model, scene.data
    q0 = scene.arm_q()
    back = -np.array([np.cos(q0[2]), np.sin(q0[2])])
    assert ALBERT.base.max_speed == 0.5 and ALBERT.base.max_accel == 0.5

    def profile(t: float) -> tuple[float, float]:
        if t < 1.0:
            return 0.25 * t * t, 0.5 * t
        if t < 2.0:
            return 0.25 + 0.5 * (t - 1.0), 0.5
        u = min(t - 2.0, 1.0)
        return 0.75 + 0.5 * u - 0.25 * u * u, 0.5 - 0.5 * u

    worst = 0.0
    for i in range(int(round(3.5 / m.opt.timestep))):
        s, v = profile((i + 1) * m.opt.timestep)
        target, speed = q0.copy(), np.zeros_like(q0)
        target[:2] += back * s
        speed[:2] = back * v
        d.ctrl[scene.arm_act] = target + scene.servo_lag * speed
        mujoco.mj_step(m, d)
        worst = max(worst, float(np.linalg.norm(scene.arm_q()[:2] - target[:2])))
    assert worst < 0.01, f"{worst * 1000:.1f} mm behind"
    np.testing.assert_allclose(scene.arm_q()[:2], q0[:2] + back, atol=2e-3)
    assert abs(scene.arm_q()[2] - q0[2]) < 1e-3


def _arm_plan_to(scene, q_from: np.ndarray, q_to: np.ndarray, name: str, seconds: float):  # noqa: ANN001, ANN202
    from lfd_bench.planning.plan import ArmSegment

    t = np.linspace(0.0, seconds, 50)
    s = (t / seconds) ** 2 * (3.0 - 2.0 * t / seconds)
    return ArmSegment(name, t, q_from + np.outer(s, q_to - q_from))


@pytest.mark.parametrize("asset_name", [("hh_glass", "glass"), ("hh_plate", "plate")])
def test_the_robot_picks_from_the_counter_with_its_arm(asset_name: tuple[str, str]) -> None:
    """The whole robot through the executor: the base parked facing the item on the counter,
    the arm above the grasp, down to it (IK), the hand closed, the item lifted 10 cm; the item
    comes up in the hand and the robot never touches the counter."""
    from lfd_bench.planning.plan import HandSegment, Plan
    from lfd_bench.sim.executor import Executor

    asset, name = asset_name
    scene, _ = _scene(seed=0)
    m, d = scene.model, scene.data
    item = scene.object_pose(name)
    heading = np.pi / 2  # facing the counter (north)
    base = Pose(np.array([item.pos[0], item.pos[1] - PICK_DISTANCE[asset], 0.0]), yaw_quat(heading))
    _, ik = _arm_ik()
    local = base.inverse() @ item
    grasp = object_grasp_pose(asset, local, approach_yaw=0.0)
    spec = OBJECT_GRASPS[asset]
    # A rim grasp comes down beside the edge and slides in; a top grasp comes straight down.
    beside = rim_approach_pose(grasp, 0.0) if spec.approach == "rim" else grasp
    above = Pose(beside.pos + np.array([0.0, 0.0, 0.08]), beside.quat)
    seed = np.asarray(ALBERT.home[3:])
    q_above = ik.solve(above @ PINCH_IN_HAND, seed)
    q_beside = ik.solve(beside @ PINCH_IN_HAND, q_above)
    q_grasp = ik.solve(grasp @ PINCH_IN_HAND, q_beside)
    lift = Pose(grasp.pos + np.array([0.0, 0.0, LIFT]), grasp.quat)
    q_lift = ik.solve(lift @ PINCH_IN_HAND, q_grasp)
    b = np.array([base.pos[0], base.pos[1], heading])
    scene.set_base_pose(base)
    scene.set_arm(np.concatenate([b, q_above]))
    scene.set_hand(0, f"{spec.grasp}_pre")
    mujoco.mj_forward(m, d)
    full = lambda q: np.concatenate([b, q])  # noqa: E731
    plan = Plan((
        HandSegment("pre-shape", f"{spec.grasp}_pre", 0.6),
        _arm_plan_to(scene, full(q_above), full(q_beside), "down", 1.5),
        _arm_plan_to(scene, full(q_beside), full(q_grasp), "in", 1.0),
        HandSegment("close", spec.grasp, 1.2),
        _arm_plan_to(scene, full(q_grasp), full(q_lift), "lift", 1.5),
    ))  # fmt: skip
    z0 = float(scene.object_pose(name).pos[2])
    Executor(scene).run(plan)
    risen = float(scene.object_pose(name).pos[2]) - z0
    assert risen > 0.8 * LIFT, f"{name} rose {risen * 100:.1f} cm"
    assert name in scene.touched_objects(0)
    assert scene.robot_touched == set(), scene.robot_touched


def test_an_opened_hand_counts_as_released() -> None:
    """After a grasp the open posture brings the fingers back within the released rule."""
    spec = OBJECT_GRASPS["hh_glass"]
    rig = Rig("hh_glass")
    obj = _object_start("hh_glass")
    rig.start(object_grasp_pose("hh_glass", obj), f"{spec.grasp}_pre", obj)
    rig.d.ctrl[rig.acts] = HAND_POSTURES[spec.grasp]
    rig.run(1.0)
    rig.d.ctrl[rig.acts] = HAND_POSTURES["open"]
    rig.run(1.0)
    m, d = rig.m, rig.d
    closed = sum(d.qpos[m.jnt_qposadr[m.joint(f"hand/{j}").id]] for j in ALBERT.hand.opening_joints)
    assert 3 * 2.44 - closed >= ALBERT.hand.released_opening
