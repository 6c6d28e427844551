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
from lfd_bench.demo.teaching import GRIPPER_MOTION_S
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.geometry import Pose
from lfd_bench.sim.robots import get_robot
from lfd_bench.tasks import TaskSpec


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
    """Where the reference object was when the person began (what the camera saw)."""


def gripper_command(task: TaskSpec, kind: str) -> float:
    """The robot's gripper set-point for an Open/Close Gripper press."""
    robot = get_robot(task.robot)
    return {"open_gripper": robot.gripper_open, "close_gripper": robot.gripper_closed}[kind]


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
            if target is not None:
                stream = demo.stream(f"object/{target}/pose")
                target_pose = Pose.from_array(stream.x[0])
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


def teaching_metrics(demo: Demonstration) -> dict[str, float]:
    """Teaching time and interface actions, as the paper's Tables 1-2 report them.

    The session starts at t = 0; teaching time is until the last button press. A sub-skill's
    teaching time runs from the previous sub-skill's last press to its own last press, so the
    parts add up to the total. ``interactions`` counts button presses.
    """
    events = sorted(demo.events, key=lambda e: e.t)
    if not events:
        return {"teaching_time_s": float("nan"), "interactions": 0.0}
    out = {"teaching_time_s": events[-1].t, "interactions": float(len(events))}
    last_press: dict[str, float] = {}
    for e in events:
        last_press[str(e.info.get("subskill"))] = e.t
    previous = 0.0
    for subskill, t in last_press.items():
        out[f"teaching_time_s/{subskill}"] = t - previous
        previous = t
    return out
