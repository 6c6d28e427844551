"""The context rules of §4: which sensor constraint each phase of a pick-and-place runs under.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002), §4: "a set of logical rules that select sensor
constraints depending on the execution context":

* **Approach**: "The main approach direction vector is determined. Force control is set to 0 in
  orthogonal direction to the approach vector. Along the grasp direction a maximum force threshold
  is been selected." Here: a straight Cartesian move along the approach direction that is a
  :class:`~lfd_bench.planning.plan.GuardedSegment` on the wrist force sensor, read through a
  low-pass filter (:data:`GUARD_FILTER_S`): it stops when the hand is pushed back along the
  approach by more than :data:`APPROACH_FORCE_N`. Across the approach the arm gives way to the
  filtered force (an admittance, :data:`APPROACH_YIELD_M_S_PER_N`): the executor has position
  servos only, so "force control set to 0" is a set-point that yields. The move is slow
  (:data:`CONTACT_SPEED_M_S`) wherever a part of the hand may meet the object.
* **Grasp**: "Set force control to 0 in all directions", then "force controlled grasping by closing
  the fingers". Here: a :class:`~lfd_bench.planning.plan.HandSegment` (the arm holds still at
  its set-point) commanding the mapped posture at a limited set-point speed
  (:data:`CLOSE_SPEED_RAD_S`), so the fingers meet the object slowly; the Barrett-like hand's
  finger servos are force-limited (their MJCF ``forcerange``, F1 and F2 at half in a prismatic
  wrap, robot.py), so each finger then pushes with at most that torque. The arm does not yield
  while the fingers close: an admittance on the wrist force there (2-5 mm/s per N) loaded the
  counter more, not less (seed 7's top grasp of the glass: 3.3 weights stiff, 6.3 and 10.5
  yielding). At 30 mm/s per N, fast enough for the hand to give way before a cup slides (a
  fingertip meets it at about 5 cm/s; it slides at 1.8 N), the cup's grasp pressed the counter
  with 14 N instead of 44 N (seed 6161, trial 0), but the glass test's grasp rose from 4.7 to
  6.4 weights, and lay-table gained 1 trial of 10 on each of two development seeds (6161,
  7373): within noise, so not adopted. In the arm's axes only across the approach, or only
  horizontally, no trial was laid and the plate was pressed with up to 450 N.
* **Retract**: "The main approach direction vector is determined" again: straight back along the
  approach (and up for a grasp from the side), plain position control.
* **Transfer**: "Segments of basic movements are chunked into complex robot moves depending on
  direction and speed": :func:`chunk_transfer` merges consecutive pieces of the demonstrated path
  whose direction turns by less than :data:`CHUNK_TURN_DEG` and whose speed stays within a factor
  :data:`CHUNK_SPEED_RATIO`; each chunk becomes one straight robot move at the chunk's speed.
* **Place** (the same approach rule toward the table): lower until the wrist sensor feels the table
  push up by :data:`PLACE_FORCE_N` (a GuardedSegment, direction +z), open the hand, retract.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.planning.cartesian import CartesianPlanner
from lfd_bench.planning.plan import ArmSegment, GuardedSegment, HandSegment

APPROACH_FORCE_N = 1.5
"""Force (N) pushing the hand back along its approach that ends an approach: a touch, not a
shove. The crockery's "broken" limit is 6 times an item's weight (lay-table-v1: 13 N for a
0.22 kg glass), and a stiff arm adds newtons per millimetre pressed on after the threshold, so
the threshold is low; the arm's own acceleration at the slow contact speed moves the reading
by a few tenths of a newton (the hand's ~1.2 kg at ≤ 0.2 m/s²). At 3 N a glass was pressed
into the counter with 19-35 N."""
PLACE_FORCE_N = 1.0
"""Force (N) the table pushes up on the carried object that ends a put-down: under half the
lightest item's weight (the glass and the cup, 0.22 kg: 2.2 N), since a held object that slips
in the fingers as it lands passes only part of its weight to the wrist (2 N let a glass be
pressed on through the whole overshoot)."""
APPROACH_SPEED_M_S = 0.05
"""TCP speed (m/s) of guarded moves: slow enough that the servos stop within a few millimetres of
the contact (the guard is checked every physics step; the arm's momentum at 5 cm/s is small)."""
CONTACT_ZONE_M = 0.04
"""The last stretch (m) of a guarded move, where contact is expected (the grasp or put-down
pose, perception's and the localisation's errors, the overshoot), is made at
:data:`CONTACT_SPEED_M_S`; the rest at the move's own speed."""
CONTACT_SPEED_M_S = 0.015
"""TCP speed (m/s) into contact: the arm is stiff, so the force builds by tens of newtons per
centimetre pressed; at 1.5 cm/s the filtered guard's ~10 ms lag presses on by 0.15 mm (at 5 cm/s
a glass was pressed into the counter with 27-35 N, over 6 times its weight)."""
PLACE_SPEED_M_S = 0.02
"""TCP speed (m/s) of the guarded put-down: slower than the approach, since the load lands with
the arm's stiffness behind it until the guard stops it (35 N on a glass at 5 cm/s)."""
MOVE_SPEED_M_S = 0.15
"""TCP speed (m/s) of free Cartesian moves (retracts, transfer chunks)."""
CART_ACCEL_M_S2 = 0.2
"""TCP acceleration (m/s²) of every Cartesian move's ramps."""
TIME_STEP_S = 0.02
"""Cartesian moves are sampled every this many seconds along their time law (:meth:`timed`)."""
GRASP_S = 1.0
"""Seconds a hand segment takes to close or open (the Barrett BH8's fingers close in about 1 s,
Barrett's BH8-282 manual, approx.)."""
PLACE_OVERSHOOT_M = 0.03
"""How far below the demonstrated put-down height a guarded lowering may go if it feels nothing:
perception's and the localisation's height error, with margin."""
APPROACH_OVERSHOOT_M = 0.01
"""How far past the mapped grasp pose a guarded approach may go if it feels nothing."""
SETTLE_S = 0.4
"""Seconds the arm holds still before a guarded move (its servos' ringing dies out in ~0.2 s)."""
GUARD_FILTER_S = 0.01
"""Time constant (s) of the low-pass filter the guards read the wrist force through (a cut-off
of 16 Hz, as a DLR/ATI-class F/T sensor's configurable filter, approx.). It replaces a 30 ms
debounce on the raw reading, which a fingertip bouncing on the glass (contact pulses of a few
milliseconds, each of tens of newtons) never satisfied: the guard pressed on until the grasp
pose. Filtered, a 5 ms pulse of 10 N lifts the reading by about 4 N, over the thresholds; the
arm's own acceleration (the ~1.2 kg hand at <= 0.2 m/s^2, < 0.3 N) stays under them."""
APPROACH_DEBOUNCE_S = 0.02
"""How long the *filtered* force must stay over an approach's threshold. At 4 ms (two physics
steps) the approach stopped on a fingertip grazing the glass, short of the grasp pose, and the
wrap closed beside it (the glass was not grasped: tests/test_household_execution.py's seed-7
trial); 20 ms on the filtered force waits for the palm's contact."""
PLACE_DEBOUNCE_S = 0.004
"""... and a put-down's (two physics steps: the load landing is the only contact expected)."""
APPROACH_YIELD_M_S_PER_N = 0.002
"""§4's "force control is set to 0 in orthogonal direction to the approach vector", as an
admittance: across the approach the hand gives way to the (filtered) wrist force at 2 mm/s per
newton. The open Barrett fingers leave 8 cm for a 7 cm glass; with the perception's 5 mm and the
base's tracking error a proximal link slid along the glass's side and wedged it against the
palm (20 N sideways, unseen by a guard that reads only along the approach). At 2 mm/s per N the
hand's give has a time constant of tens of milliseconds on a stiff contact, slower than the
guard's 10 ms filter, so it does not chatter."""
CLOSE_SPEED_RAD_S = 0.5
"""Proximal set-point speed (rad/s) of a grasp's close. Commanded at once, a finger's servo
saturates and the finger swings in at about 2 rad/s (its damping's limit) with the reflected
inertia of its drive (armature 0.005 kg m^2: some 3 kg at a contact 4 cm out) and strikes the
glass (contacts of 30-45 N rattling between F1 and F3, the counter loaded with 14-17 weights).
At 0.5 rad/s a finger meets the object at a quarter of that speed and its grip builds over
0.2 s as the set-point passes the contact by the servo's 0.1 rad saturation (the BH8's
controller closes at a set velocity and stops the finger when it stalls, Barrett's manual,
approx.). A 7 cm glass is met within 0.15 rad, inside :data:`GRASP_S`."""
CHUNK_TURN_DEG = 20.0
"""Largest change of direction (deg) within one transfer chunk."""
CHUNK_SPEED_RATIO = 2.0
"""Largest ratio of speeds within one transfer chunk."""
CHUNK_STEP_M = 0.02
"""The demonstrated path is resampled every this many metres before chunking (hand tremor and
tracker noise below it would otherwise look like turns)."""


@dataclass
class ArmMotion:
    """Cartesian moves of one arm with the base parked: a planner over the arm's joints (in the
    scene model, base held at its *estimated* pose) and the base joints to hold in the plan
    vector (the odometry command that brings the base there)."""

    planner: CartesianPlanner
    base_command: np.ndarray
    """Base joints (3,) of the plan vector while the arm moves."""
    max_joint_velocity: float
    sensor: str = "wrist_force"

    def full(self, q_arm: np.ndarray) -> np.ndarray:
        """Plan-vector rows (N, 3 + D) from arm rows (N, D)."""
        q_arm = np.atleast_2d(q_arm)
        return np.concatenate([np.tile(self.base_command, (len(q_arm), 1)), q_arm], axis=1)

    def timed(self, path: np.ndarray, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """Times and joints for a joint path: the TCP on a trapezoid at ``speed`` along its
        arc, slowed as a whole where a joint would pass the robot's limit, sampled every
        :data:`TIME_STEP_S` (the joints between the path's points by arc length)."""
        path = np.asarray(path, dtype=float)
        if len(path) < 2:
            return np.array([0.0, 0.1]), np.vstack([path, path])
        tcp = np.asarray([self.planner.forward(q).pos for q in path])
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(tcp, axis=0), axis=1))])
        total = max(float(arc[-1]), 1e-6)
        t_acc = speed / CART_ACCEL_M_S2
        if CART_ACCEL_M_S2 * t_acc**2 >= total:
            t_acc = float(np.sqrt(total / CART_ACCEL_M_S2))
            peak, flat = CART_ACCEL_M_S2 * t_acc, 0.0
        else:
            peak, flat = speed, (total - CART_ACCEL_M_S2 * t_acc**2) / speed
        duration = 2 * t_acc + flat

        def time_at(s: np.ndarray) -> np.ndarray:  # inverse of the trapezoid's progress
            s_acc = 0.5 * CART_ACCEL_M_S2 * t_acc**2
            return np.where(
                s < s_acc,
                np.sqrt(2 * np.maximum(s, 0) / CART_ACCEL_M_S2),
                np.where(
                    s <= total - s_acc,
                    t_acc + (s - s_acc) / peak,
                    duration - np.sqrt(2 * np.maximum(total - s, 0) / CART_ACCEL_M_S2),
                ),
            )

        t = time_at(arc)
        t = np.maximum.accumulate(t)
        for i in range(1, len(t)):  # strictly increasing (repeated waypoints)
            t[i] = max(t[i], t[i - 1] + 1e-3)
        step = np.diff(t)
        ratio = max(1.0, float(np.max(np.abs(np.diff(path, axis=0)) / step[:, None])
                               / self.max_joint_velocity))  # fmt: skip
        # Resampled every TIME_STEP_S along the trapezoid: kept at the path's 5 mm points, the
        # first interval (5 mm in 0.22 s) is run at its mean speed from the first step, and
        # the velocity feed-forward jumps with it. That kick put 2.7 N on the wrist of an arm
        # holding the 0.55 kg jar, over the put-down's 1 N threshold: the guard stopped at once
        # and the jar was let go 3.6 cm above the shelf.
        dur = float(t[-1])
        times = np.arange(0.0, dur, TIME_STEP_S)
        times = np.append(times[times < dur - 0.5 * TIME_STEP_S], dur)
        if abs(dur - duration * ratio) < 1e-6:  # the trapezoid's own law, slowed by ``ratio``
            a, acc_t = CART_ACCEL_M_S2 / ratio**2, t_acc * ratio
            ramp = 0.5 * a * acc_t**2
            s_at = np.where(times < acc_t, 0.5 * a * times**2,
                            np.where(times <= dur - acc_t, ramp + peak / ratio * (times - acc_t),
                                     total - 0.5 * a * (dur - times) ** 2))  # fmt: skip
            s_at = np.clip(s_at, 0.0, total)
        else:  # repeated waypoints stretched the times: between the path's own times
            s_at = np.interp(times, t, arc)
        q = np.stack([np.interp(s_at, arc, path[:, j]) for j in range(path.shape[1])], axis=1)
        return times, q

    def line(self, name: str, q_arm: np.ndarray, start: Pose, goal: Pose,
             speed: float = MOVE_SPEED_M_S) -> ArmSegment:  # fmt: skip
        """A straight TCP move ``start`` → ``goal`` from the arm joints ``q_arm``."""
        path = self.planner.straight_line(start, goal, q_arm, spacing=0.01)
        t, path = self.timed(path, speed)
        return ArmSegment(name, t, self.full(path))

    def guarded(self, name: str, q_arm: np.ndarray, start: Pose, goal: Pose, push: np.ndarray,
                threshold: float, speed: float = APPROACH_SPEED_M_S,
                debounce: float = APPROACH_DEBOUNCE_S, yield_rate: float = 0.0,
                zone: float = CONTACT_ZONE_M) -> GuardedSegment:  # fmt: skip
        """A slow straight TCP move that stops when the force on the hand along ``push`` (world,
        unit) passes ``threshold`` newtons; its last ``zone`` metres at
        :data:`CONTACT_SPEED_M_S`."""
        dist = float(np.linalg.norm(np.asarray(goal.pos) - np.asarray(start.pos)))
        if dist > zone + 0.01:  # at speed to the contact zone, then slowly into it
            u = 1.0 - zone / dist
            mid = Pose(np.asarray(start.pos) + u * (np.asarray(goal.pos) - start.pos), goal.quat)
            far = self.planner.straight_line(start, mid, q_arm, spacing=0.005)
            near = self.planner.straight_line(mid, goal, far[-1], spacing=0.005)
            t1, p1 = self.timed(far, speed)
            t2, p2 = self.timed(near, CONTACT_SPEED_M_S)
            t, path = np.concatenate([t1, t1[-1] + t2[1:]]), np.vstack([p1, p2[1:]])
        else:
            path = self.planner.straight_line(start, goal, q_arm, spacing=0.005)
            t, path = self.timed(path, min(speed, CONTACT_SPEED_M_S))
        push = np.asarray(push, dtype=float)
        push = push / np.linalg.norm(push)
        return GuardedSegment(name, t, self.full(path), self.sensor, tuple(push.tolist()),
                              threshold, debounce_s=debounce, filter_s=GUARD_FILTER_S,
                              yield_m_s_per_n=yield_rate)  # fmt: skip


def settle(motion: ArmMotion, q_arm: np.ndarray, name: str = "settle") -> ArmSegment:
    """Hold the arm still for :data:`SETTLE_S` before a guarded move: the move's force reference
    is the wrist reading at its start, and an arm still ringing from the move before shifts
    that reading by more than a put-down's threshold (a glass was let go 5 cm above the table)."""
    q = motion.full(np.vstack([q_arm, q_arm]))
    return ArmSegment(name, np.array([0.0, SETTLE_S]), q)


def approach_direction(pre: Pose, grasp: Pose) -> np.ndarray:
    """The main approach direction (unit, world): from the pre-grasp to the grasp."""
    d = np.asarray(grasp.pos) - np.asarray(pre.pos)
    n = float(np.linalg.norm(d))
    if n < 1e-6:
        raise PlanningError("pre-grasp and grasp poses coincide: no approach direction")
    return d / n


def approach(motion: ArmMotion, q_arm: np.ndarray, pre: Pose, grasp: Pose,
             straddle: float = 0.0, name: str = "approach",
             threshold: float = APPROACH_FORCE_N) -> GuardedSegment:  # fmt: skip
    """Approach rule: along the approach direction to (a little past) the grasp pose, stopping
    on a push back along it of :data:`APPROACH_FORCE_N`. ``straddle``: how far (m) the open
    fingers reach past the object along the approach at the grasp (a wrap from the side: the
    TCP ends beyond the object's axis); the slow contact zone grows by it, since the fingertips
    pass beside the object all that way. At 5 cm/s there, F1's tip struck a glass seen 13 mm
    off with 12.7 N (6.7 weights on the counter; seed 202, trial 0), a pulse the guard along the
    approach never stopped on."""
    a = approach_direction(pre, grasp)
    beyond = Pose(np.asarray(grasp.pos) + a * APPROACH_OVERSHOOT_M, grasp.quat)
    return motion.guarded(name, q_arm, pre, beyond, -a, threshold,
                          yield_rate=APPROACH_YIELD_M_S_PER_N,
                          zone=CONTACT_ZONE_M + max(0.0, straddle))  # fmt: skip


def grasp(posture: str, arm: int = 0) -> HandSegment:
    """Grasp rule: the arm held (no force on it), the fingers closed into the mapped posture by
    their force-limited servos."""
    return HandSegment(f"grasp ({posture})", posture, GRASP_S, arm=arm,
                       speed_rad_s=CLOSE_SPEED_RAD_S)  # fmt: skip


def release(arm: int = 0, posture: str = "open") -> HandSegment:
    """Ungrasp: open the hand, the arm held. ``posture``: the open hand to go to, the grasp's
    pre-shape where it has one (``circular_pre``, ``tripod_pre``): going to ``open`` swings the
    spread back to 0 with the fingers still at the object, and F1 and F2 clamped the cup against
    F3's open finger and carried it off again (seed 6161)."""
    return HandSegment("release", posture, GRASP_S, arm=arm)


def retract(motion: ArmMotion, q_arm: np.ndarray, at: Pose, direction: np.ndarray,
            distance: float, up: float = 0.0, name: str = "retract") -> ArmSegment:  # fmt: skip
    """Retract rule: straight back along ``-direction`` by ``distance`` (and ``up`` metres
    higher), orientation kept."""
    d = np.asarray(direction, dtype=float)
    goal = Pose(np.asarray(at.pos) - d / np.linalg.norm(d) * distance + (0.0, 0.0, up), at.quat)
    return motion.line(name, q_arm, at, goal)


def place(motion: ArmMotion, q_arm: np.ndarray, above: Pose, put_down: Pose) -> GuardedSegment:
    """Place rule: lower from ``above`` towards (a little below) ``put_down`` until the table
    pushes up by :data:`PLACE_FORCE_N`."""
    low = Pose(np.asarray(put_down.pos) - (0.0, 0.0, PLACE_OVERSHOOT_M), put_down.quat)
    return motion.guarded("place", q_arm, above, low, np.array([0.0, 0.0, 1.0]), PLACE_FORCE_N,
                          PLACE_SPEED_M_S, PLACE_DEBOUNCE_S)  # fmt: skip


# ------------------------------------------------------------------------------------------------
# Transfer chunking.
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Chunk:
    """One robot move of a chunked transfer: the path's index range, its end point and speed."""

    start: int
    end: int
    """Indices into the resampled path (inclusive)."""
    speed_m_s: float


def resample_path(t: np.ndarray, points: np.ndarray, step: float = CHUNK_STEP_M
                  ) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Times and points of a path kept every ``step`` metres of travel (first and last kept)."""
    t, points = np.asarray(t, dtype=float), np.asarray(points, dtype=float)
    if len(t) != len(points) or len(t) < 2 or points.ndim != 2:
        raise PlanningError(f"transfer path needs ≥ 2 timed points, got {points.shape}")
    keep = [0]
    for i in range(1, len(points)):
        if np.linalg.norm(points[i] - points[keep[-1]]) >= step:
            keep.append(i)
    if keep[-1] != len(points) - 1:
        if len(keep) > 1 and np.linalg.norm(points[-1] - points[keep[-1]]) < 0.5 * step:
            keep[-1] = len(points) - 1
        else:
            keep.append(len(points) - 1)
    return t[keep], points[keep]


def chunk_transfer(
    t: np.ndarray,
    points: np.ndarray,
    max_turn_deg: float = CHUNK_TURN_DEG,
    speed_ratio: float = CHUNK_SPEED_RATIO,
) -> tuple[np.ndarray, list[Chunk]]:
    """The demonstrated transfer path (times (N,), points (N, 3)) resampled and cut into chunks
    of similar direction and speed (§4, "Transfer"): a piece joins the current chunk when its
    direction is within ``max_turn_deg`` of the chunk's first piece and its speed within a
    factor ``speed_ratio`` of the chunk's mean. Returns the resampled points and the chunks."""
    t, points = resample_path(t, points)
    steps = np.diff(points, axis=0)
    lengths = np.linalg.norm(steps, axis=1)
    dts = np.maximum(np.diff(t), 1e-6)
    speeds = lengths / dts
    dirs = steps / np.maximum(lengths, 1e-9)[:, None]
    cos_turn = np.cos(np.radians(max_turn_deg))
    chunks: list[Chunk] = []
    first = 0
    for i in range(1, len(steps)):
        mean = float(np.sum(lengths[first:i]) / np.sum(dts[first:i]))
        same_way = float(dirs[i] @ dirs[first]) >= cos_turn
        same_pace = 1.0 / speed_ratio <= speeds[i] / max(mean, 1e-9) <= speed_ratio
        if not (same_way and same_pace):
            chunks.append(Chunk(first, i, mean))
            first = i
    mean = float(np.sum(lengths[first:]) / np.sum(dts[first:]))
    chunks.append(Chunk(first, len(steps), mean))
    return points, chunks
