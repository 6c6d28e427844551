"""Plans: what a skill asks the robot to do, as typed segments the executor only follows.

Three kinds of segment, on one clock: a timed joint trajectory of the plan vector (a mobile base's
planar joints first, then every arm's), a hand posture command (a parallel gripper's ``open`` /
``closed``, a three-finger hand's pre-shapes), and a guarded move: a joint trajectory that ends
early when a force sensor reading along a direction passes a threshold (lowering an object until
it touches the table). The executor dispatches on the type and refuses any other.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class ArmSegment:
    """A timed joint trajectory; ``t`` starts at 0 and ``q`` is (N, n_joints)."""

    name: str
    t: np.ndarray
    q: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.t[-1])


@dataclass(frozen=True)
class HandSegment:
    """Command a named posture of an arm's hand and hold the arm still for ``duration`` seconds."""

    name: str
    posture: str
    """A posture of the robot's hand (``open``, ``closed``, a pre-shape)."""
    duration: float
    arm: int = 0
    """Which arm's hand (index in the robot's ``arms``)."""
    speed_rad_s: float = 0.0
    """Rate (rad/s, or m/s for a prismatic drive) at which the hand's set-points travel to the
    posture during the segment, as a hand controller's velocity-limited move (0: at once, the
    servos as fast as their limits let them); at the segment's end the posture's set-points
    hold."""


@dataclass(frozen=True)
class GuardedSegment:
    """A joint trajectory that stops on contact: when the force sensor's reading, taken relative
    to its value at the segment's start (so the tool's weight cancels), has a component along
    ``direction`` (world frame) above ``threshold`` newtons, the arm holds where it is and the plan
    goes on with the next segment."""

    name: str
    t: np.ndarray
    q: np.ndarray
    sensor: str
    """A force sensor the robot declares (``wrist_force``)."""
    direction: tuple[float, float, float]
    """Unit vector (world frame) of the force that ends the move: (0, 0, 1) is the table
    pushing up on a tool being lowered."""
    threshold: float
    debounce_s: float = 0.01
    """How long the condition must hold before the move stops: the arm's own acceleration
    (the set-point starting to move) shakes the wrist reading for a few milliseconds, contact
    pushes for good."""
    filter_s: float = 0.0
    """Time constant (s) of a first-order low-pass filter on the force reading the condition
    is checked on, as a real force/torque sensor's is filtered (0: the raw reading). A
    filtered guard stops on a short hard contact (a knock, a bounce) that a debounce on the raw
    reading lets through: a pulse of force F lasting T raises the filtered reading by about
    F T / filter_s."""
    yield_m_s_per_n: float = 0.0
    """Across ``direction`` the arm gives way to the (filtered) force at this speed per newton
    (an admittance: zero force control across the move; 0: position control only)."""

    @property
    def duration(self) -> float:
        return float(self.t[-1])


Segment = ArmSegment | HandSegment | GuardedSegment


@dataclass(frozen=True)
class Plan:
    """The segments of one trial, in order, plus what the planner wants reported."""

    segments: tuple[Segment, ...]
    info: dict[str, float] = field(default_factory=dict)
    tcp_reference: dict[int, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    """Optional: arm index -> (times (N,) from the plan's start, TCP poses (N, 7) position and
    w-x-y-z quaternion) of a Cartesian planner's intended path, so a predicate can measure the
    tracking error between planned and executed trajectories (the executor hands it to the
    scene's trial log)."""

    @property
    def duration(self) -> float:
        return sum(s.duration for s in self.segments)

    def arm_segments(self) -> list[ArmSegment]:
        return [s for s in self.segments if isinstance(s, ArmSegment)]


def chain(q_start: np.ndarray, makers: Iterable[Callable[[np.ndarray], Segment]]) -> Plan:
    """A plan from segment makers, each called with the joints where the previous one ended.

    Skills built of taught steps (a DMP library, a pendant program) all chain this way: every
    motion starts where the last stopped, and gripper steps leave the arm where it is.
    """
    q = np.asarray(q_start, dtype=float)
    segments: list[Segment] = []
    for make in makers:
        segment = make(q)
        segments.append(segment)
        if isinstance(segment, ArmSegment | GuardedSegment):
            q = segment.q[-1]
    return Plan(tuple(segments))
