"""Plans: what a skill asks the robot to do, as data the executor only follows (DESIGN.md §3)."""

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
class GripperSegment:
    """Command the gripper (0 open ... 1 closed) and hold the arm still for ``duration`` seconds."""

    name: str
    command: float
    duration: float
    arm: int = 0
    """Which arm's gripper (index in the robot's ``arms``)."""


Segment = ArmSegment | GripperSegment


@dataclass(frozen=True)
class Plan:
    """The segments of one trial, in order, plus what the planner wants reported."""

    segments: tuple[Segment, ...]
    info: dict[str, float] = field(default_factory=dict)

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
        if isinstance(segment, ArmSegment):
            q = segment.q[-1]
    return Plan(tuple(segments))
