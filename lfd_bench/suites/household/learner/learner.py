"""The ``macro-ops`` learner: a glove demonstration in, a mobile pick-and-place program out.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002): the demonstration is analysed into a macro
operator tree of pick-and-place operations (§3, Fig. 3), each grasp is mapped to the robot's hand
(§4, Figs. 4-7) and each phase gets its sensor constraint from the context rules (§4), then the
program is "mapped to a specific robot" and executed by ALBERT (§6).

``fit`` runs the analysis (preprocess → segment → grasp phases → classify → macro-operator tree →
supervisor → grasp mapping, :mod:`lfd_bench.suites.household.learner`) and keeps, per
pick-and-place in the tree's order, the mapped grasp relative to the object, where the object was
put relative to the furniture it was put on, and the demonstrated transfer near that furniture
(JSON, never pickle).

``plan`` (:class:`TrialPlanner`) at a trial:

1. localises the base from its laser against the room map (:mod:`.localization`), from an
   odometry prior; everything after is planned in that *estimated* frame while the physics runs
   in the true one, so the localisation error shows in every placement;
2. takes the objects' poses from the trial's perception (the task's perception mode: the harness
   hands them over; no true pose is read);
3. for each pick-and-place: chooses a base pose at the furniture the object stands on from which
   the arm reaches the pre-grasp, grasp and lift (:mod:`.mobile`), drives there (rotate in place
   and straight legs, arm tucked), pre-shapes the hand, approaches under the guard, grasps
   (mapped posture), retracts, brings the load in over the platform, drives to the furniture it
   goes on, follows the chunked transfer, lowers under the guard, opens and retracts
   (:mod:`.force_rules`).

Every motion goes to the executor as joint segments; nothing is teleported or welded: the object
moves because the fingers hold it.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import cache
from typing import Any

import mujoco
import numpy as np

import lfd_bench.learners.capabilities as caps
from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError, PlanningError
from lfd_bench.geometry import Pose, quat_yaw, yaw_quat
from lfd_bench.learners.base import PlanningContext, register
from lfd_bench.planning.cartesian import CartesianPlanner
from lfd_bench.planning.collision import CollisionChecker
from lfd_bench.planning.ik import robot_ik
from lfd_bench.planning.plan import ArmSegment, GuardedSegment, HandSegment, Plan, Segment
from lfd_bench.planning.retime import retime
from lfd_bench.planning.rrt import rrt_connect
from lfd_bench.sim.placement import fixture_key
from lfd_bench.sim.robots import RobotSpec
from lfd_bench.suites.household.learner import force_rules as rules
from lfd_bench.suites.household.learner.analysis import MOVED_M
from lfd_bench.suites.household.learner.localization import (
    MapRect,
    compose2,
    localize,
    locate_fixture,
    map_segments,
    odometry_command,
    odometry_prior,
    scan_from_scene,
)
from lfd_bench.suites.household.learner.mobile import (
    DriveLimits,
    FreeSpace,
    base_trajectory,
    choose_base_pose,
    plan_drive,
)
from lfd_bench.tasks import TaskSpec

PRE_GRASP_M = 0.12
"""How far back along the approach the hand is pre-shaped before the guarded approach: the
open Barrett fingers reach about 5 cm past the TCP, a cup's wall is 4 cm from its axis, and the
localisation and tracking errors take another 1-2 cm."""
LIFT_BACK_M = 0.04
"""Retract after grasping: back along the approach by this much ..."""
LIFT_UP_M = 0.08
"""... and up by this much (the object leaves its support)."""
ABOVE_PLACE_M = 0.05
"""The guarded put-down starts this high above the demonstrated put-down height."""
RELEASE_BACK_M = 0.08
RELEASE_UP_M = 0.08
"""Retract after letting go: back along the approach and up."""
TRANSFER_REACH_M = 0.3
"""The part of the demonstrated transfer within this distance of the put-down is followed (in
chunks) after the drive: the approach to the place as the person made it."""
REPLAY_STEP_M = 0.05
"""The replay baseline's transfer keeps a point every this many metres (no chunking)."""
TRANSFER_SPEED_M_S = 0.2
"""Fastest a transfer chunk is executed (m/s): the person's carrying speed is faster than a
careful robot's."""
JOINT_MOVE_SPEED = 1.0
"""Fraction of the robot's joint speed limit free joint-space moves use."""
CARRY_OFFSETS = ((0.0, 0.0, 0.0), (0.1, 0.0, 0.0), (0.15, 0.0, 0.05), (0.2, 0.0, 0.0),
                 (0.1, 0.0, 0.1), (0.25, 0.0, 0.05), (0.3, 0.0, 0.0))  # fmt: skip
"""Offsets (base frame, m) from the tucked hand's position tried for carrying a load: a hand
held level (a grasp from the side) cannot fold as close to the torso as one pointing down."""
ARM_CLEARANCE_M = 0.01
"""Clearance the arm keeps from furniture and objects on free joint-space moves."""
ROBOT_CLEARANCE_M = 0.02
"""Clearance the whole robot (arm, hand, load) keeps from furniture and objects while the base
drives and where it parks (checked in 3D along the drive)."""
DRIVE_CHECK_M = 0.05
DRIVE_CHECK_RAD = 0.1
"""A drive is checked in 3D at samples this far apart."""
PLATFORM_BELOW_M = 0.5
"""Robot geoms reaching below this height (m) make the platform's footprint."""
TUCK_TCPS = ((0.4, 0.0, 1.2), (0.45, 0.0, 1.15), (0.35, 0.0, 1.25), (0.5, 0.0, 1.1))
"""Where (base frame, m) the tucked hand's TCP may be while driving, tried in turn: in front of
the torso, above the counter (0.90 m) and what stands on it (a glass or a jar, 15 cm)."""


# ------------------------------------------------------------------------------------------------
# The room, as the planners need it.
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Support:
    """A surface things are picked from and put on (a counter, the table): its footprint and
    top height."""

    name: str
    rect: MapRect
    top_z: float

    @property
    def frame(self) -> Pose:
        """The support's frame: centre of its top, x along its rectangle's x."""
        return Pose(np.array([self.rect.cx, self.rect.cy, self.top_z]), yaw_quat(self.rect.yaw))


@dataclass(frozen=True)
class RoomMap:
    """What the robot knows of the room: the laser's static map, the movable table's outlines
    (its own frame), the drive's obstacles and the supports, for a table pose (map frame)."""

    laser: tuple[MapRect, ...]
    """What the laser sees of the room that never moves (walls, counter, cupboard)."""
    table_laser: tuple[MapRect, ...]
    """What it sees of the table and its chairs, in the table's frame."""
    table_nominal: np.ndarray
    """(x, y, yaw) of the table where the map has it."""
    table: np.ndarray
    """(x, y, yaw) of the table as the robot believes it now stands."""
    obstacles: tuple[MapRect, ...]
    supports: dict[str, Support]

    def support_under(self, xy: np.ndarray) -> Support:
        """The support whose footprint holds ``xy`` (nearest if none does)."""
        from lfd_bench.suites.household.learner.mobile import rect_distance

        return min(self.supports.values(), key=lambda s: float(rect_distance(s.rect, xy)[0]))


def _rect(box: Any) -> MapRect:
    return MapRect(float(box.center[0]), float(box.center[1]), float(box.half[0]),
                   float(box.half[1]), float(box.yaw))  # fmt: skip


def _planar(pose: Pose) -> np.ndarray:
    return np.array([pose.pos[0], pose.pos[1], quat_yaw(pose.quat)])


def _pose3(xyyaw: Sequence[float]) -> Pose:
    return Pose(np.array([xyyaw[0], xyyaw[1], 0.0]), yaw_quat(float(xyyaw[2])))


LASER_HEIGHT_M = 0.3
"""Height of the laser's plane (the robot's ``LASER_POS``): the boxes spanning it are mapped."""
CHAIR_BASE_HALF_M = 0.2
"""Half size of a chair's base under its seat, what the laser's plane cuts (the scene file's
``chair_*_base``: 0.4 m square under a 0.45 m seat); ``room.CHAIRS`` are the seats."""


def room_map(table: Sequence[float] | None = None) -> RoomMap:
    """The household room as the robot's map (:mod:`lfd_bench.suites.household.room`), the
    table at ``table`` (x, y, yaw; None: where the map has it)."""
    from lfd_bench.suites.household import room

    nominal = _planar(room.table_pose(None))
    where = nominal if table is None else np.asarray(table, dtype=float)
    table_pose = _pose3(where)
    static = tuple(
        _rect(b) for b in (*room.WALLS, room.COUNTER, room.CUPBOARD)
        if b.bottom <= LASER_HEIGHT_M <= b.top
    )  # fmt: skip
    chairs = tuple(replace_half(c, CHAIR_BASE_HALF_M) for c in room.CHAIRS)
    table_laser = tuple(_rect(b) for b in (*room.TABLE_LEGS, *chairs))
    supports = {
        "counter": Support("counter", _rect(room.COUNTER), room.COUNTER.top),
        "table": Support("table", _rect(room.TABLE.moved(table_pose)), room.TABLE.top),
        "shelf": Support("shelf", _rect(room.SHELF), room.SHELF.top),
        "tray": Support("tray", _rect(room.TRAY), room.TRAY.top),
    }
    return RoomMap(
        laser=static,
        table_laser=table_laser,
        table_nominal=nominal,
        table=where,
        obstacles=tuple(_rect(b) for b in room.obstacles(table_pose)),
        supports=supports,
    )


def replace_half(box: Any, half: float) -> Any:
    return replace(box, half=(half, half))


# ------------------------------------------------------------------------------------------------
# What a skill keeps per pick-and-place.
# ------------------------------------------------------------------------------------------------


IDENTITY_POSE = Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))


def _pose_list(p: Pose) -> list[float]:
    return [float(v) for v in p.to_array()]


@dataclass(frozen=True)
class PickPlace:
    """One pick-and-place of the program, relative to what it acts on."""

    object: str
    grasp_type: str
    """The demonstrated grasp's Cutkosky name."""
    posture: str
    """The robot hand's closing posture (its pre-shape is ``<posture>_pre`` when the hand has
    one, else ``open``)."""
    grasp_in_object: Pose
    """The robot TCP in the object's frame at the grasp (the mapped grasp, §4)."""
    approach_in_object: np.ndarray
    """Unit approach direction in the object's frame."""
    target: str
    """Support the object is put on."""
    place_in_support: Pose
    """The object's pose in the support's frame where it was put down."""
    transfer: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    """(N, 4) times and demonstrated wrist positions (support frame) of the transfer's end,
    relative to the wrist where the put-down began."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "object": self.object,
            "grasp_type": self.grasp_type,
            "posture": self.posture,
            "grasp_in_object": _pose_list(self.grasp_in_object),
            "approach_in_object": [float(v) for v in self.approach_in_object],
            "target": self.target,
            "place_in_support": _pose_list(self.place_in_support),
            "transfer": np.asarray(self.transfer, dtype=float).tolist(),
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> PickPlace:
        transfer = np.asarray(d.get("transfer", []), dtype=float).reshape(-1, 4)
        approach = np.asarray(d["approach_in_object"], dtype=float)
        if approach.shape != (3,) or not np.isfinite(approach).all():
            raise ValueError(f"approach of {d['object']!r} must be 3 finite numbers")
        return PickPlace(
            object=str(d["object"]),
            grasp_type=str(d["grasp_type"]),
            posture=str(d["posture"]),
            grasp_in_object=Pose.from_array(np.asarray(d["grasp_in_object"], dtype=float)),
            approach_in_object=approach / np.linalg.norm(approach),
            target=str(d["target"]),
            place_in_support=Pose.from_array(np.asarray(d["place_in_support"], dtype=float)),
            transfer=transfer,
        )


# ------------------------------------------------------------------------------------------------
# The robot's arm with its base parked.
# ------------------------------------------------------------------------------------------------


@cache
def _arm_planner(robot_name: str) -> CartesianPlanner:
    """A Cartesian planner of the arm's TCP on the robot alone, base and hand held at the
    reference (set per base pose): the base stands still while the arm works."""
    from lfd_bench.sim.robots import get_robot

    robot = get_robot(robot_name)
    model = robot_ik(robot_name).model
    arm = robot.arms[0]
    return CartesianPlanner(
        model, robot.tcp_site(arm.name), [f"{robot.prefix}/{j}" for j in arm.joints]
    )


def _base_qadr(model: mujoco.MjModel, robot: RobotSpec) -> np.ndarray:
    names = robot.joint_names[: len(robot.base_joints)]
    return np.array([model.jnt_qposadr[model.joint(n).id] for n in names])


def _arm_qadr(model: mujoco.MjModel, robot: RobotSpec) -> np.ndarray:
    names = robot.joint_names[len(robot.base_joints) :]
    return np.array([model.jnt_qposadr[model.joint(n).id] for n in names])


@cache
def _checker(model: mujoco.MjModel, qadr: tuple[int, ...], margin: float,
             ignore: tuple[str, ...] = ()) -> CollisionChecker:  # fmt: skip
    """One collision checker per process of some of the robot's joints in the scene (building
    one copies the model); its reference is set before every use. ``ignore``: objects left out
    (the one the hand carries: the reference still has it where it was seen)."""
    return CollisionChecker(model, qadr, margin=margin, self_margin=0.0,
                            ignore_bodies=[f"{n}/body" for n in ignore])  # fmt: skip


def platform_radius(model: mujoco.MjModel, root: int, arm_qadr: np.ndarray,
                    below: float = PLATFORM_BELOW_M) -> float:  # fmt: skip
    """Radius (m) of the platform about the base's axis: the collision geoms of the robot that
    no arm joint moves and that reach below ``below`` metres (what drives along the floor; the
    arm and the load above it are checked in 3D instead, as they may reach over furniture)."""
    from lfd_bench.sim.bodies import subtree_mask

    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    inside = subtree_mask(model, root)
    moved = np.zeros(model.nbody, dtype=bool)
    for adr in arm_qadr:
        j = int(np.flatnonzero(model.jnt_qposadr == adr)[0])
        moved |= subtree_mask(model, int(model.jnt_bodyid[j]))
    axis = data.xpos[root][:2]
    best = 0.0
    for g in range(model.ngeom):
        b = model.geom_bodyid[g]
        if not inside[b] or moved[b] or (model.geom_contype[g] == 0 and
                                         model.geom_conaffinity[g] == 0):  # fmt: skip
            continue
        if data.geom_xpos[g][2] - model.geom_rbound[g] > below:
            continue
        best = max(best, _horizontal_reach(model, data, g, axis))
    return best


def _horizontal_reach(model: mujoco.MjModel, data: mujoco.MjData, g: int, axis: np.ndarray
                      ) -> float:  # fmt: skip
    """How far (m) from a vertical axis through ``axis`` a geom reaches horizontally: exact for
    boxes (their corners), upright cylinders and spheres, the bounding sphere otherwise."""
    centre = data.geom_xpos[g]
    size = model.geom_size[g]
    kind = int(model.geom_type[g])
    rot = data.geom_xmat[g].reshape(3, 3)
    if kind == int(mujoco.mjtGeom.mjGEOM_BOX):
        signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)])
        corners = centre + (signs * size) @ rot.T
        return float(np.max(np.linalg.norm(corners[:, :2] - axis, axis=1)))
    if kind in (int(mujoco.mjtGeom.mjGEOM_CYLINDER), int(mujoco.mjtGeom.mjGEOM_CAPSULE)):
        ends = centre + np.outer((-1, 1), rot[:, 2] * size[1])
        return float(np.max(np.linalg.norm(ends[:, :2] - axis, axis=1)) + size[0])
    if kind == int(mujoco.mjtGeom.mjGEOM_SPHERE):
        return float(np.linalg.norm(centre[:2] - axis) + size[0])
    return float(np.linalg.norm(centre[:2] - axis) + model.geom_rbound[g])


@cache
def drive_tuck(robot_name: str) -> np.ndarray:
    """The arm's joints while the base drives or parks: the hand pointing down as at home but
    raised above counter and table height (:data:`TUCK_TCPS`, base frame), so the base can
    park close to furniture with the arm over it (the robot's home has the hand below the
    counter top); the first target with a solution clear of the robot's own body."""
    planner = _arm_planner(robot_name)
    robot = planner_robot(robot_name)
    home = robot.home_array[len(robot.base_joints) :]
    planner.set_reference(planner.model.qpos0.copy())
    down = planner.forward(home)
    checker = CollisionChecker(planner.model, planner.qadr, margin=ROBOT_CLEARANCE_M,
                               self_margin=0.0)  # fmt: skip
    checker.set_reference(planner.model.qpos0.copy())
    seeds = [home, *(home + np.eye(len(home))[1] * d for d in (-0.4, -0.8))]
    for target in TUCK_TCPS:
        for seed in seeds:
            try:
                q = planner.solve(Pose(np.asarray(target, dtype=float), down.quat), seed)
            except PlanningError:
                continue
            if checker.is_free(q):
                return q
    raise PlanningError(f"robot {robot_name!r}: no tucked arm pose above the furniture")


SEED_ITERS = 25
"""IK iterations each seed gets before the closest is solved on."""
SEED_ROT_M = 0.1
"""Metres of position error one radian of orientation error counts as when seeds are ranked."""
BASE_TRIES = 30
"""Base poses tried per grasp (or put-down) variant before the next variant."""
REACH_MARGIN_M = 0.02
"""The reach test keeps the wrist this much inside the stretched arm's length."""


@cache
def arm_geometry(robot_name: str) -> tuple[np.ndarray, float, float, float]:
    """For the reach test: the shoulder (the second arm joint's body, base frame), how far the
    wrist centre (the sixth joint's body) sits behind the TCP along the tool axis, and the
    shoulder-to-wrist distance of the stretched arm and of the arm folded as far as its elbow
    (the fourth joint) allows (a 7-DoF arm of the LWR's S-R-S kind)."""
    planner = _arm_planner(robot_name)
    robot = planner_robot(robot_name)
    m = planner.model
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)  # qpos0: the arm stretched straight up
    joints = robot.arms[0].joints
    body = [m.joint(f"{robot.prefix}/{j}").bodyid[0] for j in joints]
    shoulder, elbow = data.xpos[body[1]].copy(), data.xpos[body[3]].copy()
    wrist = data.xpos[body[min(5, len(body) - 1)]].copy()
    tcp = data.site_xpos[m.site(robot.tcp_site(robot.arms[0].name)).id]
    upper, fore = float(np.linalg.norm(elbow - shoulder)), float(np.linalg.norm(wrist - elbow))
    bend = float(np.max(np.abs(m.jnt_range[m.joint(f"{robot.prefix}/{joints[3]}").id])))
    folded = float(np.sqrt(upper**2 + fore**2 - 2 * upper * fore * np.cos(np.pi - bend)))
    return shoulder, float(np.linalg.norm(tcp - wrist)), upper + fore, folded


SEED_TCP = (0.6, 0.0, 1.0)
"""Where (base frame, m) the IK seeds put the TCP: in front of the platform at counter height."""
SEED_FRAMES = (
    np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]),  # fingers down
    np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),  # forward, hand x down
    np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),  # forward, hand x up
    np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]),  # forward, hand y across
)
"""Hand orientations (columns: the hand's x, y, z in the base frame) of the IK seeds."""


@cache
def ik_seeds(robot_name: str) -> tuple[np.ndarray, ...]:
    """Arm postures to start IK from when a target's orientation is far from the arm's: one
    per typical hand orientation (:data:`SEED_FRAMES`) at :data:`SEED_TCP`. Differential IK
    from a hand pointing down seldom finds one pointing forward."""
    from lfd_bench.geometry import mat_to_quat

    planner = _arm_planner(robot_name)
    robot = planner_robot(robot_name)
    home = robot.home_array[len(robot.base_joints) :]
    planner.set_reference(planner.model.qpos0.copy())
    out = []
    for frame in SEED_FRAMES:
        target = Pose(np.asarray(SEED_TCP, dtype=float), mat_to_quat(frame))
        for seed in (home, *out, drive_tuck(robot_name)):
            try:
                out.append(planner.solve(target, seed, max_iters=400))
                break
            except PlanningError:
                continue
    return tuple(out)


# ------------------------------------------------------------------------------------------------
# The trial planner.
# ------------------------------------------------------------------------------------------------


class TrialPlanner:
    """Builds one trial's plan segment by segment, tracking the plan vector, the base's believed
    pose (map frame) and its odometry command."""

    def __init__(self, ctx: PlanningContext, rng: np.random.Generator,
                 estimates: dict[str, Pose] | None = None) -> None:  # fmt: skip
        if ctx.model is None or ctx.qpos is None:
            raise PlanningError("the household planner needs the scene model; none was given")
        self.ctx, self.rng = ctx, rng
        self.room = room_map()
        self.robot = ctx.robot
        self.model = ctx.model
        self.nb = len(self.robot.base_joints)
        if self.nb != 3:
            raise PlanningError(f"robot {self.robot.name!r} has no mobile base")
        self.q = np.asarray(ctx.q_start, dtype=float).copy()
        self.tuck = drive_tuck(self.robot.name).copy()
        self.segments: list[Segment] = []
        self.placed: dict[str, Pose] = {}
        """Where the plan puts each object down (the frame of what goes on it next)."""
        self.info: dict[str, float] = {"drive_m": 0.0, "drive_rad": 0.0, "drives": 0.0}
        self.planner = _arm_planner(self.robot.name)
        self.root = self.model.body(f"{self.robot.prefix}/").id
        limits = self.robot.base
        assert limits is not None
        self.limits = DriveLimits(
            max_speed=limits.max_speed,
            max_yaw_rate=limits.max_yaw_rate or limits.max_speed,
            max_accel=limits.max_accel or rules.CART_ACCEL_M_S2 * 2.5,
            max_yaw_accel=limits.max_accel or 1.0,
        )
        self.qpos = np.asarray(ctx.qpos, dtype=float).copy()
        self.arm_qadr = _arm_qadr(self.model, self.robot)
        self.base_qadr = _base_qadr(self.model, self.robot)
        self.platform = platform_radius(self.model, self.root, self.arm_qadr)
        self.carrying: str | None = None
        self.estimates = dict(estimates or {})
        self._localise(self.estimates)

    # -- localisation ------------------------------------------------------------------------

    def _localise(self, estimates: dict[str, Pose]) -> None:
        """The base's map pose from the laser, from an odometry prior (the true pose plus
        dead-reckoning drift: what the platform would believe after driving in); the table's
        from the laser where it sees the table's legs and chairs, else from the trial's
        perception (the camera head's estimate, ``@table``), else where the map has it."""
        true = self.q[: self.nb].copy()  # the simulated world is the map; mount at the origin
        scan = scan_from_scene(
            self.model, self.qpos, f"{self.robot.prefix}/", self.robot.prefix, self.rng,
            max_range=8.0,
        )  # fmt: skip
        prior = odometry_prior(true, self.rng)
        static = map_segments(self.room.laser)
        found = localize(scan, static, prior)
        self.belief = found.pose
        table = locate_fixture(scan, found.pose, static, map_segments(self.room.table_laser),
                               self.room.table_nominal)  # fmt: skip
        self.info["table_beams"] = float(table.beams)
        self.info["table_by_laser"] = float(table.pose is not None)
        seen = estimates.get(fixture_key("table"))
        if table.pose is not None:
            self.room = room_map(table.pose)
        elif seen is not None:
            self.room = room_map(_planar(seen))
        self.info["table_from"] = 1.0 if table.pose is not None else 2.0 if seen else 0.0
        """Where the table's pose came from: 1 the laser, 2 the camera head, 0 the map."""
        err = found.pose - true
        # Reported, never planned with: how far the estimate is from the physics' pose.
        self.info["localisation_error_mm"] = float(np.hypot(err[0], err[1]) * 1000)
        self.info["localisation_error_deg"] = float(
            abs(np.degrees(np.arctan2(np.sin(err[2]), np.cos(err[2]))))
        )
        self.info["odometry_error_mm"] = float(np.hypot(*(prior[:2] - true[:2])) * 1000)

    # -- bookkeeping -------------------------------------------------------------------------

    def _add(self, segment: Segment) -> None:
        self.segments.append(segment)
        if isinstance(segment, ArmSegment | GuardedSegment):
            self.q = segment.q[-1].copy()

    @property
    def q_arm(self) -> np.ndarray:
        return self.q[self.nb :].copy()

    def _reference(self, base_map: np.ndarray, q_arm: np.ndarray | None = None) -> None:
        """Put the arm planner's (and collision checks') base at a map pose."""
        m = self.planner.model
        ref = m.qpos0.copy()
        ref[_base_qadr(m, self.robot)] = base_map
        if q_arm is not None:
            ref[_arm_qadr(m, self.robot)] = q_arm
        self.planner.set_reference(ref)

    def put(self, name: str, pose: Pose) -> None:
        """From now on the planners' world has the object where the plan put it down."""
        m = self.model
        free = [j for j in range(m.njnt) if int(m.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_FREE)
                and m.body(int(m.jnt_bodyid[j])).name.startswith(f"{name}/")]  # fmt: skip
        if not free:
            return
        adr = int(m.jnt_qposadr[free[0]])
        self.qpos[adr : adr + 3] = pose.pos
        self.qpos[adr + 3 : adr + 7] = pose.quat

    def motion(self) -> rules.ArmMotion:
        """Cartesian moves with the base parked where it now is (believed pose)."""
        self._reference(self.belief)
        return rules.ArmMotion(self.planner, self.q[: self.nb].copy(),
                               self.robot.max_joint_velocity)  # fmt: skip

    # -- reaching ----------------------------------------------------------------------------

    def reach(self, base: np.ndarray, poses: Sequence[Pose], q_init: np.ndarray
              ) -> list[np.ndarray] | None:  # fmt: skip
        """The arm's joints at each hand pose with the base at ``base`` (map frame), each
        warm-started from the last, or None where one is out of reach or collides."""
        if not self._within_reach(base, poses):
            self._why["out of the arm's reach"] += 1
            return None
        if not self.robot_free(base, self.q_arm):
            self._why["parked robot collides"] += 1
            return None
        self._reference(base)
        qs = []
        q = np.asarray(q_init, dtype=float)
        for k, pose in enumerate(poses):
            if k == 0:  # from afar: the seed (and the arm's typical postures) that gets closest
                q = self._best_seed(pose, (q, *ik_seeds(self.robot.name)))
            try:
                q = self.planner.solve(pose, q)
            except PlanningError:
                self._why[f"IK fails at hand pose {k}"] += 1
                return None
            qs.append(q)
        if not self._arm_free(base, qs[0]):
            self._why["arm collides at the first hand pose"] += 1
            return None
        return qs

    def _best_seed(self, pose: Pose, seeds: Sequence[np.ndarray]) -> np.ndarray:
        """The seed whose first :data:`SEED_ITERS` IK iterations get the hand nearest ``pose``
        (position error plus :data:`SEED_ROT_M` per radian), advanced that far: one full solve
        instead of one per seed (differential IK from a hand pointing down seldom finds one
        pointing forward; most seeds' failures cost the full iteration budget)."""
        best, best_err = np.asarray(seeds[0], dtype=float), np.inf
        for seed in seeds:
            q, pos_err, rot_err = self.planner._solve(pose, np.asarray(seed, dtype=float),
                                                      SEED_ITERS)  # fmt: skip
            err = pos_err + SEED_ROT_M * rot_err
            if err < best_err:
                best, best_err = q, err
        return best

    def _within_reach(self, base: np.ndarray, poses: Sequence[Pose]) -> bool:
        """A cheap test before any IK: every hand pose's wrist centre between the folded and
        the stretched arm's shoulder-to-wrist distance from the shoulder (:func:`arm_geometry`)."""
        shoulder, wrist_back, length, folded = arm_geometry(self.robot.name)
        c, s = np.cos(base[2]), np.sin(base[2])
        at = np.array([base[0] + c * shoulder[0] - s * shoulder[1],
                       base[1] + s * shoulder[0] + c * shoulder[1], shoulder[2]])  # fmt: skip
        for pose in poses:
            wrist = np.asarray(pose.pos) - pose.rotation[:, 2] * wrist_back
            d = float(np.linalg.norm(wrist - at))
            if d > length - REACH_MARGIN_M or d < folded + REACH_MARGIN_M:
                return False
        return True

    def robot_free(self, base: np.ndarray, q_arm: np.ndarray) -> bool:
        """Is the whole robot (base at a map pose, arm at ``q_arm``) clear of the scene by
        :data:`ROBOT_CLEARANCE_M` (the carried object left out)?"""
        checker = self._robot_checker()
        return checker.is_free(np.concatenate([base, q_arm]))

    def _robot_checker(self) -> CollisionChecker:
        ignore = () if self.carrying is None else (self.carrying,)
        qadr = tuple(int(a) for a in (*self.base_qadr, *self.arm_qadr))
        checker = _checker(self.model, qadr, ROBOT_CLEARANCE_M, ignore)
        checker.set_reference(self.qpos)
        return checker

    def _arm_free(self, base: np.ndarray, q_arm: np.ndarray, ignore: str | None = None) -> bool:
        qpos = self.qpos.copy()
        qpos[self.base_qadr] = base
        checker = _checker(self.model, tuple(int(a) for a in self.arm_qadr), ARM_CLEARANCE_M)
        checker.set_reference(qpos)
        return checker.is_free(q_arm)

    def base_for(self, support: Support, poses: Sequence[Pose], q_init: np.ndarray,
                 max_tries: int = 40) -> tuple[np.ndarray, list[np.ndarray]]:  # fmt: skip
        """A base pose beside ``support`` from which the arm reaches every hand pose."""
        sweet = self._sweet_spot()
        _, wrist_back, _, _ = arm_geometry(self.robot.name)
        # The wrists, not the TCPs, say where the base must stand: a hand held level puts its
        # TCP a hand's length ahead of the wrist, one pointing down right under it.
        targets = np.array([(p.pos - p.rotation[:, 2] * wrist_back)[:2] for p in poses])
        space = self.space(self.platform)
        self._why: Counter[str] = Counter()
        try:
            pose, qs = choose_base_pose(
                support.rect,
                targets,
                space,
                sweet,
                lambda b: self.reach(b, poses, q_init),
                max_tries=max_tries,
            )
        except PlanningError as exc:
            why = ", ".join(f"{n}x {w}" for w, n in self._why.most_common(3))
            raise PlanningError(f"{exc} ({why})") from None
        return pose, qs  # type: ignore[return-value]

    def _sweet_spot(self) -> np.ndarray:
        """Where (base frame, xy) the wrist is most comfortable: ahead of the shoulder by the
        middle of the arm's folded and stretched shoulder-to-wrist distances."""
        shoulder, _, length, folded = arm_geometry(self.robot.name)
        return np.array([shoulder[0] + 0.5 * (length + folded), shoulder[1]])

    def space(self, radius: float) -> FreeSpace:
        return FreeSpace(self.room.obstacles, radius)

    # -- motions -----------------------------------------------------------------------------

    def hand(self, segment: HandSegment) -> None:
        self._add(segment)

    def joint_move(self, name: str, q_arm_goal: np.ndarray, check: bool = True) -> None:
        """The arm from where it is to ``q_arm_goal`` in joint space, base parked: straight if
        clear, else RRT-Connect."""
        start, goal = self.q_arm, np.asarray(q_arm_goal, dtype=float)
        if np.max(np.abs(goal - start)) < 1e-4:
            return
        path = np.stack([start, goal])
        if check:
            qpos = self.qpos.copy()
            qpos[self.base_qadr] = self.belief
            checker = _checker(self.model, tuple(int(a) for a in self.arm_qadr), ARM_CLEARANCE_M)
            checker.set_reference(qpos)
            if not checker.is_free(start):  # the hand leaving what it just let go of
                self.info["unchecked_moves"] = self.info.get("unchecked_moves", 0.0) + 1.0
            elif not checker.segment_free(start, goal, 0.05):
                lo, hi = checker.joint_limits()
                path = rrt_connect(checker, start, goal, lo, hi, self.rng, max_iters=800)
        t, q = retime(path, JOINT_MOVE_SPEED * self.robot.max_joint_velocity, 0.02,
                      stop_at_waypoints=True)  # fmt: skip
        if len(t) < 2:
            return
        base = np.tile(self.q[: self.nb], (len(t), 1))
        self._add(ArmSegment(name, t, np.concatenate([base, q], axis=1)))

    def drive(self, name: str, goal: np.ndarray) -> None:
        """Drive the base (arm held as it is) to a map pose, drivable, its platform clear of
        the furniture's footprints and the whole robot clear in 3D along the way."""
        drive = plan_drive(self.belief, goal, self.space(self.platform), self.limits)
        checker = self._robot_checker()
        last = None
        for pose in drive.poses:
            if last is not None and (np.linalg.norm(pose[:2] - last[:2]) < DRIVE_CHECK_M
                                     and abs(pose[2] - last[2]) < DRIVE_CHECK_RAD):  # fmt: skip
                continue
            last = pose
            q = np.concatenate([pose, self.q_arm])
            if not checker.is_free(q):
                hits = ", ".join(f"{a}-{b}" for a, b, _ in checker.contacts(q)[:2])
                raise PlanningError(
                    f"{name}: the robot would touch {hits} at {np.round(pose, 2).tolist()}"
                )
        t, q_map = base_trajectory(drive, self.q_arm)
        q = q_map.copy()
        q[:, : self.nb] = odometry_command(self.q[: self.nb], self.belief, q_map[:, : self.nb])
        self._add(ArmSegment(name, t, q))
        self.belief = np.asarray(drive.poses[-1], dtype=float).copy()
        self.info["drive_m"] += drive.distance_m
        self.info["drive_rad"] += drive.rotation_rad
        self.info["drives"] += 1

    def carry_pose(self, hand_world: Pose) -> np.ndarray:
        """Arm joints that bring a held load in over the platform: the tucked hand's position
        (or near it) with the hand's orientation relative to the base kept, so the load stays
        as it was lifted."""
        self._reference(self.belief)
        tucked = self.planner.forward(self.tuck)
        base_pose = Pose(np.array([*self.belief[:2], 0.0]), yaw_quat(self.belief[2]))
        in_base = base_pose.inverse() @ hand_world
        tuck_in_base = base_pose.inverse() @ tucked
        for offset in CARRY_OFFSETS:
            target = base_pose @ Pose(tuck_in_base.pos + offset, in_base.quat)
            for seed in (self.q_arm, self.tuck):
                try:
                    q = self.planner.solve(target, seed)
                except PlanningError:
                    continue
                if self.robot_free(self.belief, q):
                    return q
        raise PlanningError("no arm pose carries the load over the platform")

    def plan(self) -> Plan:
        return Plan(tuple(self.segments), dict(self.info))


# ------------------------------------------------------------------------------------------------
# The macro-ops program on the robot.
# ------------------------------------------------------------------------------------------------


def pre_posture(robot: RobotSpec, posture: str) -> str:
    """The pre-shape of a closing posture: ``<posture>_pre`` if the hand has it, else ``open``."""
    return f"{posture}_pre" if f"{posture}_pre" in robot.hand.postures else "open"


HAND_TURNS = {"tripod": 3, "circular": 3}
"""Closing postures of the Barrett-like hand that look the same turned about the approach axis:
with the spread at 60 deg its three fingers stand 120 deg apart (robot.py's ``SPREAD_TRIPOD``),
so a third of a turn is the same grasp."""
GRASP_RAISES_M = (0.0, 0.02)
"""Heights (m, along the object's z) the mapped grasp is tried at, the demonstrated first."""
OBJECT_TURNS = 8
"""Headings tried about a round object's axis (``yaw_symmetry = 0``): every 45 deg."""


def _turns(n: int) -> list[float]:
    """Angles of an n-fold symmetry, nearest the demonstrated first (0, +, -, ...)."""
    steps = [0, *(k * sign for k in range(1, n // 2 + 1) for sign in (1, -1))]
    seen, out = set(), []
    for k in steps:
        a = float(np.arctan2(np.sin(2 * np.pi * k / n), np.cos(2 * np.pi * k / n)))
        if round(a, 6) not in seen:
            seen.add(round(a, 6))
            out.append(a)
    return out


def grasp_variants(action: PickPlace, yaw_symmetry: int) -> list[tuple[Pose, np.ndarray]]:
    """The mapped grasp and the grasps that are the same to the object and the hand: turned
    about a symmetric object's axis, and about the approach axis of a symmetric closing
    posture, the demonstrated one first, then all of them raised a little
    (:data:`GRASP_RAISES_M`). Our addition (the paper maps one grasp): the robot stands where it
    can, not where the person stood, a round cup is the same cup turned, and the robot's palm is
    thicker than the person's, so a hand held level at the person's height can hit the
    counter. Each comes with its approach direction in the object's frame."""
    object_turns = _turns(OBJECT_TURNS if yaw_symmetry == 0 else max(1, yaw_symmetry))
    hand_turns = _turns(HAND_TURNS.get(action.posture, 1))
    out = []
    for dz in GRASP_RAISES_M:
        for yaw in object_turns:
            for roll in hand_turns:
                turn_obj = Pose(np.array([0.0, 0.0, dz]), yaw_quat(yaw))
                turn_hand = Pose(np.zeros(3), _about_z(roll))
                rel = turn_obj @ action.grasp_in_object @ turn_hand
                out.append((rel, turn_obj.rotation @ action.approach_in_object))
    return out


def _about_z(angle: float) -> np.ndarray:
    return yaw_quat(angle)


def pre_grasp_distance(rel: Pose, approach: np.ndarray) -> float:
    """How far back along the approach the pre-grasp stands from the grasp (m): PRE_GRASP_M,
    plus however far the grasp's TCP goes past the object's origin along the approach. A side
    wrap's TCP (the pinch point, 10 cm out from the palm) ends 7 cm past the glass's axis; 12 cm
    back from there the straight pre-shaped fingertips, 2 cm past the TCP, stood inside the
    glass's wall, and the move to the pre-grasp clipped its rim with F3 (127 N, seed 7 with 5 mm
    perception noise)."""
    a = np.asarray(approach, dtype=float)
    depth = float(np.asarray(rel.pos, dtype=float) @ (a / np.linalg.norm(a)))
    return PRE_GRASP_M + max(0.0, depth)


def backed_off(hand: Pose, back: float, up: float) -> Pose:
    """The hand moved back along its approach (its z axis) by ``back`` and raised until it is
    ``up`` above where it was (a hand that came from above is raised by the back-off itself)."""
    a = hand.rotation[:, 2]
    pos = np.asarray(hand.pos) - a * back
    rise = pos[2] - hand.pos[2]
    return Pose(pos + (0.0, 0.0, max(0.0, up - rise)), hand.quat)


def pick(tp: TrialPlanner, action: PickPlace, obj: Pose, yaw_symmetry: int = 1) -> Pose:
    """Drive to the object's support, pre-shape, approach (guarded), grasp, retract, carry.
    Returns the grasp used (the TCP in the object's frame: one of :func:`grasp_variants`)."""
    support = tp.room.support_under(obj.pos[:2])
    tp.joint_move("tuck", tp.tuck)
    failures = []
    for rel, approach in grasp_variants(action, yaw_symmetry):
        grasp = obj @ rel
        a = obj.rotation @ approach
        pre = Pose(grasp.pos - a * pre_grasp_distance(rel, approach), grasp.quat)
        lift = backed_off(grasp, LIFT_BACK_M, LIFT_UP_M)
        try:
            base, (q_pre, _q_grasp, _q_lift) = tp.base_for(support, (pre, grasp, lift), tp.tuck,
                                                           max_tries=BASE_TRIES)  # fmt: skip
            break
        except PlanningError as exc:
            failures.append(str(exc))
    else:
        raise PlanningError(f"pick {action.object}: {failures[0]}")
    tp.drive(f"drive to {support.name}", base)
    tp.hand(HandSegment("pre-shape", pre_posture(tp.robot, action.posture), rules.GRASP_S))
    tp.joint_move("to pre-grasp", q_pre)
    motion = tp.motion()
    tp._add(rules.settle(motion, tp.q_arm))
    tp._add(rules.approach(motion, tp.q_arm, pre, grasp))
    # The approach may have stopped short: the executor shifts the next segment to start where
    # the arm really is.
    tp.hand(rules.grasp(action.posture))
    tp.carrying = action.object
    tp._add(motion.line("lift", tp.q_arm, grasp, lift))
    tp.joint_move("carry", tp.carry_pose(lift), check=False)
    return rel


def place(tp: TrialPlanner, action: PickPlace, grasp_in_object: Pose, yaw_symmetry: int = 1,
          follow_transfer: bool = True, guarded: bool = True, chunked: bool = True,
          ) -> None:  # fmt: skip
    """Drive to the target support, follow the chunked transfer, lower (guarded), open,
    retract, tuck. A round object may be put down turned about its axis (the hand then comes
    from where the robot can stand)."""
    if action.target in tp.placed:  # an object put down before (a saucer): where it was put
        frame = tp.placed[action.target]
        support = tp.room.support_under(frame.pos[:2])
    elif action.target in tp.room.supports:
        support = tp.room.supports[action.target]
        frame = support.frame
    elif action.target in tp.estimates:  # an object the plan has not moved: where it was seen
        frame = _upright(tp.estimates[action.target])
        support = tp.room.support_under(frame.pos[:2])
    else:
        raise PlanningError(f"no support {action.target!r} in the room map")
    demo_goal = frame @ action.place_in_support
    turns = _turns(OBJECT_TURNS) if yaw_symmetry == 0 else [0.0]
    failures = []
    options = [(yaw, follow) for follow in dict.fromkeys((follow_transfer, False)) for yaw in turns]
    for yaw, follow in options:
        goal_obj = Pose(demo_goal.pos, (Pose(np.zeros(3), yaw_quat(yaw)) @ demo_goal).quat)
        hand = goal_obj @ grasp_in_object
        above = Pose(hand.pos + (0.0, 0.0, ABOVE_PLACE_M), hand.quat)
        release = backed_off(hand, RELEASE_BACK_M, RELEASE_UP_M)
        waypoints = transfer_waypoints(action, frame, above, chunked) if follow else []
        poses = [*(p for p, _ in waypoints), above, hand, release]
        try:
            base, qs = tp.base_for(support, poses, tp.q_arm, max_tries=BASE_TRIES)
            break
        except PlanningError as exc:
            failures.append(str(exc))
    else:
        raise PlanningError(f"place {action.object}: {failures[0]}")
    if follow_transfer and not follow:  # the demonstrated transfer is out of reach: straight in
        tp.info["transfers_dropped"] = tp.info.get("transfers_dropped", 0.0) + 1.0
    tp.drive(f"drive to {support.name}", base)
    tp.joint_move("to transfer", qs[0], check=False)
    motion = tp.motion()
    start = poses[0]
    for i, (point, speed) in enumerate(waypoints[1:] + [(above, rules.MOVE_SPEED_M_S)]):
        if np.linalg.norm(point.pos - start.pos) < 1e-3:
            continue
        tp._add(motion.line(f"transfer {i + 1}", tp.q_arm, start, point, speed))
        start = point
    if guarded:
        tp._add(rules.settle(motion, tp.q_arm))
        tp._add(rules.place(motion, tp.q_arm, above, hand))
    else:
        tp._add(motion.line("put down", tp.q_arm, above, hand))
    tp.hand(rules.release())
    tp.carrying = None
    tp._add(motion.line("retract", tp.q_arm, hand, release))
    tp.placed[action.object] = goal_obj
    tp.put(action.object, goal_obj)
    tp.joint_move("tuck", tp.tuck)


def transfer_waypoints(action: PickPlace, frame: Pose, above: Pose, chunked: bool = True
                       ) -> list[tuple[Pose, float]]:  # fmt: skip
    """The demonstrated transfer's end, chunked by direction and speed (§4), as hand poses
    ending at ``above`` (the put-down's start), each with its chunk's speed; unchunked
    (``chunked=False``, the replay baseline): every resampled point, at the path's speed."""
    tr = np.asarray(action.transfer, dtype=float)
    if len(tr) < 3:
        return [(above, rules.MOVE_SPEED_M_S)]
    points = tr[:, 1:] @ frame.rotation.T  # support axes -> world, from the put-down's start
    near = np.linalg.norm(points, axis=1) <= TRANSFER_REACH_M
    first = int(np.argmax(near)) if near.any() else len(points) - 1
    t, p = tr[first:, 0], points[first:]
    if len(t) < 3:
        return [(above, rules.MOVE_SPEED_M_S)]
    if not chunked:
        t, resampled = rules.resample_path(t, p, REPLAY_STEP_M)
        speeds = np.linalg.norm(np.diff(resampled, axis=0), axis=1) / np.maximum(np.diff(t), 1e-6)
        out = [(Pose(above.pos + resampled[0], above.quat), rules.MOVE_SPEED_M_S)]
        out += [(Pose(above.pos + r, above.quat), float(np.clip(v, 0.03, TRANSFER_SPEED_M_S)))
                for r, v in zip(resampled[1:], speeds, strict=True)]  # fmt: skip
        out[-1] = (above, out[-1][1])
        return out
    resampled, chunks = rules.chunk_transfer(t, p)
    out = [(Pose(above.pos + resampled[0], above.quat), rules.MOVE_SPEED_M_S)]
    for c in chunks:
        out.append((Pose(above.pos + resampled[c.end], above.quat),
                    float(min(max(c.speed_m_s, 0.03), TRANSFER_SPEED_M_S))))  # fmt: skip
    out[-1] = (above, out[-1][1])
    return out


@dataclass
class MacroOpsSkill:
    """The program: the macro-operator tree and its pick-and-places, in the tree's order."""

    tree: dict[str, Any]
    actions: list[PickPlace]
    skipped: list[str] = field(default_factory=list)
    """Actions of the demonstration left out of the program, and why (reported, not planned)."""

    def plan(self, estimates: dict[str, Pose], ctx: PlanningContext, rng: np.random.Generator
             ) -> Plan:  # fmt: skip
        tp = TrialPlanner(ctx, rng, estimates)
        for action in self.actions:
            if action.object not in estimates:
                raise PlanningError(f"{action.object} was not perceived")
            obj = _upright(estimates[action.object])
            symmetry = ctx.task.object(action.object).yaw_symmetry
            used = pick(tp, action, obj, symmetry)
            place(tp, action, used, symmetry)
        return tp.plan()

    def describe(self) -> str:
        lines = ["macro-operator program:"]
        lines += [f"(left out: {why})" for why in self.skipped]
        for i, a in enumerate(self.actions, 1):
            lines.append(f"{i}. pick {a.object} ({a.grasp_type} -> {a.posture}), place on "
                         f"{a.target}")  # fmt: skip
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        return {"tree": self.tree, "actions": [a.to_dict() for a in self.actions],
                "skipped": list(self.skipped)}  # fmt: skip


def _upright(pose: Pose) -> Pose:
    return Pose(np.asarray(pose.pos, dtype=float), yaw_quat(quat_yaw(pose.quat)))


# ------------------------------------------------------------------------------------------------
# Fitting: the analysis pipeline.
# ------------------------------------------------------------------------------------------------


def demo_table(task: TaskSpec) -> Pose:
    """The table's pose in the demonstration (the task's fixture offset the demonstrator set
    the room up with)."""
    from lfd_bench.sim.placement import demo_placement, fixture_key
    from lfd_bench.suites.household import room

    return room.table_pose(demo_placement(task).get(fixture_key("table")))


def demo_supports(table: Pose) -> tuple[Any, ...]:
    """The furniture tops of the demonstration's room (for the analysis' "what it stood on")."""
    from lfd_bench.suites.household import room

    return (room.COUNTER, room.TRAY, room.TABLE.moved(table), room.SHELF)


def analyse(demo: Demonstration, task: TaskSpec) -> tuple[Any, Any]:
    """The analysis helper's pipeline on one demonstration: preprocess, segment, grasp phases,
    classify and map (:func:`.analysis.analyse`), the supervisor's review and the corrected
    re-analysis (§5), and the macro-operator tree (§3, Fig. 3). Returns the corrected
    analysis and the tree."""
    from lfd_bench.suites.household.learner.analysis import analyse as run_analysis
    from lfd_bench.suites.household.learner.macro_ops import build_tree
    from lfd_bench.suites.household.learner.supervisor import (
        corrected_analysis,
        hypotheses_of,
        review,
    )

    surfaces = demo_supports(demo_table(task))
    analysis = run_analysis(demo, surfaces)
    truth = demo.meta.get("truth/actions")
    if truth:
        analysis = corrected_analysis(analysis, review(hypotheses_of(analysis), truth))
    return analysis, build_tree(analysis, task.id)


@cache
def tcp_in_palm(robot_name: str) -> Pose:
    """The TCP site's pose in the palm site's frame (power grasps are mapped palm to palm, §4;
    the IK moves the TCP)."""
    planner = _arm_planner(robot_name)
    m = planner.model
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    robot = planner_robot(robot_name)
    prefix = robot.gripper_prefix(robot.arms[0].name)

    def site(name: str) -> Pose:
        i = m.site(prefix + name).id
        return Pose.from_matrix(data.site_xmat[i].reshape(3, 3), data.site_xpos[i])

    return site("palm").inverse() @ site(robot.hand.tcp_site)


def planner_robot(robot_name: str) -> RobotSpec:
    from lfd_bench.sim.robots import get_robot

    return get_robot(robot_name)


def _support_frame(name: str, table: Pose, placed: dict[str, Pose]) -> Pose | None:
    """A support's frame in the demonstration: a piece of furniture's (:class:`Support`), or
    an object's pose where the demonstration left it (a saucer the cup goes on)."""
    if name in placed:
        return placed[name]
    room = room_map(_planar(table))
    support = room.supports.get(name)
    return None if support is None else support.frame


APPROACH_WINDOW_S = 0.3
"""The demonstrated approach direction is the wrist's motion over this last stretch before the
grasp (the reach's final, slow part)."""
MIN_APPROACH_M = 0.01
"""Shorter than this, that motion is noise: the hand's tool axis is taken instead."""


def demo_approach(pre: Any, a: Any, tcp: Pose, obj: Pose) -> np.ndarray:
    """§4's "main approach direction vector" of one grasp, in the object's frame: where the
    demonstrated wrist moved over the last :data:`APPROACH_WINDOW_S` before the grasp (the
    mapped hand's tool axis where it hardly moved). A rim pinch is slid in from the side even
    though the hand's axis points down at the rim."""
    t0 = a.interval.t_grasp
    i1 = int(np.searchsorted(pre.t, t0))
    i0 = int(np.searchsorted(pre.t, t0 - APPROACH_WINDOW_S))
    if 0 <= i0 < i1 < len(pre.t):
        move = pre.wrist[i1, :3] - pre.wrist[i0, :3]
        if np.linalg.norm(move) >= MIN_APPROACH_M:
            return obj.rotation.T @ (move / np.linalg.norm(move))
    return tcp.rotation[:, 2]


CENTRE_VERTICAL_COS = 0.7
"""An approach whose direction is within 45 deg of the vertical comes from above (then the whole
horizontal offset of a power grasp is taken out, not only the sideways one)."""


def centred_on_axis(tcp: Pose, approach: np.ndarray) -> Pose:
    """A prismatic power grasp's TCP (in the object's frame, z up its axis) moved onto the
    object's axis across the approach: the depth along the approach and the height are kept,
    the sideways offset is taken out (from above: all of the horizontal offset).

    The person's palm centre sits off the axis of what it wraps (the thumb side of a hand is
    thicker, the fingers curl unevenly); the Barrett's straight pre-shaped fingers stand about
    8.6 cm apart across its closing plane and clear an 8 cm glass only when centred on it: the
    demonstrated 2.3 cm sideways offset put F3's tip onto the glass 7 cm before the grasp pose
    (seed 7, 20 N, the glass shoved 5 cm along the counter). The robot's hand closes
    symmetrically about its tool axis, so the axis through the object's is its centred grasp
    (our addition; the paper maps the palm with a fixed transform, §4)."""
    p = np.asarray(tcp.pos, dtype=float).copy()
    a = np.asarray(approach, dtype=float)
    a_h = np.array([a[0], a[1], 0.0])
    n = float(np.linalg.norm(a_h))
    if n < 1e-9 or abs(a[2]) / float(np.linalg.norm(a)) > CENTRE_VERTICAL_COS:
        p[:2] = 0.0
    else:
        u = a_h / n
        p[:2] = float(p[:2] @ u[:2]) * u[:2]
    return Pose(p, tcp.quat)


def actions_from(analysis: Any, task: TaskSpec, skipped: list[str] | None = None
                 ) -> list[PickPlace]:  # fmt: skip
    """One :class:`PickPlace` per analysed action with an object, a mapped grasp and a support
    it was put on, in the demonstration's (the tree's) order; why the others were left out is
    appended to ``skipped``."""
    skipped = [] if skipped is None else skipped
    table = demo_table(task)
    pre = analysis.pre
    out: list[PickPlace] = []
    placed: dict[str, Pose] = {}
    for a in analysis.actions:
        if a.obj is None or a.mapped is None or a.mapped.hand_pose_object is None:
            skipped.append(f"grasp at {a.interval.t_grasp:.2f} s: no object or no mapped grasp")
            continue
        if a.pose_after is None:
            skipped.append(f"{a.obj}: not seen after its release")
            continue
        if a.pose_before is not None:
            # A supervisor may name an object the camera saw stay put (the person's hand closed
            # on it and let go, but never carried it): nothing was demonstrated to copy, and
            # re-enacting a put-back where it stood has only risk (a rim grasp that does not
            # hold drops it; seed 7: a plate hit with 60 N).
            moved = float(np.linalg.norm(np.asarray(a.pose_after)[:3]
                                         - np.asarray(a.pose_before)[:3]))  # fmt: skip
            if moved <= MOVED_M:
                skipped.append(f"{a.obj}: not moved by the demonstration ({100 * moved:.1f} cm)")
                continue
        hand = Pose.from_array(np.asarray(a.mapped.hand_pose_object, dtype=float))
        tcp = hand @ tcp_in_palm(task.robot) if a.mapped.power else hand
        frame = _support_frame(a.support_after, table, placed)
        if frame is None:  # put down on nothing the room knows: no goal to carry it to
            skipped.append(f"{a.obj}: put on {a.support_after!r}, no furniture nor object placed")
            continue
        after = Pose.from_array(np.asarray(a.pose_after, dtype=float))
        before = Pose.from_array(np.asarray(a.pose_before if a.pose_before is not None
                                            else a.pose_after, dtype=float))  # fmt: skip
        approach = demo_approach(pre, a, tcp, before)
        if a.mapped.power and a.mapped.posture == "prismatic":  # (circular: the circle site)
            tcp = centred_on_axis(tcp, approach)
        end = a.t_contact_table or a.interval.t_release
        m = (pre.t >= a.interval.t_grasp) & (pre.t <= end)
        wrist = pre.wrist[m, :3]
        rel = (wrist - wrist[-1]) @ frame.rotation if len(wrist) else np.zeros((0, 3))
        transfer = (
            np.column_stack([pre.t[m] - pre.t[m][0], rel]) if len(wrist) else np.zeros((0, 4))
        )
        out.append(PickPlace(
            object=a.obj, grasp_type=a.grasp_type, posture=a.mapped.posture,
            grasp_in_object=tcp, approach_in_object=approach,
            target=a.support_after, place_in_support=frame.inverse() @ after,
            transfer=transfer,
        ))  # fmt: skip
        placed[a.obj] = after
    return out


@register("macro-ops")
class MacroOpsLearner:
    """Macro operators from a glove demonstration, mapped to ALBERT (Ehrenmann et al. 2002)."""

    name = "macro-ops"
    needs = frozenset({caps.GLOVE, caps.FINGERTIP_FORCES, caps.HAND_POSES, caps.OBJECT_POSES})
    robots = ("albert",)  # a base, one arm and a three-finger hand: built for ALBERT

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> MacroOpsSkill:
        if not demos:
            raise InvalidDemoFileError(f"macro-ops needs a demonstration of {task.id}")
        analysis, tree = analyse(demos[0], task)
        skipped: list[str] = []
        actions = actions_from(analysis, task, skipped)
        if not actions:
            raise InvalidDemoFileError(
                f"demonstration of {task.id} gives no pick-and-place the robot can do"
                + (f" ({'; '.join(skipped)})" if skipped else "")
            )
        return MacroOpsSkill(tree.to_dict(), actions, skipped)

    def skill_from_dict(self, data: dict[str, Any], task: TaskSpec) -> MacroOpsSkill:
        return MacroOpsSkill(dict(data["tree"]), [PickPlace.from_dict(a) for a in data["actions"]],
                             [str(x) for x in data.get("skipped", [])])  # fmt: skip


__all__ = [
    "MacroOpsLearner",
    "MacroOpsSkill",
    "PickPlace",
    "RoomMap",
    "Support",
    "TrialPlanner",
    "compose2",
    "pick",
    "place",
]
