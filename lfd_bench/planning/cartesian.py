"""Cartesian paths of one arm's tool site: a straight line between two poses, or a pose trajectory.

The OIP paper's ``move`` tries a straight Cartesian path first (then RRT-Connect), and ``follow``
tracks a demonstrated trajectory with waypoints at least 2 cm apart (DESIGN.md §7). Both become a
dense joint path here: differential IK (mink + daqp) at every waypoint, each warm-started from the
previous solution so the arm stays on one branch, and a check that no joint jumps between
consecutive waypoints (a jump means a branch flip, which the straight line would not survive).

The planner works on any ``MjModel`` (the full cell, objects and other arm included): only the
named joints move. The others are held by a :class:`mink.DofFreezingTask` passed as an equality
constraint of :func:`mink.solve_ik` (mink 1.3.0 then solves the same problem as if those DoFs were
deleted); their velocities are also zeroed and their positions restored after each step, so they
stay bit-identical to the reference configuration.

Joint vectors given and returned are those of the named joints, in the given order (``D`` of them);
the rest of the configuration is the reference (:meth:`CartesianPlanner.set_reference`, the
model's ``qpos0`` until set). A full ``qpos`` (``nq`` values) may be passed as ``q_init`` instead:
it becomes the reference.
"""

from __future__ import annotations

from collections.abc import Sequence

import mink
import mujoco
import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose, rotation_angle
from lfd_bench.sim.motion import slerp

CONVERGED_POS = 1e-4
"""IK stops early once the site is within 0.1 mm ..."""
CONVERGED_ROT = 1e-3
"""... and 1 mrad of the target."""
ACCEPT_POS = 1e-3
"""A solution is accepted within 1 mm ..."""
ACCEPT_ROT = 1e-2
"""... and 0.01 rad; beyond that :class:`PlanningError`."""
MAX_JUMP = 0.3
SPLIT = 4
SPLIT_DEPTH = 2
"""A jumping span is split into SPLIT steps, at most SPLIT_DEPTH times over."""
"""Largest change (rad or m) of any joint between consecutive waypoints: more is a branch flip."""
ANGLE_SPACING = 0.1
"""Largest rotation (rad) between consecutive waypoints of a straight line."""

_ONE_DOF = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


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


class CartesianPlanner:
    """Straight-line and trajectory-following joint paths of ``site`` moving ``joint_names``."""

    def __init__(
        self,
        model: mujoco.MjModel,
        site: str,
        joint_names: Sequence[str],
        posture_cost: float = 1e-3,
        max_jump: float = MAX_JUMP,
    ) -> None:
        self.model = model
        self.site = site
        model.site(site)  # KeyError naming the site if absent
        self.joint_names = tuple(joint_names)
        qadr, dofs = [], []
        for name in self.joint_names:
            jid = model.joint(name).id
            if int(model.jnt_type[jid]) not in _ONE_DOF:
                raise ValueError(f"joint {name!r} is not a hinge or slide joint")
            qadr.append(model.jnt_qposadr[jid])
            dofs.append(model.jnt_dofadr[jid])
        self.qadr = np.array(qadr)
        self.free_dofs = np.array(dofs)
        self.other_qadr = np.setdiff1d(np.arange(model.nq), self.qadr)
        self.frozen_dofs = np.setdiff1d(np.arange(model.nv), self.free_dofs)
        self.max_jump = max_jump
        self.reference = model.qpos0.copy()
        self.configuration = mink.Configuration(model)
        self.frame_task = mink.FrameTask(
            site, "site", position_cost=1.0, orientation_cost=0.5, lm_damping=1e-6
        )
        self.posture_task = mink.PostureTask(model, cost=posture_cost)
        self.limits = [mink.ConfigurationLimit(model)]
        self.constraints = (
            [mink.DofFreezingTask(model, dof_indices=self.frozen_dofs.tolist())]
            if len(self.frozen_dofs)
            else []
        )

    # ----------------------------------------------------------------------------------------

    def set_reference(self, qpos: np.ndarray) -> None:
        """The full configuration the joints not planned for are held at."""
        qpos = np.asarray(qpos, dtype=float)
        if qpos.shape != (self.model.nq,):
            raise ValueError(f"reference qpos must have {self.model.nq} values, got {qpos.shape}")
        self.reference = qpos.copy()

    def full(self, q: np.ndarray) -> np.ndarray:
        """The full qpos: the reference with the planned joints set to ``q``."""
        qpos = self.reference.copy()
        qpos[self.qadr] = q
        return qpos

    def forward(self, q: np.ndarray) -> Pose:
        """Site pose for the planned joints ``q`` (rest at the reference)."""
        self.configuration.update(self.full(self._joints(q)))
        t = self.configuration.get_transform_frame_to_world(self.site, "site")
        return Pose(np.asarray(t.translation()), np.asarray(t.rotation().wxyz))

    def solve(self, target: Pose, q_init: np.ndarray, max_iters: int = 200) -> np.ndarray:
        """Joints (D,) putting the site at ``target``, warm-started from ``q_init``.

        Raises :class:`PlanningError` when the residual stays above 1 mm / 0.01 rad.
        """
        q, pos_err, rot_err = self._solve(target, self._joints(q_init), max_iters)
        if pos_err > ACCEPT_POS or rot_err > ACCEPT_ROT:
            raise PlanningError(
                f"IK of {self.site} did not reach {np.round(target.pos, 3).tolist()} "
                f"(residual {pos_err * 1000:.1f} mm, {np.degrees(rot_err):.1f} deg)"
            )
        return q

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
    ) -> np.ndarray:
        """Joint path through a pose trajectory resampled (:func:`resample`) so waypoints are
        >= ``spacing`` apart, solved like :meth:`straight_line`."""
        return self._track(resample(poses, spacing, angle_spacing), q_init, "trajectory")

    # ----------------------------------------------------------------------------------------

    def _track(self, targets: list[Pose], q_init: np.ndarray, what: str) -> np.ndarray:
        """Joints at every target, warm-started from the previous one. Where consecutive
        solutions differ by more than ``max_jump`` the span is split (up to twice, into 4 and
        then 16 steps) before it counts as a branch flip: near a redundant arm's awkward poses a
        smooth motion can need a big joint step over a small Cartesian one. The solutions at the
        split points join the path, so it stays continuous."""
        q = self._joints(q_init)
        out: list[np.ndarray] = []
        for i, target in enumerate(targets):
            where = f"Cartesian {what} of {self.site} at waypoint {i}/{len(targets) - 1}"
            if i == 0:
                q = self._accept(target, q, where)
                out.append(q)
                continue
            steps = self._span(targets[i - 1], target, q, where, depth=0)
            out.extend(steps)
            q = steps[-1]
        return np.asarray(out)

    def _accept(self, target: Pose, q0: np.ndarray, where: str) -> np.ndarray:
        q, pos_err, rot_err = self._solve(target, q0, max_iters=100)
        if pos_err > ACCEPT_POS or rot_err > ACCEPT_ROT:
            raise PlanningError(
                f"{where.replace(' at ', ' fails at ')} {np.round(target.pos, 3).tolist()}: "
                f"residual {pos_err * 1000:.1f} mm, {np.degrees(rot_err):.1f} deg"
            )
        return q

    def _span(
        self, start: Pose, goal: Pose, q: np.ndarray, where: str, depth: int
    ) -> list[np.ndarray]:
        """Solutions from ``start`` (solved as ``q``) to ``goal``, split where a joint jumps."""
        q_new = self._accept(goal, q, where)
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
            out.extend(self._span(prev, mid, q, where, depth + 1))
            q, prev = out[-1], mid
        return out

    def _solve(
        self, target: Pose, q0: np.ndarray, max_iters: int
    ) -> tuple[np.ndarray, float, float]:
        dt = 0.05
        qpos = self.full(q0)
        self.configuration.update(qpos)
        self.posture_task.set_target(qpos)
        self.frame_task.set_target(
            mink.SE3.from_rotation_and_translation(
                mink.SO3(np.asarray(target.quat, dtype=float)), np.asarray(target.pos, dtype=float)
            )
        )
        tasks = [self.frame_task, self.posture_task]
        for _ in range(max_iters):
            err = self.frame_task.compute_error(self.configuration)
            if np.linalg.norm(err[:3]) < CONVERGED_POS and np.linalg.norm(err[3:]) < CONVERGED_ROT:
                break
            vel = mink.solve_ik(
                self.configuration,
                tasks,
                dt,
                solver="daqp",
                damping=1e-4,
                limits=self.limits,
                constraints=self.constraints,
            )
            vel[self.frozen_dofs] = 0.0
            qpos = self.configuration.integrate(vel, dt)
            qpos[self.other_qadr] = self.reference[self.other_qadr]
            self.configuration.update(qpos)
        err = self.frame_task.compute_error(self.configuration)
        q = self.configuration.q[self.qadr].copy()
        return q, float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))

    def _joints(self, q: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape == (self.model.nq,) and self.model.nq != len(self.qadr):
            self.set_reference(q)
            return q[self.qadr].copy()
        if q.shape != (len(self.qadr),):
            raise ValueError(
                f"joint vector must have {len(self.qadr)} values ({', '.join(self.joint_names)}) "
                f"or be a full qpos of {self.model.nq}, got shape {q.shape}"
            )
        return q.copy()
