"""Cartesian paths of one arm's tool site: a straight line between two poses, or a pose trajectory.

The OIP paper's ``move`` tries a straight Cartesian path first (then RRT-Connect), and ``follow``
tracks a demonstrated trajectory with waypoints at least 2 cm apart (Huang, Fox and Cakmak 2017,
§VI; the authors' code). Both become a
dense joint path here: differential IK (mink + daqp) at every waypoint, each warm-started from the
previous solution so the arm stays on one branch, and a check that no joint jumps between
consecutive waypoints (a jump means a branch flip, which the straight line would not survive).

The planner is a :class:`~lfd_bench.planning.ik.SiteIK` (any ``MjModel``, only the named joints
move) with paths on top.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose, rotation_angle
from lfd_bench.planning.ik import ACCEPT_POS, ACCEPT_ROT, SiteIK
from lfd_bench.sim.motion import slerp

MAX_JUMP = 0.3
SPLIT = 4
SPLIT_DEPTH = 2
"""A jumping span is split into SPLIT steps, at most SPLIT_DEPTH times over."""
"""Largest change (rad or m) of any joint between consecutive waypoints: more is a branch flip."""
ANGLE_SPACING = 0.1
"""Largest rotation (rad) between consecutive waypoints of a straight line."""


def interpolate(start: Pose, goal: Pose, spacing: float, angle_spacing: float) -> list[Pose]:
    """Poses from ``start`` to ``goal`` (both included), at most ``spacing`` m and
    ``angle_spacing`` rad apart: position linear, orientation by slerp."""
    dist = float(np.linalg.norm(np.asarray(goal.pos) - np.asarray(start.pos)))
    angle = rotation_angle(start.quat, goal.quat)
    n = max(1, int(np.ceil(max(dist / spacing, angle / angle_spacing) - 1e-9)))
    p0, p1 = np.asarray(start.pos, dtype=float), np.asarray(goal.pos, dtype=float)
    return [
        Pose(p0 + (p1 - p0) * (i / n), slerp(start.quat, goal.quat, i / n)) for i in range(n + 1)
    ]


def resample(
    poses: Sequence[Pose], spacing: float, angle_spacing: float = ANGLE_SPACING
) -> list[Pose]:
    """The paper's follow resampling: keep a pose once it is ``spacing`` m (or ``angle_spacing``
    rad) from the last one kept. The first pose is kept; so is the last, replacing the last kept
    one if that is too close (so every gap stays >= spacing unless only two poses remain)."""
    if not poses:
        raise PlanningError("follow needs at least one pose")
    kept = [poses[0]]
    for pose in poses[1:]:
        if _far(kept[-1], pose, spacing, angle_spacing):
            kept.append(pose)
    last = poses[-1]
    if kept[-1] is not last:
        if len(kept) > 1 and not _far(kept[-1], last, spacing, angle_spacing):
            kept[-1] = last
        else:
            kept.append(last)
    return kept


def _far(a: Pose, b: Pose, spacing: float, angle_spacing: float) -> bool:
    moved = float(np.linalg.norm(np.asarray(b.pos) - np.asarray(a.pos)))
    return moved >= spacing or rotation_angle(a.quat, b.quat) >= angle_spacing


class CartesianPlanner(SiteIK):
    """Straight-line and trajectory-following joint paths of ``site`` moving ``joint_names``."""

    def __init__(
        self,
        model: mujoco.MjModel,
        site: str,
        joint_names: Sequence[str],
        posture_cost: float = 1e-3,
        max_jump: float = MAX_JUMP,
    ) -> None:
        super().__init__(model, site, joint_names, posture_cost)
        self.max_jump = max_jump

    def straight_line(
        self,
        start: Pose,
        goal: Pose,
        q_init: np.ndarray,
        spacing: float = 0.02,
        angle_spacing: float = ANGLE_SPACING,
    ) -> np.ndarray:
        """Joint path (N, D) moving the site on the segment ``start`` → ``goal`` (orientation by
        slerp), waypoints at most ``spacing`` m / ``angle_spacing`` rad apart."""
        if spacing <= 0 or angle_spacing <= 0:
            raise ValueError("spacing and angle_spacing must be positive")
        return self._track(interpolate(start, goal, spacing, angle_spacing), q_init, "line")

    def follow(
        self,
        poses: Sequence[Pose],
        q_init: np.ndarray,
        spacing: float = 0.02,
        angle_spacing: float = ANGLE_SPACING,
        via_pos: float = ACCEPT_POS,
    ) -> np.ndarray:
        """Joint path through a pose trajectory resampled (:func:`resample`) so waypoints are
        >= ``spacing`` apart, solved like :meth:`straight_line`. Every waypoint but the last is
        accepted within ``via_pos`` (m) of its position: a copied human trajectory's waypoints
        are via points, and the last is its goal."""
        return self._track(resample(poses, spacing, angle_spacing), q_init, "trajectory", via_pos)

    # ----------------------------------------------------------------------------------------

    def _track(
        self, targets: list[Pose], q_init: np.ndarray, what: str, via_pos: float = ACCEPT_POS
    ) -> np.ndarray:
        """Joints at every target, warm-started from the previous one. Where consecutive
        solutions differ by more than ``max_jump`` the span is split (up to twice, into 4 and
        then 16 steps) before it counts as a branch flip: near a redundant arm's awkward poses a
        smooth motion can need a big joint step over a small Cartesian one. The solutions at the
        split points join the path, so it stays continuous."""
        q = self._joints(q_init)
        out: list[np.ndarray] = []
        last = len(targets) - 1
        for i, target in enumerate(targets):
            where = f"Cartesian {what} of {self.site} at waypoint {i}/{last}"
            tol = ACCEPT_POS if i in (0, last) else via_pos
            if i == 0:
                q = self._accept(target, q, where, tol)
                out.append(q)
                continue
            steps = self._span(targets[i - 1], target, q, where, 0, tol, via_pos)
            out.extend(steps)
            q = steps[-1]
        return np.asarray(out)

    def _accept(
        self, target: Pose, q0: np.ndarray, where: str, pos_tol: float = ACCEPT_POS
    ) -> np.ndarray:
        q, pos_err, rot_err = self._solve(target, q0, max_iters=100)
        if pos_err > pos_tol or rot_err > ACCEPT_ROT:
            raise PlanningError(
                f"{where.replace(' at ', ' fails at ')} {np.round(target.pos, 3).tolist()}: "
                f"residual {pos_err * 1000:.1f} mm, {np.degrees(rot_err):.1f} deg"
            )
        return q

    def _span(
        self,
        start: Pose,
        goal: Pose,
        q: np.ndarray,
        where: str,
        depth: int,
        tol: float = ACCEPT_POS,
        via_pos: float = ACCEPT_POS,
    ) -> list[np.ndarray]:
        """Solutions from ``start`` (solved as ``q``) to ``goal`` (within ``tol``; the split
        points between within ``via_pos``), split where a joint jumps."""
        q_new = self._accept(goal, q, where, tol)
        jump = np.abs(q_new - q)
        j = int(np.argmax(jump))
        if jump[j] <= self.max_jump:
            return [q_new]
        if depth >= SPLIT_DEPTH:
            raise PlanningError(
                f"{where.replace(' at ', ' jumps at ')}: joint {self.joint_names[j]} moves "
                f"{jump[j]:.2f} > {self.max_jump} (branch flip)"
            )
        out: list[np.ndarray] = []
        prev = start
        for k in range(1, SPLIT + 1):
            u = k / SPLIT
            mid = Pose(start.pos + u * (goal.pos - start.pos), slerp(start.quat, goal.quat, u))
            out.extend(
                self._span(prev, mid, q, where, depth + 1, tol if k == SPLIT else via_pos, via_pos)
            )
            q, prev = out[-1], mid
        return out
