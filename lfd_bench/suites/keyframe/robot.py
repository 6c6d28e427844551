"""The keyframe suite's robot: a symmetric humanoid torso with two 6-DoF arms and two grippers.

Cui et al. (2024), "Research on LFD System of Humanoid Dual-Arm Robot", §1 and §4: a
self-designed symmetric humanoid dual-arm robot, six DoF per arm, a Kinect2 on its head, a
mechanical gripper on the right arm and a "container" at the end of the left arm (§5.2,
Table 7). The model (``assets/robots/dual_arm_humanoid.xml``, ``kf_gripper.xml``) has the
same small parallel gripper on both arms (the registry's one hand for every arm) and a palm
tray on the back of the left hand, which receives the picked blocks palm-up.

Frames. The scene's world frame is the paper's dual-arm base frame (§5: x to the robot's left,
-y forward, z up, origin between the shoulders; the ``keyframe_base`` site): the robot is
mounted facing world -y, its floor origin 1.25 m below the shoulders. A tabulated position in
mm is the world position in m.

Orientations. The paper gives poses as ZYX Euler angles in degrees, ``(a, b, c)`` meaning
``R = Rz(a) Ry(b) Rx(c)`` of a tool frame the paper does not draw. Read that way its numbers
fit one picture of the hands (Tables 2, 5, 7): the right tool frame's x axis is the approach
direction (45 deg down and inward onto the blocks), and the left tool frame's z axis points
forward with x and y 45 deg above the horizontal either side, so the palm normal is their
bisector. :data:`TOOL_IN_PINCH` holds the constant rotation from the paper's tool frame of
each arm to our pinch frame (z along the fingers, x the closing direction); :func:`paper_pose`
turns a tabulated row into the pinch target the IK solves for.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lfd_bench.geometry import Pose
from lfd_bench.sim.robots import ArmSpec, HandSpec, RobotSpec, SensorSpec, register_robot

ROBOT_NAME = "dual-arm-humanoid"

ARM_JOINTS = (
    "shoulder_pitch",
    "shoulder_roll",
    "elbow",
    "forearm_roll",
    "wrist_pitch",
    "wrist_roll",
)

SHOULDER_HEIGHT = 1.25
"""Shoulder line above the floor (m); the world origin is there (the paper's base frame)."""
TABLE_TOP_Z = -0.501
"""Table top in the base frame (m): the paper's 4 cm blocks rest at z = -0.481 (Table 6)."""

_S = np.sqrt(0.5)
TOOL_IN_PINCH: dict[str, np.ndarray] = {
    # Left: pinch z (fingers) = the tool's z (forward at the receiving pose, Table 5 D3/H3),
    # pinch y (the tray's normal) = the bisector of tool x and y (straight up there): Rz(-45).
    "left": np.array([[_S, _S, 0.0], [-_S, _S, 0.0], [0.0, 0.0, 1.0]]),
    # Right: pinch z = the tool's x (the approach, 44.6 deg down at B3/F3), pinch x (jaws) =
    # the bisector of tool y and z (horizontal there), so the pads close on vertical faces.
    "right": np.array([[0.0, 0.0, 1.0], [_S, -_S, 0.0], [_S, _S, 0.0]]),
}
"""Rotation of the pinch frame in the paper's tool frame, per arm (columns: pinch x, y, z)."""


def euler_zyx_deg(angles: tuple[float, float, float]) -> np.ndarray:
    """``Rz(a) Ry(b) Rx(c)`` for the paper's ``(a, b, c)`` in degrees (§5, "Euler angles ZYX")."""
    a, b, c = np.radians(angles)
    rz = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[np.cos(b), 0.0, np.sin(b)], [0.0, 1.0, 0.0], [-np.sin(b), 0.0, np.cos(b)]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(c), -np.sin(c)], [0.0, np.sin(c), np.cos(c)]])
    return rz @ ry @ rx


def paper_pose(
    arm: str, position_mm: tuple[float, float, float], euler_deg: tuple[float, float, float]
) -> Pose:
    """The world pose of an arm's pinch site for one of the paper's tabulated points."""
    rotation = euler_zyx_deg(euler_deg) @ TOOL_IN_PINCH[arm]
    return Pose.from_matrix(rotation, np.asarray(position_mm, dtype=float) / 1000.0)


# The picking task's start (and end) poses, Table 5 A1 (left, palm up in front) and B1 (right,
# 0.2 m above and beside the cube): IK solutions, rounded (tests/test_keyframe_robot.py).
HOME = (
    -0.094, 0.146, 1.433, -0.084, 0.225, -1.639,
    0.266, 0.505, 1.605, 2.005, 1.373, -0.668,
)  # fmt: skip
"""Home (rad): the left arm's joints, then the right arm's."""

DUAL_ARM_HUMANOID = register_robot(
    RobotSpec(
        name=ROBOT_NAME,
        model_file="dual_arm_humanoid",
        prefix="humanoid",
        hand=HandSpec(
            model_file="kf_gripper",
            actuators=("fingers",),
            postures={"open": (0.0,), "closed": (1.0,)},
            opening_joints=("left_finger", "right_finger"),
            # Fully open is 70 mm; above 55 mm the pads have let go of a 4 cm block.
            released_opening=0.055,
        ),
        arms=(
            ArmSpec(
                "left", tuple(f"l_{j}" for j in ARM_JOINTS), "left_attachment_site", "l_gripper"
            ),
            ArmSpec(
                "right", tuple(f"r_{j}" for j in ARM_JOINTS), "right_attachment_site", "r_gripper"
            ),
        ),  # fmt: skip
        home=HOME,
        base_pos=(0.0, 0.0, -SHOULDER_HEIGHT),
        # The robot frame's x (forward) becomes world -y: the paper's base frame is the world's.
        base_yaw=-np.pi / 2,
        # Joint modules of this size run ~2-3 rad/s; 1 rad/s keeps plans at a demonstrator's pace.
        max_joint_velocity=1.0,
        sensors=(
            SensorSpec("wrist_force", "force", "hand:ft", arm="right"),
            SensorSpec("wrist_torque", "torque", "hand:ft", arm="right"),
        ),
    )
)


SORTING_ROBOT_NAME = "dual-arm-humanoid-sorting"
GRASP_READY_LEFT = (0.266, 0.504, 1.609, 2.011, 1.376, 2.466)
"""The left arm as a gripping hand, the mirror image of the right's B1 pose (Table 5): the same
joint angles (the arms' joint axes are mirrored in the model) with the wrist turned half a turn,
which a parallel gripper does not notice; the exact mirror is past the wrist roll's limit."""
SORTING_HOME = (*GRASP_READY_LEFT, *HOME[6:])

DUAL_ARM_HUMANOID_SORTING = register_robot(
    replace(DUAL_ARM_HUMANOID, name=SORTING_ROBOT_NAME, home=SORTING_HOME)
)
"""The same robot and model for the desktop-sorting task (Cui et al. 2024, §4.4), where both
hands grasp: it starts with both grippers ready above the desk. The picking task's home holds
the left hand palm-up as the container, and from there the left arm's IK cannot reach a
downward grasp (the wrist must turn by about 4 rad), so the variant changes only ``home``."""
