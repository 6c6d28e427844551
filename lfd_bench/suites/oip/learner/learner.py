"""The ``oip`` learner: one observed demonstration in, an Object Interaction Program out.

``fit`` reads what perception made of the demonstration (the ``object/``, ``wrist/``,
``hand_points/`` and ``hand_min_dist/`` streams of an observed demonstration, never its
``truth/`` streams) and synthesises the program (:mod:`.synthesis`). The skill is the program plus
the objects' demonstration start poses (to tell identical objects apart at a trial), saved as
JSON. ``plan`` grounds the program in a trial's estimates through :mod:`.transfer`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError, PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.learners import capabilities as caps
from lfd_bench.learners.base import PlanningContext, register
from lfd_bench.planning.plan import Plan
from lfd_bench.sim.robots import get_robot
from lfd_bench.suites.oip.learner.program import Program, pose_from_list, pose_to_list
from lfd_bench.suites.oip.learner.synthesis import ARMS, ObservedDemo, synthesize
from lfd_bench.suites.oip.learner.transfer import Transfer
from lfd_bench.tasks import TaskSpec


def observed_demo(demo: Demonstration) -> ObservedDemo:
    """The perceived streams of an observed demonstration, as program synthesis takes them."""
    if "object_extents" not in demo.meta or not any(n.startswith("wrist/") for n in demo.streams):
        raise InvalidDemoFileError(
            f"demonstration of {demo.task} by {demo.demonstrator!r} has no perceived hand and "
            "object streams; oip learns from a filmed person (the observed-human demonstrator)"
        )
    try:
        extents = {n: np.asarray(e, dtype=float) for n, e in demo.meta["object_extents"].items()}
    except (KeyError, AttributeError, TypeError) as exc:
        raise InvalidDemoFileError(f"demonstration of {demo.task} has no object extents") from exc
    names = list(extents)
    t = demo.stream(f"object/{names[0]}").t
    try:
        return ObservedDemo(
            t=t,
            wrist={arm: demo.stream(f"wrist/{arm}").x for arm in ARMS},
            hand_points_near={
                arm: {n: demo.stream(f"hand_points/{arm}/{n}").x for n in names} for arm in ARMS
            },
            hand_min_dist={
                arm: {n: demo.stream(f"hand_min_dist/{arm}/{n}").x for n in names} for arm in ARMS
            },
            objects={n: demo.stream(f"object/{n}").x for n in names},
            object_extents=extents,
            corrected={n: demo.stream(f"corrected/{n}").x for n in names},
        )
    except ValueError as exc:
        raise InvalidDemoFileError(f"demonstration of {demo.task}: {exc}") from None


@dataclass
class OipSkill:
    program: Program
    start_poses: dict[str, Pose]
    """Object body poses at the start of the demonstration."""

    def plan(
        self, estimates: dict[str, Pose], ctx: PlanningContext, rng: np.random.Generator
    ) -> Plan:
        if ctx.model is None or ctx.qpos is None:
            raise PlanningError("the oip skill plans on the scene model; none was given")
        nested = {o.name: o.rests_in for o in ctx.task.rigid_objects if o.rests_in}
        drops = tuple(b for o in ctx.task.objects if o.is_particles for b in o.instances)
        transfer = Transfer(
            ctx.model, ctx.qpos, get_robot(ctx.task.robot), estimates, ctx.table_z, rng, ctx.dt,
            nested_in=nested, unseen=drops,
        )  # fmt: skip
        return transfer.plan(self.program)

    def describe(self) -> str:
        """The program as a person reads it (written beside the skill file)."""
        return self.program.listing(times=True)

    def to_dict(self) -> dict[str, Any]:
        return {
            "program": self.program.to_dict(),
            "start_poses": {n: pose_to_list(p) for n, p in self.start_poses.items()},
        }


@register("oip")
class OipLearner:
    """Program synthesis from one observed demonstration (Huang, Fox & Cakmak)."""

    name = "oip"
    needs = frozenset(
        {
            caps.HAND_POSES,  # wrist/<side>: where each hand went
            caps.HAND_CONTACT,  # hand_points/, hand_min_dist/: which hand held what
            caps.OBJECT_TRACKS,  # object/<n>, corrected/<n> on every frame, object_extents
        }
    )
    robots = ("pr2",)  # the transfer plans two arms named left and right; built for the PR2

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> OipSkill:
        if len(demos) != 1:
            raise InvalidDemoFileError(
                f"oip learns from exactly one demonstration, got {len(demos)}"
            )
        demo = demos[0]
        try:
            program = synthesize(observed_demo(demo), task.id)
        except ValueError as exc:  # the perceived streams make no valid program
            raise InvalidDemoFileError(
                f"demonstration of {task.id} gives no valid program: {exc}"
            ) from None
        starts = {
            n: Pose.from_array(np.asarray(v, dtype=float))
            for n, v in demo.meta.get("start_poses", {}).items()
        }
        return OipSkill(program, starts)

    def skill_from_dict(self, data: dict[str, Any], task: TaskSpec) -> OipSkill:
        program = Program.from_dict(data["program"])
        if program.task != task.id:
            raise ValueError(f"program is for {program.task!r}, not {task.id!r}")
        starts = {
            n: pose_from_list(v, f"start pose of {n}") for n, v in data["start_poses"].items()
        }
        return OipSkill(program, starts)
