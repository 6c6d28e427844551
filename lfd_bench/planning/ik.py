"""Inverse kinematics of the arm with mink, on a model of the robot alone.

The IK model is the robot without the cell's objects (fewer DoFs, no free joints), compiled once
per process. Solutions are warm-started from a demonstrated configuration so the arm stays on
the branch (elbow up, wrist side) the person taught.
"""

from __future__ import annotations

from functools import cache

import mink
import mujoco
import numpy as np
from dm_control import mjcf

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.sim.robots import RobotSpec, get_robot
from lfd_bench.sim.scene import attach_robot

POSITION_TOL = 1e-4
"""IK converged when the TCP is within 0.1 mm ..."""
ORIENTATION_TOL = 1e-3
"""... and 1 mrad of the target."""


class ArmIK:
    """Differential IK (mink + daqp) of a TCP pose target for one arm."""

    def __init__(self, robot: RobotSpec) -> None:
        root = mjcf.RootElement(model="ik")
        root.compiler.angle = "radian"
        attach_robot(root, robot)
        self.model = mujoco.MjModel.from_xml_string(root.to_xml_string(), assets=root.get_assets())
        self.robot = robot
        self.qadr = np.array(
            [self.model.jnt_qposadr[self.model.joint(f"arm/{j}").id] for j in robot.arm_joints]
        )
        self.configuration = mink.Configuration(self.model)
        self.frame_task = mink.FrameTask(
            "arm/gripper/pinch", "site", position_cost=1.0, orientation_cost=0.5, lm_damping=1e-6
        )
        self.posture_task = mink.PostureTask(self.model, cost=1e-4)
        self.limits = [mink.ConfigurationLimit(self.model)]

    def _full(self, q_arm: np.ndarray) -> np.ndarray:
        q = self.model.qpos0.copy()
        q[self.qadr] = q_arm
        return q

    def forward(self, q_arm: np.ndarray) -> Pose:
        """TCP pose for an arm configuration."""
        self.configuration.update(self._full(q_arm))
        t = self.configuration.get_transform_frame_to_world("arm/gripper/pinch", "site")
        return Pose(np.asarray(t.translation()), np.asarray(t.rotation().wxyz))

    def solve(
        self, target: Pose, q_init: np.ndarray, max_iters: int = 300, dt: float = 0.05
    ) -> np.ndarray:
        """Arm joints reaching ``target``; raises :class:`PlanningError` if it does not converge."""
        self.configuration.update(self._full(q_init))
        self.posture_task.set_target(self._full(q_init))
        self.frame_task.set_target(
            mink.SE3.from_rotation_and_translation(mink.SO3(np.asarray(target.quat)), target.pos)
        )
        tasks = [self.frame_task, self.posture_task]
        for _ in range(max_iters):
            err = self.frame_task.compute_error(self.configuration)
            if np.linalg.norm(err[:3]) < POSITION_TOL and np.linalg.norm(err[3:]) < ORIENTATION_TOL:
                return self.configuration.q[self.qadr].copy()
            vel = mink.solve_ik(
                self.configuration, tasks, dt, solver="daqp", damping=1e-4, limits=self.limits
            )
            self.configuration.integrate_inplace(vel, dt)
        err = self.frame_task.compute_error(self.configuration)
        mm, deg = np.linalg.norm(err[:3]) * 1000, np.degrees(np.linalg.norm(err[3:]))
        raise PlanningError(
            f"IK did not converge for TCP at {np.round(target.pos, 3).tolist()} "
            f"(residual {mm:.1f} mm, {deg:.1f} deg)"
        )

    def solve_path(self, targets: list[Pose], q_init: np.ndarray) -> np.ndarray:
        """Joint path (N, D) through a sequence of TCP poses, each warm-started from the last."""
        out = np.empty((len(targets), len(self.qadr)))
        q = np.asarray(q_init, dtype=float)
        for i, target in enumerate(targets):
            q = self.solve(target, q, max_iters=50)
            out[i] = q
        return out


@cache
def arm_ik(robot_name: str) -> ArmIK:
    """The process-wide IK solver of a robot."""
    return ArmIK(get_robot(robot_name))
