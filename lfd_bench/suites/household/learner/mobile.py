"""The mobile base: where to stand at a piece of furniture, and how to drive there.

ALBERT's platform ODETE has a differential drive (Ehrenmann, Zöllner, Rogalla and Dillmann 2002,
§6): it turns in place and drives along its heading, never sideways. The simulated base is three
position-servoed planar joints (:class:`~lfd_bench.sim.robots.MobileBaseSpec`), holonomic at the
joint level, so the drivability is the planner's job: every drive here is a chain of
rotate-in-place and straight (forward or backward) legs, each on a trapezoidal speed profile within
the base's speed limit and :data:`MAX_ACCEL` / :data:`MAX_YAW_ACCEL`.

Obstacles are the room's rectangles (walls, furniture, chairs) grown by the base's footprint
radius plus :data:`CLEARANCE_M`. A straight drive is tried first; where it is blocked, A* on a
:data:`GRID_M` grid finds a way round and its corners are pulled straight by line of sight.

A base pose at a piece of furniture is searched over standoffs, sideways offsets and headings
facing its nearest side; a pose is taken when the footprint is clear and the arm reaches every
hand pose of the manipulation there (the caller's ``reach``: IK with the base held).
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import product

import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.suites.household.learner.localization import MapRect

MAX_ACCEL = 0.5
"""Linear acceleration limit (m/s²) of the drive: indoor service platforms are set to 0.3-1 m/s²
so a standing upper body and a carried cup do not rock (Pioneer 3-DX's default 0.3 m/s²,
MobileRobots' operations manual; ROS navigation's default ``acc_lim_x`` 2.5 is for bare bases)."""
MAX_YAW_ACCEL = 1.0
"""Yaw acceleration limit (rad/s²), same reasoning: a turn in place at 0.5 m from the axis gives
0.5 m/s² at the hand."""
CLEARANCE_M = 0.05
"""Clearance (m) the footprint keeps from every wall and piece of furniture while driving and
standing: the localisation error (~1 cm) and the servo's lag (~1 cm at speed) with margin."""
GRID_M = 0.05
"""Cell size (m) of the A* grid for drives round obstacles."""
MAX_YAW_RAD = 1.5 * np.pi
"""A drive ends with its yaw within this of zero (turning the long way where the short way
would leave it beyond): the base's yaw servo has a range (±2π), and drive after drive the
shortest turns can add up past it."""
SAMPLE_S = 0.02
"""Sample period (s) of drive trajectories (the executor interpolates between samples)."""
STANDOFFS_M = (0.0, 0.05, 0.1, 0.15, 0.2, 0.3)
"""Gaps (m) between the clear footprint and the furniture's side tried for a base pose."""
SIDE_OFFSETS_M = (0.0, -0.1, 0.1, -0.2, 0.2, -0.3, 0.3)
"""Offsets (m) along the furniture's side from the hand targets' centre."""
HEADINGS_RAD = tuple(np.radians((0.0, -20.0, 20.0, -40.0, 40.0)))
"""Base headings tried, relative to facing the side square on."""


@dataclass(frozen=True)
class DriveLimits:
    """How fast the base may go: the robot's speed limit and this module's accelerations."""

    max_speed: float
    max_yaw_rate: float
    max_accel: float = MAX_ACCEL
    max_yaw_accel: float = MAX_YAW_ACCEL


# ------------------------------------------------------------------------------------------------
# Free space.
# ------------------------------------------------------------------------------------------------


def rect_distance(rect: MapRect, points: np.ndarray) -> np.ndarray:
    """Distance (N,) of points (N, 2) to a rectangle (0 inside)."""
    c, s = np.cos(rect.yaw), np.sin(rect.yaw)
    d = np.asarray(points, dtype=float).reshape(-1, 2) - (rect.cx, rect.cy)
    local = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)
    out = np.maximum(np.abs(local) - (rect.hx, rect.hy), 0.0)
    return np.hypot(out[:, 0], out[:, 1])


@dataclass(frozen=True)
class FreeSpace:
    """Where a circular footprint of ``radius`` keeps ``clearance`` from every obstacle."""

    obstacles: tuple[MapRect, ...]
    radius: float
    clearance: float = CLEARANCE_M
    inside: MapRect | None = None
    """The room's floor (inside its walls), if known: a point outside it is never free. Thin
    walls alone leave the floor beyond them "clear", and a base pose chosen out there (a
    shelf's place pose behind the cupboard's wall) had no drive to it."""

    def clearance_at(self, points: np.ndarray) -> np.ndarray:
        """Gap (N,) between the footprint at each point and the nearest obstacle (negative
        outside :attr:`inside`)."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        d = np.full(len(points), np.inf)
        if self.obstacles:
            d = np.min([rect_distance(r, points) for r in self.obstacles], axis=0)
        if self.inside is not None:
            d = np.where(rect_distance(self.inside, points) > 0, -np.inf, d)
        return d - self.radius

    def free(self, points: np.ndarray) -> np.ndarray:
        return self.clearance_at(points) >= self.clearance

    def segment_free(self, a: np.ndarray, b: np.ndarray, step: float = 0.02) -> bool:
        n = max(2, int(np.ceil(np.linalg.norm(np.asarray(b) - a) / step)) + 1)
        u = np.linspace(0.0, 1.0, n)[:, None]
        return bool(self.free(a + u * (np.asarray(b) - a)).all())


def grid_path(space: FreeSpace, start: np.ndarray, goal: np.ndarray, margin: float = 3.0
              ) -> list[np.ndarray]:  # fmt: skip
    """Waypoints (start, corners..., goal) of a collision-free way on an A* grid, shortcut by
    line of sight; :class:`PlanningError` when there is none."""
    lo = np.minimum(start, goal) - margin
    hi = np.maximum(start, goal) + margin
    if space.obstacles:
        corners = np.concatenate([r.corners() for r in space.obstacles])
        lo = np.maximum(lo, corners.min(axis=0) - 0.5)
        hi = np.minimum(hi, corners.max(axis=0) + 0.5)
    nx, ny = (np.ceil((hi - lo) / GRID_M).astype(int) + 1).tolist()
    xs, ys = lo[0] + GRID_M * np.arange(nx), lo[1] + GRID_M * np.arange(ny)
    cells = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    # Cells keep half a cell more than the clearance, so the corners found stay clear after the
    # line-of-sight shortcut (checked at the true clearance) cuts between them.
    free = (space.clearance_at(cells) >= space.clearance + 0.5 * GRID_M).reshape(nx, ny)

    def cell(p: np.ndarray) -> tuple[int, int]:
        i, j = np.clip(np.round((p - lo) / GRID_M).astype(int), 0, (nx - 1, ny - 1))
        return int(i), int(j)

    s, g = cell(start), cell(goal)
    free[s] = free[g] = True  # the ends were checked by the caller at their exact points
    moves = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]
    cost = {s: 0.0}
    parent: dict[tuple[int, int], tuple[int, int]] = {}
    frontier = [(0.0, s)]
    while frontier:
        _, c = heapq.heappop(frontier)
        if c == g:
            break
        for di, dj in moves:
            n = (c[0] + di, c[1] + dj)
            if not (0 <= n[0] < nx and 0 <= n[1] < ny) or not free[n]:
                continue
            new = cost[c] + float(np.hypot(di, dj))
            if new < cost.get(n, np.inf):
                cost[n], parent[n] = new, c
                heapq.heappush(frontier, (new + float(np.hypot(n[0] - g[0], n[1] - g[1])), n))
    if g not in cost:
        raise PlanningError(
            f"no collision-free drive from {np.round(start, 2).tolist()} to "
            f"{np.round(goal, 2).tolist()} (footprint {space.radius:.2f} m + "
            f"{space.clearance:.2f} m clearance)"
        )
    chain = [g]
    while chain[-1] != s:
        chain.append(parent[chain[-1]])
    points = [start] + [lo + GRID_M * np.array(c) for c in reversed(chain[1:-1])] + [goal]
    out = [points[0]]
    i = 0
    while i < len(points) - 1:  # line-of-sight shortcut: the farthest visible point next
        j = len(points) - 1
        while j > i + 1 and not space.segment_free(points[i], points[j]):
            j -= 1
        out.append(points[j])
        i = j
    return [np.asarray(p, dtype=float) for p in out]


# ------------------------------------------------------------------------------------------------
# Differential-drive trajectories.
# ------------------------------------------------------------------------------------------------


def trapezoid(length: float, v_max: float, a_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Times and progress (0 → length) of a rest-to-rest move within speed and acceleration
    limits (a triangle when the move is too short to reach full speed), sampled every
    :data:`SAMPLE_S`."""
    if length <= 1e-9:
        return np.zeros(1), np.zeros(1)
    t_acc = v_max / a_max
    if a_max * t_acc**2 >= length:  # never reaches v_max
        t_acc = float(np.sqrt(length / a_max))
        v_peak = a_max * t_acc
        t_flat = 0.0
    else:
        v_peak = v_max
        t_flat = (length - a_max * t_acc**2) / v_max
    total = 2 * t_acc + t_flat
    n = max(2, int(np.ceil(total / SAMPLE_S)) + 1)
    t = np.linspace(0.0, total, n)
    s = np.where(
        t < t_acc,
        0.5 * a_max * t**2,
        np.where(
            t < t_acc + t_flat,
            0.5 * a_max * t_acc**2 + v_peak * (t - t_acc),
            length - 0.5 * a_max * np.maximum(total - t, 0.0) ** 2,
        ),
    )
    return t, np.clip(s, 0.0, length)


def _wrap(a: float) -> float:
    return float(np.arctan2(np.sin(a), np.cos(a)))


def drive_legs(waypoints: Sequence[np.ndarray], yaw_start: float, yaw_goal: float
               ) -> list[tuple[str, np.ndarray, np.ndarray]]:  # fmt: skip
    """The legs of a drive through ``waypoints``: ("turn", from, to) and ("straight", from, to)
    as (x, y, yaw) poses. Each straight leg is driven forward or backward (a differential drive
    may reverse, never slide sideways), the choice over all legs that turns least in total,
    the final turn to ``yaw_goal`` included."""
    segs = [(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
            for a, b in zip(waypoints[:-1], waypoints[1:], strict=True)
            if np.linalg.norm(np.asarray(b) - a) >= 1e-6]  # fmt: skip
    headings = [float(np.arctan2(*(b - a)[::-1])) for a, b in segs]
    best, best_cost = (), np.inf
    for choice in product((0.0, np.pi), repeat=len(headings)):
        yaw, cost = float(yaw_start), 0.0
        for h, flip in zip(headings, choice, strict=True):
            turn = _turn(yaw, h + flip)
            cost += abs(turn)
            yaw += turn
        cost += abs(_turn(yaw, yaw_goal))
        if cost < best_cost - 1e-9:
            best, best_cost = choice, cost
    legs: list[tuple[str, np.ndarray, np.ndarray]] = []
    yaw = float(yaw_start)
    for (a, b), h, flip in zip(segs, headings, best, strict=True):
        turn = _turn(yaw, h + flip)
        if abs(turn) > 1e-6:
            legs.append(("turn", np.array([*a, yaw]), np.array([*a, yaw + turn])))
            yaw += turn
        legs.append(("straight", np.array([*a, yaw]), np.array([*b, yaw])))
    turn = _turn(yaw, yaw_goal)
    if abs(turn) > 1e-6:
        end = np.asarray(waypoints[-1])
        legs.append(("turn", np.array([*end, yaw]), np.array([*end, yaw + turn])))
    return legs


def _turn(yaw: float, heading: float) -> float:
    """The turn (rad) from ``yaw`` to ``heading``: the short way, or the long way where the
    short way would leave the yaw beyond :data:`MAX_YAW_RAD` (the yaw servo's range is ±2π; a
    turn between legs went past it too, not only the final one: seed 303, trial 0, "'drive to
    counter' takes albert_base_yaw outside its servo range")."""
    turn = _wrap(heading - yaw)
    if abs(yaw + turn) > MAX_YAW_RAD:
        turn -= np.sign(turn) * 2 * np.pi
    return turn


def legs_trajectory(legs: Sequence[tuple[str, np.ndarray, np.ndarray]], limits: DriveLimits
                    ) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Times (N,) and base poses (N, 3) of the legs driven one after another, each from rest
    to rest on its trapezoid."""
    times, poses, t0 = [np.zeros(1)], [legs[0][1][None, :]] if legs else [], 0.0
    if not legs:
        return np.zeros(0), np.zeros((0, 3))
    for kind, a, b in legs:
        if kind == "turn":
            t, s = trapezoid(abs(b[2] - a[2]), limits.max_yaw_rate, limits.max_yaw_accel)
        else:
            t, s = trapezoid(float(np.linalg.norm(b[:2] - a[:2])), limits.max_speed,
                             limits.max_accel)  # fmt: skip
        length = s[-1] if s[-1] > 0 else 1.0
        u = (s / length)[:, None]
        times.append(t0 + t[1:])
        poses.append(a + u[1:] * (b - a))
        t0 += float(t[-1])
    return np.concatenate(times), np.concatenate(poses)


@dataclass(frozen=True)
class Drive:
    """A planned drive: the base's poses over time in the map frame and how far it goes."""

    t: np.ndarray
    poses: np.ndarray
    """(N, 3) x, y, yaw (continuous, not wrapped) in the map frame."""
    distance_m: float
    rotation_rad: float
    waypoints: tuple[np.ndarray, ...]


def plan_drive(
    start: Sequence[float],
    goal: Sequence[float],
    space: FreeSpace,
    limits: DriveLimits,
    head_on_m: float = 0.0,
) -> Drive:
    """A drivable, collision-free base trajectory from ``start`` to ``goal`` (x, y, yaw, map
    frame): straight if the way is clear, else round the obstacles (:func:`grid_path`).

    ``head_on_m``: the drive leaves ``start`` straight back (or ahead) along its heading by this
    much and comes into ``goal`` straight along the goal's heading over the last this much, so
    the base turns in place only out there, not beside the furniture: the tucked arm reaches
    past the platform's footprint, and a turn in place beside a wall swept the fingers into it
    (seed 4242: "the robot would touch albert/hand/f1_dist-walls"). A point out there that is
    not clear is left out."""
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    for name, p in (("start", start), ("goal", goal)):
        gap = float(space.clearance_at(p[:2])[0])
        if gap < space.clearance - 1e-3:
            raise PlanningError(
                f"base {name} {np.round(p, 2).tolist()} is {gap * 100:.1f} cm from an obstacle, "
                f"closer than the drive's {space.clearance * 100:.0f} cm clearance"
            )
    head: list[np.ndarray] = [start[:2]]
    tail: list[np.ndarray] = [goal[:2]]
    if head_on_m > 0:
        out_of = _straight_out(space, start, head_on_m, goal[:2])
        into = _straight_out(space, goal, head_on_m, start[:2])
        if out_of is not None:
            head.append(out_of)
        if into is not None:
            tail.insert(0, into)
    a, b = head[-1], tail[0]
    if space.segment_free(a, b):
        middle = [a, b]
    else:
        middle = grid_path(space, a, b)
    waypoints = [*head[:-1], *middle, *tail[1:]]
    legs = drive_legs(waypoints, start[2], goal[2])
    t, poses = legs_trajectory(legs, limits)
    if len(t) == 0:
        t, poses = np.array([0.0, SAMPLE_S]), np.stack([start, start])
    distance = float(sum(np.linalg.norm(b[:2] - a[:2]) for k, a, b in legs if k == "straight"))
    rotation = float(sum(abs(b[2] - a[2]) for k, a, b in legs if k == "turn"))
    return Drive(t, poses, distance, rotation, tuple(waypoints))


def _straight_out(space: FreeSpace, pose: np.ndarray, distance: float, towards: np.ndarray
                  ) -> np.ndarray | None:  # fmt: skip
    """The point ``distance`` from ``pose`` along its heading axis, ahead or behind, whichever
    is nearer ``towards``, if the straight way to it is clear; None otherwise."""
    axis = np.array([np.cos(pose[2]), np.sin(pose[2])])
    options = sorted((pose[:2] + sign * distance * axis for sign in (1.0, -1.0)),
                     key=lambda p: float(np.linalg.norm(p - towards)))  # fmt: skip
    for p in options:
        if space.segment_free(pose[:2], p):
            return p
    return None


def sideways_speed(t: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """The base's speed across its heading (N-1,) between samples: zero for a drivable path."""
    v = np.diff(poses[:, :2], axis=0) / np.diff(t)[:, None]
    yaw = 0.5 * (poses[1:, 2] + poses[:-1, 2])
    return -np.sin(yaw) * v[:, 0] + np.cos(yaw) * v[:, 1]


# ------------------------------------------------------------------------------------------------
# Where to stand.
# ------------------------------------------------------------------------------------------------


def _sides_by_nearness(rect: MapRect, point: np.ndarray
                       ) -> list[tuple[np.ndarray, np.ndarray, float]]:  # fmt: skip
    """The four sides of ``rect`` (midpoint, outward normal, half length), the one ``point`` is
    least behind first."""
    c, s = np.cos(rect.yaw), np.sin(rect.yaw)
    ax, ay = np.array([c, s]), np.array([-s, c])
    sides = [(ax, rect.hx, rect.hy), (-ax, rect.hx, rect.hy), (ay, rect.hy, rect.hx),
             (-ay, rect.hy, rect.hx)]  # fmt: skip
    centre = np.array([rect.cx, rect.cy])
    scored = []
    for k, (normal, depth, half) in enumerate(sides):
        mid = centre + normal * depth
        gap = float((np.asarray(point) - mid) @ normal)
        scored.append((-gap, k, mid, normal, half))  # least behind (nearest the open room)
    scored.sort(key=lambda item: (item[0], item[1]))
    return [(mid, normal, half) for _, _, mid, normal, half in scored]


def base_candidates(
    furniture: MapRect,
    targets_xy: np.ndarray,
    space: FreeSpace,
    sweet_spot: np.ndarray,
    side: tuple[np.ndarray, np.ndarray] | None = None,
) -> list[np.ndarray]:
    """Base poses (x, y, yaw) facing the furniture's side nearest the hand targets, clear of
    every obstacle, best first: the targets' centre nearest the arm's sweet spot (a point in
    the base frame where the arm reaches comfortably)."""
    centre = np.mean(np.asarray(targets_xy, dtype=float).reshape(-1, 2), axis=0)
    if side is not None:
        return _side_candidates(side[0], side[1], centre, space, sweet_spot)
    # The nearest side with room in front of it: a box at the back of the counter has its
    # wrist targets nearer the wall side, where no base can stand (seed 7373, every trial).
    for mid, normal, _ in _sides_by_nearness(furniture, centre):
        found = _side_candidates(mid, normal, centre, space, sweet_spot)
        if found:
            return found
    return []


def _side_candidates(mid: np.ndarray, normal: np.ndarray, centre: np.ndarray, space: FreeSpace,
                     sweet_spot: np.ndarray) -> list[np.ndarray]:  # fmt: skip
    """:func:`base_candidates` along one side (midpoint ``mid``, outward ``normal``)."""
    along = np.array([-normal[1], normal[0]])
    foot = mid + along * float((centre - mid) @ along)  # the targets' centre, on the side
    face = float(np.arctan2(-normal[1], -normal[0]))
    out: list[tuple[float, np.ndarray]] = []
    for gap in STANDOFFS_M:
        for offset in SIDE_OFFSETS_M:
            xy = foot + normal * (space.radius + space.clearance + gap) + along * offset
            if not space.free(xy)[0]:
                continue
            for dyaw in HEADINGS_RAD:
                yaw = face + dyaw
                c, s = np.cos(yaw), np.sin(yaw)
                d = centre - xy
                local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
                out.append((float(np.linalg.norm(local - sweet_spot)), np.array([*xy, yaw])))
    out.sort(key=lambda item: item[0])
    return [pose for _, pose in out]


def choose_base_pose(
    furniture: MapRect,
    targets_xy: np.ndarray,
    space: FreeSpace,
    sweet_spot: np.ndarray,
    reach: Callable[[np.ndarray], object | None],
    max_tries: int = 40,
    side: tuple[np.ndarray, np.ndarray] | None = None,
    within: Callable[[np.ndarray], bool] | None = None,
) -> tuple[np.ndarray, object]:
    """The first candidate base pose (:func:`base_candidates`) from which ``reach(pose)`` finds
    the arm's joints for every hand pose (it returns them, or None), and what it returned;
    :class:`PlanningError` when none of the first ``max_tries`` does. ``within``: a cheap test
    (no IK) a candidate must pass to be tried at all, so that ``max_tries`` counts only the
    candidates worth an IK solve: the candidates are ranked by a sweet spot in the plane, and
    for a 20 cm box in a tray at the back of the counter the first 30 all stood too far back for
    its pre-grasp 60 cm above the shoulder, though nearer ones reach it."""
    candidates = base_candidates(furniture, targets_xy, space, sweet_spot, side)
    if not candidates:
        raise PlanningError("no clear base pose beside the furniture for the robot's footprint")
    centre = np.round(np.mean(targets_xy, axis=0), 2).tolist()
    near = f"the arm reaches the hand poses near {centre}"
    if within is not None:
        candidates = [pose for pose in candidates if within(pose)]
        if not candidates:
            raise PlanningError(f"{near} from no base pose beside the furniture (out of the "
                                "arm's reach)")  # fmt: skip
    for pose in candidates[:max_tries]:
        found = reach(pose)
        if found is not None:
            return pose, found
    raise PlanningError(f"{near} from none of {min(max_tries, len(candidates))} base poses")


def base_trajectory(drive: Drive, q_arm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The drive as a joint trajectory of the plan vector: base joints then the held arm."""
    q = np.concatenate([drive.poses, np.tile(np.asarray(q_arm, dtype=float), (len(drive.t), 1))],
                       axis=1)  # fmt: skip
    return drive.t, q
