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
spread set, the fingers open) and ``<type>`` (the close: the proximal set-points far past where
the fingers meet the object, so each finger's servo saturates at its 2.5 N m limit on the object,
the Barrett's "close with torque": about 25 N at a contact 0.1 m out on a finger; the stalled
fingers then hold, as the BH8's worm drives do). A planner commands the pre-shape (a
:class:`~lfd_bench.planning.plan.HandSegment`), moves the hand into place, then the close;
``open`` opens the fingers and sets the spread to 0. Opening after a tripod or circular grasp:
command its pre-shape (the spread stays) rather than ``open``, or the spreading fingers sweep.

Grasps (:data:`OBJECT_GRASPS`, checked by tests/test_household_models.py): the power grasps come
from above (:func:`top_grasp_pose`: tool axis down, palm just above the object); the plate and
the saucer are pinched at their rims from outside (:func:`rim_grasp_pose`: tool axis 23 deg
below the horizontal, F1 and F2 sliding under the rim from outside, :func:`rim_approach_pose`,
F3 closing onto it from above). The
geometry leaves a few millimetres: the top grasps hold with the hand 4 mm off, the rim grasps
need the fingertips within about 2-3 mm of their height and radius.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd_bench.geometry import Pose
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
SPREAD_CIRCULAR = np.pi / 3
"""Spread (rad) that puts F1, F2 and F3 120 deg apart around the `circle` site (60 deg)."""
SPREAD_TRIPOD = 0.5
"""Spread (rad, 29 deg) of the tripod rim pinch: F1 and F2 apart under a disk's rim, F3 on top.
A tripod round a 15 cm saucer's edge (Cutkosky's fingertip tripod) does not fit a BH8: the open
fingers span a circle of at most 0.058 m radius (barrett_hand.xml, site `circle`)."""

HAND_POSTURES: dict[str, tuple[float, ...]] = {
    "open": (0.0, 0.0, 0.0, 0.0),
    "closed": (0.0, FINGER_CLOSED, FINGER_CLOSED, FINGER_CLOSED),
    # Two-finger precision: F1 and F2 side by side against F3 (a plate's rim: F1/F2 under it, F3
    # on top, the hand tilted, see rim_grasp_pose).
    "precision_pre": (0.0, 0.0, 0.0, 0.0),
    "precision": (0.0, 1.2, 1.2, 1.2),
    # Tripod: F1 and F2 spread apart, three contacts (a saucer's rim).
    "tripod_pre": (SPREAD_TRIPOD, 0.0, 0.0, 0.0),
    "tripod": (SPREAD_TRIPOD, 1.2, 1.2, 1.2),
    # Circular power: 120 deg apart, the fingers wrapping a cylinder's wall from above.
    "circular_pre": (SPREAD_CIRCULAR, 0.0, 0.0, 0.0),
    "circular": (SPREAD_CIRCULAR, FINGER_CLOSED, FINGER_CLOSED, FINGER_CLOSED),
    # Prismatic power: spread 0, F1 and F2 side by side wrapping against F3.
    "prismatic_pre": (0.0, 0.0, 0.0, 0.0),
    "prismatic": (0.0, FINGER_CLOSED, FINGER_CLOSED, FINGER_CLOSED),
}
"""Named hand set-points (spread, F1, F2, F3) in rad; see the module docstring."""

FINGER_TORQUE = 2.5
"""Proximal motor torque limit (N m) of one finger (barrett_hand.xml's ``forcerange``)."""
PAIRED_FINGER_TORQUE = FINGER_TORQUE / 2
"""Each of F1 and F2's limit (N m) in the prismatic wrap, where they act as one virtual finger
against F3 across a held object: Ehrenmann et al. (2002), §4, map
a two-group grasp so that "two robot fingers act as one", and one virtual finger squeezes as
hard as the one opposite it. At full torque on both, F1 and F2 pushed a 7 cm glass with twice
F3's force: F3 gave way, the glass was shoved across the counter and tipped onto its edge,
which pressed the counter with 90 N (41.7 times its weight; seed 101); at half torque the
same grasp loads the counter with 5.4 weights. (The BH8's controller sets each motor's
current limit, approx.) The rim pinches have their own (:data:`RIM_FINGER_TORQUE`)."""
RIM_FINGER_TORQUE = 1.5
"""Each of F1 and F2's limit (N m) in the rim pinches (precision, tripod): they lift the disk
under its rim against F3 pressing on top and against its weight. At full torque the two
together (5 N m) pushed F3 (2.5 N m) open over seconds and the plate or the saucer turned out
of the hand: the plate fell in the model tests' 12 s sway and in half the lay-table trials
(seed 6161), the saucer on the way in to the table. At half torque (1.25 N m) the 0.4 kg
plate barely rose off the counter; at 1.5 N m both stay within 7 mm through the sway
(tests/test_household_models.py)."""
OPPOSED_FINGER_TORQUE = FINGER_TORQUE / 2
"""F3's limit (N m) in the circular wrap. There F1 and F2 meet the cup's or the jar's wall across
it from each other, squeezing along the hand's x, while F3 pushes along -y, across their line:
only F1's and F2's friction holds F3's push. At full torque F3 pushed 20 N against 9 N of their
friction, and the cup crept out of the hand and fell when the base drove with it at 0.25-0.31
m/s² (seed 6161, and the slow sway of tests/test_household_models.py); at half torque F1 and F2
squeeze with 21 N and the cup stays within 2.4 mm over 12 s of sway."""
POSTURE_FORCE_LIMITS: dict[str, tuple[float, ...]] = {
    "prismatic": (np.nan, PAIRED_FINGER_TORQUE, PAIRED_FINGER_TORQUE, np.nan),
    "circular": (np.nan, np.nan, np.nan, OPPOSED_FINGER_TORQUE),
    "precision": (np.nan, RIM_FINGER_TORQUE, RIM_FINGER_TORQUE, np.nan),
    "tripod": (np.nan, RIM_FINGER_TORQUE, RIM_FINGER_TORQUE, np.nan),
}
"""Force limits (spread, F1, F2, F3; NaN: the MJCF's) while a posture is commanded."""

GRASP_TYPES = ("precision", "tripod", "circular", "prismatic")
"""The robot's grasp types; each has a closing posture of its name and a pre-shape
``<type>_pre``."""

# Hand geometry (barrett_hand.xml): where the parts of the open hand sit in the hand frame.
PALM_Z = 0.091
"""The palm face along the tool axis from the flange (site `palm`)."""
FINGER_BASE_Z = 0.0841
"""Proximal joints along the tool axis (0.025 sensor + 0.0252 knuckle plane + 0.0339)."""
FINGER_BASE_Y = 0.05
"""Proximal joints off the tool axis (F3 at +y, F1 and F2 at -y at spread 0)."""
PROXIMAL_LENGTH = 0.0699
DISTAL_LENGTH = 0.040
"""Distal capsule to its tip's centre (the tip's radius, 0.010 m, beyond)."""
FINGER_RADIUS = 0.010
DISTAL_RATIO = 0.344
CIRCLE_Y = -0.0186
"""The `circle` site's offset (the centre of a circular grasp at 60 deg spread)."""


def fingertip(theta: float) -> tuple[float, float]:
    """(inward travel, height along the tool axis) of a fingertip's centre at proximal angle
    ``theta``: how far it has moved towards the tool axis from its base's 0.05 m, and where it
    is along the axis from the flange (straight links, distal coupled at 0.344)."""
    travel = PROXIMAL_LENGTH * np.sin(theta) + DISTAL_LENGTH * np.sin((1 + DISTAL_RATIO) * theta)
    along = (
        FINGER_BASE_Z
        + PROXIMAL_LENGTH * np.cos(theta)
        + DISTAL_LENGTH * np.cos((1 + DISTAL_RATIO) * theta)
    )
    return float(travel), float(along)


def _frame(y_axis: np.ndarray, z_axis: np.ndarray) -> np.ndarray:
    y = y_axis / np.linalg.norm(y_axis)
    z = z_axis / np.linalg.norm(z_axis)
    return np.column_stack([np.cross(y, z), y, z])


TOP_CLEARANCE = 0.005
"""Gap (m) between the palm and an object's top in a grasp from above."""
TIP_CLEARANCE = 0.006
"""Least gap (m) between the open fingertips and the support in a grasp from above."""


def top_grasp_pose(grasp: str, base: np.ndarray, height: float, closing_yaw: float) -> Pose:
    """Flange pose of a power grasp from above (``prismatic`` or ``circular``) on an object
    standing with its base centre at ``base`` (world, m) and ``height`` tall: the tool axis
    straight down, the palm 5 mm above the top or as low as the open fingertips allow over the
    support, the closing direction (the hand's y, F1/F2 towards F3) at ``closing_yaw`` (rad).
    A circular grasp centres the object on the `circle` site, a prismatic one on the tool axis.
    """
    if grasp not in ("prismatic", "circular"):
        raise ValueError(f"top grasps are prismatic or circular, not {grasp!r}")
    _, tip_along = fingertip(0.0)
    reach = tip_along + FINGER_RADIUS - PALM_Z  # open fingertips below the palm face
    palm_z = float(base[2]) + max(height + TOP_CLEARANCE, reach + TIP_CLEARANCE)
    rot = _frame(np.array([np.cos(closing_yaw), np.sin(closing_yaw), 0.0]),
                 np.array([0.0, 0.0, -1.0]))  # fmt: skip
    offset = np.array([0.0, CIRCLE_Y if grasp == "circular" else 0.0, PALM_Z])
    return Pose.from_matrix(rot, np.array([base[0], base[1], palm_z]) - rot @ offset)


RIM_TILT = 0.4
"""Tilt (rad, 23 deg) of the tool axis below the horizontal in a rim grasp."""
RIM_TIP_HEIGHT = 0.0103
"""Height (m) of F1's and F2's fingertip centres above the support in a rim grasp: they slide
under the rim, 0.3 mm above the support (fingertip radius 0.010 m)."""


def rim_grasp_pose(grasp: str, centre: np.ndarray, approach_yaw: float, tip_radius: float) -> Pose:
    """Flange pose of a rim pinch (``precision`` or ``tripod``) on a flat round object (a plate,
    a saucer) lying with its base centre at ``centre``: the hand comes from outside along
    ``approach_yaw`` (the horizontal direction from the hand towards the centre), its tool axis
    tilted :data:`RIM_TILT` below the horizontal, F3 above the rim and F1/F2 below, their
    fingertips at ``tip_radius`` from the centre and :data:`RIM_TIP_HEIGHT` above the support.
    Closing then squeezes the rim between F3 on top and F1/F2 underneath (the object hangs
    tilted by about 15-25 deg from the pinch, tests/test_household_models.py)."""
    if grasp not in ("precision", "tripod"):
        raise ValueError(f"rim grasps are precision or tripod, not {grasp!r}")
    spread = HAND_POSTURES[f"{grasp}_pre"][0]
    inward = np.array([np.cos(approach_yaw), np.sin(approach_yaw), 0.0])
    axis = np.cos(RIM_TILT) * inward + np.array([0.0, 0.0, -np.sin(RIM_TILT)])
    up = np.sin(RIM_TILT) * inward + np.array([0.0, 0.0, np.cos(RIM_TILT)])
    rot = _frame(up, axis)
    _, tip_along = fingertip(0.0)
    lateral = 0.025 + FINGER_BASE_Y * np.sin(spread)
    tips = np.array([0.0, -FINGER_BASE_Y * np.cos(spread), tip_along])  # F1/F2 midpoint, hand
    radial = np.sqrt(max(tip_radius**2 - lateral**2, 0.0))
    target = np.asarray(centre, dtype=float) - radial * inward
    target[2] = float(centre[2]) + RIM_TIP_HEIGHT
    return Pose.from_matrix(rot, target - rot @ tips)


RIM_SLIDE = 0.03
"""How far (m) outside its grasp pose a rim grasp comes down: F1 and F2 reach under the rim
only from outside, so the hand descends beside the edge and slides in horizontally."""


def rim_approach_pose(grasp_pose: Pose, approach_yaw: float, slide: float = RIM_SLIDE) -> Pose:
    """Where a rim grasp's hand comes down before sliding in: ``grasp_pose`` moved ``slide``
    back against ``approach_yaw`` (the direction from the hand to the object's centre)."""
    back = -slide * np.array([np.cos(approach_yaw), np.sin(approach_yaw), 0.0])
    return Pose(grasp_pose.pos + back, grasp_pose.quat)


@dataclass(frozen=True)
class ObjectGrasp:
    """How the robot holds one of the suite's objects (tests/test_household_models.py checks
    each)."""

    grasp: str
    """Robot grasp type (:data:`GRASP_TYPES`)."""
    approach: str
    """``top`` (:func:`top_grasp_pose`) or ``rim`` (:func:`rim_grasp_pose`)."""
    size: float
    """Height (m) for a top grasp; the fingertips' radius for a rim grasp."""
    closing_yaw: float = 0.0
    """For a top grasp, the closing direction in the object's frame (rad): a cup's handle sits
    in the wide gap between F1 and F2 (the hand's -y), so the cup closes along -handle."""


OBJECT_GRASPS: dict[str, ObjectGrasp] = {
    # The plate's fingertips 7 mm inside its 0.13 m edge, under the rim.
    "hh_plate": ObjectGrasp("precision", "rim", 0.123),
    "hh_saucer": ObjectGrasp("tripod", "rim", 0.075),
    # The handle is the cup's +x: the hand's -y points along it.
    "hh_cup": ObjectGrasp("circular", "top", 0.075, closing_yaw=np.pi),
    "hh_glass": ObjectGrasp("prismatic", "top", 0.12),
    "hh_can": ObjectGrasp("prismatic", "top", 0.115),
    # The box's 6 cm depth is its x: close along it.
    "hh_box": ObjectGrasp("prismatic", "top", 0.14),
    "hh_jar": ObjectGrasp("circular", "top", 0.11),
}
"""The grasp each object asset is meant for (the person's grasp of it mapped to the hand, §4)."""


def object_grasp_pose(asset: str, base: Pose, approach_yaw: float = 0.0) -> Pose:
    """The flange pose that grasps an object (by its asset) standing at ``base``: a top grasp
    closes along the object's own :attr:`ObjectGrasp.closing_yaw`; a rim grasp comes from
    ``approach_yaw`` (the direction from the hand to the object's centre)."""
    spec = OBJECT_GRASPS[asset]
    if spec.approach == "rim":
        return rim_grasp_pose(spec.grasp, base.pos, approach_yaw, spec.size)
    heading = base.rotation[:, 0]
    yaw = float(np.arctan2(heading[1], heading[0])) + spec.closing_yaw
    return top_grasp_pose(spec.grasp, base.pos, spec.size, yaw)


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
            # The opening is 3 x 2.44 rad minus the three proximal angles. An opened hand's
            # fingers stall near 0 (joint friction 1 N m / kp 25): 7.314-7.319 rad measured
            # after every object's grasp; the widest grasp, at its posture's torques, closes
            # them by 0.16 rad in all (the 7 cm glass in the prismatic wrap, F1 and F2 at half
            # torque: 7.162; the box 7.123, the can 7.111). Halfway: 7.24. (7.12, set before
            # the model tests applied the posture torques, read the held glass as let go.)
            released_opening=7.24,
            tcp_site="pinch",
            posture_force_limits=POSTURE_FORCE_LIMITS,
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
            kp=2e4,
            kv=3000.0,
            yaw_kp=5000.0,
            yaw_kv=400.0,
            max_speed=0.5,
            max_yaw_rate=1.0,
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
