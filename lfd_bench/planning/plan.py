"""Plans: what a skill asks the robot to do, as data the executor only follows (DESIGN.md §3)."""

from __future__ import annotations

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


def interpolate(segment: ArmSegment, t: float) -> np.ndarray:
    """Joint set-point of a segment at time ``t`` (clamped to its ends)."""
    t = float(np.clip(t, 0.0, segment.duration))
    i = int(np.searchsorted(segment.t, t, side="right")) - 1
    i = min(max(i, 0), len(segment.t) - 2)
    t0, t1 = segment.t[i], segment.t[i + 1]
    u = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
    return segment.q[i] + u * (segment.q[i + 1] - segment.q[i])
