"""Cut a kinesthetic recording into the steps the person taught, from its button events.

Both kinesthetic learners read demonstrations the same way: each Start Demo ... End Demo span is
a motion step (joint samples, its reference object, where that object was), each gripper button
a gripper step. The paper's segmentation is exactly this: the person marks sub-skills with the
buttons.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.geometry import Pose
from lfd_bench.tasks import TaskSpec

GRIPPER_MOTION_S = 1.0
"""How long the gripper takes to open or close fully (a taught gripper step lasts this long)."""

GRIPPER_POSTURES = {"open_gripper": "open", "close_gripper": "closed"}
"""The hand posture each gripper button commands."""


@dataclass(frozen=True)
class MotionStep:
    subskill: str
    target: str | None
    t: np.ndarray
    """Seconds from the step's start."""
    q: np.ndarray
    tcp: np.ndarray
    """(N, 7) TCP poses."""
    target_pose: Pose | None
    """Where the reference object was when the person began (what the camera saw); None when
    the demonstration has no pose of it (learners that re-target on it refuse such a step)."""


@dataclass(frozen=True)
class GripperStep:
    subskill: str
    command: str
    """"open_gripper" or "close_gripper"."""
    duration: float


TaughtStep = MotionStep | GripperStep


def taught_steps(demo: Demonstration, task: TaskSpec) -> list[TaughtStep]:
    """The demonstration's steps in the order they were taught."""
    if demo.task != task.id:
        raise InvalidDemoFileError(f"demonstration is of {demo.task!r}, not {task.id!r}")
    q = demo.stream("robot/qpos")
    tcp = demo.stream("robot/tcp_pose")
    steps: list[TaughtStep] = []
    open_start = None
    events = sorted(demo.events, key=lambda e: e.t)
    for i, e in enumerate(events):
        if e.kind == "start_demo":
            open_start = e
        elif e.kind == "end_demo":
            if open_start is None:
                raise InvalidDemoFileError(
                    f"{demo.task}: End Demo at t={e.t:.2f} without Start Demo"
                )
            sel = (q.t >= open_start.t) & (q.t <= e.t)
            if sel.sum() < 10:
                raise InvalidDemoFileError(
                    f"{demo.task}: sub-skill {e.info.get('subskill')!r} too short"
                )
            target = open_start.info.get("target")
            target_pose = None
            if target is not None and f"object/{target}/pose" in demo.streams:
                target_pose = Pose.from_array(demo.streams[f"object/{target}/pose"].x[0])
            steps.append(
                MotionStep(
                    subskill=str(open_start.info.get("subskill")),
                    target=target,
                    t=q.t[sel] - q.t[sel][0],
                    q=q.x[sel],
                    tcp=tcp.x[sel],
                    target_pose=target_pose,
                )
            )
            open_start = None
        elif e.kind in ("open_gripper", "close_gripper"):
            nxt = events[i + 1].t if i + 1 < len(events) else demo.duration
            duration = min(GRIPPER_MOTION_S, nxt - e.t)
            steps.append(GripperStep(str(e.info.get("subskill")), e.kind, duration))
    if not any(isinstance(s, MotionStep) for s in steps):
        raise InvalidDemoFileError(f"{demo.task}: demonstration has no Start/End Demo segments")
    return steps
