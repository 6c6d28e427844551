"""The ``hand-replay`` baseline: the demonstrated wrist copied onto the robot, nothing mapped.

What the macro-ops learner adds over a plain replay is what Ehrenmann, Zöllner, Rogalla and
Dillmann (2002) §4 adds over the demonstration: grasps mapped to the robot's hand relative to the
object, and sensor constraints chosen by context. This baseline keeps the demonstration's other
parts (the same analysis finds when the hand grasped and let go, the same base placement, drives
and localisation) and drops those two:

* the hand goes where the person's palm was, relative to the *furniture* (the counter, the table),
  not to the object: a cup set down 4 cm from where the person found it is grasped 4 cm off;
* one fixed power grasp for everything: the robot's palm at the person's palm with the fixed
  palm-to-palm transform of §4's power-grasp rule, the ``closed`` posture (no grasp type, no
  finger groups, no pre-shape);
* no force rules: the approach and the put-down are position-controlled straight moves to where
  the person's palm was (no guarded stop: a put-down too high drops the object, too low presses
  it into the table), and the transfer near the table is the person's wrist path as recorded
  (resampled, not chunked by direction and speed).

It should do clearly worse: a flat plate or saucer held by its rim cannot be closed on with a fist
(the fingers meet over the rim or push the plate away), every grasp is off by the object's
displacement, and every put-down is off by the difference between where the person's palm and
the robot's TCP hold the object.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

import lfd_bench.learners.capabilities as caps
from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError, PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.learners.base import PlanningContext, register
from lfd_bench.planning.plan import HandSegment, Plan
from lfd_bench.suites.household.learner import force_rules as rules
from lfd_bench.suites.household.learner.learner import (
    LIFT_BACK_M,
    LIFT_UP_M,
    PRE_GRASP_M,
    PickPlace,
    TrialPlanner,
    _planar,
    _pose_list,
    _support_frame,
    analyse,
    backed_off,
    demo_table,
    place,
    tcp_in_palm,
)
from lfd_bench.tasks import TaskSpec

RELEASE_WINDOW_S = 0.2
"""The palm at the put-down: the median wrist over this last stretch before the object met the
table (the analysis' put-down instant, else the release)."""
POSTURE = "closed"
"""The one grasp of the baseline: every finger closed (a fist round whatever is there)."""


@dataclass(frozen=True)
class ReplayAction:
    """One pick-and-place as the person's palm did it, relative to the furniture."""

    object: str
    source: str
    """Support the object was picked from."""
    grasp_in_source: Pose
    """The robot TCP (palm to palm, §4's fixed power-grasp transform) in the source's frame."""
    place: PickPlace
    """The put-down, as :func:`~.learner.place` takes it, with the *hand* as the "object": its
    pose in the target's frame at the release, an identity grasp."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "object": self.object,
            "source": self.source,
            "grasp_in_source": _pose_list(self.grasp_in_source),
            "place": self.place.to_dict(),
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> ReplayAction:
        return ReplayAction(
            object=str(d["object"]),
            source=str(d["source"]),
            grasp_in_source=Pose.from_array(np.asarray(d["grasp_in_source"], dtype=float)),
            place=PickPlace.from_dict(d["place"]),
        )


IDENTITY = Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))


def replay_actions(analysis: Any, task: TaskSpec) -> list[ReplayAction]:
    """The person's palm at each grasp and release, relative to the furniture it was over."""
    from lfd_bench.suites.household import human_hand
    from lfd_bench.suites.household.learner.grasp_mapping import POWER_PALM_AXES

    table = demo_table(task)
    pre = analysis.pre
    out: list[ReplayAction] = []
    placed: dict[str, Pose] = {}
    to_tcp = tcp_in_palm(task.robot)

    def robot_tcp(wrist: np.ndarray) -> Pose:
        palm = np.asarray(human_hand.palm_pose(np.asarray(wrist, dtype=float)), dtype=float)
        hand = Pose.from_matrix(Pose.from_array(palm).rotation @ POWER_PALM_AXES, palm[:3])
        return hand @ to_tcp

    for a in analysis.actions:
        if a.obj is None:
            continue
        source_name = _furniture(a.support_before, placed, table)
        target_name = _furniture(a.support_after, placed, table)
        source = _support_frame(source_name, table, {})
        target = _support_frame(target_name, table, {})
        if source is None or target is None:  # as macro-ops: left out, not a failed fit
            continue
        grasp = robot_tcp(a.wrist)
        t_put = a.t_contact_table or a.interval.t_release
        window = (pre.t >= t_put - RELEASE_WINDOW_S) & (pre.t <= t_put)
        if not window.any():
            window = np.abs(pre.t - t_put) == np.min(np.abs(pre.t - t_put))
        k = np.flatnonzero(window)[len(np.flatnonzero(window)) // 2]
        wrist_put = np.concatenate([np.median(pre.wrist[window, :3], axis=0), pre.wrist[k, 3:]])
        release = robot_tcp(wrist_put)
        end = a.t_contact_table or a.interval.t_release
        m = (pre.t >= a.interval.t_grasp) & (pre.t <= end)
        wrist = pre.wrist[m, :3]
        rel = (wrist - wrist[-1]) @ target.rotation if len(wrist) else np.zeros((0, 3))
        transfer = (
            np.column_stack([pre.t[m] - pre.t[m][0], rel]) if len(wrist) else np.zeros((0, 4))
        )
        hand_place = PickPlace(
            object=a.obj, grasp_type="replay", posture=POSTURE, grasp_in_object=IDENTITY,
            approach_in_object=np.array([0.0, 0.0, 1.0]), target=target_name,
            place_in_support=target.inverse() @ release, transfer=transfer,
        )  # fmt: skip
        out.append(ReplayAction(a.obj, source_name, source.inverse() @ grasp, hand_place))
        if a.pose_after is not None:
            placed[a.obj] = Pose.from_array(np.asarray(a.pose_after, dtype=float))
    return out


def _furniture(support: str, placed: dict[str, Pose], table: Pose) -> str:
    """The piece of furniture a support is or stands on (a saucer: the table it was put on)."""
    if support in placed:
        from lfd_bench.suites.household.learner.learner import room_map

        return room_map(_planar(table)).support_under(placed[support].pos[:2]).name
    return support


def replay_pick(tp: TrialPlanner, action: ReplayAction) -> None:
    """Drive to the source, move straight to where the palm was (no guard), close the fist,
    lift, carry."""
    if action.source in tp.placed:
        frame = tp.placed[action.source]
        support = tp.room.support_under(frame.pos[:2])
    elif action.source in tp.room.supports:
        support = tp.room.supports[action.source]
        frame = support.frame
    else:
        raise PlanningError(f"no support {action.source!r} in the room map")
    grasp = frame @ action.grasp_in_source
    a = grasp.rotation[:, 2]
    pre = Pose(grasp.pos - a * PRE_GRASP_M, grasp.quat)
    lift = backed_off(grasp, LIFT_BACK_M, LIFT_UP_M)
    tp.joint_move("tuck", tp.tuck)
    base, (q_pre, _, _) = tp.base_for(support, (pre, grasp, lift), tp.tuck)
    tp.drive(f"drive to {support.name}", base)
    tp.hand(HandSegment("open", "open", rules.GRASP_S))
    tp.joint_move("to pre-grasp", q_pre)
    motion = tp.motion()
    tp._add(motion.line("approach", tp.q_arm, pre, grasp, rules.APPROACH_SPEED_M_S))
    tp.hand(rules.grasp(POSTURE))
    tp.carrying = action.object
    tp._add(motion.line("lift", tp.q_arm, grasp, lift))
    tp.carry("carry", lift)


@dataclass
class HandReplaySkill:
    actions: list[ReplayAction]

    def plan(self, estimates: dict[str, Pose], ctx: PlanningContext, rng: np.random.Generator
             ) -> Plan:  # fmt: skip
        tp = TrialPlanner(ctx, rng, estimates)
        for action in self.actions:
            replay_pick(tp, action)
            place(tp, action.place, IDENTITY, follow_transfer=True, guarded=False, chunked=False)
        return tp.plan()

    def describe(self) -> str:
        return "\n".join(
            ["hand replay (palm relative to the furniture, a fist, no force rules):"]
            + [f"{i}. {a.object}: {a.source} -> {a.place.target}"
               for i, a in enumerate(self.actions, 1)]
        )  # fmt: skip

    def to_dict(self) -> dict[str, Any]:
        return {"actions": [a.to_dict() for a in self.actions]}


@register("hand-replay")
class HandReplayLearner:
    """The demonstrated palm replayed relative to the furniture, one fist grasp, no guards."""

    name = "hand-replay"
    # The same analysis finds its grasps and releases (forces, glove) before the palm is copied.
    needs = frozenset({caps.GLOVE, caps.FINGERTIP_FORCES, caps.HAND_POSES, caps.OBJECT_POSES})
    robots = ("albert",)  # a base, one arm and a three-finger hand: built for ALBERT

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> HandReplaySkill:
        if not demos:
            raise InvalidDemoFileError(f"hand-replay needs a demonstration of {task.id}")
        analysis, _ = analyse(demos[0], task)
        actions = replay_actions(analysis, task)
        if not actions:
            raise InvalidDemoFileError(f"demonstration of {task.id} shows no pick-and-place")
        return HandReplaySkill(actions)

    def skill_from_dict(self, data: dict[str, Any], task: TaskSpec) -> HandReplaySkill:
        return HandReplaySkill([ReplayAction.from_dict(a) for a in data["actions"]])
