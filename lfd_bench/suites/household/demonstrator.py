"""The data-glove demonstrator: a person who lays the table, wearing a glove, a magnetic tracker
and fingertip force sensors, watched by a camera head.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002), §3: the demonstration is recorded by a
22-sensor data glove, a magnetic tracker on the back of the hand, force-sensing resistors on the
five fingertips and an active camera head with view-based object recognition; §6: "in a single
demonstration, crockery is placed for one person". :class:`GlovePerson` (``"glove-human"``)
plays a :mod:`.script` with the :mod:`.human_hand` in the task's scene, in two steps:

1. :func:`perform`: what the person really does. For each pick-and-place the wrist (a mocap
   body carrying the hand through a soft weld) reaches the object along minimum-jerk strokes
   (Flash and Hogan 1985), pre-shapes the hand, closes it (the fingers stop on the object: the
   grasp holds by contact and friction only), lifts, carries the object to where the script
   says (aimed with the object's real pose in the hand, as a person watches what they carry),
   sets it down a few millimetres into its support so that the landing shows in the fingertip
   forces (§3, Fig. 2: a static-grasp plateau, external-force peaks), opens and retreats. The
   demonstration's speed (x0.9-1.1), where reaches end (a few mm) and physiological tremor
   (8-12 Hz, Elble and Koller 1990) are drawn from the seed.
2. :func:`measure`: what the sensors report (:mod:`.sensors`), stream by stream as
   :mod:`.streams` says; the truth is kept apart under ``truth/`` and in
   ``meta["truth/actions"]``.

The robot is parked out of the way during the demonstration (the script's ``robot_park``), and
the hand is parked with its collisions off whenever no one demonstrates.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
from dm_control import mjcf

import lfd_bench.learners.capabilities as caps
from lfd_bench._resources import data_dir
from lfd_bench.demo.demonstrators import Demonstrator, register_demonstrator
from lfd_bench.demo.record import Demonstration, Stream
from lfd_bench.exceptions import InvalidTaskFileError
from lfd_bench.geometry import Pose, quat_to_mat, yaw_quat
from lfd_bench.sim.motion import minimum_jerk, slerp
from lfd_bench.suites.household import human_hand as hand
from lfd_bench.suites.household import sensors
from lfd_bench.suites.household.script import GloveScript, PickPlace, load_glove_script
from lfd_bench.suites.household.streams import (
    CAMERA_HZ,
    DEMONSTRATOR,
    FINGERS,
    FORCE_HZ,
    GLOVE_HZ,
    GLOVE_JOINTS,
    TRACKER_HZ,
    TRANSMITTER_META,
)

if TYPE_CHECKING:
    from lfd_bench.sim.robots import RobotSpec
    from lfd_bench.sim.scene import Scene
    from lfd_bench.tasks import TaskSpec

SENSOR_STREAM = 0x61F
"""Second entry of each sensor's seed, ``default_rng([seed, SENSOR_STREAM, k])``: apart from
the person's, so sensor noise does not change what the person does."""
FIELD_STREAM = 0xF1E
"""The room's field distortion: ``default_rng([FIELD_STREAM, seed])``."""
PARK = (0.0, 0.0, -0.5)
"""Where the hand waits, collisions off, when no one demonstrates."""
SETTLE_S = 0.3
"""After the demonstration the items settle this long before the task's predicate judges them."""
SETTLE_HZ = 25.0
"""The settling is logged for the predicate at this rate (the trial trace's)."""
TRUTH_HZ = 100.0
"""Rate of the ``truth/`` streams."""

# Human timings of the parts of a pick-and-place the script does not time (s, nominal).
APPROACH_S = 0.7
"""The last centimetres to the object, slower than the reach (the reach's homing-in phase)."""
CLOSE_S = 0.45
"""Closing the hand on the object: 0.3-0.6 s from the start of closing to a stable grip
(Johansson and Westling 1984, Exp. Brain Res. 56: preload phase and grip-force rise)."""
HOLD_S = 0.25
"""The grip settles before the lift (the loading phase, ibid.)."""
LIFT_S = 0.7
LOWER_S = 0.9
PRESS_S = 0.35
"""The object rests on its support, pressed lightly, before the fingers open."""
PRESS_M = 0.006
"""How far below the support the set-down aims (m): the object lands and the fingers feel it."""
OPEN_S = 0.4
UNLOAD_FRACTION = 0.5
"""The share of :data:`OPEN_S` the grip force takes to fall before the fingers open."""
RETREAT_S = 0.6
LIFT_M = 0.08
"""Lift straight up off the support before carrying (m)."""
REFLEX_LATENCY_S = 0.07
"""When the carried object hits its support, the grip force rises by itself after 60-80 ms:
a triggered response of the fingers to the sudden load change (Johansson and Westling 1988,
'Programmed and triggered actions to rapid load changes during precision grip', Exp. Brain Res.
71: latency 60-80 ms). It is what makes the landing a peak in the fingertip forces (§3, Fig. 2,
'external forces')."""
REFLEX_S = 0.2
"""Duration of the triggered grip response (s; ibid., about 0.15-0.25 s)."""
REFLEX_DEG = 12.0
"""How much further the grasping fingers' joints are driven during the response (deg)."""
CLEAR_S = 0.5
CLEAR_M = 0.12
"""After letting go the hand rises this far (m) before it moves on: the next reach or the way
back to rest does not sweep through what was just set down."""
HELD_M = 0.05
"""An object that moved more than this in the hand since the lift is taken as lost (m)."""
REST_S = 1.0
TAIL_S = 0.5
RELAXED = hand.posture(
    thumb_cmc_abd=10, index_mcp=15, index_pip=20, index_dip=10, middle_mcp=18, middle_pip=22,
    middle_dip=10, ring_mcp=20, ring_pip=25, ring_dip=12, little_mcp=22, little_pip=28,
    little_dip=14,
)  # fmt: skip
"""The relaxed hand, slightly flexed (the resting posture of the fingers)."""
WRIST_FLEX_DEG = (5.0, 15.0)
"""The wrist's flexion wanders in this range (deg): read by the glove, moves nothing of the
hand distal of the receiver."""


# -- the scene the person acts in --------------------------------------------------------------


@dataclass
class Stage:
    """A compiled scene with the hand in it, as the person needs it: the objects' bodies and
    sizes, named frames (sites, bodies, objects), the place setting."""

    model: mujoco.MjModel
    data: mujoco.MjData
    objects: list[str]
    place_setting: dict[str, np.ndarray] = field(default_factory=dict)
    """World (x, y) of each place-setting item and the table top height under ``"_top"``."""

    def __post_init__(self) -> None:
        m = self.model
        self.body = {n: m.body(f"{n}/body").id for n in self.objects}
        self.hand = HandAddresses(m)
        self.object_geoms = {n: np.flatnonzero(m.geom_bodyid == self.body[n]) for n in self.objects}

    def object_pose(self, name: str) -> Pose:
        b = self.body[name]
        return Pose(self.data.xpos[b].copy(), self.data.xquat[b].copy())

    def frame(self, name: str) -> Pose:
        """A named frame's world pose: an object (its base), a site or a body of the scene."""
        if name == "world":
            return Pose.identity()
        if name.startswith("setting/"):
            item = name.split("/", 1)[1]
            if item not in self.place_setting:
                valid = ", ".join(f"setting/{k}" for k in self.place_setting if k != "_top")
                raise InvalidTaskFileError(f"unknown place-setting frame {name!r}; valid: {valid}")
            xy, top = self.place_setting[item], self.place_setting["_top"]
            return Pose(np.array([xy[0], xy[1], float(top[0])]), np.array([1.0, 0, 0, 0]))
        if name in self.body:
            return self.object_pose(name)
        m, d = self.model, self.data
        sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, name)
        if sid >= 0:
            return Pose(d.site_xpos[sid].copy(), _mat_quat(d.site_xmat[sid].reshape(3, 3)))
        bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
        if bid >= 0:
            return Pose(d.xpos[bid].copy(), d.xquat[bid].copy())
        raise InvalidTaskFileError(f"glove script names frame {name!r}, not in the scene")

    def size(self, name: str, heading: float | None = None) -> tuple[float, float]:
        """(radius, height) of an object: the median radial extent of its geoms (a cup's walls,
        not its handle) and the top of the highest.

        ``heading`` (world yaw, rad; None: every direction) is the direction the hand comes in
        along: the extent of an object that is one box (a grocery box) is then how far its
        faces reach along it from its centre, the half-width a grasp closing along it spans
        (its half-diagonal, the all-round extent, made the hand close 15 cm wide on a 6 cm deep
        box). Round objects built of box segments (a cup's walls) keep their radial extent."""
        m = self.model
        radial, top = [], 0.0
        geoms = self.object_geoms[name]
        if len(geoms) != 1 or m.geom_type[geoms[0]] != mujoco.mjtGeom.mjGEOM_BOX:
            heading = None
        for g in geoms:
            pos, size, kind = m.geom_pos[g], m.geom_size[g], m.geom_type[g]
            rot = quat_to_mat(m.geom_quat[g])
            if kind == mujoco.mjtGeom.mjGEOM_BOX:
                corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1)
                                    for sz in (-1, 1)]) * size  # fmt: skip
                pts = pos + corners @ rot.T
                if heading is None:
                    radial.append(float(np.hypot(pts[:, 0], pts[:, 1]).max()))
                else:
                    body = self.object_pose(name).rotation
                    local = body.T @ np.array([np.cos(heading), np.sin(heading), 0.0])
                    radial.append(float(np.abs(pts[:, :2] @ local[:2]).max()))
                top = max(top, float(pts[:, 2].max()))
            else:
                half = size[1] if kind != mujoco.mjtGeom.mjGEOM_SPHERE else size[0]
                radial.append(float(np.hypot(pos[0], pos[1]) + size[0]))
                top = max(top, float(pos[2] + half))
        return float(np.median(radial)), top


def _mat_quat(mat: np.ndarray) -> np.ndarray:
    from lfd_bench.geometry import mat_to_quat

    return mat_to_quat(mat)


class HandAddresses:
    """The hand in a compiled scene: the arm's mocap, the palm's free joint, the finger joints
    and servos, the fingertip touch sensors and sites, the geoms whose collisions park turns
    off."""

    def __init__(self, model: mujoco.MjModel) -> None:
        m = self.model = model
        name = hand.body_name
        self.mocap = int(m.body_mocapid[m.body(name("arm")).id])
        self.palm = m.body(name("palm")).id
        free = m.joint(name("free")).id
        self.free_qpos = int(m.jnt_qposadr[free])
        self.free_dof = int(m.jnt_dofadr[free])
        joints = [m.joint(name(j)).id for j in hand.JOINTS]
        self.qpos = m.jnt_qposadr[joints]
        self.dof = m.jnt_dofadr[joints]
        self.act = np.array([m.actuator(name(j)).id for j in hand.JOINTS])
        self.touch = np.array([m.sensor_adr[m.sensor(name(f"{f}_touch")).id] for f in FINGERS])
        self.tips = np.array([m.site(name(f"{f}_tip")).id for f in FINGERS])
        self.palm_site = m.site(name("palm_centre")).id
        bodies = [self.palm] + [m.body(name(j)).id for j in hand.JOINTS]
        self.geoms = np.flatnonzero(np.isin(m.geom_bodyid, bodies))

    def collide(self, on: bool) -> None:
        """Turn the hand's collisions on (a demonstration) or off (parked)."""
        m = self.model
        m.geom_contype[self.geoms] = hand.CONTYPE if on else 0
        m.geom_conaffinity[self.geoms] = hand.CONTYPE if on else 0

    def place(self, data: mujoco.MjData, wrist: Pose, q: np.ndarray) -> None:
        """Put the hand at ``wrist`` with joint angles ``q``, at rest (arm and palm together)."""
        data.mocap_pos[self.mocap] = wrist.pos
        data.mocap_quat[self.mocap] = wrist.quat
        data.qpos[self.free_qpos : self.free_qpos + 3] = wrist.pos
        data.qpos[self.free_qpos + 3 : self.free_qpos + 7] = wrist.quat
        data.qvel[self.free_dof : self.free_dof + 6] = 0.0
        data.qpos[self.qpos] = q
        data.qvel[self.dof] = 0.0
        data.ctrl[self.act] = q

    def park(self, data: mujoco.MjData) -> None:
        self.collide(False)
        self.place(data, Pose(np.array(PARK), np.array([1.0, 0, 0, 0])), RELAXED)

    def wrist(self, data: mujoco.MjData) -> Pose:
        """The receiver's true pose (the palm body's frame)."""
        return Pose(data.xpos[self.palm].copy(), data.xquat[self.palm].copy())


# -- what the person does -----------------------------------------------------------------------


@dataclass
class Log:
    """The truth, every physics step."""

    t: list[float] = field(default_factory=list)
    wrist: list[np.ndarray] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    forces: list[np.ndarray] = field(default_factory=list)
    tips: list[np.ndarray] = field(default_factory=list)
    palm: list[np.ndarray] = field(default_factory=list)
    objects: dict[str, list[np.ndarray]] = field(default_factory=dict)


@dataclass
class Performance:
    log: Log
    actions: list[dict[str, Any]]
    speed: float
    wrist_flex: np.ndarray
    """(T,) rad, on the log's clock."""


class _Person:
    """Plays a script on a stage, step by step (the plan of each phase is made when it starts,
    from where things really are then)."""

    def __init__(self, stage: Stage, script: GloveScript, rng: np.random.Generator) -> None:
        self.stage, self.script, self.rng = stage, script, rng
        self.m, self.d = stage.model, stage.data
        self.h = stage.hand
        var = script.variability
        self.speed = float(rng.uniform(*var.speed))
        self.jitter = var.via_jitter_mm / 1000.0
        self.tremor = [(rng.uniform(8.0, 12.0, 3), rng.uniform(0, 2 * np.pi, 3)) for _ in range(3)]
        self.tremor_m = var.tremor_mm / 1000.0
        self.log = Log(objects={n: [] for n in stage.objects})
        self.wrist = Pose.identity()
        self.q = RELAXED.copy()
        self.watch: str | None = None
        self.touchdown: float | None = None
        self.reflex_gain: np.ndarray | None = None

    # one stroke: wrist and fingers from where they are to a goal along minimum jerk
    def move(self, duration: float, wrist: Pose | None = None, q: np.ndarray | None = None) -> None:
        w0, q0 = self.wrist, self.q
        w1 = wrist if wrist is not None else w0
        q1 = q if q is not None else q0
        n = max(1, int(round(duration / self.speed / self.m.opt.timestep)))
        for k in range(1, n + 1):
            u = float(minimum_jerk(k / n))
            pos = w0.pos + u * (w1.pos - w0.pos)
            self.d.mocap_pos[self.h.mocap] = pos + self._tremor(float(self.d.time))
            self.d.mocap_quat[self.h.mocap] = slerp(w0.quat, w1.quat, u)
            self.d.ctrl[self.h.act] = q0 + u * (q1 - q0) + self._reflex(float(self.d.time))
            # mj_step computes positions, contacts and sensors for the state it starts from and
            # then integrates: the joint angles of that state are the ones before the step.
            t, q = float(self.d.time), self.d.qpos[self.h.qpos].copy()
            mujoco.mj_step(self.m, self.d)
            self._sample(t, q)
        self.wrist, self.q = Pose(w1.pos.copy(), w1.quat.copy()), q1.copy()

    def _strength(self, fingers: tuple[str, ...], factor: float) -> None:
        """Set the servo stiffness of ``fingers`` to ``factor`` times :data:`~.human_hand.
        FINGER_KP` (a grasp's :attr:`~.human_hand.HandGrasp.strength`; 1 restores it)."""
        kp = hand.FINGER_KP * factor
        for i, name in enumerate(hand.JOINTS):
            if name.split("_")[0] in fingers:
                a = self.h.act[i]
                self.m.actuator_gainprm[a, 0] = kp
                self.m.actuator_biasprm[a, 1] = -kp

    def _reflex(self, t: float) -> np.ndarray:
        """The triggered grip response's extra servo target at time ``t`` (zero outside it)."""
        if self.touchdown is None or self.reflex_gain is None:
            return 0.0 * self.q
        u = (t - self.touchdown - REFLEX_LATENCY_S) / REFLEX_S
        if not 0.0 <= u <= 1.0:
            return 0.0 * self.q
        return self.reflex_gain * np.sin(np.pi * u)

    def _tremor(self, t: float) -> np.ndarray:
        out = np.zeros(3)
        for axis, (f, ph) in enumerate(self.tremor):
            out[axis] = np.sin(2 * np.pi * f * t + ph).sum()
        return out * self.tremor_m / np.sqrt(1.5 * 3)

    def _sample(self, t: float, q: np.ndarray) -> None:
        """Log the state ``mj_step`` just computed (time ``t``, hand joints ``q``)."""
        d, h, log = self.d, self.h, self.log
        log.t.append(t)
        log.wrist.append(np.concatenate([d.xpos[h.palm], d.xquat[h.palm]]))
        log.q.append(q)
        log.forces.append(d.sensordata[h.touch].copy())
        log.tips.append(d.site_xpos[h.tips].copy())
        log.palm.append(d.site_xpos[h.palm_site].copy())
        for n in self.stage.objects:
            b = self.stage.body[n]
            log.objects[n].append(np.concatenate([d.xpos[b], d.xquat[b]]))
        if self.watch is not None and self.touchdown is None and self._supported(self.watch):
            self.touchdown = float(d.time)

    def _supported(self, name: str) -> bool:
        """Whether the object touches anything but the hand (its support, after a carry)."""
        d = self.d
        mine = self.stage.object_geoms[name]
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            if g1 in mine or g2 in mine:
                other = g2 if g1 in mine else g1
                if other not in self.h.geoms and other not in mine:
                    return True
        return False

    def _jittered(self, pose: Pose, scale: float = 1.0) -> Pose:
        return Pose(pose.pos + self.rng.normal(0.0, self.jitter * scale, 3), pose.quat)

    def start(self, rest: Pose) -> None:
        self.h.collide(True)
        self.wrist, self.q = rest, RELAXED.copy()
        self.h.place(self.d, rest, RELAXED)
        mujoco.mj_forward(self.m, self.d)
        self._sample(float(self.d.time), self.d.qpos[self.h.qpos].copy())

    def pick_and_place(self, action: PickPlace) -> dict[str, Any]:
        st = self.stage
        obj = st.object_pose(action.object)
        heading = np.radians(action.approach_deg)
        radius, height = st.size(action.object, heading)
        g = hand.hand_grasp(action.grasp, round(radius, 4), round(height, 4), action.grip_height)
        grasp_frame = Pose(obj.pos.copy(), yaw_quat(heading))
        wrist_grasp = grasp_frame @ g.wrist
        approach = grasp_frame.rotation @ g.approach
        pre = Pose(
            wrist_grasp.pos - action.approach_distance * approach + np.array([0, 0, g.rise]),
            wrist_grasp.quat,
        )
        high = max(obj.pos[2] + height, self.wrist.pos[2]) + action.transfer_height
        above = Pose(np.array([pre.pos[0], pre.pos[1], max(high, pre.pos[2])]), pre.quat)
        # Reach: up and over to above the pre-grasp, down to it (pre-shaping on the way).
        mid = Pose(0.5 * (self.wrist.pos + above.pos), slerp(self.wrist.quat, above.quat, 0.5))
        mid = Pose(np.array([mid.pos[0], mid.pos[1], high]), mid.quat)
        self.move(action.reach_s * 0.5, self._jittered(mid, 2.0), g.preshape)
        self.move(action.reach_s * 0.5, self._jittered(pre), g.preshape)
        self.move(APPROACH_S, self._jittered(wrist_grasp, 0.3))
        self._strength(g.fingers, g.strength)
        self.move(CLOSE_S, q=g.closed)
        t_grasp = float(self.d.time)
        self.move(HOLD_S)
        lift = Pose(self.wrist.pos + np.array([0.0, 0.0, LIFT_M]), self.wrist.quat)
        self.move(LIFT_S, lift)
        # Aim the carry with where the object really is in the hand now.
        in_hand = self._in_hand(action.object, g)
        target = self._target(action)
        now = st.object_pose(action.object)
        yaw_now = float(np.arctan2(now.rotation[1, 0], now.rotation[0, 0]))
        yaw = yaw_now if action.place.yaw_deg is None else np.radians(action.place.yaw_deg)
        goal = Pose(target.copy(), yaw_quat(yaw))
        wrist_place = goal @ in_hand.inverse()
        press = Pose(wrist_place.pos - np.array([0.0, 0.0, PRESS_M]), wrist_place.quat)
        carry_h = max(self.wrist.pos[2], wrist_place.pos[2] + action.transfer_height)
        over = Pose(np.array([wrist_place.pos[0], wrist_place.pos[1], carry_h]), wrist_place.quat)
        up = Pose(np.array([self.wrist.pos[0], self.wrist.pos[1], carry_h]), self.wrist.quat)
        # The carry: straight up off the support, then one minimum-jerk stroke across (a
        # person walking with it; stopping half-way would double the accelerations).
        self.move(0.3 * action.transfer_s * (carry_h - self.wrist.pos[2]) / 0.2 + 0.05, up)
        self._carry(action, up, over, target)
        # Above the place the person looks again (the object may have shifted in the hand on
        # the way, and the target may have moved) and aims the set-down anew, unless it is no
        # longer in the hand (dropped on the way: the hand just sets down empty).
        in_hand_now = self._in_hand(action.object, g)
        if np.linalg.norm(in_hand_now.pos - in_hand.pos) < HELD_M:
            target = self._target(action)
            wrist_place = Pose(target.copy(), yaw_quat(yaw)) @ in_hand_now.inverse()
            press = Pose(wrist_place.pos - np.array([0.0, 0.0, PRESS_M]), wrist_place.quat)
            self.move(0.4, Pose(np.array([*press.pos[:2], self.wrist.pos[2]]), press.quat))
        self.watch, self.touchdown = action.object, None
        self.reflex_gain = np.radians(REFLEX_DEG) * np.sign(g.closed - g.contact)
        self.move(LOWER_S, press)
        self.move(PRESS_S)
        self.watch, self.reflex_gain = None, None
        t_release = float(self.d.time)
        # Letting go in two phases (Johansson and Westling 1984: the grip force falls first,
        # then the fingers open): the squeeze is relaxed with every finger still on the object,
        # so no servo loaded against the object (a thumb on a cup's near side) pushes it across
        # its support once the others have opened.
        self.move(UNLOAD_FRACTION * OPEN_S, q=g.contact)
        self.move((1.0 - UNLOAD_FRACTION) * OPEN_S, q=g.release)
        self._strength(g.fingers, 1.0)
        retreat_dir = approach if g.approach[2] == 0 else np.array([0.0, 0.0, -1.0])
        retreat = Pose(
            self.wrist.pos - 0.08 * retreat_dir + np.array([0, 0, 0.03]), self.wrist.quat
        )
        self.move(RETREAT_S, retreat)
        # Clear of what was just set down before going anywhere else.
        self.move(CLEAR_S, Pose(self.wrist.pos + np.array([0.0, 0.0, CLEAR_M]), self.wrist.quat))
        return {
            "object": action.object,
            "grasp_type": action.grasp,
            "t_grasp": t_grasp,
            "t_release": t_release,
            "t_contact_table": self.touchdown if self.touchdown is not None else t_release,
            "target": target.tolist(),
        }

    def _carry(self, action: PickPlace, up: Pose, over: Pose, target: np.ndarray) -> None:
        """The stroke across from ``up`` to ``over``, by way of the place's ``via`` point if it
        has one (the object over it at the carry height): a shelf between side panels is
        reached from its open front; carried straight from the counter, the groceries struck
        the cupboard's north side panel and were knocked out of the hand. The script's
        ``transfer_s`` is shared between the legs by their lengths."""
        if action.place.via is None:
            self.move(action.transfer_s, self._jittered(over))
            return
        v = self.stage.frame(action.place.frame).transform_point(np.array(action.place.via))
        xy = over.pos[:2] + (v[:2] - target[:2])
        via = Pose(np.array([xy[0], xy[1], over.pos[2]]), over.quat)
        d1 = float(np.linalg.norm(via.pos - up.pos))
        d2 = float(np.linalg.norm(over.pos - via.pos))
        share = d1 / max(d1 + d2, 1e-9)
        self.move(max(share * action.transfer_s, 0.3), self._jittered(via))
        self.move(max((1.0 - share) * action.transfer_s, 0.6), self._jittered(over))

    def _in_hand(self, name: str, g: hand.HandGrasp) -> Pose:
        """The held object's pose in the hand, as the set-down is aimed with.

        Its real pose, except for a grasp that lets the object hang tilted in the pinch
        (:attr:`~.human_hand.HandGrasp.hangs`: a plate held by its rim): levelled about the
        grasping fingertips' centre, as it will rest once the support has levelled it. A person
        sets such an object down with the hand as it is, the far side first, rather than
        twisting the wrist to level it in the air: aimed with its tilted pose the wrist turned
        by the tilt during the carry, the plate swung in the pinch and fell on 2 of seeds 0-10
        and landed 7-13 cm off on others."""
        pose = self.stage.object_pose(name)
        wrist = self.h.wrist(self.d)
        z = pose.rotation[:, 2]
        axis = np.cross(z, [0.0, 0.0, 1.0])
        s, c = float(np.linalg.norm(axis)), float(z[2])
        if not g.hangs or s < 1e-9:
            return wrist.inverse() @ pose
        pivot = self.d.site_xpos[self.h.tips[[FINGERS.index(f) for f in g.fingers]]].mean(axis=0)
        k = axis / s
        kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        rot = np.eye(3) + s * kx + (1 - c) * (kx @ kx)
        level = Pose(pivot + rot @ (pose.pos - pivot), _mat_quat(rot @ pose.rotation))
        return wrist.inverse() @ level

    def _target(self, action: PickPlace) -> np.ndarray:
        """World position of the object's base at its place (the script's frame and offset)."""
        frame = self.stage.frame(action.place.frame)
        return frame.transform_point(np.array(action.place.pos))


def perform(stage: Stage, script: GloveScript, rng: np.random.Generator) -> Performance:
    """The person's true motion for one demonstration drawn from ``rng``, in the physics."""
    person = _Person(stage, script, rng)
    p = script.person
    first = np.radians(script.actions[0].approach_deg)
    rest_rot = Pose(np.zeros(3), yaw_quat(first)) @ Pose(np.zeros(3), _mat_quat(hand._TOP_AXES))
    rest = Pose(stage.frame(p.rest_frame).transform_point(np.array(p.rest)), rest_rot.quat)
    person.start(rest)
    person.move(0.3)
    actions = [person.pick_and_place(a) for a in script.actions]
    person.move(REST_S, Pose(rest.pos, person.wrist.quat), RELAXED)
    person.move(TAIL_S)
    t = np.asarray(person.log.t)
    f, ph = rng.uniform(0.05, 0.2), rng.uniform(0, 2 * np.pi)
    lo, hi = np.radians(WRIST_FLEX_DEG)
    flex = 0.5 * (lo + hi) + 0.5 * (hi - lo) * np.sin(2 * np.pi * f * t + ph)
    return Performance(person.log, actions, person.speed, flex)


# -- what the sensors report -------------------------------------------------------------------


def measure(perf: Performance, script: GloveScript, seed: int) -> dict[str, Stream]:
    """The demonstration's streams (:mod:`.streams`): measured ones and the ``truth/`` ones."""
    log = perf.log
    t = np.asarray(log.t) - log.t[0]
    q = np.asarray(log.q)
    glove_true = hand.joints_to_glove(q, perf.wrist_flex)
    wrist = np.asarray(log.wrist)
    forces = np.asarray(log.forces)
    tips = np.asarray(log.tips)
    palm = np.asarray(log.palm)
    duration = float(t[-1])
    rngs = [np.random.default_rng([seed, SENSOR_STREAM, k]) for k in range(8)]
    p = script.person
    field_ = sensors.FieldDistortion.draw(
        np.array(p.transmitter), np.random.default_rng([FIELD_STREAM, seed])
    )
    camera, look = np.array(p.camera), np.array(p.camera_target)
    streams: dict[str, Stream] = {}
    tg = sensors.clock(duration, GLOVE_HZ)
    streams["glove/joints"] = Stream(tg, sensors.glove(t, glove_true, tg, rngs[0]))
    tf = sensors.clock(duration, FORCE_HZ)
    streams["glove/forces"] = Stream(tf, sensors.fingertip_forces(t, forces, tf, rngs[1]))
    tt = sensors.clock(duration, TRACKER_HZ)
    streams["tracker/wrist"] = Stream(tt, sensors.tracker(t, wrist, tt, field_, rngs[2]))
    tc = sensors.clock(duration, CAMERA_HZ)
    th, xh = sensors.camera_hand(t, wrist, tc, camera, look, rngs[3])
    if len(th) >= 2:
        streams["camera/hand"] = Stream(th, xh)
    hand_points = np.concatenate([palm[:, None, :], tips], axis=1)
    for i, (name, poses) in enumerate(log.objects.items()):
        arr = np.asarray(poses)
        to, xo = sensors.camera_object(
            t,
            arr,
            hand_points,
            tc,
            camera,
            look,
            np.random.default_rng([seed, SENSOR_STREAM, 100 + i]),
        )
        if len(to) >= 2:
            streams[f"camera/object/{name}/pose"] = Stream(to, xo)
    tr = sensors.clock(duration, TRUTH_HZ)
    k = np.clip(np.searchsorted(t, tr, side="right") - 1, 0, len(t) - 1)
    streams["truth/wrist"] = Stream(tr, wrist[k])
    streams["truth/glove"] = Stream(tr, glove_true[k])
    streams["truth/forces"] = Stream(tr, forces[k])
    streams["truth/fingertips"] = Stream(tr, tips[k].reshape(len(k), -1))
    for name, poses in log.objects.items():
        streams[f"truth/object/{name}/pose"] = Stream(tr, np.asarray(poses)[k])
    return streams


def placed(
    stage: Stage, action: dict[str, Any], tol_m: float = 0.03, tilt_deg: float = 10.0
) -> bool:
    """Whether an object ended within ``tol_m`` of its target and upright (the person's own
    check; the task's predicates judge the trial)."""
    pose = stage.object_pose(action["object"])
    err = np.linalg.norm(pose.pos - np.array(action["target"]))
    tilt = np.degrees(np.arccos(np.clip(pose.rotation[2, 2], -1.0, 1.0)))
    return bool(err < tol_m and tilt < tilt_deg)


def record_on_stage(
    stage: Stage, script: GloveScript, seed: int, task: str | None = None
) -> Demonstration:
    """Perform and measure one demonstration on a stage (no task registry needed)."""
    rng = np.random.default_rng(seed)
    perf = perform(stage, script, rng)
    t0 = perf.log.t[0]
    actions = []
    for a in perf.actions:
        a = dict(a)
        for key in ("t_grasp", "t_release", "t_contact_table"):
            a[key] = float(a[key] - t0)
        a["placed"] = placed(stage, a)
        actions.append(a)
    streams = measure(perf, script, seed)
    stage.hand.park(stage.data)
    mujoco.mj_forward(stage.model, stage.data)
    meta: dict[str, Any] = {
        "truth/actions": actions,
        TRANSMITTER_META: list(script.person.transmitter),
        "camera": list(script.person.camera),
        "camera_target": list(script.person.camera_target),
        "speed": perf.speed,
        "script": script.source.name,
        "glove_joints": list(GLOVE_JOINTS),
        "fingers": list(FINGERS),
        "all_placed": all(a["placed"] for a in actions),
    }
    return Demonstration(
        task=task or script.task,
        demonstrator=DEMONSTRATOR,
        demonstrator_version=script.version,
        seed=seed,
        streams=streams,
        events=(),
        meta=meta,
    )


# -- the registry's hooks --------------------------------------------------------------------------


def script_path(task_id: str) -> Path:
    """The shipped script of a household task: ``scripted_demos/household/<name>.toml`` (the
    task's name without its ``-v<N>``)."""
    suite, name = task_id.split("/", 1)
    stem = name.rsplit("-v", 1)[0] if "-v" in name else name
    return data_dir("scripted_demos") / suite / f"{stem}.toml"


def stage_of(scene: Scene) -> Stage:
    """The person's view of a task's scene."""
    from lfd_bench.suites.household import room

    names = [o.name for o in scene.task.rigid_objects]
    stage = Stage(scene.model, scene.data, names)
    try:
        table = scene.fixture_pose("table")
    except (KeyError, AttributeError):
        table = room.table_pose()
    stage.place_setting = dict(room.place_setting(table))
    stage.place_setting["_top"] = np.array([table.pos[2] + room.TABLE_TOP])
    return stage


def record_script(scene: Scene, script: GloveScript, seed: int) -> Demonstration:
    """Set the task's scene up for the demonstration (objects placed as the task draws them
    for ``seed``, the robot parked where the script says), perform and measure the script, and
    judge the person's own result with the task's predicate."""
    from lfd_bench.evaluation.success import evaluate_success
    from lfd_bench.sim.placement import demo_placement

    scene.reset(demo_placement(scene.task), np.random.default_rng(seed))
    if script.person.robot_park is not None and scene.robot.base_joints:
        x, y, yaw = script.person.robot_park
        scene.set_base_pose(Pose(np.array([x, y, 0.0]), yaw_quat(np.radians(yaw))))
        mujoco.mj_forward(scene.model, scene.data)
    demo = record_on_stage(stage_of(scene), script, seed, scene.task.id)
    # The person's own result is judged on what is left once the hand is gone (parked): the
    # items settle for SETTLE_S, logged at the trial trace's 25 Hz (what rests on what: the cup
    # on its saucer). The person's motion is not in that log: the glove is no robot hand to
    # the scene's logs, so its grip would read as impacts on what it holds.
    steps = max(1, int(round(1.0 / (SETTLE_HZ * scene.model.opt.timestep))))
    for _ in range(int(round(SETTLE_S * SETTLE_HZ))):
        mujoco.mj_step(scene.model, scene.data, nstep=steps)
        scene.sample()
    success, failure, _ = evaluate_success(scene)
    demo.meta["task_success"] = bool(success)
    demo.meta["task_failure"] = failure
    return demo


class GlovePerson(Demonstrator):
    """A person demonstrating with one instrumented hand (§3): the learner gets the glove, the
    tracker, the fingertip forces and the camera head's views, never the person's true motion."""

    name = DEMONSTRATOR
    version = 1
    records = frozenset(
        {
            caps.GLOVE,  # glove/joints
            caps.FINGERTIP_FORCES,  # glove/forces
            caps.HAND_POSES,  # tracker/wrist, camera/hand
            caps.OBJECT_POSES,  # camera/object/<n>/pose on every camera frame
        }
    )

    def add_to_scene(self, arena: mjcf.RootElement, task: TaskSpec, robot: RobotSpec) -> None:
        hand.add_hand(arena, park=PARK)

    def bind(self, scene: Scene) -> HandAddresses:
        return HandAddresses(scene.model)

    def reset(self, scene: Scene) -> None:
        scene.human.park(scene.data)

    def count(self, task: TaskSpec) -> int:
        return load_glove_script(script_path(task.script_id)).demonstrations

    def check_script(self, task: TaskSpec) -> None:
        load_glove_script(script_path(task.script_id))

    def record(self, scene: Scene, seed: int) -> Demonstration:
        return record_script(scene, load_glove_script(script_path(scene.task.script_id)), seed)

    def metrics(self, demo: Demonstration) -> dict[str, float]:
        actions = demo.meta.get("truth/actions", [])
        return {
            "demo_actions": float(len(actions)),
            "demo_placed": float(sum(bool(a.get("placed")) for a in actions)),
        }

    def summary(self, demo: Demonstration) -> str:
        m = self.metrics(demo)
        return (
            f"{demo.duration:.1f} s, {int(m['demo_actions'])} pick-and-place actions, "
            f"{int(m['demo_placed'])} placed; task done by the demonstrator: "
            f"{demo.meta.get('task_success')}"
        )


register_demonstrator(GlovePerson())
