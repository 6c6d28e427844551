"""Joint-space moves of a keyframe plan: Table 1's "get ready" and "back to origin".

Cui et al. (2024), Table 1: "Get ready: terminal curve, joint space, origin pose -> ready pose"
and "Back to origin: terminal curve, joint space, end pose -> origin position"; §5 opens with a
joint-space motion experiment that compares the arms' executed start and end motions with the
planned ones by the comprehensive errors of eq. 11-12 (0.364 mm, 0.218 deg). A plan of the
keyframe learners begins and ends with such a move (:func:`joint_move`), and
:func:`joint_space_reference` records what each one means the TCP to do (forward kinematics of
the planned joints) so that a predicate can measure eq. 11-12 on them. Those references sit in
``Plan.tcp_reference`` under keys from :data:`JOINT_SPACE_KEY` on, apart from the Cartesian
reference of each arm (keys 0, 1) that the circle and picking predicates measure.
"""

from __future__ import annotations

import numpy as np

from lfd_bench.learners.base import PlanningContext
from lfd_bench.planning.plan import ArmSegment, Segment
from lfd_bench.sim.motion import minimum_jerk

DENSE_S = 0.02
"""Spacing of the set-points of a joint-space move (s)."""
MIN_DURATION_S = 1.0
PEAK_FACTOR = 1.875
"""A minimum-jerk move's peak speed over its mean speed: pacing the largest joint's travel by
it keeps every joint under the robot's speed limit."""
JOINT_SPACE_KEY = 100
"""``Plan.tcp_reference`` key of the first joint-space move's left arm; move k, arm i is at
``JOINT_SPACE_KEY + 2 k + i``."""
NAMES = ("get ready", "back to origin")
def joint_move(
    name: str, q0: np.ndarray, q1: np.ndarray, max_speed: float, min_span: float = 1e-4
) -> ArmSegment | None:
    """A minimum-jerk move from ``q0`` to ``q1`` paced by the joint speed limit (at least
    :data:`MIN_DURATION_S`), or None when no joint is further than ``min_span`` (rad) away."""
    span = float(np.max(np.abs(q1 - q0)))
    if span <= min_span:
        return None
    duration = max(MIN_DURATION_S, PEAK_FACTOR * span / max_speed)
    tt = np.arange(0.0, duration + 1e-9, DENSE_S)
    tt[-1] = duration
    s = np.asarray(minimum_jerk(tt / duration))
    return ArmSegment(name, tt, q0 + s[:, None] * (q1 - q0))


def joint_space_reference(
    segments: tuple[Segment, ...] | list[Segment], ctx: PlanningContext
) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Per joint-space move and arm, (plan times, TCP poses (N, 7) position and w-x-y-z
    quaternion) by forward kinematics of the planned set-points."""
    robot = ctx.robot
    out: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    clock, k = 0.0, 0
    for seg in segments:
        if isinstance(seg, ArmSegment) and seg.name in NAMES:
            for i, arm in enumerate(a.name for a in robot.arms):
                ik, sl = ctx.ik(arm), robot.arm_slice(arm)
                poses = [ik.forward(np.asarray(q)[sl]) for q in seg.q]
                rows = np.array([np.concatenate([p.pos, p.quat]) for p in poses])
                out[JOINT_SPACE_KEY + 2 * k + i] = (clock + np.asarray(seg.t, dtype=float), rows)
            k += 1
        clock += seg.duration
    return out
