"""``waypoint-replay``: the teach-pendant baseline of the paper's comparison (UR PolyScope).

A pendant user stores the poses where the arm was brought to rest and the gripper actions, and
the program replays exactly those joint configurations with point-to-point moves. Nothing is
re-targeted: the program does not know where objects are now, which is the point the paper makes
("adapt to environmental change: no"). Key poses are where the demonstrated arm rested (TCP speed
below 1 cm/s for 0.2 s) and every sub-skill's end.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.geometry import Pose
from lfd_bench.learners import capabilities as caps
from lfd_bench.learners.base import PlanningContext, register
from lfd_bench.learners.taught_steps import (
    GRIPPER_POSTURES,
    GripperStep,
    MotionStep,
    taught_steps,
)
from lfd_bench.planning.plan import ArmSegment, HandSegment, Plan, Segment, chain
from lfd_bench.sim.motion import min_jerk_joint_path
from lfd_bench.tasks import TaskSpec

REST_SPEED = 0.01
REST_MIN_S = 0.2


def key_poses(step: MotionStep) -> list[tuple[float, np.ndarray]]:
    """(time from step start, joints) of each rest in a motion step, ending with its last sample."""
    dt = np.gradient(step.t)
    speed = np.linalg.norm(np.gradient(step.tcp[:, :3], axis=0), axis=1) / dt
    resting = speed < REST_SPEED
    keys, run_start = [], None
    for i, r in enumerate(resting):
        if r and run_start is None:
            run_start = i
        if (not r or i == len(resting) - 1) and run_start is not None:
            end = i if r else i - 1
            if step.t[end] - step.t[run_start] >= REST_MIN_S and step.t[run_start] > 0.3:
                keys.append((float(step.t[run_start]), step.q[run_start].copy()))
            run_start = None
    keys = [k for k in keys if step.t[-1] - k[0] > 0.3]
    keys.append((float(step.t[-1]), step.q[-1].copy()))
    return keys


@dataclass(frozen=True)
class WaypointProgram:
    """A pendant program: move-joint to each stored pose, gripper actions in between."""

    task: TaskSpec
    steps: tuple[dict[str, Any], ...]

    def plan(
        self, estimates: dict[str, Pose], ctx: PlanningContext, rng: np.random.Generator
    ) -> Plan:
        return chain(
            ctx.q_start, [partial(self._segment, i, s, ctx.dt) for i, s in enumerate(self.steps)]
        )

    @staticmethod
    def _segment(i: int, step: dict[str, Any], dt: float, q: np.ndarray) -> Segment:
        name = f"{i}:{step['subskill']}"
        if step["kind"] == "gripper":
            return HandSegment(name, step["posture"], step["duration"])
        path = min_jerk_joint_path(q, np.asarray(step["q"], dtype=float), step["duration"], dt)
        return ArmSegment(name, np.arange(len(path)) * dt, path)

    def to_dict(self) -> dict[str, Any]:
        return {"steps": list(self.steps)}


@register("waypoint-replay")
class WaypointReplayLearner:
    name = "waypoint-replay"
    needs = frozenset(
        {
            caps.JOINT_TRAJECTORY,  # the stored key poses
            caps.EE_POSES,  # where the TCP rested (speed below 1 cm/s)
            caps.TAUGHT_SEGMENTS,
            caps.GRIPPER_EVENTS,
        }
    )
    robots = None  # joint space: the demonstration's robot is the task's

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> WaypointProgram:
        if not demos:
            raise InvalidDemoFileError("no demonstrations to learn from")
        steps: list[dict[str, Any]] = []
        for s in taught_steps(demos[0], task):
            if isinstance(s, GripperStep):
                steps.append(
                    {
                        "kind": "gripper",
                        "subskill": s.subskill,
                        "posture": GRIPPER_POSTURES[s.command],
                        "duration": s.duration,
                    }
                )
                continue
            previous = 0.0
            for t, q in key_poses(s):
                steps.append(
                    {
                        "kind": "move",
                        "subskill": s.subskill,
                        "q": q.tolist(),
                        "duration": max(0.5, t - previous),
                    }
                )
                previous = t
        return WaypointProgram(task, tuple(steps))

    def skill_from_dict(self, data: dict[str, Any], task: TaskSpec) -> WaypointProgram:
        steps = tuple(dict(s) for s in data["steps"])
        for s in steps:
            if s["kind"] not in ("gripper", "move"):
                raise ValueError(f"unknown program step kind {s['kind']!r}")
        return WaypointProgram(task, steps)
