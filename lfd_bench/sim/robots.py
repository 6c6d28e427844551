"""Robot descriptions: which MJCF files make a robot, and the names the rest of the code needs.

One :class:`RobotSpec` per robot, registered by name; task files refer to robots by that name.
Numbers come from ``assets/robots/*.xml`` (the sources of each are cited there).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd_bench.exceptions import UnknownNameError


@dataclass(frozen=True)
class RobotSpec:
    """A single-arm robot with a parallel gripper, as mounted in a work cell."""

    name: str
    arm_file: str
    """MJCF file stem in ``assets/robots/`` for the arm (has an ``attachment_site``)."""
    gripper_file: str
    """MJCF file stem for the gripper (has a ``pinch`` site and a ``fingers`` actuator)."""
    arm_joints: tuple[str, ...]
    home: tuple[float, ...]
    """Home joint configuration (rad), the ``home`` keyframe of every scene."""
    base_pos: tuple[float, float, float]
    base_yaw: float
    """Mount yaw (rad) of the arm's base on the table."""
    max_joint_velocity: float
    """Joint speed limit used when timing plans (rad/s)."""
    gripper_open: float = 0.0
    gripper_closed: float = 1.0

    @property
    def n_joints(self) -> int:
        return len(self.arm_joints)

    @property
    def home_array(self) -> np.ndarray:
        return np.asarray(self.home, dtype=float)


UR5_2F85 = RobotSpec(
    name="ur5_2f85",
    arm_file="ur5",
    gripper_file="gripper_2f85",
    arm_joints=("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"),
    # A ready pose beside the work area, TCP at (0.28, -0.12, 0.38) pointing down, fingers
    # closing along x (a side grasp is then a pure wrist-1 pitch away, far from the wrist
    # singularity). Away from the objects on purpose: every reach then moves the big joints by a
    # good fraction of a radian in a consistent direction, so joint-space DMP goal scaling stays
    # near 1 (a joint that barely moves in the demo and a lot in a trial would get its tremor
    # magnified many times).
    home=(-0.7714, -2.0064, 1.661, -1.2254, -1.5708, -0.7714),
    base_pos=(0.0, 0.0, 0.0),
    # With this URDF-style base frame the arm reaches along +x at shoulder_pan = 0, over the table.
    base_yaw=0.0,
    # UR5 joints are rated 3.15 rad/s; teaching-speed plans stay far below it.
    max_joint_velocity=3.14,
)

_ROBOTS = {r.name: r for r in (UR5_2F85,)}


def get_robot(name: str) -> RobotSpec:
    try:
        return _ROBOTS[name]
    except KeyError:
        raise UnknownNameError("robot", name, _ROBOTS) from None
