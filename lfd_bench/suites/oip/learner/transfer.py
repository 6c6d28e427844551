"""Task transfer and execution planning of an OIP (seeds/001, §VI): a program becomes a plan.

At a trial the program is grounded in what perception found: every pose of the program is
relative to an object, so it is mapped through that object's *estimated* box pose. Then, step by
step and arm by arm (the paper's synchronised slices):

* **grasp**: the grasp planner (:mod:`lfd_bench.planning.grasps`) scores candidates on the
  object's surface cloud with the paper's terms (antipodality, collisions with the object and
  the table, closeness to the demonstrated wrist, reachability of the arm's later poses with
  this grasp, relaxed about the axis of round objects); the arm moves to the pre-grasp pose and
  straight in, then the gripper closes;
* **move**: the held object's goal is the demonstrated pose relative to the reference object
  (the held object's own start pose when it is its own reference); the gripper goal follows from
  the grasp chosen. A straight Cartesian line is tried first; if IK fails on it or it collides,
  RRT-Connect over MuJoCo collision checks plans in joint space instead;
* **follow**: the demonstrated trajectory, relative to its reference, is tracked through IK and
  must be free of collisions (the carried object included) except with its reference, grazing
  no deeper than ``FOLLOW_TOUCH_M``; a follow the demonstration ended with the objects touching
  (a box pushed against another) is bent over its last centimetres to close the gap perception
  left (:func:`close_contact`);
* **ungrasp**: the gripper opens and the arm backs off along its approach and up (or, where it
  cannot reach that, up only, back only, or less of both: ``RETREATS``).

The open gripper's way to a pre-grasp keeps ``APPROACH_CLEARANCE_M`` from everything but its own
links: at top speed the servos cut corners, and a finger grazing a cup flings it off the table.

Each arm's motion in a step is retimed within the joint speed limit (the follow keeps the
demonstration's pace unless that is too fast: then it is slowed as a whole, the paper's slowdown
factor), and the two arms are synchronised slice by slice into one joint trajectory (an arm that
moves only in a later slice holds where the step found it until then). Each arm is
planned against the other arm's end-of-step joints, so the synchronised slice is then checked as a
whole: both arms' joints interpolated together, every sample tested for arm-arm contact. When the
arms would touch, the step is planned again with a held round object turned about its axis (the
paper's way out: "because the tool used in our experiments is radially symmetric, the robot can
hold it in such a way that prevents its arms from colliding", Huang, Fox & Cakmak 2017, §VII-A 6,
through the relaxed IK of §VI-C); a step no turn frees fails as a plan failure. Any planning
failure raises :class:`~lfd_bench.exceptions.PlanningError` with the reason.
"""

from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass
from functools import cache

import mujoco
import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.perception.boxes import ObjectBox, box_separation, box_shell, boxes_of
from lfd_bench.planning.cartesian import CartesianPlanner
from lfd_bench.planning.collision import CollisionChecker
from lfd_bench.planning.grasps import (
    MAX_WRIST_DISTANCE,
    GripperGeometry,
    SurfaceCloud,
    is_radially_symmetric,
    pre_grasp,
    relaxed_yaw_options,
    select_grasp,
    surface_cloud,
    to_pinch_site,
)
from lfd_bench.planning.plan import ArmSegment, GuardedSegment, HandSegment, Plan, Segment
from lfd_bench.planning.retime import retime, synchronise
from lfd_bench.planning.rrt import rrt_connect
from lfd_bench.sim.bodies import prefixed_root
from lfd_bench.sim.robots import RobotSpec
from lfd_bench.suites.oip.learner.program import (
    Follow,
    Grasp,
    Move,
    Program,
    Ungrasp,
    object_in_reference,
)

IK_RESTARTS = 6
"""Random restarts of IK when the warm-started solution collides."""
RETREAT_M = 0.08
"""How far an arm backs off along its approach after letting go, then as much again upward."""
RETREATS = ((1.0, 1.0), (0.0, 1.0), (1.0, 0.0), (0.5, 0.5), (0.0, 0.5), (0.5, 0.0), (0.25, 0.25))
"""Retreats tried after letting go, in ``RETREAT_M`` units: (back along the approach, up)."""
GRIPPER_S = 0.8
"""Seconds to close or open a gripper (the arm holds still meanwhile)."""
DEMO_WRIST_RADIUS_M = 0.08
"""Grasp candidates keep their palm within this distance of the demonstrated wrist. The
authors' planner cuts at 0.4 m and leaves the rest to the -4000 d^2 term (Huang, Fox & Cakmak
2017, §VI-B: "similarity to demonstration"). On the benchmark's 1 cm clouds that term cannot
outweigh the antipodal counts: a top grasp of the 9 cm cup pinches its walls along their whole
height, a level one a 2 cm strip, so with the 0.4 m cut the top grasp wins wherever the wrist is
(tests/test_grasps.py). Within 8 cm of a wrist held beside the cup's wall no grasp from above is
left, and the side grasp the paper says its planner copied wins: this radius is where we go
beyond the paper. Where no grasp within it is clear and reaches every later pose (a box at the
far edge of the arm's reach, held from outside as the person did), the authors' 0.4 m cut is
taken instead."""
APPROACH_CLEARANCE_M = 0.01
"""The open gripper's way to a pre-grasp keeps this far from everything (objects, table, the
other arm) where it can (a pre-grasp beside the table top may itself be closer: then touching is
all that is refused): at the arm's top speed the servos cut corners by several millimetres, and
a finger grazing a cup on the way flings it off the table."""
APPROACH_CHECK_RAD = 0.005
"""A way kept ``APPROACH_CLEARANCE_M`` clear is checked at joint samples at most this far apart
(rad): the planner's 0.02 rad lets a fingertip 0.8 m out move 16 mm between checks, more than
the clearance, and one RRT way to a pre-grasp beside the steadied box cut its corner 1.5 mm deep
and tipped it over. A way that fails is planned again at this resolution."""
PUT_DOWN_CLEARANCE_M = 0.002
"""A carried object's goal keeps its bottom at least this far above the table top."""
TABLE_GRID_M = 0.008
TABLE_PATCH_M = 0.15
"""Table points within this distance of an object join its grasp obstacles."""
TABLE_CLEARANCE_M = 0.01
"""The table obstacle is raised by this much: fingers must stay clear of the top, not graze it."""


@cache
def _collision_checker(
    model: mujoco.MjModel,
    qadr: tuple[int, ...],
    ignore: tuple[str, ...],
    carried: str | None = None,
    carried_allowed: tuple[str, ...] = (),
    margin: float = 0.0,
) -> CollisionChecker:
    """One checker per model, arm, ignored objects and carried object, for the whole process:
    building one copies the model, which every move of every trial would otherwise do again.
    Callers set the reference configuration (and what is carried) before each use."""
    return CollisionChecker(
        model,
        qadr,
        ignore_bodies=[f"{n}/body" for n in ignore],
        carried=None if carried is None else f"{carried}/body",
        carried_allowed=carried_allowed,
        margin=margin,
        self_margin=min(margin, 0.0),
    )


FOLLOW_TURNS = 5
"""Turns of a round held object a follow tries (0, ±π/10, ±2π/10): each is a whole trajectory's
IK, so fewer than a move's. A two-arm step whose arms would touch tries every turn (all of
:func:`relaxed_yaw_options`, nearest first) of one arm's held round object."""
TURN_COUNT = len(relaxed_yaw_options(Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])), True))
"""How many distinct turns relaxed IK has (20 at π/10)."""
ARM_CLEARANCE_M = 0.005
"""The two arms keep this much clearance from each other along their synchronised paths (the
execution tracks the plan within a few millimetres)."""
ARM_CHECK_RAD = 0.02
"""Synchronised two-arm paths are checked at samples at most this far apart in every joint."""


FOLLOW_TOUCH_M = 0.003
"""How deep a followed trajectory may graze the world (a forearm brushing the table top while the
wrist copies the person's pour): touching, not going through. Moves keep clear; a follow is the
demonstration's shape, and no other turn of it may exist."""
FOLLOW_VIA_M = 0.01
"""How far a followed trajectory's intermediate waypoints may be missed where the arm cannot
reach them exactly (its last is held to the IK tolerance, 1 mm). Our addition: the person lifts a
cup or swings a pour higher or wider than the PR2's arm reaches with the gripper turned as the
hand was, and the authors' executor gives no rule for a waypoint out of reach; a follow is the
demonstration's shape, and a centimetre off its apex keeps that shape."""
CONTACT_PRESS_M = 0.003
"""How far past touching a follow that ends in contact aims (the held object's box into its
reference's): the grip lets the object lag a little behind the hand. The PR2's PID servos track
the goal under the contact's push back (:class:`~lfd_bench.sim.servo.IntegralAction`), so a
deeper press only stores force in the contact, which kicks the box away when the hand lets go
(10 mm did: boxes pressed 3 mm into each other sprang 1-2 cm apart)."""
CONTACT_APPROACH_M = 0.03
"""The final stretch of a follow over which the gap is closed, ramping in."""
CONTACT_GUARD_START_M = 0.01
"""With a wrist force sensor, a follow that ends in contact stops this far short of where the
boxes were seen to touch, and a guarded push goes on from there ..."""
CONTACT_GUARD_REACH_M = 0.015
"""... at most this far past it (perception's error, a few millimetres, and the grip's give) ..."""
CONTACT_GUARD_SPEED_M_S = 0.01
"""... slowly (1 cm/s), ..."""
CONTACT_GUARD_N = 3.0
"""... until the reference pushes back this hard (N) against the push: contact. Dragging the
pushed box over the table reads well under a newton once it slides; 3 N holds the boxes together
without shoving the steadied box out of its grip."""
CONTACT_HAND_M = 0.03
"""How far beside a contact partner's box its hand's fingers may be (a finger 2 cm thick on the
box's side, and some room): no grasp of the other object reaches there at the contact. Above a
box pushed across the table at a steadied one too: the pushing hand is there, and a steadying
fingertip overhanging the contact face just above the pushed box's top is caught by it."""
CONTACT_CLOSER_M = 0.012
"""How much nearer than in the demonstration (where the tracker saw the boxes 4-6 mm apart) a
contact partner's face may come once the contact is closed and pushed (``CONTACT_GUARD_REACH_M``
past the perceived contact, less the press a guard stops at): no fingertip may reach there."""
CONTACT_MAX_SHIFT_M = 0.03
"""A gap wider than this is no perception error to close: the follow is left as demonstrated."""
CONTACT_LIFT_M = 0.02
"""A held object that a follow ending in contact brings across the table to its reference with
its bottom at most this far above the table top is lowered onto the table over the final
approach (to ``PUT_DOWN_CLEARANCE_M``): the person slid the box lifted (3-15 mm in our
demonstrations), and a box pushed that high catches a fingertip above the steadied box's face or,
let go against the steadied box, drops and comes to rest 2 mm off it. Higher than this is
a deliberate carry, left as demonstrated."""


def final_approach(goals: list[Pose]) -> tuple[int, np.ndarray] | None:
    """Where a follow's final ``CONTACT_APPROACH_M`` begins and its horizontal direction (unit),
    or None when that approach is mostly vertical (a put-down, closed by gravity)."""
    if len(goals) < 2:
        return None
    end = goals[-1].pos
    far = [i for i, g in enumerate(goals) if np.linalg.norm(g.pos - end) >= CONTACT_APPROACH_M]
    first = far[-1] if far else 0
    motion = end - goals[first].pos
    horizontal = np.array([motion[0], motion[1], 0.0])
    if np.linalg.norm(horizontal) < max(0.005, 0.5 * np.linalg.norm(motion)):
        return None
    return first, horizontal / np.linalg.norm(horizontal)


def contact_normal(
    goals: list[Pose], held_extent: np.ndarray, reference: Pose, ref_extent: np.ndarray
) -> tuple[int, np.ndarray, float] | None:
    """For a follow that should end with its held object against its reference: where its
    final approach begins, the horizontal normal (unit) of the reference's face it comes at,
    pointing the way the held object closes the gap, and the gap (m; negative: overlap). None
    where the approach is vertical, comes at the face more than 60 degrees off its normal, or
    ends further off than ``CONTACT_MAX_SHIFT_M``: nothing a perception error explains.

    The gap is measured across the face the held object comes at (the face axis the boxes are
    furthest apart along, :func:`~lfd_bench.perception.boxes.box_separation`). It is closed
    along that face's normal, not along the copied approach: the object's copied positions
    inherit the tracked hand's orientation error times the hand's lever arm (10 cm), which over
    the last 3 cm turned one approach 45 degrees off the face."""
    approach = final_approach(goals)
    if approach is None:
        return None
    first, d = approach
    gap, n = box_separation(goals[-1], held_extent, reference, ref_extent)
    n = np.array([n[0], n[1], 0.0])
    if abs(gap) > CONTACT_MAX_SHIFT_M or np.linalg.norm(n) < 0.5:
        return None
    n = n / np.linalg.norm(n)
    if n @ d < 0.5:
        return None
    return first, n, float(gap)


def close_contact(
    goals: list[Pose],
    held_extent: np.ndarray,
    reference: Pose,
    ref_extent: np.ndarray,
    press: float = CONTACT_PRESS_M,
) -> list[Pose]:
    """A follow's box goals of the held object, its last stretch shifted so that the object
    ends pressed ``press`` into its reference across the face it comes at (a negative press
    ends that far short: where a guarded push takes over).

    The paper's robot pushes one box until it touches the other (Huang, Fox & Cakmak 2017,
    §VII-A 5: "moves a box to place it in contact with another box"); a program copied from
    one filmed demonstration ends wherever the depth tracker saw the boxes, 4-6 mm apart, and
    the steadied box may sit a few millimetres from where it was seen. Our addition: a follow
    that the demonstration ended touching (:attr:`Follow.ends_in_contact`) keeps its shape and
    has its final ``CONTACT_APPROACH_M`` bent by the perceived gap plus the press, along the
    face's normal (:func:`contact_normal`). Vertical approaches are left alone: a put-down is
    closed by gravity when the gripper opens."""
    contact = contact_normal(goals, held_extent, reference, ref_extent)
    if contact is None:
        return goals
    first, n, gap = contact
    back = goals[first].pos
    motion = goals[-1].pos - back
    d = motion / max(float(np.linalg.norm(motion)), 1e-9)
    along = np.array([float((g.pos - back) @ d) for g in goals])
    weight = np.clip(along / max(float(motion @ d), 1e-9), 0.0, 1.0)
    weight[:first] = 0.0
    shift = (gap + press) * n
    return [Pose(g.pos + w * shift, g.quat) for g, w in zip(goals, weight, strict=True)]


def above_table(goal: Pose, extent: np.ndarray, table_z: float) -> Pose:
    """Nothing goes through the table the system sees: a carried object's box goal that tracker
    noise left a millimetre or two low is lifted onto the top (``PUT_DOWN_CLEARANCE_M``)."""
    half_z = 0.5 * float(np.abs(goal.rotation) @ extent @ np.array([0.0, 0.0, 1.0]))
    low = table_z + PUT_DOWN_CLEARANCE_M - (goal.pos[2] - half_z)
    if low > 0:
        goal = Pose(goal.pos + np.array([0.0, 0.0, low]), goal.quat)
    return goal


def lower_onto_table(goals: list[Pose], held_extent: np.ndarray, table_z: float) -> list[Pose]:
    """A follow's box goals of the held object with its final approach across the table
    lowered, ramping in, so that it ends ``PUT_DOWN_CLEARANCE_M`` above the table top: where
    the demonstrated object ends at most ``CONTACT_LIFT_M`` above it (a slide the person did
    lifted), and the approach is horizontal (:func:`final_approach`).

    Our addition: the OIP copies the person's motion, lift included (Huang, Fox & Cakmak 2017,
    §V-A), and pushing one box against another (§VII-A 5) is a slide; the paper's robot uses the
    table it perceives only to keep clear of it (§VII-C), as do the put-downs here
    (``PUT_DOWN_CLEARANCE_M``). No goal is lowered below that clearance."""
    approach = final_approach(goals)
    if approach is None:
        return goals
    first, _ = approach

    def bottom(pose: Pose) -> float:
        return float(pose.pos[2]) - 0.5 * float(np.abs(pose.rotation) @ held_extent @ [0, 0, 1])

    floor = table_z + PUT_DOWN_CLEARANCE_M
    lift = bottom(goals[-1]) - floor
    if lift <= 0.0 or lift > CONTACT_LIFT_M:
        return goals
    back = goals[first].pos
    motion = goals[-1].pos - back
    motion[2] = 0.0
    d = motion / max(float(np.linalg.norm(motion)), 1e-9)
    out = list(goals[:first])
    for g in goals[first:]:
        w = float(np.clip((g.pos - back) @ d / max(float(motion @ d), 1e-9), 0.0, 1.0))
        drop = min(w * lift, max(bottom(g) - floor, 0.0))
        out.append(Pose(g.pos - np.array([0.0, 0.0, drop]), g.quat))
    out[-1] = Pose(goals[-1].pos - np.array([0.0, 0.0, lift]), goals[-1].quat)
    return out


@cache
def _arm_pair_checker(
    model: mujoco.MjModel,
    qadr: tuple[int, ...],
    roots: tuple[str, str],
) -> CollisionChecker:
    """A checker over both arms' joints (``qadr``: arm A's then arm B's) that counts only
    contacts between the two arms' subtrees (links and grippers), ``ARM_CLEARANCE_M`` apart."""
    return CollisionChecker(model, qadr, between=([roots[0]], [roots[1]]), margin=ARM_CLEARANCE_M)


def path_samples(q: np.ndarray, resolution_rad: float = ARM_CHECK_RAD) -> np.ndarray:
    """Indices of a sampled joint path (N, D) at most about ``resolution_rad`` apart in every
    joint (the first and last always kept): what a path check must visit."""
    q = np.asarray(q, dtype=float)
    if len(q) < 2:
        return np.arange(len(q))
    travel = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(q, axis=0)).max(axis=1))])
    bins = np.floor(travel / resolution_rad)
    keep = np.flatnonzero(np.diff(bins, prepend=-1.0) > 0)
    return np.union1d(keep, [len(q) - 1])


def _relaxed(goal: Pose, pinch_in_box: Pose, round_obj: bool) -> list[Pose]:
    """Pinch poses reaching a held object's goal box pose, turned about a round object's axis
    (the box's z through its centre) nearest first: the relaxed IK of Huang et al. (2017, §VI-C)."""
    return [goal @ option for option in relaxed_yaw_options(pinch_in_box, round_obj)]


@dataclass
class _ArmState:
    q: np.ndarray
    held: str | None = None
    pinch_in_object: Pose | None = None
    """The chosen grasp: pinch site in the held object's box frame."""
    demo_grasp: Grasp | None = None
    held_round: bool = False
    """The held object is radially symmetric: its goals may turn about its axis (relaxed IK)."""


@dataclass(frozen=True)
class _GuardPlan:
    """A guarded push of one arm: its joint path, timing, the force sensor it stops on and the
    direction (world) of the force that ends it."""

    t: np.ndarray
    q: np.ndarray
    sensor: str
    direction: tuple[float, float, float]


@dataclass
class TransferReport:
    """What planning found, for the trial record."""

    straight_moves: int = 0
    rrt_moves: int = 0
    arm_turn_replans: int = 0
    """Two-arm steps planned again with a held round object turned, to keep the arms apart."""


class Transfer:
    """Plans one trial of a program on a scene model whose objects stand where they are seen."""

    def __init__(
        self,
        model: mujoco.MjModel,
        qpos: np.ndarray,
        robot: RobotSpec,
        estimates: dict[str, Pose],
        table_z: float,
        rng: np.random.Generator,
        dt: float,
        nested_in: dict[str, str] | None = None,
        unseen: tuple[str, ...] = (),
    ) -> None:
        self.model, self.robot, self.rng, self.dt = model, robot, rng, dt
        self.nested_in = dict(nested_in or {})
        self.unseen = tuple(unseen)
        """Bodies the planner cannot see and ignores (water drops: perception knows the cup)."""
        """Objects that start inside another (a cup in a cup): name -> container."""
        self.boxes: dict[str, ObjectBox] = boxes_of(model, list(estimates))
        self.table_z = table_z
        self.qpos = np.asarray(qpos, dtype=float).copy()
        for name, pose in estimates.items():  # the planner's world is the perceived one
            jnt = model.body_jntadr[model.body_parentid[model.body(f"{name}/body").id]]
            adr = model.jnt_qposadr[jnt]
            self.qpos[adr : adr + 3] = pose.pos
            self.qpos[adr + 3 : adr + 7] = pose.quat
        self.start = {n: self.boxes[n].box_pose(p) for n, p in estimates.items()}
        self.now = dict(self.start)
        """Predicted box pose of every object as the plan goes on."""
        self.arms: dict[str, _ArmState] = {}
        self.planners: dict[str, CartesianPlanner] = {}
        self.qadr: dict[str, np.ndarray] = {}
        for arm in robot.arms:
            names = [f"{robot.prefix}/{j}" for j in arm.joints]
            self.qadr[arm.name] = np.array([model.jnt_qposadr[model.joint(n).id] for n in names])
            self.arms[arm.name] = _ArmState(self.qpos[self.qadr[arm.name]].copy())
            self.planners[arm.name] = CartesianPlanner(model, robot.tcp_site(arm.name), names)
        self.clouds: dict[str, SurfaceCloud] = {}
        self.report = TransferReport()

    # -- the world the planner sees ---------------------------------------------------------

    def _world_qpos(self) -> np.ndarray:
        """Reference configuration: both arms where the plan has them, objects as predicted."""
        q = self.qpos.copy()
        for name, state in self.arms.items():
            q[self.qadr[name]] = state.q
        for name, box_pose in self.now.items():
            body = self.boxes[name].body_pose(box_pose)
            jnt = self.model.body_jntadr[
                self.model.body_parentid[self.model.body(f"{name}/body").id]
            ]
            adr = self.model.jnt_qposadr[jnt]
            q[adr : adr + 3] = body.pos
            q[adr + 3 : adr + 7] = body.quat
        return q

    def _planner(self, arm: str) -> CartesianPlanner:
        planner = self.planners[arm]
        planner.set_reference(self._world_qpos())
        return planner

    def _checker(self, arm: str, ignore: list[str], margin: float = 0.0) -> CollisionChecker:
        checker = _collision_checker(
            self.model,
            tuple(self.qadr[arm]),
            tuple(sorted({*ignore, *self.unseen})),
            margin=margin,
        )
        checker.set_reference(self._world_qpos())
        return checker

    def _carrying_checker(
        self, arm: str, interacting: str | None = None, margin: float = 0.0
    ) -> CollisionChecker:
        """The arm's checker with its held object riding in the hand: a carried box must not
        sweep through the other box or the other arm. It may touch the hand holding it, the
        table, and an object nested with it; with ``interacting`` (a follow's reference: the
        cup pours into the bowl, the box is pushed against the other) also that object, with
        the object and the arm."""
        state = self.arms[arm]
        held = state.held
        partners = [a for a, b in self.nested_in.items() if b == held]
        partners += [b for a, b in self.nested_in.items() if a == held]
        partners += [] if interacting is None else [interacting]
        allowed = (
            self.model.body(prefixed_root(self.model, self.robot.gripper_prefix(arm))).name,
            "table",
            *(f"{p}/body" for p in partners),
        )
        ignore = (*self.unseen, *(() if interacting is None else (interacting,)))
        checker = _collision_checker(
            self.model, tuple(self.qadr[arm]), ignore, held, allowed, margin
        )
        checker.set_reference(self._world_qpos())
        box = self.boxes[held]
        body_in_pinch = state.pinch_in_object.inverse() @ box.in_body.inverse()
        checker.carry(self.robot.tcp_site(arm), body_in_pinch)
        return checker

    def _pinch(self, arm: str) -> Pose:
        return self._planner(arm).forward(self.arms[arm].q)

    # -- motions ----------------------------------------------------------------------------

    def _move_to(
        self,
        arm: str,
        goal: Pose,
        ignore: list[str],
        q_goal: np.ndarray | None = None,
        carrying: bool = False,
        margin: float = 0.0,
    ) -> np.ndarray:
        """Joint path to a pinch pose: straight line first, RRT-Connect if that fails. With
        ``q_goal`` (joints already found for that pose) the path must end there: a straight
        joint-space segment if it is free, else RRT-Connect. ``carrying``: the arm's held object
        is checked along with the arm."""
        state = self.arms[arm]
        planner = self._planner(arm)
        checker = self._carrying_checker(arm) if carrying else self._checker(arm, ignore, margin)
        if q_goal is None:
            try:
                path = planner.straight_line(planner.forward(state.q), goal, state.q)
                if all(checker.is_free(q) for q in path[1:]):
                    self.report.straight_moves += 1
                    return path
            except PlanningError:
                pass
            q_goal = self._solve_free(arm, goal, state.q, checker)
        elif checker.segment_free(state.q, q_goal) and (
            margin <= 0.0 or checker.segment_free(state.q, q_goal, APPROACH_CHECK_RAD)
        ):
            self.report.straight_moves += 1
            return np.vstack([state.q, q_goal])
        low, high = checker.joint_limits()
        # Rolling joints (forearm and wrist roll: ±2 turns, or endless) are sampled within a
        # turn of both ends; over their whole range the tree would be four times sparser.
        rolls = (high - low) > 2 * np.pi
        low = np.where(rolls, np.maximum(low, np.minimum(state.q, q_goal) - np.pi), low)
        high = np.where(rolls, np.minimum(high, np.maximum(state.q, q_goal) + np.pi), high)
        try:
            path = rrt_connect(checker, state.q, q_goal, low, high, self.rng, max_iters=1500)
            if margin > 0.0 and not all(
                checker.segment_free(a, b, APPROACH_CHECK_RAD, check_start=False)
                for a, b in itertools.pairwise(path)
            ):  # a corner cut between the coarse checks: plan again, checking as finely
                path = rrt_connect(
                    checker, state.q, q_goal, low, high, self.rng, max_iters=1500,
                    resolution=APPROACH_CHECK_RAD,
                )  # fmt: skip
        except PlanningError as exc:
            where = np.round(goal.pos, 3).tolist()
            raise PlanningError(f"{arm} arm: no path to {where} ({exc})") from None
        self.report.rrt_moves += 1
        return path

    def _solve_free(
        self, arm: str, goal: Pose, q0: np.ndarray, checker: CollisionChecker, max_iters: int = 100
    ) -> np.ndarray:
        """Joints reaching ``goal`` without collision: IK warm-started from ``q0`` first, then
        from random configurations (the arm's other branches: elbow up instead of the forearm
        on the table). Raises :class:`PlanningError` when none is free."""
        planner = self._planner(arm)
        low_limit, high_limit = low, high = checker.joint_limits()
        rolls = (high - low) > 2 * np.pi  # restarts within a turn of q0 (as the RRT samples)
        low = np.where(rolls, np.maximum(low, q0 - np.pi), low)
        high = np.where(rolls, np.minimum(high, q0 + np.pi), high)
        seeds = [q0] + [self.rng.uniform(low, high) for _ in range(IK_RESTARTS)]
        blocked: list[tuple[str, str, float]] = []
        """The deepest contact of each IK solution found (for the error message)."""
        for seed in seeds:
            try:
                q = planner.solve(goal, seed, max_iters=max_iters)
            except PlanningError:
                continue
            # A rolling joint (forearm, wrist roll) is taken the short way round where that
            # stays within its range.
            short = q0 + (q - q0 + np.pi) % (2 * np.pi) - np.pi
            q = np.where(rolls & (short >= low_limit) & (short <= high_limit), short, q)
            if checker.is_free(q):
                return q
            blocked.append(checker.contacts(q)[0])
        where = np.round(goal.pos, 3).tolist()
        if blocked:
            a, b, depth = max(blocked, key=lambda c: c[2])  # the shallowest of the solutions
            raise PlanningError(
                f"{arm} arm: every IK solution at {where} is in collision "
                f"(least: {a}–{b} {depth * 1000:+.0f} mm)"
            )
        raise PlanningError(f"{arm} arm: IK does not reach {where}")

    def _cloud(self, obj: str) -> SurfaceCloud:
        if obj not in self.clouds:
            self.clouds[obj] = surface_cloud(self.model, f"{obj}/body")
        return self.clouds[obj]

    def _table_points(self, obj: str) -> np.ndarray:
        """Table-top points around the object, in its body frame (grasp obstacles)."""
        body = self.boxes[obj].body_pose(self.now[obj])
        ticks = np.arange(-TABLE_PATCH_M, TABLE_PATCH_M + 1e-9, TABLE_GRID_M)
        gx, gy = np.meshgrid(ticks, ticks)
        world = np.stack(
            [
                gx.ravel() + body.pos[0],
                gy.ravel() + body.pos[1],
                np.full(gx.size, self.table_z + TABLE_CLEARANCE_M),
            ],
            axis=1,
        )
        return (world - body.pos) @ body.rotation

    def _neighbour_points(self, obj: str) -> np.ndarray:
        """Surface points of the other objects near ``obj``, in its body frame (grasp
        obstacles: the top cup's grasp must not close on the bottom cup too)."""
        body = self.boxes[obj].body_pose(self.now[obj])
        out = [np.zeros((0, 3))]
        for other, box_pose in self.now.items():
            if other == obj or np.linalg.norm(box_pose.pos - self.now[obj].pos) > 0.3:
                continue
            pose = self.boxes[other].body_pose(box_pose)
            world = self._cloud(other).points @ pose.rotation.T + pose.pos
            local = (world - body.pos) @ body.rotation
            if self.nested_in.get(other) == obj:
                # What sits inside the grasped object is walled off from the fingers: only its
                # parts sticking out of the container's box are in the way.
                box = self.boxes[obj]
                inside = np.all(np.abs(local - box.centre) <= box.extent / 2, axis=1)
                local = local[~inside]
            out.append(local)
        return np.vstack(out)

    def _contact_partner_points(self, program: Program, index: int, obj: str) -> np.ndarray:
        """Surface points, in ``obj``'s body frame, of each object that a later follow ending in
        contact (:attr:`Follow.ends_in_contact`) brings against ``obj``, where it will then be
        relative to ``obj``: grasp obstacles, so that neither hand closes on the face the other
        object comes to touch. Our addition to the grasp score of Huang, Fox & Cakmak (2017,
        §VI-B), which weighs only the object's present neighbours: a steadied box gripped with
        its fingertips past the face the pushed box comes to leaves them between the two boxes,
        where the pushed box or the other hand's fingertips then meet them (and a pushed box's
        own fingertips past its leading face reach the steadied box first). The partner's box
        is grown sideways by ``CONTACT_HAND_M``, the room the other hand's fingers take on its
        sides (the grasp score's fingers are open, and closed ones sit further in), and toward
        the object by ``CONTACT_CLOSER_M``."""
        held: dict[str, Grasp] = {}
        out = [np.zeros((0, 3))]
        for k, step in enumerate(program.steps):
            for action in step.actions():
                if isinstance(action, Grasp):
                    held[action.arm] = action
                elif isinstance(action, Ungrasp):
                    held.pop(action.arm, None)
                elif isinstance(action, Follow) and action.ends_in_contact and k > index:
                    grasp = held.get(action.arm)
                    ref = action.reference
                    if grasp is None or ref not in self.boxes or obj not in (grasp.object, ref):
                        continue
                    mover = grasp.object
                    if mover == ref:
                        continue
                    path = [  # the follow's goals (:meth:`_object_goal`)
                        above_table(
                            self.now[ref] @ object_in_reference(ee, grasp.ee_in_object),
                            self.boxes[mover].extent,
                            self.table_z,
                        )
                        for ee in action.trajectory
                    ]
                    # Closed across a side face, as the follow closes it (not a put-down on
                    # top of the reference, nor a gap too wide to close).
                    pushed = (
                        contact_normal(
                            path, self.boxes[mover].extent, self.now[ref], self.boxes[ref].extent
                        )
                        is not None
                    )
                    if pushed:  # where the push will carry it (the follow's own lowering)
                        path = lower_onto_table(path, self.boxes[mover].extent, self.table_z)
                    at_contact = {ref: self.now[ref], mover: path[-1]}
                    partner = mover if obj == ref else ref
                    pose = at_contact[partner]
                    # Grown across the contact by the other hand's room, toward obj by how
                    # much further than the demonstration saw it the contact is closed, and,
                    # for the steadied object's grasp where the partner is pushed at it across
                    # the table, upward by the other hand's room: no fingertip of the steadying
                    # hand may overhang the face the boxes meet at just above the pushed box,
                    # where a box carried a few millimetres high (the grip's give, the person's
                    # lift) catches it and the guard stops on the fingertip, short of the box.
                    facing = pose.rotation.T @ (at_contact[obj].pos - pose.pos)
                    grow = np.full(3, 2 * CONTACT_HAND_M)
                    grow[int(np.argmax(np.abs(facing[:2])))] = 2 * CONTACT_CLOSER_M
                    grow[2] = 0.0
                    centre = np.zeros(3)
                    if pushed and obj == ref:  # boxes stand upright: their z is the world's
                        grow[2] = CONTACT_HAND_M
                        centre[2] = CONTACT_HAND_M / 2
                    shell = box_shell(self.boxes[partner].extent + grow, TABLE_GRID_M) + centre
                    body = self.boxes[obj].body_pose(at_contact[obj])
                    world = shell @ pose.rotation.T + pose.pos
                    out.append((world - body.pos) @ body.rotation)
        return np.vstack(out)

    def _future_goals(self, program: Program, index: int, arm: str, grasp: Grasp) -> list[Pose]:
        """Box poses the grasped object must take later in the program (for reachability)."""
        goals: list[Pose] = []
        for step in program.steps[index + 1 :]:
            action = step.action(arm)
            if isinstance(action, Ungrasp):
                break
            if isinstance(action, Move):
                goals.append(
                    self._object_goal(arm, action.reference, action.ee_in_reference, grasp)
                )
            elif isinstance(action, Follow):
                for ee in (action.trajectory[0], action.trajectory[-1]):
                    goals.append(self._object_goal(arm, action.reference, ee, grasp))
        return goals

    def _grasp(self, program: Program, index: int, arm: str, action: Grasp) -> np.ndarray:
        state = self.arms[arm]
        obj = action.object
        box = self.boxes[obj]
        body = box.body_pose(self.now[obj])
        cloud = self._cloud(obj)
        round_obj = is_radially_symmetric(cloud.points)
        demo_wrist = box.in_body @ action.ee_in_object
        futures = self._future_goals(program, index, arm, action)
        planner = self._planner(arm)
        checker = self._checker(arm, ignore=[obj])
        clear = self._checker(arm, ignore=[])
        found: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}
        """Per candidate: the pre-grasp joints and the straight way in that reachability found,
        so the plan takes exactly those (another IK branch could hit the table)."""

        def reachable(tool_in_body: Pose) -> float:
            """Prefix of the grasp's poses the arm reaches: the pre-grasp without collision and
            the straight line in to the grasp without collision, then each later pose of the
            held object (relaxed for round ones)."""
            pinch_in_body = to_pinch_site(tool_in_body)
            pinch_in_box = box.in_body.inverse() @ pinch_in_body
            poses = [body @ to_pinch_site(pre_grasp(tool_in_body)), body @ pinch_in_body]
            poses += [goal @ pinch_in_box for goal in futures]
            q = state.q
            key = tool_in_body.to_array().tobytes()
            for k, pose in enumerate(poses):
                options = _relaxed(futures[k - 2], pinch_in_box, round_obj) if k >= 2 else [pose]
                for option in options:
                    try:
                        if k == 0:  # the approach must be free; later poses only reachable
                            q = self._solve_free(arm, option, q, clear, max_iters=60)
                        elif k == 1:  # ... and so must the straight way in
                            line = planner.straight_line(poses[0], option, q)
                            if not all(checker.is_free(c) for c in line[1:]):
                                continue
                            found[key] = (q.copy(), line)
                            q = line[-1]
                        else:
                            q = planner.solve(option, q, max_iters=60)
                        break
                    except PlanningError:
                        continue
                else:
                    return k / len(poses)
            return 1.0

        obstacles = np.vstack(
            [
                self._table_points(obj),
                self._neighbour_points(obj),
                self._contact_partner_points(program, index, obj),
            ]
        )
        for radius, calls in ((DEMO_WRIST_RADIUS_M, 12), (MAX_WRIST_DISTANCE, 40)):
            tool, score = select_grasp(
                cloud, GripperGeometry(), obstacles, demo_wrist, reachable, self.rng,
                max_reachability_calls=calls, max_wrist_distance=radius,
            )  # fmt: skip
            if score.reachable_fraction == 1.0 and not score.obstacle_collisions:
                break  # else the authors' own cut, as far as the arm reaches
        if score.obstacle_collisions:
            raise PlanningError(f"no grasp of {obj} clear of the table and the other objects")
        if score.reachable_fraction < 1.0:
            raise PlanningError(
                f"no reachable grasp of {obj} for the {arm} arm (best reaches "
                f"{score.reachable_fraction:.0%} of its {len(futures) + 2} poses)"
            )
        pinch_in_body = to_pinch_site(tool)
        state.pinch_in_object = box.in_body.inverse() @ pinch_in_body
        q_pre, inward = found[tool.to_array().tobytes()]
        pre = body @ to_pinch_site(pre_grasp(tool))
        try:
            approach = self._move_to(arm, pre, ignore=[], q_goal=q_pre, margin=APPROACH_CLEARANCE_M)
        except PlanningError:  # the pre-grasp itself (or the start) is closer than that
            approach = self._move_to(arm, pre, ignore=[], q_goal=q_pre)
        state.q = inward[-1]
        self.report.straight_moves += 1
        state.held, state.demo_grasp, state.held_round = obj, action, round_obj
        return np.vstack([approach, inward[1:]])

    def _ref_pose(self, arm: str, reference: str) -> Pose:
        state = self.arms[arm]
        return self.start[reference] if reference == state.held else self.now[reference]

    def _object_goal(self, arm: str, reference: str, ee_in_ref: Pose, grasp: Grasp) -> Pose:
        goal = self._ref_pose(arm, reference) @ object_in_reference(ee_in_ref, grasp.ee_in_object)
        return above_table(goal, self.boxes[grasp.object].extent, self.table_z)

    def _carry(self, arm: str, action: Move, only: int | None = None) -> tuple[np.ndarray, int]:
        """Move the held object to its goal; a round one may arrive turned about its axis (the
        paper's relaxed IK, §VI-C), the turn nearest the demonstrated one that the arm reaches
        without collision. ``only``: try that turn alone (an index into the turns, nearest
        first). Returns the path and the index of the turn taken."""
        state = self.arms[arm]
        goal = self._object_goal(arm, action.reference, action.ee_in_reference, state.demo_grasp)
        options = _relaxed(goal, state.pinch_in_object, state.held_round)
        failure: PlanningError | None = None
        for k, pinch in enumerate(options):
            if only is not None and k != only:
                continue
            try:
                path = self._move_to(arm, pinch, ignore=[], carrying=True)
            except PlanningError as exc:
                failure = failure or exc
                continue
            state.q = path[-1]
            self.now[state.held] = pinch @ state.pinch_in_object.inverse()
            return path, k
        raise failure or PlanningError(f"{arm} arm: no turn {only} of {state.held}")

    def _force_sensor(self, arm: str) -> str | None:
        """The force sensor at an arm's wrist, if the robot has one."""
        for sensor in self.robot.sensors:
            if sensor.kind == "force" and sensor.hand_site and self.robot.sensor_arm(sensor) == arm:
                return sensor.name
        return None

    def _follow(
        self, arm: str, action: Follow, only: int | None = None
    ) -> tuple[np.ndarray, np.ndarray, float, int, _GuardPlan | None]:
        """Follow the demonstrated trajectory of the held object; a round object's whole
        trajectory may be turned about its axis (relaxed IK), by the smallest turn that works.
        ``only``: try that turn alone. Returns the lead-in to the trajectory's start, the tracked
        trajectory, the demonstrated duration, the index of the turn taken and, for a follow
        that ends in contact on an arm with a wrist force sensor, the guarded push that closes
        it (:meth:`_guarded_push`)."""
        state = self.arms[arm]
        goals = [
            self._object_goal(arm, action.reference, ee, state.demo_grasp)
            for ee in action.trajectory
        ]
        guard_on: tuple[str, np.ndarray] | None = None
        if action.ends_in_contact and action.reference != state.held:
            sensor = self._force_sensor(arm)
            pair = (
                self.boxes[state.held].extent,
                self.now[action.reference],
                self.boxes[action.reference].extent,
            )
            contact = contact_normal(goals, *pair)
            press = CONTACT_PRESS_M if sensor is None else -CONTACT_GUARD_START_M
            goals = close_contact(goals, *pair, press=press)
            if contact is not None:  # across the table: a slide, not the person's lift
                goals = lower_onto_table(goals, pair[0], self.table_z)
            if sensor is not None and contact is not None:
                guard_on = (sensor, contact[1])
        turns = list(enumerate(relaxed_yaw_options(state.pinch_in_object, state.held_round)))
        failure: PlanningError | None = None
        for k, pinch_in_box in turns[:FOLLOW_TURNS] if only is None else turns[only : only + 1]:
            pinches = [g @ pinch_in_box for g in goals]
            before = state.q
            try:
                lead, path = self._follow_pinches(arm, pinches, action.reference)
                guard = None if guard_on is None else self._guarded_push(
                    arm, pinches[-1], *guard_on, action.reference
                )  # fmt: skip
            except PlanningError as exc:
                state.q = before
                failure = failure or exc
                continue
            end = pinches[-1]
            if guard_on is not None:  # the held box ends where it touches, as far as we know
                end = Pose(end.pos + CONTACT_GUARD_START_M * guard_on[1], end.quat)
            self.now[state.held] = end @ state.pinch_in_object.inverse()
            return lead, path, float(action.times[-1] - action.times[0]), k, guard
        raise failure or PlanningError(f"{arm} arm: no turn {only} of {state.held}")

    def _guarded_push(
        self, arm: str, start: Pose, sensor: str, direction: np.ndarray, reference: str
    ) -> _GuardPlan:
        """A slow straight push of the held object from ``start`` (pinch site) along the
        follow's final approach, ``CONTACT_GUARD_START_M`` to where the boxes were seen to touch
        and ``CONTACT_GUARD_REACH_M`` beyond, that the executor ends once the wrist sensor feels
        ``CONTACT_GUARD_N`` against the push. Our addition, on a sensor the stock PR2 lacks: a
        push planned from a filmed demonstration and a depth estimate ends a few millimetres off
        either way, and pressed by position alone the two boxes either stop short or store the
        press and spring apart when the hands let go."""
        state = self.arms[arm]
        reach = CONTACT_GUARD_START_M + CONTACT_GUARD_REACH_M
        goal = Pose(start.pos + reach * direction, start.quat)
        path = self._planner(arm).straight_line(start, goal, state.q, spacing=0.005)
        checker = self._carrying_checker(arm, reference, margin=-FOLLOW_TOUCH_M)
        hit = next((i for i in path_samples(path) if not checker.is_free(path[i])), None)
        if hit is not None:
            a, b, depth = checker.contacts(path[hit])[0]
            raise PlanningError(
                f"{arm} arm: the guarded push collides ({a}–{b} {depth * 1000:+.0f} mm)"
            )
        touch = int(round((len(path) - 1) * CONTACT_GUARD_START_M / reach))
        state.q = path[touch]  # where the push should stop; the executor starts from where it did
        t = np.linspace(0.0, reach / CONTACT_GUARD_SPEED_M_S, len(path))
        force = -np.asarray(direction, dtype=float)
        return _GuardPlan(t, path, sensor, (float(force[0]), float(force[1]), float(force[2])))

    def _follow_pinches(
        self, arm: str, pinches: list[Pose], reference: str
    ) -> tuple[np.ndarray, np.ndarray]:
        """The lead-in to the trajectory's first pose and the tracked trajectory itself, which
        must be free of collisions except with its reference."""
        state = self.arms[arm]
        start = state.q
        lead = self._move_to(arm, pinches[0], ignore=[], carrying=True)
        state.q = lead[-1]
        planner = self._planner(arm)
        try:
            try:
                path = planner.follow(pinches, state.q, via_pos=FOLLOW_VIA_M)
            except PlanningError:  # a branch flip between sparse waypoints: track more densely
                path = planner.follow(
                    pinches, state.q, spacing=0.01, angle_spacing=0.03, via_pos=FOLLOW_VIA_M
                )
        except PlanningError:
            state.q = start
            raise
        checker = self._carrying_checker(arm, reference, margin=-FOLLOW_TOUCH_M)
        hit = next((i for i in path_samples(path) if not checker.is_free(path[i])), None)
        if hit is not None:  # tracked through IK, the follow must be as free as a move
            state.q = start
            a, b, depth = checker.contacts(path[hit])[0]
            raise PlanningError(
                f"{arm} arm: the followed trajectory collides at pose {hit + 1} of {len(path)} "
                f"({a}–{b} {depth * 1000:+.0f} mm)"
            )
        state.q = path[-1]
        return lead, path

    def _retreat(self, arm: str) -> np.ndarray:
        """Back the opened gripper off along its approach and up (``RETREAT_M`` each); where
        the arm cannot reach that (a side grasp put down near the body), up only, then back
        only, then half of both."""
        state = self.arms[arm]
        pinch = self._pinch(arm)
        state.held, state.pinch_in_object, state.demo_grasp = None, None, None
        up = np.array([0.0, 0.0, 1.0])
        failure: PlanningError | None = None
        for back, rise in RETREATS:
            out = pinch.transform_point(np.array([0.0, 0.0, -back * RETREAT_M]))  # site z: palm
            goal = Pose(out + rise * RETREAT_M * up, pinch.quat)
            try:
                path = self._move_to(arm, goal, ignore=[])
            except PlanningError as exc:
                failure = failure or exc
                continue
            state.q = path[-1]
            return path
        assert failure is not None
        raise failure

    # -- the whole program ------------------------------------------------------------------

    def plan(self, program: Program) -> Plan:
        segments: list[Segment] = []
        for index in range(len(program.steps)):
            segments.extend(self._plan_step(program, index))
        info = {
            "straight_moves": float(self.report.straight_moves),
            "rrt_moves": float(self.report.rrt_moves),
            "arm_turn_replans": float(self.report.arm_turn_replans),
        }
        return Plan(tuple(segments), info)

    def _plan_step(self, program: Program, index: int) -> list[Segment]:
        """One step of the program, both arms together, free of arm-arm contact.

        The step is planned arm by arm (:meth:`_step_motions`), synchronised, and the two arms'
        joint paths are checked together sample by sample (:meth:`_arms_touch`). If they touch,
        the step is planned again with one arm's held round object turned another way about its
        axis (relaxed IK, Huang et al. 2017, §VI-C: "this allows the robot to ... avoid
        collisions when its two grippers are close together"), nearest turns first, one arm at a
        time; if no turn frees the arms, the step fails as a plan failure naming where the arms
        meet."""
        saved = (copy.deepcopy(self.arms), dict(self.now))
        arm_names = [a.name for a in self.robot.arms]
        forced: dict[str, int] = {}
        alternatives: list[tuple[str, int]] | None = None
        touch: str | None = None
        while True:
            try:
                pre, timed, closing, turns, guards = self._step_motions(program, index, forced)
            except PlanningError:
                if not forced:  # the step as planned first: its failure is the step's
                    raise
                pre = None
            if pre is not None:
                moving = self._synchronised(arm_names, timed, step_index=index)
                where = self._arms_touch(arm_names, timed, moving)
                if where is None:
                    pushes = [
                        self._guarded_segment(arm_names, arm, guard, index)
                        for arm, guard in guards.items()
                    ]
                    grippers = [self._gripper(arm, "closed") for arm in closing]
                    return [*pre, *moving, *pushes, *grippers]
                if alternatives is None:
                    touch = where
                    alternatives = sorted(
                        (
                            (arm, k)
                            for arm, used in turns.items()
                            if used is not None
                            for k in range(TURN_COUNT)
                            if k != used
                        ),
                        key=lambda option: option[1],
                    )
            self.arms, self.now = copy.deepcopy(saved[0]), dict(saved[1])
            if not alternatives:
                raise PlanningError(
                    f"step {index + 1}: the arms would touch ({touch})"
                    + ("; no turn of a held round object keeps them apart" if forced else "")
                )
            arm, k = alternatives.pop(0)
            forced = {arm: k}
            self.report.arm_turn_replans += 1

    def _step_motions(
        self, program: Program, index: int, forced: dict[str, int]
    ) -> tuple[
        list[Segment], dict[str, list], list[str], dict[str, int | None], dict[str, _GuardPlan]
    ]:
        """Each arm's motion in a step, retimed: (segments before the motion (grippers
        opening), per arm its slices ((t, q) or None each), arms whose grippers close after it,
        per arm the turn index its held round object took in a move or follow (None
        otherwise), the guarded pushes that end the step's follows). ``forced``: per arm, the
        turn to take. A follow's lead-in to its first pose is a slice of its own, before the
        step's main slice, so that two follows start together and keep the demonstrated pace
        side by side (stirring while pouring) however long one arm's lead-in is."""
        step = program.steps[index]
        vmax = self.robot.max_joint_velocity
        pre: list[Segment] = []
        timed: dict[str, list[tuple[np.ndarray, np.ndarray] | None]] = {}
        closing: list[str] = []
        turns: dict[str, int | None] = {}
        guards: dict[str, _GuardPlan] = {}
        for arm in [a.name for a in self.robot.arms]:
            action = step.action(arm)
            start_q = self.arms[arm].q.copy()
            lead, path, min_duration, turn = None, None, 0.0, None
            if isinstance(action, Grasp):
                path = self._grasp(program, index, arm, action)
                closing.append(arm)
            elif isinstance(action, Move):
                path, turn = self._carry(arm, action, only=forced.get(arm))
            elif isinstance(action, Follow):
                lead, path, min_duration, turn, guard = self._follow(
                    arm, action, only=forced.get(arm)
                )
                if guard is not None:
                    guards[arm] = guard
            elif isinstance(action, Ungrasp):
                pre.append(self._gripper(arm, "open"))
                path = self._retreat(arm)
            turns[arm] = turn if self.arms[arm].held_round else None
            slices: list[tuple[np.ndarray, np.ndarray] | None] = []
            for part, start in ((lead, start_q), (path, start_q if lead is None else lead[-1])):
                if part is None or np.allclose(part, start):
                    slices.append(None)
                    continue
                t, q = retime(np.vstack([start, part]), vmax, self.dt)
                if part is path and min_duration > t[-1]:  # the demonstrated pace where it can
                    t = t * (min_duration / t[-1])
                slices.append((t, q))
            timed[arm] = slices
        if all(s[0] is None for s in timed.values()):  # no lead-in: one slice
            timed = {arm: s[1:] for arm, s in timed.items()}
        return pre, timed, closing, turns, guards

    def _arms_touch(
        self, arm_names: list[str], timed: dict, moving: list[ArmSegment]
    ) -> str | None:
        """Where the two arms come closer than ``ARM_CLEARANCE_M`` along the synchronised
        slice (both arms' joints interpolated together), or None. Only a step in which both arms
        move (in the same slice) needs it: an arm moving alone was planned against the other's
        actual joints."""
        if len(arm_names) != 2 or all(
            a is None or b is None
            for a, b in zip(timed[arm_names[0]], timed[arm_names[1]], strict=True)
        ):
            return None
        qadr = tuple(int(i) for a in arm_names for i in self.qadr[a])
        first_joints = [
            self.model.joint(f"{self.robot.prefix}/{a.joints[0]}") for a in self.robot.arms
        ]
        root_a, root_b = (self.model.body(int(j.bodyid[0])).name for j in first_joints)
        checker = _arm_pair_checker(self.model, qadr, (root_a, root_b))
        checker.set_reference(self._world_qpos())
        for segment in moving:
            for i in path_samples(segment.q):
                if not checker.is_free(segment.q[i]):
                    a, b, depth = checker.contacts(segment.q[i])[0]
                    return (
                        f"{a} and {b} {depth * 1000:+.0f} mm apart at "
                        f"{segment.t[i]:.1f} s of {segment.t[-1]:.1f} s"
                    )
        return None

    def _guarded_segment(
        self, arm_names: list[str], arm: str, guard: _GuardPlan, step_index: int
    ) -> GuardedSegment:
        """A guarded push as a plan segment: the other arm holds where the step left it."""
        q = np.hstack(
            [guard.q if a == arm else np.tile(self.arms[a].q, (len(guard.t), 1)) for a in arm_names]
        )
        return GuardedSegment(
            f"step {step_index + 1} push", guard.t, q, guard.sensor, guard.direction,
            CONTACT_GUARD_N,
        )  # fmt: skip

    def _gripper(self, arm: str, posture: str) -> HandSegment:
        index = [a.name for a in self.robot.arms].index(arm)
        return HandSegment(f"{arm} gripper", posture, GRIPPER_S, arm=index)

    def _synchronised(
        self, arm_names: list[str], timed: dict[str, list], step_index: int
    ) -> list[ArmSegment]:
        """The step's slices on one clock: each slice of both arms starts together and lasts as
        long as the slower arm's (the paper's synchronised slices)."""
        if all(v is None for slices in timed.values() for v in slices):
            return []
        name = f"step {step_index + 1}"
        if len(arm_names) == 1:
            return [ArmSegment(name, t - t[0], q) for t, q in filter(None, timed[arm_names[0]])]
        a, b = arm_names
        # An arm that moves in some slice holds, before its motion, where that motion starts
        # (its state is already the step's end); one that never moves holds where it is.
        out_a, out_b = synchronise(
            timed[a], timed[b], *(None if any(timed[x]) else self.arms[x].q for x in (a, b))
        )
        return [
            ArmSegment(name, ta - ta[0], np.hstack([qa, qb]))
            for (ta, qa), (_, qb) in zip(out_a, out_b, strict=True)
        ]
