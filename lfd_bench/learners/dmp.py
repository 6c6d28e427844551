"""``dmp``: the paper's skill library of joint-space DMPs, one per taught motion sub-skill.

Fitting (paper 000 §4.3): every Start Demo ... End Demo span becomes a multi-joint DMP (one
transformation system per joint on a shared phase, weights by locally weighted regression);
gripper buttons become gripper steps; the library keeps them in the taught order, keyed by
sub-skill. With several demonstrations, each span is time-normalised and averaged first.

Planning: a sub-skill that ends at an object ("approach the block", "move to the glass") gets its
goal from the perceived object: the TCP pose relative to that object at the end of the demo, mapped
to joints with mink IK warm-started from the demonstrated goal. A sub-skill without a reference
object ("pour": turn the wrist and back) keeps its demonstrated joint displacement. Each DMP
starts where the previous one ended, so the library chains.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError, UnknownNameError
from lfd_bench.geometry import Pose
from lfd_bench.learners import capabilities as caps
from lfd_bench.learners.base import PlanningContext, register
from lfd_bench.learners.movement_primitive import DiscreteDMP, DMPConfig
from lfd_bench.learners.taught_steps import (
    GRIPPER_POSTURES,
    GripperStep,
    MotionStep,
    taught_steps,
)
from lfd_bench.planning.goals import demo_frame, joint_goal, relative_pose
from lfd_bench.planning.plan import ArmSegment, HandSegment, Plan, Segment, chain
from lfd_bench.tasks import TaskSpec


@dataclass(frozen=True)
class MotionPrimitive:
    """One library entry: a DMP plus what it needs to be re-targeted."""

    subskill: str
    target: str | None
    dmp: DiscreteDMP
    tcp_in_target: Pose | None

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": "motion",
            "subskill": self.subskill,
            "target": self.target,
            "dmp": self.dmp.to_dict(),
            "tcp_in_target": None
            if self.tcp_in_target is None
            else self.tcp_in_target.to_array().tolist(),
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> MotionPrimitive:
        rel = d["tcp_in_target"]
        return MotionPrimitive(
            str(d["subskill"]),
            d["target"],
            DiscreteDMP.from_dict(d["dmp"]),
            None if rel is None else Pose.from_array(np.asarray(rel, dtype=float)),
        )


@dataclass(frozen=True)
class GripperAction:
    subskill: str
    posture: str
    """The hand posture the button commands (``open`` / ``closed``)."""
    duration: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": "gripper",
            "subskill": self.subskill,
            "posture": self.posture,
            "duration": self.duration,
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> GripperAction:
        return GripperAction(str(d["subskill"]), str(d["posture"]), float(d["duration"]))


Entry = MotionPrimitive | GripperAction


def _average_spans(spans: list[MotionStep], samples: int = 500) -> tuple[np.ndarray, np.ndarray]:
    """Time-normalise the same sub-skill from several demonstrations and average it."""
    duration = float(np.mean([s.t[-1] for s in spans]))
    u = np.linspace(0.0, 1.0, samples)
    q = np.mean(
        [
            np.stack([np.interp(u, s.t / s.t[-1], s.q[:, j]) for j in range(s.q.shape[1])], 1)
            for s in spans
        ],
        axis=0,
    )
    return u * duration, q


class SkillLibrary:
    """The DMP skill library of one task (the paper's "approach-grab-move-release-leave")."""

    def __init__(self, task: TaskSpec, entries: Sequence[Entry]) -> None:
        self.task = task
        self.entries = tuple(entries)

    def subskills(self) -> list[str]:
        return [e.subskill for e in self.entries]

    def plan(
        self, estimates: dict[str, Pose], ctx: PlanningContext, rng: np.random.Generator
    ) -> Plan:
        return chain(
            ctx.q_start,
            [partial(self._segment, i, e, estimates, ctx) for i, e in enumerate(self.entries)],
        )

    def _segment(
        self, i: int, entry: Entry, estimates: dict[str, Pose], ctx: PlanningContext, q: np.ndarray
    ) -> Segment:
        name = f"{i}:{entry.subskill}"
        if isinstance(entry, GripperAction):
            return HandSegment(name, entry.posture, entry.duration)
        dmp = entry.dmp
        if entry.target is None:
            goal = q + (dmp.goal - dmp.x0)
        else:
            if entry.target not in estimates:
                raise UnknownNameError("perceived object", entry.target, estimates)
            obj = self.task.object(entry.target)
            goal = joint_goal(ctx.ik(), obj, estimates[entry.target], entry.tcp_in_target, dmp.goal)
        t, x, _ = dmp.rollout(x0=q, goal=goal, duration=dmp.duration, dt=ctx.dt)
        return ArmSegment(name, t, x)

    def to_dict(self) -> dict[str, Any]:
        return {"entries": [e.to_dict() for e in self.entries]}


@register("dmp")
class DMPLearner:
    """Fits the paper's joint-space DMP skill library from kinesthetic demonstrations."""

    name = "dmp"
    needs = frozenset(
        {
            caps.JOINT_TRAJECTORY,  # every span's joints become a DMP
            caps.EE_POSES,  # the TCP at a span's end, relative to its target object
            caps.TAUGHT_SEGMENTS,
            caps.GRIPPER_EVENTS,
            caps.OBJECT_POSES,  # where the target stood when the person began
        }
    )
    robots = None  # joint space: the demonstration's robot is the task's

    def __init__(self, config: DMPConfig | None = None) -> None:
        self.config = config or DMPConfig()

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> SkillLibrary:
        if not demos:
            raise InvalidDemoFileError("no demonstrations to learn from")
        per_demo = [taught_steps(d, task) for d in demos]
        layout = [(type(s), s.subskill) for s in per_demo[0]]
        for d, steps in zip(demos, per_demo, strict=True):
            if [(type(s), s.subskill) for s in steps] != layout:
                raise InvalidDemoFileError(
                    f"demonstration seed {d.seed} teaches different steps than seed {demos[0].seed}"
                )
        entries: list[Entry] = []
        for k, first in enumerate(per_demo[0]):
            if isinstance(first, GripperStep):
                entries.append(
                    GripperAction(first.subskill, GRIPPER_POSTURES[first.command], first.duration)
                )
                continue
            spans = [steps[k] for steps in per_demo]
            t, q = (first.t, first.q) if len(spans) == 1 else _average_spans(spans)
            rel = None
            if first.target is not None:
                if first.target_pose is None:
                    raise InvalidDemoFileError(
                        f"{task.id}: sub-skill {first.subskill!r} ends at {first.target!r}, but "
                        f"the demonstration has no pose of it (object/{first.target}/pose)"
                    )
                obj = task.object(first.target)
                rel = relative_pose(
                    demo_frame(obj, first.target_pose), Pose.from_array(first.tcp[-1])
                )
            entries.append(
                MotionPrimitive(
                    first.subskill, first.target, DiscreteDMP.fit(t, q, self.config), rel
                )
            )
        return SkillLibrary(task, entries)

    def skill_from_dict(self, data: dict[str, Any], task: TaskSpec) -> SkillLibrary:
        entries = [
            MotionPrimitive.from_dict(e) if e["kind"] == "motion" else GripperAction.from_dict(e)
            for e in data["entries"]
        ]
        return SkillLibrary(task, entries)
