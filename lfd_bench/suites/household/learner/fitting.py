"""Fitting a ``macro-ops`` skill: the analysis pipeline on one glove demonstration and the
pick-and-places read from it (Ehrenmann, Zöllner, Rogalla and Dillmann 2002, §3-§5)."""

from __future__ import annotations

from typing import Any

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.geometry import Pose
from lfd_bench.sim.placement import fixture_key
from lfd_bench.suites.household.learner.analysis import MOVED_M
from lfd_bench.suites.household.learner.arm_model import site_in_tcp, tcp_in_palm
from lfd_bench.suites.household.learner.program import PickPlace
from lfd_bench.suites.household.learner.room_map import _planar, room_map
from lfd_bench.suites.household.robot import FINGER_RADIUS, PALM_Z, TIP_CLEARANCE, fingertip
from lfd_bench.tasks import TaskSpec

# ------------------------------------------------------------------------------------------------
# Fitting: the analysis pipeline.
# ------------------------------------------------------------------------------------------------


def demo_table(task: TaskSpec) -> Pose:
    """The table's pose in the demonstration (the task's fixture offset the demonstrator set
    the room up with)."""
    from lfd_bench.sim.placement import demo_placement
    from lfd_bench.suites.household import room

    return room.table_pose(demo_placement(task).get(fixture_key("table")))


def demo_supports(table: Pose) -> tuple[Any, ...]:
    """The furniture tops of the demonstration's room (for the analysis' "what it stood on")."""
    from lfd_bench.suites.household import room

    return (room.COUNTER, room.TRAY, room.TABLE.moved(table), room.SHELF)


def analyse(demo: Demonstration, task: TaskSpec) -> tuple[Any, Any]:
    """The analysis helper's pipeline on one demonstration: preprocess, segment, grasp phases,
    classify and map (:func:`.analysis.analyse`), the supervisor's review and the corrected
    re-analysis (§5), and the macro-operator tree (§3, Fig. 3). Returns the corrected
    analysis and the tree."""
    from lfd_bench.suites.household.learner.analysis import analyse as run_analysis
    from lfd_bench.suites.household.learner.macro_ops import build_tree
    from lfd_bench.suites.household.learner.supervisor import (
        corrected_analysis,
        hypotheses_of,
        review,
    )

    surfaces = demo_supports(demo_table(task))
    analysis = run_analysis(demo, surfaces)
    truth = demo.meta.get("truth/actions")
    if truth:
        analysis = corrected_analysis(analysis, review(hypotheses_of(analysis), truth))
    return analysis, build_tree(analysis, task.id)


def _support_frame(name: str, table: Pose, placed: dict[str, Pose]) -> Pose | None:
    """A support's frame in the demonstration: a piece of furniture's (:class:`Support`), or
    an object's pose where the demonstration left it (a saucer the cup goes on)."""
    if name in placed:
        return placed[name]
    room = room_map(_planar(table))
    support = room.supports.get(name)
    return None if support is None else support.frame


APPROACH_WINDOW_S = 0.3
"""The demonstrated approach direction is the wrist's motion over this last stretch before the
grasp (the reach's final, slow part)."""
MIN_APPROACH_M = 0.01
"""Shorter than this, that motion is noise: the hand's tool axis is taken instead."""


def demo_approach(pre: Any, a: Any, tcp: Pose, obj: Pose) -> np.ndarray:
    """§4's "main approach direction vector" of one grasp, in the object's frame: where the
    demonstrated wrist moved over the last :data:`APPROACH_WINDOW_S` before the grasp (the
    mapped hand's tool axis where it hardly moved). A rim pinch is slid in from the side even
    though the hand's axis points down at the rim."""
    t0 = a.interval.t_grasp
    i1 = int(np.searchsorted(pre.t, t0))
    i0 = int(np.searchsorted(pre.t, t0 - APPROACH_WINDOW_S))
    if 0 <= i0 < i1 < len(pre.t):
        move = pre.wrist[i1, :3] - pre.wrist[i0, :3]
        if np.linalg.norm(move) >= MIN_APPROACH_M:
            return obj.rotation.T @ (move / np.linalg.norm(move))
    return tcp.rotation[:, 2]


MAX_GRASP_OFFSET_M = 0.3
"""A mapped grasp whose TCP is farther than this from the object's origin was not a grasp of
that object (the robot hand's pinch point is 0.1 m out from the palm, the suite's largest item
20 cm tall): unpack-groceries seed 8128's jar was mapped with the TCP 1.9 m from it, and its
put-down pose, carried over by that offset, lay outside the room ("no collision-free drive")."""
CENTRE_VERTICAL_COS = 0.7
"""An approach whose direction is within 45 deg of the vertical comes from above (then the whole
horizontal offset of a power grasp is taken out, not only the sideways one)."""


def centred_on_axis(tcp: Pose, approach: np.ndarray) -> Pose:
    """A prismatic power grasp's TCP (in the object's frame, z up its axis) moved onto the
    object's axis across the approach: the depth along the approach and the height are kept,
    the sideways offset is taken out (from above: all of the horizontal offset).

    The person's palm centre sits off the axis of what it wraps (the thumb side of a hand is
    thicker, the fingers curl unevenly); the Barrett's straight pre-shaped fingers stand about
    8.6 cm apart across its closing plane and clear an 8 cm glass only when centred on it: the
    demonstrated 2.3 cm sideways offset put F3's tip onto the glass 7 cm before the grasp pose
    (seed 7, 20 N, the glass shoved 5 cm along the counter). The robot's hand closes
    symmetrically about its tool axis, so the axis through the object's is its centred grasp
    (our addition; the paper maps the palm with a fixed transform, §4)."""
    p = np.asarray(tcp.pos, dtype=float).copy()
    a = np.asarray(approach, dtype=float)
    a_h = np.array([a[0], a[1], 0.0])
    n = float(np.linalg.norm(a_h))
    if n < 1e-9 or abs(a[2]) / float(np.linalg.norm(a)) > CENTRE_VERTICAL_COS:
        p[:2] = 0.0
    else:
        u = a_h / n
        p[:2] = float(p[:2] @ u[:2]) * u[:2]
    return Pose(p, tcp.quat)


def centred_circular(tcp: Pose, approach: np.ndarray, robot_name: str) -> Pose:
    """A circular power grasp from above (in the object's frame, z up its axis) with the hand's
    ``circle`` site (the centre its three fingers close on) on the object's axis, and the TCP
    no lower than where the open fingertips clear the support by ``TIP_CLEARANCE``.

    The circular wrap counterpart of :func:`centred_on_axis`. The Barrett's open fingers at 60
    deg spread stand 5.9 cm from the circle site (inner surfaces), 1.9 cm outside an 8 cm cup's
    wall; the demonstrated palm was 1.5 cm off the cup's axis and its TCP 8 mm above the cup's
    foot (seed 303 trial 1: F3's tip landed on the rim, 17.8 weights, the guard stopped the hand
    7 cm high and the fingers closed on the rim's top: 39 weights on the counter lifting). The
    height rule is robot.py's ``top_grasp_pose``'s (the grasp tests/test_household_models.py
    shakes). A grasp from the side is left as mapped (our addition; the paper maps the palm with
    a fixed transform, §4)."""
    a = np.asarray(approach, dtype=float)
    if abs(a[2]) / float(np.linalg.norm(a)) <= CENTRE_VERTICAL_COS:
        return tcp
    p = np.asarray(tcp.pos, dtype=float).copy()
    circle = tcp @ site_in_tcp(robot_name, "circle")
    p[:2] -= np.asarray(circle.pos, dtype=float)[:2]
    tcp_along = PALM_Z + float(tcp_in_palm(robot_name).pos[2])
    tips_below = fingertip(0.0)[1] + FINGER_RADIUS - tcp_along  # open tips past the TCP
    p[2] = max(float(p[2]), tips_below + TIP_CLEARANCE)
    return Pose(p, tcp.quat)


def actions_from(analysis: Any, task: TaskSpec, skipped: list[str] | None = None
                 ) -> list[PickPlace]:  # fmt: skip
    """One :class:`PickPlace` per analysed action with an object, a mapped grasp and a support
    it was put on, in the demonstration's (the tree's) order; why the others were left out is
    appended to ``skipped``."""
    skipped = [] if skipped is None else skipped
    table = demo_table(task)
    pre = analysis.pre
    out: list[PickPlace] = []
    placed: dict[str, Pose] = {}
    for a in analysis.actions:
        if a.obj is None or a.mapped is None or a.mapped.hand_pose_object is None:
            skipped.append(f"grasp at {a.interval.t_grasp:.2f} s: no object or no mapped grasp")
            continue
        if a.pose_after is None:
            skipped.append(f"{a.obj}: not seen after its release")
            continue
        if a.pose_before is not None:
            # A supervisor may name an object the camera saw stay put (the person's hand closed
            # on it and let go, but never carried it): nothing was demonstrated to copy, and
            # re-enacting a put-back where it stood has only risk (a rim grasp that does not
            # hold drops it; seed 7: a plate hit with 60 N).
            moved = float(np.linalg.norm(np.asarray(a.pose_after)[:3]
                                         - np.asarray(a.pose_before)[:3]))  # fmt: skip
            if moved <= MOVED_M:
                skipped.append(f"{a.obj}: not moved by the demonstration ({100 * moved:.1f} cm)")
                continue
        hand = Pose.from_array(np.asarray(a.mapped.hand_pose_object, dtype=float))
        tcp = hand @ tcp_in_palm(task.robot) if a.mapped.power else hand
        if float(np.linalg.norm(tcp.pos)) > MAX_GRASP_OFFSET_M:
            skipped.append(f"{a.obj}: its mapped grasp is {np.linalg.norm(tcp.pos):.2f} m from it "
                           "(the hand was not on it)")  # fmt: skip
            continue
        frame = _support_frame(a.support_after, table, placed)
        if frame is None:  # put down on nothing the room knows: no goal to carry it to
            skipped.append(f"{a.obj}: put on {a.support_after!r}, no furniture nor object placed")
            continue
        after = Pose.from_array(np.asarray(a.pose_after, dtype=float))
        before = Pose.from_array(np.asarray(a.pose_before if a.pose_before is not None
                                            else a.pose_after, dtype=float))  # fmt: skip
        approach = demo_approach(pre, a, tcp, before)
        if a.mapped.power and a.mapped.posture == "prismatic":
            tcp = centred_on_axis(tcp, approach)
        elif a.mapped.power and a.mapped.posture == "circular":
            tcp = centred_circular(tcp, approach, task.robot)
        end = a.t_contact_table or a.interval.t_release
        m = (pre.t >= a.interval.t_grasp) & (pre.t <= end)
        wrist = pre.wrist[m, :3]
        rel = (wrist - wrist[-1]) @ frame.rotation if len(wrist) else np.zeros((0, 3))
        transfer = (
            np.column_stack([pre.t[m] - pre.t[m][0], rel]) if len(wrist) else np.zeros((0, 4))
        )
        out.append(PickPlace(
            object=a.obj, grasp_type=a.grasp_type, posture=a.mapped.posture,
            grasp_in_object=tcp, approach_in_object=approach,
            target=a.support_after, place_in_support=frame.inverse() @ after,
            transfer=transfer,
        ))  # fmt: skip
        placed[a.obj] = after
    return out
