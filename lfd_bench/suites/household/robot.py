"""The household suite's robot: ALBERT, a 7-DoF arm with a Barrett hand on a mobile platform.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002), §6 and Fig. 11 (right): a stereo camera head, a
7-DoF light-weight Amtec arm (about 35 kg), a DLR 6-DoF force/torque sensor between the arm and a
three-finger Barrett hand, all on the differential-drive platform ODETE with a planar SICK laser
scanner. The models are ``assets/robots/albert.xml`` and ``barrett_hand.xml`` (their numbers'
sources are cited there).

Frames. The world is the room's (``assets/scenes/household_room.xml``); the robot's base frame is
x forward, y left, z up on the floor under the platform's centre, moved by the planar base joints
(``base_x``, ``base_y``, ``base_yaw``) that lead the plan vector. The hand's frame: z out of the
palm along the fingers, F3 on the +y side closing towards -y against F1 and F2.

Hand postures. Each is a tuple of set-points for :data:`HAND_ACTUATORS` (spread angle, then the
proximal angles of F1, F2, F3, in rad). A grasp type has two: ``<type>_pre`` (the pre-shape: the
spread set, the fingers open far enough to clear the object) and ``<type>`` (the close: the
proximal set-points far past where the fingers meet the object, so each finger's servo saturates
at its 2 N m force limit on the object, the Barrett's "close with torque"; about 20 N at a contact
0.1 m out on a finger). A planner commands the pre-shape, moves the hand into place, then the
close; ``open`` opens the fingers and keeps the spread at 0 (a power-prismatic pre-shape).
"""

from __future__ import annotations

import numpy as np

from lfd_bench.sim.robots import (
    ArmSpec,
    HandSpec,
    MobileBaseSpec,
    RobotSpec,
    SensorSpec,
    register_robot,
)
from lfd_bench.suites.household.streams import ROBOT

ARM_JOINTS = ("a1", "a2", "a3", "a4", "a5", "a6", "a7")
"""The arm's joints, base to flange (KUKA's A1-A7 naming for the LWR-style chain)."""

HAND_ACTUATORS = ("spread", "f1", "f2", "f3")
"""The Barrett hand's four motors, in the order of every posture's values."""

FINGER_CLOSED = 2.44
"""Proximal joint limit (rad), BH8-282 URDF: a close commands it, the object stops the finger."""
SPREAD_TRIPOD = np.pi / 3
"""Spread (rad) that puts F1, F2 and F3 120 deg apart around the palm (60 deg of spread)."""

HAND_POSTURES: dict[str, tuple[float, ...]] = {
    "open": (0.0, 0.0, 0.0, 0.0),
    "closed": (0.0, FINGER_CLOSED, FINGER_CLOSED, FINGER_CLOSED),
    # Two-finger precision: F1 and F2 side by side against F3, fingertips meeting at `pinch`.
    "precision_pre": (0.0, 0.0, 0.0, 0.0),
    "precision": (0.0, 1.2, 1.2, 1.2),
    # Tripod: the three fingertips 120 deg apart, closing on a rim or a small disk.
    "tripod_pre": (SPREAD_TRIPOD, 0.0, 0.0, 0.0),
    "tripod": (SPREAD_TRIPOD, 1.4, 1.4, 1.4),
    # Circular power: the same spread, the fingers wrapping a cylinder or sphere on the palm.
    "circular_pre": (SPREAD_TRIPOD, 0.0, 0.0, 0.0),
    "circular": (SPREAD_TRIPOD, FINGER_CLOSED, FINGER_CLOSED, FINGER_CLOSED),
    # Prismatic power: spread 0, F1 and F2 side by side wrapping against F3.
    "prismatic_pre": (0.0, 0.0, 0.0, 0.0),
    "prismatic": (0.0, FINGER_CLOSED, FINGER_CLOSED, FINGER_CLOSED),
}
"""Named hand set-points (spread, F1, F2, F3) in rad; see the module docstring."""

GRASP_POSTURES = {
    "precision": "precision",
    "tripod": "tripod",
    "circular": "circular",
    "prismatic": "prismatic",
}
"""Robot grasp type -> its closing posture (the pre-shape is ``<posture>_pre``)."""

LASER_BEAMS = 61
LASER_ANGLES = np.radians(np.linspace(-90.0, 90.0, LASER_BEAMS))
"""Beam directions in the base frame (rad, 0 = forward, positive to the left): 3 deg apart."""
LASER_SITES = tuple(f"laser_{i:02d}" for i in range(LASER_BEAMS))
LASER_POS = (0.3, 0.0, 0.3)
"""Where every beam starts, in the base frame (m): the platform's front rim, 0.3 m up."""
LASER_RANGE = 8.0
"""Range (m) of a SICK LMS200-class scanner for dark surfaces (approx.); MuJoCo reads -1 when a
beam hits nothing, which the reader maps to NaN."""

TOUCH_SENSORS = ("touch_f1", "touch_f2", "touch_f3", "touch_palm")

HOME_ARM = (0.0, 0.0, 0.0, 1.9, 0.0, -1.24, 0.0)
"""The arm's home (rad): upper arm upright, forearm 19 deg below the horizontal, the hand
pointing straight down with the TCP 0.47 m ahead of the platform's centre and 0.82 m above the
floor (0.17 m past the platform's rim): clear of the platform and the column
(tests/test_household_models.py checks it), above a 0.75 m table top."""
HOME = (0.0, 0.0, 0.0, *HOME_ARM)
"""Home of the plan vector: the base joints (x, y, yaw; a task's ``[base_start]`` sets them),
then the arm's."""

ALBERT = register_robot(
    RobotSpec(
        name=ROBOT,
        model_file="albert",
        prefix="albert",
        hand=HandSpec(
            model_file="barrett_hand",
            actuators=HAND_ACTUATORS,
            postures=HAND_POSTURES,
            opening_joints=("f1_prox", "f2_prox", "f3_prox"),
            # The opening is 3 x 2.44 rad minus the three proximal angles: a hand whose fingers
            # are back within 0.1 rad of open on average (7.32 - 0.3) has let go; every grasp
            # closes the fingers by at least 0.3 rad each.
            released_opening=7.02,
            tcp_site="pinch",
        ),
        arms=(ArmSpec("arm", ARM_JOINTS, "attachment_site", "hand"),),
        home=HOME,
        base_pos=(0.0, 0.0, 0.0),
        base_yaw=0.0,
        # Amtec PowerCube modules run up to about 1-2 rad/s (approx.); 0.8 rad/s keeps plans
        # at a careful service-robot pace.
        max_joint_velocity=0.8,
        # Head straight ahead, tilted 0.6 rad down at the counter and the table in front.
        fixed=(("head_pan", 0.0), ("head_tilt", 0.6)),
        sensors=(
            SensorSpec("wrist_force", "force", "hand:ft"),
            SensorSpec("wrist_torque", "torque", "hand:ft"),
            SensorSpec("touch_f1", "touch", "hand:f1_tip"),
            SensorSpec("touch_f2", "touch", "hand:f2_tip"),
            SensorSpec("touch_f3", "touch", "hand:f3_tip"),
            SensorSpec("touch_palm", "touch", "hand:palm_touch"),
            *(SensorSpec(site, "rangefinder", site) for site in LASER_SITES),
        ),
        # Differential drive (ODETE), modelled at the joint level: x/y servos kp 2e4 N/m with kv
        # 3000 N s/m (about critical for the robot's ~120 kg), yaw 5000 N m/rad and 400 N m s/rad
        # (~8 kg m^2). Limits of an indoor platform of this class (approx.): 0.5 m/s, 1 rad/s,
        # 0.5 m/s^2; the base planner keeps paths drivable (no sideways motion).
        base=MobileBaseSpec(
            kp=2e4, kv=3000.0, yaw_kp=5000.0, yaw_kv=400.0, max_speed=0.5, max_yaw_rate=1.0,
            max_accel=0.5,
        ),  # fmt: skip
    )
)
"""ALBERT: platform, 7-DoF arm, F/T sensor, Barrett hand, stereo head, laser scanner."""


def laser_ranges(scene) -> np.ndarray:  # noqa: ANN001 - a lfd_bench.sim.scene.Scene
    """The scanner's current ranges (m), beam by beam in :data:`LASER_ANGLES` order; NaN where a
    beam hit nothing within :data:`LASER_RANGE`."""
    out = np.array([scene.sensor(site)[0] for site in LASER_SITES], dtype=float)
    out[(out < 0) | (out > LASER_RANGE)] = np.nan
    return out


def touch_forces(scene) -> np.ndarray:  # noqa: ANN001 - a lfd_bench.sim.scene.Scene
    """Normal forces (N) on the tactile sites, in :data:`TOUCH_SENSORS` order (F1, F2, F3, palm)."""
    return np.array([scene.sensor(name)[0] for name in TOUCH_SENSORS], dtype=float)
