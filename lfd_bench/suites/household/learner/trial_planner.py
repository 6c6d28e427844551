"""One trial's plan for a mobile manipulator, segment by segment: localisation against the room
map, base poses from which the arm reaches, drives, joint-space and Cartesian moves
(Ehrenmann, Zöllner, Rogalla and Dillmann 2002, §6: the program "mapped to a specific robot")."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import replace

import mujoco
import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose, yaw_quat
from lfd_bench.learners.base import PlanningContext
from lfd_bench.planning.collision import CollisionChecker
from lfd_bench.planning.plan import ArmSegment, GuardedSegment, HandSegment, Plan, Segment
from lfd_bench.planning.retime import retime
from lfd_bench.planning.rrt import rrt_connect
from lfd_bench.sim.placement import fixture_key
from lfd_bench.suites.household.learner import force_rules as rules
from lfd_bench.suites.household.learner.arm_model import (
    ARM_CLEARANCE_M,
    ROBOT_CLEARANCE_M,
    _arm_planner,
    _arm_qadr,
    _base_qadr,
    _checker,
    arm_geometry,
    drive_tuck,
    ik_seeds,
    platform_radius,
)
from lfd_bench.suites.household.learner.localization import (
    localize,
    locate_fixture,
    map_segments,
    odometry_command,
    odometry_prior,
    scan_from_scene,
)
from lfd_bench.suites.household.learner.mobile import (
    Drive,
    DriveLimits,
    FreeSpace,
    base_trajectory,
    choose_base_pose,
    plan_drive,
)
from lfd_bench.suites.household.learner.room_map import Support, _planar, room_map

JOINT_MOVE_SPEED = 1.0
"""Fraction of the robot's joint speed limit free joint-space moves use."""
LOADED_MOVE_SPEED = 0.5
"""The fraction while the hand holds something: a plate pinched at its rim hangs from the
fingertips, and swung in at full joint speed it was shaken out (seed 4242)."""
LOADED_ACCEL = 0.5
"""The drive's accelerations while the hand holds something, as a fraction of the empty
platform's: a 0.4 kg plate hanging from a rim pinch 0.6 m ahead of the axis swung out of the
fingers when the base started and stopped at full acceleration (seed 777, trial 2)."""
CARRY_OFFSETS = ((0.0, 0.0, 0.0), (0.1, 0.0, 0.0), (0.15, 0.0, 0.05), (0.2, 0.0, 0.0),
                 (0.1, 0.0, 0.1), (0.25, 0.0, 0.05), (0.3, 0.0, 0.0))  # fmt: skip
"""Offsets (base frame, m) from the tucked hand's position tried for carrying a load: a hand
held level (a grasp from the side) cannot fold as close to the torso as one pointing down."""
CARRY_SPEED_M_S = 0.15
"""TCP speed (m/s) of the straight move that brings a load in over the platform."""
CARRY_TURNS_RAD = tuple(np.radians((0.0, 45.0, -45.0, 90.0, -90.0, 135.0, -135.0, 180.0)))
"""Turns of the carried load about the vertical tried at each carry offset."""
DRIVE_CHECK_M = 0.05
DRIVE_CHECK_RAD = 0.1
"""A drive is checked in 3D at samples this far apart."""
HEAD_ON_M = (0.0, 0.3, 0.5)
"""Straight legs (m) out of the start and into the goal tried for a drive, in turn, until one
is clear in 3D (:func:`~.mobile.plan_drive`'s ``head_on_m``): the shortest drive first."""
SEED_ITERS = 25
"""IK iterations each seed gets before the closest is solved on."""
SEED_ROT_M = 0.1
"""Metres of position error one radian of orientation error counts as when seeds are ranked."""
BASE_TRIES = 30
"""Base poses tried per grasp (or put-down) variant before the next variant."""
NEIGHBOUR_CLEARANCE_M = 0.03
"""Clearance (m) the open hand keeps from crockery already put down, at every pose of a
put-down: at 1 cm the opening fingers of the saucer's rim pinch still struck the plate's rim
beside it (34 N, 8.6 weights; seed 6161, trial 6): the hand stops a few millimetres off its
plan where the guard ends the put-down, and the fingers sweep on opening."""
REACH_MARGIN_M = 0.02
"""The reach test keeps the wrist this much inside the stretched arm's length."""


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
        self.loaded_limits = replace(self.limits, max_accel=self.limits.max_accel * LOADED_ACCEL,
                                     max_yaw_accel=self.limits.max_yaw_accel * LOADED_ACCEL)
        """Gentler starts and stops while the hand holds something."""
        self.qpos = np.asarray(ctx.qpos, dtype=float).copy()
        self.arm_qadr = _arm_qadr(self.model, self.robot)
        self.base_qadr = _base_qadr(self.model, self.robot)
        self.platform = platform_radius(self.model, self.root, self.arm_qadr)
        table = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "table")
        self._table_body: int | None = table if table >= 0 else None
        """The movable table's body (the collision checkers are moved to the believed pose)."""
        self.carrying: str | None = None
        self._drives: dict[tuple, Drive | str] = {}
        """Drives checked so far (or why none was clear), by start, goal, arm and load."""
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

    def mark(self) -> tuple[int, np.ndarray]:
        """Where the plan stands (segments so far, plan vector), for :meth:`rollback`."""
        return len(self.segments), self.q.copy()

    def rollback(self, mark: tuple[int, np.ndarray]) -> None:
        """Drop the segments added since ``mark`` (an alternative is tried instead)."""
        n, q = mark
        del self.segments[n:]
        self.q = q.copy()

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

    def reach(self, base: np.ndarray, poses: Sequence[Pose], q_init: np.ndarray,
              clear_of: tuple[str, ...] = ()) -> list[np.ndarray] | None:  # fmt: skip
        """The arm's joints at each hand pose with the base at ``base`` (map frame), each
        warm-started from the last, or None where one is out of reach or collides.
        ``clear_of``: objects (the crockery already put down) the arm must keep
        :data:`ARM_CLEARANCE_M` from at every pose, not only at the first: putting the saucer
        down beside the plate, F1 pressed the plate's rim with 34 N (8.7 weights, seed 6161)."""
        if not self._within_reach(base, poses):
            self._why["out of the arm's reach"] += 1
            return None
        if not self.robot_free(base, self.q_arm):
            self._why["parked robot collides"] += 1
            return None
        # The seeds first: computed once per process, they set the arm planner's reference to
        # the base at the origin, and computed after the reference below they made the first
        # reach of a process solve for a base standing elsewhere (it failed, and a worker's
        # first trial planned differently from the same trial run later: seed 202, trial 4).
        seeds = ik_seeds(self.robot.name)
        self._reference(base)
        qs = []
        q = np.asarray(q_init, dtype=float)
        for k, pose in enumerate(poses):
            if k == 0:  # from afar: the seed (and the arm's typical postures) that gets closest
                q = self._best_seed(pose, (q, *seeds))
            try:
                q = self.planner.solve(pose, q)
            except PlanningError:
                self._why[f"IK fails at hand pose {k}"] += 1
                return None
            qs.append(q)
        if not self._arm_free(base, qs[0]):
            self._why["arm collides at the first hand pose"] += 1
            return None
        if clear_of and any(self._touches(base, q, clear_of) for q in qs[1:]):
            self._why[f"the arm would touch {', '.join(clear_of)}"] += 1
            return None
        return qs

    def _touches(self, base: np.ndarray, q_arm: np.ndarray, names: tuple[str, ...]) -> bool:
        """Does the arm at ``q_arm`` (base at ``base``, the hand open) come within
        :data:`NEIGHBOUR_CLEARANCE_M` of one of the named objects?"""
        checker = self._arm_checker(base, NEIGHBOUR_CLEARANCE_M)
        prefixes = tuple(f"{n}/" for n in names)
        return any(a.startswith(prefixes) or b.startswith(prefixes)
                   for a, b, _ in checker.contacts(q_arm))  # fmt: skip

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

    @property
    def _held(self) -> tuple[str, ...]:
        """The object in the hand, if any: left out of the collision checks."""
        return () if self.carrying is None else (self.carrying,)

    def _robot_checker(self) -> CollisionChecker:
        qadr = tuple(int(a) for a in (*self.base_qadr, *self.arm_qadr))
        checker = self._furnished(_checker(self.model, qadr, ROBOT_CLEARANCE_M, self._held))
        checker.set_reference(self.qpos)
        return checker

    def _arm_checker(self, base: np.ndarray, margin: float, ignore: tuple[str, ...] = ()
                     ) -> CollisionChecker:  # fmt: skip
        """A checker of the arm's joints with the base parked at ``base`` (map frame)."""
        qpos = self.qpos.copy()
        qpos[self.base_qadr] = base
        checker = self._furnished(
            _checker(self.model, tuple(int(a) for a in self.arm_qadr), margin, ignore)
        )
        checker.set_reference(qpos)
        return checker

    def _furnished(self, checker: CollisionChecker) -> CollisionChecker:
        """A cached collision checker with the table where the robot believes it stands. A
        checker copies the model it is built from, so it kept the table of the process's first
        trial (the table is a fixture moved in the model, not in qpos): a later trial's drive
        was refused for touching a table that stood elsewhere (seed 202, trial 3: "the robot
        would touch table-albert/base_link"), and a drive past the real one was not checked."""
        m = checker.model
        if self._table_body is not None:
            x, y, yaw = (float(v) for v in self.room.table)
            m.body_pos[self._table_body] = (x, y, m.body_pos[self._table_body][2])
            m.body_quat[self._table_body] = yaw_quat(yaw)
        return checker

    def _arm_free(self, base: np.ndarray, q_arm: np.ndarray) -> bool:
        return self._arm_checker(base, ARM_CLEARANCE_M).is_free(q_arm)

    def base_for(self, support: Support, poses: Sequence[Pose], q_init: np.ndarray,
                 max_tries: int = 40, clear_of: tuple[str, ...] = ()
                 ) -> tuple[np.ndarray, list[np.ndarray]]:  # fmt: skip
        """A base pose beside ``support`` from which the arm reaches every hand pose (clear of
        ``clear_of``, :meth:`reach`)."""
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
                lambda b: self._reach_by_drive(b, poses, q_init, clear_of),
                max_tries=max_tries,
                side=support.side(),
                within=lambda b: self._within_reach(b, poses),
            )
        except PlanningError as exc:
            why = ", ".join(f"{n}x {w}" for w, n in self._why.most_common(3))
            raise PlanningError(f"{exc} ({why})" if why else str(exc)) from None
        return pose, qs  # type: ignore[return-value]

    def _reach_by_drive(self, base: np.ndarray, poses: Sequence[Pose], q_init: np.ndarray,
                        clear_of: tuple[str, ...] = ()) -> list[np.ndarray] | None:  # fmt: skip
        """:meth:`reach`, and only where the base can drive there from where it stands with
        the arm as it is now (the tucked arm, or the arm carrying a load): the drive is checked
        in 3D, so a base pose beside a wall the arm would sweep into is passed over for the
        next instead of failing the plan."""
        qs = self.reach(base, poses, q_init, clear_of)
        if qs is None:
            return None
        try:
            self._drive_to(base)
        except PlanningError:
            self._why["no drive there clear in 3D"] += 1
            return None
        return qs

    def _drive_to(self, goal: np.ndarray) -> Drive:
        """The first drive (:data:`HEAD_ON_M`) from the believed pose to ``goal`` along which
        the whole robot, arm held as it is, stays clear in 3D; remembered for :meth:`drive`."""
        key = (tuple(np.round(self.belief, 9)), tuple(np.round(goal, 9)),
               tuple(np.round(self.q_arm, 9)), self.carrying, tuple(sorted(self.placed)))
        cached = self._drives.get(key)
        if isinstance(cached, Drive):
            return cached
        if cached is not None:
            raise PlanningError(cached)
        why = ""
        for head_on in HEAD_ON_M:
            try:
                limits = self.limits if self.carrying is None else self.loaded_limits
                drive = plan_drive(self.belief, goal, self.space(self.platform), limits, head_on)
            except PlanningError as exc:
                why = why or str(exc)
                continue
            hit = self._drive_hits(drive)
            if hit is None:
                self._drives[key] = drive
                return drive
            why = why or hit
        self._drives[key] = why
        raise PlanningError(why)

    def _drive_hits(self, drive: Drive) -> str | None:
        """Where along ``drive`` the robot (arm as it is now) would touch something, or None."""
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
                return f"the robot would touch {hits} at {np.round(pose, 2).tolist()}"
        return None

    def _sweet_spot(self) -> np.ndarray:
        """Where (base frame, xy) the wrist is most comfortable: ahead of the shoulder by the
        middle of the arm's folded and stretched shoulder-to-wrist distances."""
        shoulder, _, length, folded = arm_geometry(self.robot.name)
        return np.array([shoulder[0] + 0.5 * (length + folded), shoulder[1]])

    def space(self, radius: float) -> FreeSpace:
        return FreeSpace(self.room.obstacles, radius, inside=self.room.floor)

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
            checker = self._arm_checker(self.belief, ARM_CLEARANCE_M, self._held)
            if not checker.is_free(start):  # the hand leaving what it just let go of
                self.info["unchecked_moves"] = self.info.get("unchecked_moves", 0.0) + 1.0
            elif not checker.segment_free(start, goal, 0.05):
                lo, hi = checker.joint_limits()
                path = rrt_connect(checker, start, goal, lo, hi, self.rng, max_iters=800)
        speed = JOINT_MOVE_SPEED if self.carrying is None else LOADED_MOVE_SPEED
        t, q = retime(path, speed * self.robot.max_joint_velocity, 0.02,
                      stop_at_waypoints=True)  # fmt: skip
        if len(t) < 2:
            return
        base = np.tile(self.q[: self.nb], (len(t), 1))
        self._add(ArmSegment(name, t, np.concatenate([base, q], axis=1)))

    def drive(self, name: str, goal: np.ndarray) -> None:
        """Drive the base (arm held as it is) to a map pose, drivable, its platform clear of
        the furniture's footprints and the whole robot clear in 3D along the way."""
        try:
            drive = self._drive_to(goal)
        except PlanningError as exc:
            raise PlanningError(f"{name}: {exc}") from None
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
        (or near it, :data:`CARRY_OFFSETS`) with the hand's tilt kept, so the load stays as it
        was lifted, turned about the vertical if need be (:data:`CARRY_TURNS_RAD`: a level
        load stays level). The saucer's top grasp, held as lifted, put the wrist into the
        forearm at the tucked position and out of reach everywhere ahead of it (seed 4242)."""
        # The seeds first: computed once per process, they move the planner's reference.
        seeds = (self.q_arm, self.tuck, *ik_seeds(self.robot.name))
        self._reference(self.belief)
        tucked = self.planner.forward(self.tuck)
        base_pose = Pose(np.array([*self.belief[:2], 0.0]), yaw_quat(self.belief[2]))
        in_base = base_pose.inverse() @ hand_world
        tuck_in_base = base_pose.inverse() @ tucked
        for offset in CARRY_OFFSETS:
            for turn in CARRY_TURNS_RAD:
                quat = (Pose(np.zeros(3), yaw_quat(turn)) @ in_base).quat
                target = base_pose @ Pose(tuck_in_base.pos + offset, quat)
                q_near = self._best_seed(target, seeds)
                try:
                    q = self.planner.solve(target, q_near)
                except PlanningError:
                    continue
                if self.robot_free(self.belief, q):
                    return q
        raise PlanningError("no arm pose carries the load over the platform")

    def carry(self, name: str, hand_world: Pose) -> None:
        """Bring the held load in over the platform (:meth:`carry_pose`, :meth:`loaded_move`);
        the arm ends exactly at the carry pose, which the drives are checked with."""
        self.loaded_move(name, self.carry_pose(hand_world), exact=True)

    def loaded_move(self, name: str, q_goal: np.ndarray, exact: bool = False) -> None:
        """Move a held load to the arm joints ``q_goal``: a straight TCP move at
        :data:`CARRY_SPEED_M_S` (the hand's orientation interpolated, a level load kept
        level), then the rest in joint space; all in joint space where the line has no IK
        solution. A joint move turns the hand however the joints interpolate: a plate pinched
        at its rim was tipped out of the fingers half way to the carry pose (seed 777, trial
        4), a saucer on the way to the table's transfer (seed 6161, trial 0). The line's IK
        may end with the elbow elsewhere than ``q_goal``'s (the arm is redundant), and parked
        beside the table that elbow hit it: hence the joint-space rest, about the same hand
        pose, where ``exact`` (the arm must end at ``q_goal``) or where the line's end is not
        clear of the scene. That rest can be a long swing of the joints, and a saucer swung
        out of the hand in it at the table (seed 6161, trial 0): without ``exact`` a clear
        end of the line is kept."""
        self._reference(self.belief)
        start = self.planner.forward(self.q_arm)
        goal = self.planner.forward(q_goal)
        try:
            self._add(self.motion().line(name, self.q_arm, start, goal, CARRY_SPEED_M_S))
        except PlanningError:
            pass
        else:
            if not exact and self._arm_free(self.belief, self.q_arm):
                return
        # Checked: from the line's end the joints may have a long way to the carry pose, and
        # unchecked the arm struck its own platform on the way and stayed there, every later
        # segment then starting from where it stuck (seed 7373, trial 3: the saucer put down
        # 50 cm above the table, and let fall).
        self.joint_move(name, q_goal)

    def plan(self) -> Plan:
        return Plan(tuple(self.segments), dict(self.info))


# ------------------------------------------------------------------------------------------------
