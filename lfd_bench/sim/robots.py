"""Robot descriptions: which MJCF files make a robot, and the names the rest of the code needs.

One :class:`RobotSpec` per robot, registered by name; task files refer to robots by that name.
Numbers come from ``assets/robots/*.xml`` (the sources of each are cited there).

A robot is one MJCF model (``model_file``, attached under the prefix ``prefix``) with the same
hand (:class:`HandSpec`: a parallel gripper, or any hand with named postures) on each of its arms,
optionally on a planar mobile base (:class:`MobileBaseSpec`), with the sensors it declares.
Plans and servos address the arms' joints as one vector,
the arms' joints in the order of :attr:`RobotSpec.arms`, so a single-arm UR5 and a two-arm PR2 go
through the same executor; joints that no plan moves (a torso lift, a head) are held where
``fixed`` says.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lfd_bench.exceptions import UnknownNameError


@dataclass(frozen=True)
class HandSpec:
    """An end effector as data: its MJCF, actuators, named postures, TCP and "released" rule.

    A parallel gripper is one hand among others: a plan commands a *posture* by name (``open``,
    ``closed``, or a pre-shape of a three-finger hand) and the executor sets the hand's actuators
    to that posture's values; nothing downstream assumes two fingers.
    """

    model_file: str
    """MJCF file stem in ``assets/robots/``."""
    actuators: tuple[str, ...]
    """Actuator names inside the hand's MJCF, in the order of each posture's values."""
    postures: dict[str, tuple[float, ...]]
    """Named control set-points, one value per actuator; ``open`` and ``closed`` are required."""
    opening_joints: tuple[str, ...]
    """Joints whose travels add up to how far the hand is closed (a parallel gripper's two
    jaws): the opening is their summed range minus their summed position."""
    released_opening: float
    """Opening (m) above which the hand counts as having let go (a success-check threshold)."""
    tcp_site: str = "pinch"
    """Site of the tool centre point (Menagerie's ``pinch`` convention)."""
    posture_force_limits: dict[str, tuple[float, ...]] = field(default_factory=dict)
    """Optional, per posture: each actuator's force (torque) limit while that posture is
    commanded, as a hand controller sets its motors' current limits per grasp (NaN: the MJCF's
    ``forcerange``). A posture not listed runs at the MJCF's limits."""

    def __post_init__(self) -> None:
        for name in ("open", "closed"):
            if name not in self.postures:
                raise ValueError(f"hand {self.model_file!r} needs an {name!r} posture")
        for name, values in self.postures.items():
            if len(values) != len(self.actuators):
                raise ValueError(
                    f"hand {self.model_file!r} posture {name!r} has {len(values)} values for "
                    f"{len(self.actuators)} actuators"
                )
        for name, limits in self.posture_force_limits.items():
            if name not in self.postures or len(limits) != len(self.actuators):
                raise ValueError(
                    f"hand {self.model_file!r}: force limits of {name!r} need a posture of that "
                    f"name and one value per actuator"
                )

    def force_limits(self, name: str, default: np.ndarray) -> np.ndarray:
        """(N, 2) actuator force ranges while posture ``name`` is commanded: ``default`` (the
        MJCF's) where the posture sets no limit."""
        limits = self.posture_force_limits.get(name)
        if limits is None:
            return default
        lim = np.asarray(limits, dtype=float)
        out = np.array(default, dtype=float)
        given = np.isfinite(lim)
        out[given] = np.column_stack([-lim[given], lim[given]])
        return out

    def posture(self, name: str) -> np.ndarray:
        try:
            return np.asarray(self.postures[name], dtype=float)
        except KeyError:
            raise UnknownNameError("hand posture", name, self.postures) from None


@dataclass(frozen=True)
class ArmSpec:
    """One arm: its joints (names inside the robot's MJCF) and the hand at its wrist."""

    name: str
    """The arm's name in programs and plans (``arm`` on a single-arm robot, ``left``/``right``)."""
    joints: tuple[str, ...]
    mount_site: str
    """Site of the robot's MJCF where the hand is attached."""
    gripper: str
    """Model name of the attached hand: its elements are ``<prefix>/<gripper>/...``."""


@dataclass(frozen=True)
class SensorSpec:
    """A MuJoCo sensor the robot carries, added to the composed model under ``<prefix>/<name>``.

    ``site`` is named inside the hand's MJCF (``hand:<site>``) or the robot's (``<site>``).
    """

    name: str
    kind: str
    """MuJoCo sensor element on a site: ``force`` or ``torque`` (a wrist F/T sensor is one of
    each), ``touch`` (a tactile pad: the normal force of contacts inside the site's volume),
    ``rangefinder`` (one beam along the site's z axis)."""
    site: str
    arm: str | None = None
    """For a hand site: which arm's hand (default the first)."""

    @property
    def hand_site(self) -> str | None:
        """The site's name inside the hand's MJCF, or None for a site of the robot's."""
        return self.site[len("hand:") :] if self.site.startswith("hand:") else None


@dataclass(frozen=True)
class MobileBaseSpec:
    """A planar base (x, y, yaw), driven by position servos: its joints lead the plan vector.

    The base is modelled holonomically at the joint level; a differential-drive robot's planner
    keeps its base paths drivable (no sideways motion).
    """

    kp: float = 2000.0
    kv: float = 400.0
    max_speed: float = 0.5
    """m/s (and rad/s for yaw, unless ``max_yaw_rate`` is given) the planners may ask of the
    base."""
    yaw_kp: float | None = None
    """Gain of the yaw servo (N m/rad); None: ``kp``."""
    yaw_kv: float | None = None
    """Damping of the yaw servo (N m s/rad); None: ``kv``."""
    max_yaw_rate: float | None = None
    """rad/s the planners may ask of the yaw; None: ``max_speed``."""
    max_accel: float | None = None
    """m/s^2 (and rad/s^2 for yaw) the planners may ask of the base; None: no limit stated."""
    xy_range: tuple[float, float] = (-10.0, 10.0)
    """Set-point range (m) of the x and y servos (a servo needs a ctrlrange; a plan outside it is
    refused by the executor)."""
    yaw_range: tuple[float, float] = (-2 * np.pi, 2 * np.pi)
    """Set-point range (rad) of the yaw servo: base paths keep their heading unwrapped within
    two turns."""

    @property
    def joints(self) -> tuple[str, ...]:
        return ("base_x", "base_y", "base_yaw")

    def ctrlrange(self, joint: str) -> tuple[float, float]:
        """Set-point range of one base joint's servo."""
        return self.yaw_range if joint == "base_yaw" else self.xy_range

    def gains(self, joint: str) -> tuple[float, float]:
        """(kp, kv) of one base joint's position servo."""
        if joint == "base_yaw":
            return (self.kp if self.yaw_kp is None else self.yaw_kp,
                    self.kv if self.yaw_kv is None else self.yaw_kv)  # fmt: skip
        return self.kp, self.kv


@dataclass(frozen=True)
class RobotSpec:
    """A robot with one or two arms, each with the same hand, optionally on a mobile base."""

    name: str
    model_file: str
    """MJCF file stem in ``assets/robots/`` of the robot without grippers."""
    prefix: str
    """Model name the robot is attached under: its joints are ``<prefix>/<joint>``."""
    hand: HandSpec
    """The hand on every arm."""
    arms: tuple[ArmSpec, ...]
    home: tuple[float, ...]
    """Home configuration (rad) of :attr:`arm_joints`."""
    base_pos: tuple[float, float, float]
    base_yaw: float
    """Mount yaw (rad) of the robot's base."""
    max_joint_velocity: float
    """Joint speed limit used when timing plans (rad/s)."""
    fixed: tuple[tuple[str, float], ...] = ()
    """Joints no plan moves, held at these values by their servos (torso height, head tilt)."""
    table_excludes: tuple[str, ...] = ()
    """Robot bodies that sit on or in the table by design (no contact with it is computed)."""
    sensors: tuple[SensorSpec, ...] = ()
    """Sensors added to the composed model (a wrist force/torque sensor for guarded moves)."""
    base: MobileBaseSpec | None = None
    """A planar mobile base, or None for a robot fixed at ``base_pos``/``base_yaw``."""
    servo_integral: tuple[tuple[str, float, float], ...] = ()
    """(joint, i gain in N m / (rad s), clamp of the integral term in N m) of each servo with
    integral action (:class:`~lfd_bench.sim.servo.IntegralAction`); the others are PD only."""

    @property
    def base_joints(self) -> tuple[str, ...]:
        """The mobile base's planar joints (none for a fixed robot)."""
        return self.base.joints if self.base is not None else ()

    @property
    def arm_joints(self) -> tuple[str, ...]:
        """The joint vector of plans: the base's joints, then every arm's, arm after arm."""
        return self.base_joints + tuple(j for arm in self.arms for j in arm.joints)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """:attr:`arm_joints` as named in a composed scene (base joints sit on the robot's
        attachment frame, ``<prefix>/base_x/`` ...; arm joints inside it, ``<prefix>/<joint>``)."""
        base = tuple(f"{self.prefix}/{j}/" for j in self.base_joints)
        return base + tuple(f"{self.prefix}/{j}" for arm in self.arms for j in arm.joints)

    @property
    def actuator_names(self) -> tuple[str, ...]:
        """The servo of each joint of :attr:`joint_names`, as named in a composed scene."""
        base = tuple(f"{self.prefix}_{j}" for j in self.base_joints)
        return base + tuple(f"{self.prefix}/{j}" for arm in self.arms for j in arm.joints)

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
        start = len(self.base_joints)
        for arm in self.arms:
            if arm.name == name:
                return slice(start, start + len(arm.joints))
            start += len(arm.joints)
        raise UnknownNameError("arm", name, [a.name for a in self.arms])

    def gripper_prefix(self, arm: str) -> str:
        return f"{self.prefix}/{self.arm(arm).gripper}/"

    def sensor_arm(self, sensor: SensorSpec) -> str:
        """The arm whose hand carries a hand sensor."""
        return sensor.arm or self.arms[0].name

    def sensor_name(self, sensor: SensorSpec) -> str:
        """A sensor's name in a composed scene (scoped by the model that holds its site)."""
        if sensor.hand_site is not None:
            return self.gripper_prefix(self.sensor_arm(sensor)) + sensor.name
        return f"{self.prefix}/{sensor.name}"

    def tcp_site(self, arm: str) -> str:
        """The TCP site of an arm's hand, as named in a composed scene."""
        return self.gripper_prefix(arm) + self.hand.tcp_site


UR5_2F85 = RobotSpec(
    name="ur5_2f85",
    model_file="ur5",
    prefix="arm",
    hand=HandSpec(
        model_file="gripper_2f85",
        actuators=("fingers",),
        # ctrl 0 = open, 1 = closed (one tendon over both jaws, like the real single motor).
        postures={"open": (0.0,), "closed": (1.0,)},
        opening_joints=("left_finger", "right_finger"),
        # Fully open is 85 mm; above 70 mm the pads have let go of anything the tasks hold.
        released_opening=0.07,
    ),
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
    # A wrist force/torque sensor between the flange and the gripper (the UR5's tool flange
    # reading, as an ATI-style F/T sensor would give it): guarded moves stop on it.
    sensors=(
        SensorSpec("wrist_force", "force", "hand:ft", arm="arm"),
        SensorSpec("wrist_torque", "torque", "hand:ft", arm="arm"),
    ),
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
    hand=HandSpec(
        model_file="pr2_gripper",
        actuators=("fingers",),
        postures={"open": (0.0,), "closed": (1.0,)},
        opening_joints=("left_finger", "right_finger"),
        # Same rule as the 2F-85's: 70 mm of the 90 mm stroke open has let go.
        released_opening=0.07,
    ),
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
    # A force sensor at each wrist (the hand's mounting face), which the stock PR2 lacks (its
    # grippers have fingertip pressure pads and an accelerometer): our addition, so that a box
    # pushed against another stops on contact (the oip transfer's guarded push) instead of by
    # position alone, as the paper's robot did.
    sensors=(
        SensorSpec("left_wrist_force", "force", "hand:ft", arm="left"),
        SensorSpec("right_wrist_force", "force", "hand:ft", arm="right"),
    ),
    # The i gains and clamps of the PR2's arm trajectory controllers (PR2/pr2_robot
    # pr2_controller_configuration: pr2_arm_controllers.yaml), beside their p gains (the MJCF's kp):
    # a load the arm carries or pushes is worked off instead of leaving a steady-state error.
    servo_integral=tuple(
        (f"{side}_{joint}", ki, clamp)
        for side in ("l", "r")
        for joint, ki, clamp in zip(
            _PR2_ARM,
            (800.0, 700.0, 600.0, 450.0, 300.0, 300.0, 300.0),
            (4, 4, 4, 4, 2, 2, 2),
            strict=True,
        )
    ),
)

_ROBOTS: dict[str, RobotSpec] = {r.name: r for r in (UR5_2F85, PR2)}


def register_robot(robot: RobotSpec) -> RobotSpec:
    """Make a robot available to task files by name (a suite from another package adds its own);
    refuses a second robot of the same name."""
    if robot.name in _ROBOTS and _ROBOTS[robot.name] is not robot:
        raise ValueError(f"robot {robot.name!r} registered twice")
    _ROBOTS[robot.name] = robot
    return robot


def get_robot(name: str) -> RobotSpec:
    if name not in _ROBOTS:  # a suite's own robot: its modules register it when it loads
        from lfd_bench.suites import load_all

        load_all()
    try:
        return _ROBOTS[name]
    except KeyError:
        raise UnknownNameError("robot", name, _ROBOTS) from None
