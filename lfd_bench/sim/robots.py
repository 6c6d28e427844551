"""Robot descriptions: which MJCF files make a robot, and the names the rest of the code needs.

One :class:`RobotSpec` per robot, registered by name; task files refer to robots by that name.
Numbers come from ``assets/robots/*.xml`` (the sources of each are cited there).

A robot is one MJCF model (``model_file``, attached under the prefix ``prefix``) with one
parallel gripper on each of its arms. Plans and servos address the arms' joints as one vector,
the arms' joints in the order of :attr:`RobotSpec.arms`, so a single-arm UR5 and a two-arm PR2 go
through the same executor; joints that no plan moves (a torso lift, a head) are held where
``fixed`` says.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd_bench.exceptions import UnknownNameError


@dataclass(frozen=True)
class ArmSpec:
    """One arm: its joints (names inside the robot's MJCF) and the gripper at its wrist."""

    name: str
    """The arm's name in programs and plans (``arm`` on a single-arm robot, ``left``/``right``)."""
    joints: tuple[str, ...]
    mount_site: str
    """Site of the robot's MJCF where the gripper is attached."""
    gripper: str
    """Model name of the attached gripper: its elements are ``<prefix>/<gripper>/...``."""


@dataclass(frozen=True)
class RobotSpec:
    """A robot with one or two arms, each with a parallel gripper."""

    name: str
    model_file: str
    """MJCF file stem in ``assets/robots/`` of the robot without grippers."""
    prefix: str
    """Model name the robot is attached under: its joints are ``<prefix>/<joint>``."""
    gripper_file: str
    """MJCF file stem of the gripper (has a ``pinch`` site and a ``fingers`` actuator)."""
    arms: tuple[ArmSpec, ...]
    home: tuple[float, ...]
    """Home configuration (rad) of :attr:`arm_joints`."""
    base_pos: tuple[float, float, float]
    base_yaw: float
    """Mount yaw (rad) of the robot's base."""
    max_joint_velocity: float
    """Joint speed limit used when timing plans (rad/s)."""
    gripper_open: float = 0.0
    gripper_closed: float = 1.0
    fixed: tuple[tuple[str, float], ...] = ()
    """Joints no plan moves, held at these values by their servos (torso height, head tilt)."""
    table_excludes: tuple[str, ...] = ()
    """Robot bodies that sit on or in the table by design (no contact with it is computed)."""

    @property
    def arm_joints(self) -> tuple[str, ...]:
        """Every arm's joints, arm after arm: the joint vector of plans."""
        return tuple(j for arm in self.arms for j in arm.joints)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """:attr:`arm_joints` as named in a composed scene."""
        return tuple(f"{self.prefix}/{j}" for j in self.arm_joints)

    @property
    def n_joints(self) -> int:
        return len(self.arm_joints)

    @property
    def home_array(self) -> np.ndarray:
        return np.asarray(self.home, dtype=float)

    def arm(self, name: str) -> ArmSpec:
        for arm in self.arms:
            if arm.name == name:
                return arm
        raise UnknownNameError("arm", name, [a.name for a in self.arms])

    def arm_slice(self, name: str) -> slice:
        """Where an arm's joints sit in the joint vector of plans."""
        start = 0
        for arm in self.arms:
            if arm.name == name:
                return slice(start, start + len(arm.joints))
            start += len(arm.joints)
        raise UnknownNameError("arm", name, [a.name for a in self.arms])

    def gripper_prefix(self, arm: str) -> str:
        return f"{self.prefix}/{self.arm(arm).gripper}/"


UR5_2F85 = RobotSpec(
    name="ur5_2f85",
    model_file="ur5",
    prefix="arm",
    gripper_file="gripper_2f85",
    arms=(
        ArmSpec(
            "arm",
            ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"),
            "attachment_site",
            "gripper",
        ),
    ),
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
    # The base sits on the table top: its and the shoulder's capsules overlap the table by design.
    table_excludes=("base", "shoulder_link"),
)

_PR2_ARM = (
    "shoulder_pan",
    "shoulder_lift",
    "upper_arm_roll",
    "elbow_flex",
    "forearm_roll",
    "wrist_flex",
    "wrist_roll",
)

PR2 = RobotSpec(
    name="pr2",
    model_file="pr2",
    prefix="pr2",
    gripper_file="pr2_gripper",
    arms=(
        ArmSpec("left", tuple(f"l_{j}" for j in _PR2_ARM), "left_attachment_site", "l_gripper"),
        ArmSpec("right", tuple(f"r_{j}" for j in _PR2_ARM), "right_attachment_site", "r_gripper"),
    ),
    # Both hands 0.3 m above the table's near half, pinch at (0.45, +-0.3, 1.05) pointing down
    # (an IK solution, rounded; tests/test_pr2_model.py), out of the way of the work area.
    home=(
        0.819,
        -0.287,
        1.125,
        -1.64,
        1.226,
        -1.975,
        2.184,
        -0.819,
        -0.287,
        -1.125,
        -1.64,
        -1.226,
        -1.975,
        -2.184,
    ),  # fmt: skip
    base_pos=(0.0, 0.0, 0.0),
    base_yaw=0.0,
    # The PR2's arm joints are limited to about 2-3 rad/s in its URDF; the authors' executor
    # moved far slower. 1 rad/s keeps retimed plans at a careful, human-like pace.
    max_joint_velocity=1.0,
    # Torso 0.2 m up, head tilted 1 rad down at the table.
    fixed=(("torso_lift", 0.2), ("head_pan", 0.0), ("head_tilt", 1.0)),
)

_ROBOTS = {r.name: r for r in (UR5_2F85, PR2)}


def get_robot(name: str) -> RobotSpec:
    try:
        return _ROBOTS[name]
    except KeyError:
        raise UnknownNameError("robot", name, _ROBOTS) from None
