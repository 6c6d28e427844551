"""The ``macro-ops`` learner: a glove demonstration in, a mobile pick-and-place program out.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002): the demonstration is analysed into a macro
operator tree of pick-and-place operations (§3, Fig. 3), each grasp is mapped to the robot's hand
(§4, Figs. 4-7) and each phase gets its sensor constraint from the context rules (§4), then the
program is "mapped to a specific robot" and executed by ALBERT (§6).

``fit`` runs the analysis (preprocess → segment → grasp phases → classify → macro-operator tree →
supervisor → grasp mapping, :mod:`lfd_bench.suites.household.learner`) and keeps, per
pick-and-place in the tree's order, the mapped grasp relative to the object, where the object was
put relative to the furniture it was put on, and the demonstrated transfer near that furniture
(JSON, never pickle).

``plan`` (:class:`.trial_planner.TrialPlanner`) at a trial:

1. localises the base from its laser against the room map (:mod:`.localization`), from an
   odometry prior; everything after is planned in that *estimated* frame while the physics runs
   in the true one, so the localisation error shows in every placement;
2. takes the objects' poses from the trial's perception (the task's perception mode: the harness
   hands them over; no true pose is read);
3. for each pick-and-place: chooses a base pose at the furniture the object stands on from which
   the arm reaches the pre-grasp, grasp and lift (:mod:`.mobile`), drives there (rotate in place
   and straight legs, arm tucked), pre-shapes the hand, approaches under the guard, grasps
   (mapped posture), retracts, brings the load in over the platform, drives to the furniture it
   goes on, follows the chunked transfer, lowers under the guard, opens and retracts
   (:mod:`.force_rules`).

Every motion goes to the executor as joint segments; nothing is teleported or welded: the object
moves because the fingers hold it.

The parts live in their own modules: :mod:`.room_map` (the room as the planners know it),
:mod:`.program` (what a skill keeps per pick-and-place), :mod:`.arm_model` (the arm with its base
parked: planner, collision checkers, tucked pose, reach geometry, IK seeds),
:mod:`.trial_planner` (one trial's plan, segment by segment), :mod:`.pick_place` (the pick and
place operations) and :mod:`.fitting` (the analysis pipeline and the pick-and-places read from
it). This module registers the learner and re-exports their public names.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import lfd_bench.learners.capabilities as caps
from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError, PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.learners.base import PlanningContext, register
from lfd_bench.planning.plan import Plan
from lfd_bench.suites.household.learner.arm_model import (
    ARM_CLEARANCE_M,
    PLATFORM_BELOW_M,
    ROBOT_CLEARANCE_M,
    TUCK_TCPS,
    _arm_planner,
    _arm_qadr,
    _base_qadr,
    _checker,
    arm_geometry,
    drive_tuck,
    ik_seeds,
    planner_robot,
    platform_radius,
    tcp_in_palm,
)
from lfd_bench.suites.household.learner.fitting import (
    APPROACH_WINDOW_S,
    CENTRE_VERTICAL_COS,
    MIN_APPROACH_M,
    _support_frame,
    actions_from,
    analyse,
    centred_on_axis,
    demo_approach,
    demo_supports,
    demo_table,
)
from lfd_bench.suites.household.learner.localization import compose2
from lfd_bench.suites.household.learner.pick_place import (
    ABOVE_PLACE_M,
    GRASP_RAISES_M,
    HAND_TURNS,
    LIFT_BACK_M,
    LIFT_UP_M,
    OBJECT_TURNS,
    PRE_GRASP_M,
    RELEASE_BACK_M,
    RELEASE_UP_M,
    REPLAY_STEP_M,
    TRANSFER_REACH_M,
    TRANSFER_SPEED_M_S,
    _turns,
    _upright,
    backed_off,
    grasp_variants,
    model_power_posture,
    pick,
    place,
    pre_grasp_distance,
    pre_posture,
    transfer_waypoints,
)
from lfd_bench.suites.household.learner.program import (
    IDENTITY_POSE,
    PickPlace,
    _pose_list,
)
from lfd_bench.suites.household.learner.room_map import (
    RoomMap,
    Support,
    _planar,
    room_map,
)
from lfd_bench.suites.household.learner.trial_planner import (
    BASE_TRIES,
    CARRY_OFFSETS,
    DRIVE_CHECK_M,
    DRIVE_CHECK_RAD,
    JOINT_MOVE_SPEED,
    REACH_MARGIN_M,
    SEED_ITERS,
    SEED_ROT_M,
    TrialPlanner,
)
from lfd_bench.suites.household.robot import OBJECT_GRASPS, object_grasp_pose
from lfd_bench.tasks import TaskSpec


@dataclass
class MacroOpsSkill:
    """The program: the macro-operator tree and its pick-and-places, in the tree's order."""

    tree: dict[str, Any]
    actions: list[PickPlace]
    skipped: list[str] = field(default_factory=list)
    """Actions of the demonstration left out of the program, and why (reported, not planned)."""

    def plan(self, estimates: dict[str, Pose], ctx: PlanningContext, rng: np.random.Generator
             ) -> Plan:  # fmt: skip
        tp = TrialPlanner(ctx, rng, estimates)
        for action in self.actions:
            if action.object not in estimates:
                raise PlanningError(f"{action.object} was not perceived")
            obj = _upright(estimates[action.object])
            spec = ctx.task.object(action.object)
            symmetry = spec.yaw_symmetry
            model = OBJECT_GRASPS.get(spec.asset)
            closing = model.closing_yaw if model is not None and symmetry != 0 else None
            rim = model if model is not None and model.approach == "rim" else None
            power_posture = model_power_posture(action, model)
            power = None
            if power_posture is not None:  # the model's grasp of it, not the mapped one
                power = (power_posture, object_grasp_pose(spec.asset, IDENTITY_POSE))
            used, posture = pick(tp, action, obj, symmetry, closing, rim, power)
            place(tp, action, used, symmetry, posture=posture)
        return tp.plan()

    def describe(self) -> str:
        lines = ["macro-operator program:"]
        lines += [f"(left out: {why})" for why in self.skipped]
        for i, a in enumerate(self.actions, 1):
            lines.append(f"{i}. pick {a.object} ({a.grasp_type} -> {a.posture}), place on "
                         f"{a.target}")  # fmt: skip
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        return {"tree": self.tree, "actions": [a.to_dict() for a in self.actions],
                "skipped": list(self.skipped)}  # fmt: skip


@register("macro-ops")
class MacroOpsLearner:
    """Macro operators from a glove demonstration, mapped to ALBERT (Ehrenmann et al. 2002)."""

    name = "macro-ops"
    needs = frozenset({caps.GLOVE, caps.FINGERTIP_FORCES, caps.HAND_POSES, caps.OBJECT_POSES})
    robots = ("albert",)  # a base, one arm and a three-finger hand: built for ALBERT

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> MacroOpsSkill:
        if not demos:
            raise InvalidDemoFileError(f"macro-ops needs a demonstration of {task.id}")
        analysis, tree = analyse(demos[0], task)
        skipped: list[str] = []
        actions = actions_from(analysis, task, skipped)
        if not actions:
            raise InvalidDemoFileError(
                f"demonstration of {task.id} gives no pick-and-place the robot can do"
                + (f" ({'; '.join(skipped)})" if skipped else "")
            )
        return MacroOpsSkill(tree.to_dict(), actions, skipped)

    def skill_from_dict(self, data: dict[str, Any], task: TaskSpec) -> MacroOpsSkill:
        return MacroOpsSkill(dict(data["tree"]), [PickPlace.from_dict(a) for a in data["actions"]],
                             [str(x) for x in data.get("skipped", [])])  # fmt: skip


__all__ = [
    "ABOVE_PLACE_M",
    "APPROACH_WINDOW_S",
    "ARM_CLEARANCE_M",
    "BASE_TRIES",
    "CARRY_OFFSETS",
    "CENTRE_VERTICAL_COS",
    "DRIVE_CHECK_M",
    "DRIVE_CHECK_RAD",
    "GRASP_RAISES_M",
    "HAND_TURNS",
    "IDENTITY_POSE",
    "JOINT_MOVE_SPEED",
    "LIFT_BACK_M",
    "LIFT_UP_M",
    "MIN_APPROACH_M",
    "MacroOpsLearner",
    "MacroOpsSkill",
    "OBJECT_TURNS",
    "PLATFORM_BELOW_M",
    "PRE_GRASP_M",
    "PickPlace",
    "REACH_MARGIN_M",
    "RELEASE_BACK_M",
    "RELEASE_UP_M",
    "REPLAY_STEP_M",
    "ROBOT_CLEARANCE_M",
    "RoomMap",
    "SEED_ITERS",
    "SEED_ROT_M",
    "Support",
    "TRANSFER_REACH_M",
    "TRANSFER_SPEED_M_S",
    "TUCK_TCPS",
    "TrialPlanner",
    "_arm_planner",
    "_arm_qadr",
    "_base_qadr",
    "_checker",
    "_planar",
    "_pose_list",
    "_support_frame",
    "_turns",
    "_upright",
    "actions_from",
    "analyse",
    "arm_geometry",
    "backed_off",
    "centred_on_axis",
    "compose2",
    "demo_approach",
    "demo_supports",
    "demo_table",
    "drive_tuck",
    "grasp_variants",
    "ik_seeds",
    "pick",
    "place",
    "planner_robot",
    "platform_radius",
    "pre_grasp_distance",
    "pre_posture",
    "room_map",
    "tcp_in_palm",
    "transfer_waypoints",
]
