"""Inverse kinematics through mink, one path for every robot: a site moving named joints.

:class:`SiteIK` solves differential IK (mink + daqp) for a site target on any ``MjModel`` (a robot
alone, or the full cell with objects and another arm), moving only the named joints. Solutions are
warm-started (from a demonstrated configuration, or the previous waypoint) so the arm stays on the
branch (elbow up, wrist side) it started on.

The joints not planned for are either held by a :class:`mink.DofFreezingTask` passed as an equality
constraint of :func:`mink.solve_ik` (mink 1.3.0 then solves the same problem as if those DoFs were
deleted; their velocities are also zeroed and their positions restored after each step, so they
stay bit-identical to the reference configuration), or, on a robot-only model where they cannot
move the site (a gripper's jaws), simply left to the posture task (``freeze_others=False``).

Joint vectors given and returned are those of the named joints, in the given order (``D`` of them);
the rest of the configuration is the reference (:meth:`SiteIK.set_reference`, the model's
``qpos0`` until set). A full ``qpos`` (``nq`` values) may be passed as ``q_init`` instead: it
becomes the reference.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

import mink
import mujoco
import numpy as np
from dm_control import mjcf

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose

CONVERGED_POS = 1e-4
"""IK stops early once the site is within 0.1 mm ..."""
CONVERGED_ROT = 1e-3
"""... and 1 mrad of the target."""
ACCEPT_POS = 1e-3
"""By default a solution is accepted within 1 mm ..."""
ACCEPT_ROT = 1e-2
"""... and 0.01 rad; beyond that :class:`PlanningError`."""

_ONE_DOF = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


class SiteIK:
    """Differential IK of ``site`` moving ``joint_names`` of ``model``."""

    def __init__(
        self,
        model: mujoco.MjModel,
        site: str,
        joint_names: Sequence[str],
        posture_cost: float = 1e-3,
        freeze_others: bool = True,
        accept: tuple[float, float] = (ACCEPT_POS, ACCEPT_ROT),
        max_iters: int = 200,
    ) -> None:
        self.model = model
        self.site = site
        model.site(site)  # KeyError naming the site if absent
        self.joint_names = tuple(joint_names)
        self.accept = accept
        """Largest residual (m, rad) :meth:`solve` accepts."""
        self.max_iters = max_iters
        """Iterations :meth:`solve` may take by default."""
        qadr, dofs = [], []
        for name in self.joint_names:
            jid = model.joint(name).id
            if int(model.jnt_type[jid]) not in _ONE_DOF:
                raise ValueError(f"joint {name!r} is not a hinge or slide joint")
            qadr.append(model.jnt_qposadr[jid])
            dofs.append(model.jnt_dofadr[jid])
        self.qadr = np.array(qadr)
        self.free_dofs = np.array(dofs)
        if freeze_others:
            self.other_qadr = np.setdiff1d(np.arange(model.nq), self.qadr)
            self.frozen_dofs = np.setdiff1d(np.arange(model.nv), self.free_dofs)
        else:
            self.other_qadr = np.zeros(0, dtype=int)
            self.frozen_dofs = np.zeros(0, dtype=int)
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

    def solve(
        self, target: Pose, q_init: np.ndarray, max_iters: int | None = None
    ) -> np.ndarray:
        """Joints (D,) putting the site at ``target``, warm-started from ``q_init``.

        Raises :class:`PlanningError` when the residual stays above :attr:`accept`.
        """
        iters = self.max_iters if max_iters is None else max_iters
        q, pos_err, rot_err = self._solve(target, self._joints(q_init), iters)
        if pos_err > self.accept[0] or rot_err > self.accept[1]:
            raise PlanningError(
                f"IK of {self.site} did not reach {np.round(target.pos, 3).tolist()} "
                f"(residual {pos_err * 1000:.1f} mm, {np.degrees(rot_err):.1f} deg)"
            )
        return q

    def solve_path(
        self, targets: Sequence[Pose], q_init: np.ndarray, max_iters: int = 50
    ) -> np.ndarray:
        """Joint path (N, D) through a sequence of site poses, each warm-started from the last."""
        out = np.empty((len(targets), len(self.qadr)))
        q = self._joints(q_init)
        for i, target in enumerate(targets):
            q = self.solve(target, q, max_iters=max_iters)
            out[i] = q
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


@cache
def robot_ik(robot_name: str, arm: str | None = None) -> SiteIK:
    """The process-wide IK of one arm's TCP on a model of the robot alone (no cell, no objects).

    Compiled once per process. Strict: a target is reached within 0.1 mm and 1 mrad or the solve
    fails, since the goals it serves (a taught grasp relative to a perceived object) are exact.
    """
    from lfd_bench.sim.robots import get_robot
    from lfd_bench.sim.scene import attach_robot

    robot = get_robot(robot_name)
    arm_spec = robot.arms[0] if arm is None else robot.arm(arm)
    root = mjcf.RootElement(model="ik")
    root.compiler.angle = "radian"
    attach_robot(root, robot)
    model = mujoco.MjModel.from_xml_string(root.to_xml_string(), assets=root.get_assets())
    joints = list(robot.joint_names[: len(robot.base_joints)])
    joints += [f"{robot.prefix}/{j}" for j in arm_spec.joints]
    return SiteIK(
        model,
        robot.tcp_site(arm_spec.name),
        joints,
        posture_cost=1e-4,
        freeze_others=False,
        accept=(CONVERGED_POS, CONVERGED_ROT),
        max_iters=300,
    )
