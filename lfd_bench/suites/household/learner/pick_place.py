"""The macro-ops program's pick and place operations on the robot (Ehrenmann, Zöllner, Rogalla
and Dillmann 2002, §3 Fig. 3: pick → approach, grasp, disapproach; place → approach, ungrasp,
disapproach; each phase under its context rule, §4, :mod:`.force_rules`)."""

from __future__ import annotations

import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose, mat_to_quat, quat_to_mat, quat_yaw, rotvec_to_quat, yaw_quat
from lfd_bench.planning.plan import HandSegment
from lfd_bench.sim.robots import RobotSpec
from lfd_bench.suites.household.learner import force_rules as rules
from lfd_bench.suites.household.learner.arm_model import site_in_tcp
from lfd_bench.suites.household.learner.program import PickPlace
from lfd_bench.suites.household.learner.trial_planner import BASE_TRIES, TrialPlanner
from lfd_bench.suites.household.robot import RIM_SLIDE, ObjectGrasp, rim_grasp_pose

PRE_GRASP_M = 0.12
"""How far back along the approach the hand is pre-shaped before the guarded approach: the
open Barrett fingers reach about 5 cm past the TCP, a cup's wall is 4 cm from its axis, and the
localisation and tracking errors take another 1-2 cm."""
LIFT_BACK_M = 0.04
"""Retract after grasping: back along the approach by this much ..."""
LIFT_CLEAR_M = 0.02
"""The lift starts straight up by this much, slowly (:data:`LIFT_SPEED_M_S`): a side wrap's
back-off dragged the glass along the counter while it still stood on it (seed 202, trials 3
and 4 run in one process: 4.7 and 7.1 weights on the counter, 3.8 and 6.3 lifting straight
up first)."""
LIFT_SPEED_M_S = 0.03
LIFT_UP_M = 0.08
"""... and up by this much (the object leaves its support)."""
ABOVE_PLACE_M = 0.05
"""The guarded put-down starts this high above the demonstrated put-down height."""
RELEASE_BACK_M = 0.08
RELEASE_UP_M = 0.08
"""Retract after letting go: back along the approach and up."""
TRANSFER_REACH_M = 0.3
"""The part of the demonstrated transfer within this distance of the put-down is followed (in
chunks) after the drive: the approach to the place as the person made it."""
REPLAY_STEP_M = 0.05
"""The replay baseline's transfer keeps a point every this many metres (no chunking)."""
TRANSFER_SPEED_M_S = 0.2
"""Fastest a transfer chunk is executed (m/s): the person's carrying speed is faster than a
careful robot's."""

# The macro-ops program on the robot.
# ------------------------------------------------------------------------------------------------


def pre_posture(robot: RobotSpec, posture: str) -> str:
    """The pre-shape of a closing posture: ``<posture>_pre`` if the hand has it, else ``open``."""
    return f"{posture}_pre" if f"{posture}_pre" in robot.hand.postures else "open"


TURN_SITES = {"circular": "circle"}
"""The hand site a closing posture's turns are made about (the centre the fingers close on),
where it is off the tool axis: turned about the TCP, a circular wrap centred on the cup by its
`circle` site (1.9 cm off the axis) moved 3.2 cm off it and F3 landed on the rim (24.5 weights,
seed 303)."""
IDENTITY_QUAT = np.array([1.0, 0.0, 0.0, 0.0])
HAND_TURNS = {"tripod": 3, "circular": 3}
"""Closing postures of the Barrett-like hand that look the same turned about the approach axis:
with the spread at 60 deg its three fingers stand 120 deg apart (robot.py's ``SPREAD_TRIPOD``),
so a third of a turn is the same grasp."""
GRASP_RAISES_M = (0.0, 0.02)
"""Heights (m, along the object's z) the mapped grasp is tried at, the demonstrated first."""
OBJECT_TURNS = 8
"""Headings tried about a round object's axis (``yaw_symmetry = 0``): every 45 deg."""


def _turns(n: int) -> list[float]:
    """Angles of an n-fold symmetry, nearest the demonstrated first (0, +, -, ...)."""
    steps = [0, *(k * sign for k in range(1, n // 2 + 1) for sign in (1, -1))]
    seen, out = set(), []
    for k in steps:  # by k mod n: the half turn came twice, as +pi and -pi
        if k % n not in seen:
            seen.add(k % n)
            out.append(float(np.arctan2(np.sin(2 * np.pi * k / n), np.cos(2 * np.pi * k / n))))
    return out


def _object_turns(yaw_symmetry: int) -> list[float]:
    """The turns about an object's axis that leave it the same (``yaw_symmetry``; 0: round,
    :data:`OBJECT_TURNS` of them), the demonstrated heading first."""
    return _turns(OBJECT_TURNS if yaw_symmetry == 0 else max(1, yaw_symmetry))


def _by_closing(action: PickPlace, turns: list[float], closing_yaw: float | None) -> list[float]:
    """Hand turns about the approach axis, those whose closing direction (the hand's y, F1/F2
    towards F3) lies nearest ``closing_yaw`` (the object's frame) first; as given without one.

    The three turns of a circular wrap are the same grasp to the hand, not to a cup: its handle
    must sit in the wide gap between F1 and F2 (robot.py's ``OBJECT_GRASPS``, the object model
    the camera head recognises it by). The palm mapped from the person's (§4) put F1's tip on
    the handle's top (seed 303: 16.9 weights approaching, the cup then slipped out and fell);
    turned by a third, the handle stands in the gap. The mapped grasp's place and height are
    kept (our addition)."""
    if closing_yaw is None or len(turns) < 2:
        return turns
    want = np.array([np.cos(closing_yaw), np.sin(closing_yaw)])

    def misalignment(roll: float) -> float:
        y = (action.grasp_in_object @ Pose(np.zeros(3), _about_z(roll))).rotation[:2, 1]
        return -float(y @ want) / max(float(np.linalg.norm(y)), 1e-9)

    return sorted(turns, key=misalignment)


def grasp_variants(
    action: PickPlace,
    yaw_symmetry: int,
    closing_yaw: float | None = None,
    turn_centre: np.ndarray | None = None,
    raises: tuple[float, ...] = GRASP_RAISES_M,
) -> list[tuple[Pose, np.ndarray]]:
    """The mapped grasp and the grasps that are the same to the object and the hand: turned
    about a symmetric object's axis, and about the approach axis of a symmetric closing
    posture, the demonstrated one first, then all of them raised a little
    (:data:`GRASP_RAISES_M`). Our addition (the paper maps one grasp): the robot stands where it
    can, not where the person stood, a round cup is the same cup turned, and the robot's palm is
    thicker than the person's, so a hand held level at the person's height can hit the
    counter. Each comes with its approach direction in the object's frame. ``closing_yaw``: an
    object model's preferred closing direction (:func:`_by_closing`), for an object that is not
    round. ``turn_centre``: the point (TCP frame) the hand turns about (:data:`TURN_SITES`);
    the TCP without one."""
    c = np.zeros(3) if turn_centre is None else np.array([*np.asarray(turn_centre)[:2], 0.0])
    object_turns = _object_turns(yaw_symmetry)
    hand_turns = _by_closing(action, _turns(HAND_TURNS.get(action.posture, 1)), closing_yaw)
    out = []
    for dz in raises:
        for yaw in object_turns:
            for roll in hand_turns:
                turn_obj = Pose(np.array([0.0, 0.0, dz]), yaw_quat(yaw))
                turn_hand = (
                    Pose(c, IDENTITY_QUAT)
                    @ Pose(np.zeros(3), _about_z(roll))
                    @ Pose(-c, IDENTITY_QUAT)
                )
                rel = turn_obj @ action.grasp_in_object @ turn_hand
                out.append((rel, turn_obj.rotation @ action.approach_in_object))
    out += [v for v in (_levelled(rel, a) for rel, a in out) if v is not None]
    return out


LEVEL_MAX_DEG = 30.0
"""A grasp from above whose approach leans less than this from the vertical is also tried
levelled (:func:`_levelled`)."""
DOWN = np.array([0.0, 0.0, -1.0])


def _levelled(rel: Pose, approach: np.ndarray) -> tuple[Pose, np.ndarray] | None:
    """A grasp from above turned about its TCP so that it approaches straight down, or None
    where it does already (or comes from the side). Our addition, tried after the mapped
    grasps: the person's palm leant 13 deg towards the back of the tray over the box, and the
    wrist, 27 cm up the tool axis, then stood 6 cm further back, beyond the arm's reach from
    every base pose in front of the counter (unpack-groceries, development seed 555)."""
    a = np.asarray(approach, dtype=float) / np.linalg.norm(approach)
    cos = float(a @ DOWN)
    if cos > np.cos(np.radians(0.5)) or cos < np.cos(np.radians(LEVEL_MAX_DEG)):
        return None
    axis = np.cross(a, DOWN)
    angle = float(np.arccos(np.clip(cos, -1.0, 1.0)))
    turn = quat_to_mat(rotvec_to_quat(axis / np.linalg.norm(axis) * angle))  # a -> down
    return Pose(np.asarray(rel.pos, dtype=float), mat_to_quat(turn @ rel.rotation)), DOWN.copy()


RIM_SLIDE_FORCE_N = 3.0
"""Push (N) back along the slide that ends a rim pinch's slide in: above the approach's 1.5 N,
which a fingertip brushing the rim's edge on the way under passed for its 20 ms, and the
slide stopped a centimetre short with F3 beyond the rim (seed 6161, trial 2: the plate hung
from F1 and F2 and fell). Under the crockery's "broken" limits (the saucer's 9 N)."""
RIM_POSTURES = ("precision", "tripod")
"""Mapped postures that become the hand's rim pinch on an object pinched at its rim."""
RIM_ABOVE_M = 0.08
"""A rim pinch's hand comes down beside the edge from this high (m) over where it slides in."""
RIM_LIFT_M = 0.0005
"""How far (m) a rim pinch's fingertips are raised off where they came down before sliding in
under the rim: off the support, so the slide does not start with the counter's friction on
the wrist; and little, since under a rim the fingertips have 2-3 mm (the rim pose leaves them
0.3 mm over the support): raised 2 mm they caught the plate's sloping rim and pushed the plate
1.4 cm along the counter (seed 6161)."""


def rim_pinch_posture(action: PickPlace, rim: ObjectGrasp | None) -> str | None:
    """The hand's rim pinch posture (the object model's) for a mapped precision or tripod
    grasp of an object pinched at its rim; None for any other grasp or object (:func:`pick`)."""
    if rim is None or action.posture not in RIM_POSTURES:
        return None
    return rim.grasp


def rim_variants(action: PickPlace, posture: str, tip_radius: float, yaw_symmetry: int,
                 flange_in_tcp: Pose) -> list[tuple[Pose, np.ndarray]]:  # fmt: skip
    """A precision grasp of a flat round object (a plate, a saucer) as the robot's rim pinch
    (:func:`~lfd_bench.suites.household.robot.rim_grasp_pose`): where on the rim comes from the
    demonstration (the mapped grasp centre's bearing from the object's axis, §4: a precision
    grasp is placed relative to G), how the three fingers hold a rim from the hand's model: F1
    and F2 under it, F3 on top, the hand tilted. The person's thumb-on-top, index-under hook of a
    plate lying flat, mapped finger for finger, put the Barrett fingertips on the counter beside
    the rim, and the plate was never lifted (seed 4242). Each variant's approach (object frame)
    is the slide in, horizontal towards the axis; turned like :func:`grasp_variants` for a
    round object."""
    g = np.asarray(action.grasp_in_object.pos, dtype=float)
    bearing = float(np.arctan2(g[1], g[0]))
    tcp_in_flange = flange_in_tcp.inverse()
    out = []
    for turn in _object_turns(yaw_symmetry):
        inward = bearing + turn + np.pi  # from the hand towards the axis
        flange = rim_grasp_pose(posture, np.zeros(3), inward, tip_radius)
        out.append((flange @ tcp_in_flange, np.array([np.cos(inward), np.sin(inward), 0.0])))
    return out


POWER_POSTURES = ("circular", "prismatic")


def model_power_posture(action: PickPlace, model: ObjectGrasp | None) -> str | None:
    """The object model's power grasp where it differs from the mapped power grasp, else None.
    The person's spherical grasp of a box maps to the hand's circular wrap (§4: circular or
    prismatic by the grasp type), and the three fingers, 120 deg apart on a circle of 5.8 cm,
    cannot go round a box 14 cm wide: a fingertip came down on its top (unpack-groceries,
    development seeds 555 and 8383). The mapping decides a power grasp; which one the Barrett
    holds this object with is the object model's (robot.py's ``OBJECT_GRASPS``), as for a rim
    pinch (:func:`rim_pinch_posture`)."""
    if model is None or model.approach != "top" or action.posture not in POWER_POSTURES:
        return None
    if model.grasp not in POWER_POSTURES or model.grasp == action.posture:
        return None
    return model.grasp


def model_variants(flange_in_object: Pose, flange_in_tcp: Pose, yaw_symmetry: int
                   ) -> list[tuple[Pose, np.ndarray]]:  # fmt: skip
    """The object model's top grasp (its flange pose in the object's frame) as TCP poses, turned
    like :func:`grasp_variants` for a symmetric object and by half a turn about the tool axis
    (F3 on the other side of the same two faces), each approaching straight down."""
    tcp = flange_in_object @ flange_in_tcp.inverse()
    out = []
    for turn in _object_turns(yaw_symmetry):
        for roll in (0.0, np.pi):
            rel = Pose(np.zeros(3), yaw_quat(turn)) @ tcp @ Pose(np.zeros(3), _about_z(roll))
            out.append((rel, DOWN.copy()))
    return out


def _about_z(angle: float) -> np.ndarray:
    return yaw_quat(angle)


def pre_grasp_distance(rel: Pose, approach: np.ndarray) -> float:
    """How far back along the approach the pre-grasp stands from the grasp (m): PRE_GRASP_M,
    plus however far the grasp's TCP goes past the object's origin along the approach. A side
    wrap's TCP (the pinch point, 10 cm out from the palm) ends 7 cm past the glass's axis; 12 cm
    back from there the straight pre-shaped fingertips, 2 cm past the TCP, stood inside the
    glass's wall, and the move to the pre-grasp clipped its rim with F3 (127 N, seed 7 with 5 mm
    perception noise)."""
    a = np.asarray(approach, dtype=float)
    depth = float(np.asarray(rel.pos, dtype=float) @ (a / np.linalg.norm(a)))
    return PRE_GRASP_M + max(0.0, depth)


def backed_off(hand: Pose, back: float, up: float) -> Pose:
    """The hand moved back along its approach (its z axis) by ``back`` and raised until it is
    ``up`` above where it was (a hand that came from above is raised by the back-off itself)."""
    a = hand.rotation[:, 2]
    pos = np.asarray(hand.pos) - a * back
    rise = pos[2] - hand.pos[2]
    return Pose(pos + (0.0, 0.0, max(0.0, up - rise)), hand.quat)


def _grasps(tp: TrialPlanner, action: PickPlace, yaw_symmetry: int, closing_yaw: float | None,
            rim: ObjectGrasp | None, power: tuple[str, Pose] | None
            ) -> tuple[str, list[tuple[Pose, np.ndarray]]]:  # fmt: skip
    """The posture :func:`pick` closes to and the grasps it tries, best first: the rim pinch's
    (:func:`rim_variants`), the object model's power grasp (:func:`model_variants`) or the
    mapped grasp's (:func:`grasp_variants`)."""
    flange = site_in_tcp(tp.robot.name, "ft")
    pinch = rim_pinch_posture(action, rim)
    if pinch is not None:
        assert rim is not None  # a rim pinch needs the object's rim model
        return pinch, rim_variants(action, pinch, rim.size, yaw_symmetry, flange)
    if power is not None:
        return power[0], model_variants(power[1], flange, yaw_symmetry)
    site = TURN_SITES.get(action.posture)
    centre = site_in_tcp(tp.robot.name, site).pos if site is not None else None
    # An object put down onto another (a cup onto its saucer) is taken high first: the
    # circular wrap's fingertips reach to the cup's foot and struck the saucer's rim as the cup
    # was put in it (13-36 N, 9-24 saucer weights; seed 6161).
    onto_object = action.target not in tp.room.supports
    raises = GRASP_RAISES_M[::-1] if onto_object else GRASP_RAISES_M
    return action.posture, grasp_variants(action, yaw_symmetry, closing_yaw, centre, raises)


def pick(tp: TrialPlanner, action: PickPlace, obj: Pose, yaw_symmetry: int = 1,
         closing_yaw: float | None = None, rim: ObjectGrasp | None = None,
         power: tuple[str, Pose] | None = None) -> tuple[Pose, str]:  # fmt: skip
    """Drive to the object's support, pre-shape, approach (guarded), grasp, retract, carry.
    Returns the grasp used (the TCP in the object's frame: one of :func:`grasp_variants`, or of
    :func:`rim_variants`) and the posture the hand closed to.

    ``rim``: the object's model where the hand pinches it at its rim (a plate, a saucer). A
    precision grasp of it is then the hand's rim pinch: the hand comes down beside the edge and
    slides in, both guarded, and closes to the model's rim posture. The mapping (§4) decides
    how many virtual fingers oppose the thumb and where on the rim; how the Barrett's three
    fingers make a rim pinch is the hand's: the person's saucer tripod, mapped to two groups,
    closed F1 and F2 side by side (``precision``) and the saucer turned out between them on
    the lift (seed 6161, every trial); spread apart under the rim (``tripod``, F1 and F2 still
    one group against F3) it was carried to the table.

    ``power``: the object model's power posture and its flange pose in the object's frame,
    where the model holds the object with another power grasp than the mapped one
    (:func:`model_power_posture`)."""
    support = tp.room.support_under(obj.pos[:2])
    tp.joint_move("tuck", tp.tuck)
    failures = []
    posture, variants = _grasps(tp, action, yaw_symmetry, closing_yaw, rim, power)
    rim_pinch = rim_pinch_posture(action, rim) is not None
    for rel, approach in variants:
        grasp = obj @ rel
        a = obj.rotation @ approach
        if rim_pinch:
            beside = Pose(grasp.pos - a * RIM_SLIDE, grasp.quat)
            pre = Pose(beside.pos + (0.0, 0.0, RIM_ABOVE_M), grasp.quat)
            lift = Pose(grasp.pos + (0.0, 0.0, LIFT_UP_M), grasp.quat)
            poses: tuple[Pose, ...] = (pre, beside, grasp, lift)
        else:
            pre = Pose(grasp.pos - a * pre_grasp_distance(rel, approach), grasp.quat)
            lift = backed_off(grasp, LIFT_BACK_M, LIFT_UP_M)
            poses = (pre, grasp, lift)
        try:
            base, qs = tp.base_for(support, poses, tp.tuck, max_tries=BASE_TRIES)
            break
        except PlanningError as exc:
            failures.append(str(exc))
    else:
        raise PlanningError(f"pick {action.object}: {failures[0]}")
    tp.drive(f"drive to {support.name}", base)
    tp.hand(HandSegment("pre-shape", pre_posture(tp.robot, posture), rules.GRASP_S))
    tp.joint_move("to pre-grasp", qs[0])
    motion = tp.motion()
    tp._add(rules.settle(motion, tp.q_arm))
    if rim_pinch:
        # Down beside the edge, guarded: where the fingertips touch the support first (the
        # support is higher than believed) the guard stops them there; then off it by
        # RIM_LIFT_M (the executor starts each segment where the arm stopped, so the move is
        # relative), still, and slide in guarded. Sliding on with the touch's force still on the
        # wrist, the slide's guard stopped it at once (seed 4242, the saucer).
        tp._add(rules.approach(motion, tp.q_arm, pre, beside, name="down beside the rim"))
        off = Pose(beside.pos + (0.0, 0.0, RIM_LIFT_M), beside.quat)
        tp._add(motion.line("off the support", tp.q_arm, beside, off, LIFT_SPEED_M_S))
        tp._add(rules.settle(motion, tp.q_arm))
        inside = Pose(grasp.pos + (0.0, 0.0, RIM_LIFT_M), grasp.quat)
        tp._add(rules.approach(motion, tp.q_arm, off, inside, name="slide under the rim",
                               threshold=RIM_SLIDE_FORCE_N))
    else:
        straddle = pre_grasp_distance(rel, approach) - PRE_GRASP_M
        tp._add(rules.approach(motion, tp.q_arm, pre, grasp, straddle))
    # The approach may have stopped short: the executor shifts the next segment to start where
    # the arm really is.
    tp.hand(rules.grasp(posture))
    tp.carrying = action.object
    up = Pose(np.asarray(grasp.pos) + (0.0, 0.0, LIFT_CLEAR_M), grasp.quat)
    tp._add(motion.line("lift", tp.q_arm, grasp, up, LIFT_SPEED_M_S))
    tp._add(motion.line("lift back", tp.q_arm, up, lift))
    tp.carry("carry", lift)
    return rel, posture


def place(tp: TrialPlanner, action: PickPlace, grasp_in_object: Pose, yaw_symmetry: int = 1,
          follow_transfer: bool = True, guarded: bool = True, chunked: bool = True,
          posture: str | None = None) -> None:  # fmt: skip
    """Drive to the target support, follow the chunked transfer, lower (guarded), open,
    retract, tuck. A round object may be put down turned about its axis (the hand then comes
    from where the robot can stand)."""
    if action.target in tp.placed:  # an object put down before (a saucer): where it was put
        frame = tp.placed[action.target]
        support = tp.room.support_under(frame.pos[:2])
    elif action.target in tp.room.supports:
        support = tp.room.supports[action.target]
        frame = support.frame
    elif action.target in tp.estimates:  # an object the plan has not moved: where it was seen
        frame = _upright(tp.estimates[action.target])
        support = tp.room.support_under(frame.pos[:2])
    else:
        raise PlanningError(f"no support {action.target!r} in the room map")
    demo_goal = frame @ action.place_in_support
    # What is already put down, but what this object goes on, the arm keeps clear of.
    neighbours = tuple(n for n in tp.placed if n != action.target)
    turns = _turns(OBJECT_TURNS) if yaw_symmetry == 0 else [0.0]
    failures = []
    options = [(yaw, follow) for follow in dict.fromkeys((follow_transfer, False)) for yaw in turns]
    for yaw, follow in options:
        goal_obj = Pose(demo_goal.pos, (Pose(np.zeros(3), yaw_quat(yaw)) @ demo_goal).quat)
        hand = goal_obj @ grasp_in_object
        above = Pose(hand.pos + (0.0, 0.0, ABOVE_PLACE_M), hand.quat)
        release = backed_off(hand, RELEASE_BACK_M, RELEASE_UP_M)
        waypoints = transfer_waypoints(action, frame, above, chunked) if follow else []
        poses = [*(p for p, _ in waypoints), above, hand, release]
        try:
            base, qs = tp.base_for(support, poses, tp.q_arm, max_tries=BASE_TRIES,
                                   clear_of=neighbours)
            break
        except PlanningError as exc:
            failures.append(str(exc))
    else:
        raise PlanningError(f"place {action.object}: {failures[0]}")
    if follow_transfer and not follow:  # the demonstrated transfer is out of reach: straight in
        tp.info["transfers_dropped"] = tp.info.get("transfers_dropped", 0.0) + 1.0
    tp.drive(f"drive to {support.name}", base)
    # In to the transfer's start keeping the load's tilt; where the arm then cannot follow the
    # transfer's lines from the posture that move ended in, again ending at the planned one.
    mark = tp.mark()
    try:
        motion = _transfer_and_put_down(tp, qs[0], poses[0], waypoints, above, hand, guarded,
                                        exact=False)  # fmt: skip
    except PlanningError:
        tp.rollback(mark)
        motion = _transfer_and_put_down(tp, qs[0], poses[0], waypoints, above, hand, guarded,
                                        exact=True)  # fmt: skip
    held = posture or action.posture
    tp.hand(rules.release(posture=pre_posture(tp.robot, held)))
    tp.carrying = None
    tp._add(motion.line("retract", tp.q_arm, hand, release))
    tp.placed[action.object] = goal_obj
    tp.put(action.object, goal_obj)
    tp.joint_move("tuck", tp.tuck)


def _transfer_and_put_down(tp: TrialPlanner, q_start: np.ndarray, start: Pose,
                           waypoints: list[tuple[Pose, float]], above: Pose, hand: Pose,
                           guarded: bool, exact: bool) -> rules.ArmMotion:  # fmt: skip
    """The load in to the transfer's start (:meth:`TrialPlanner.loaded_move`), along the
    transfer's chunks to ``above`` and down to ``hand`` (guarded, or straight for the replay);
    the motion planner used, for the retract."""
    tp.loaded_move("to transfer", q_start, exact=exact)
    motion = tp.motion()
    for i, (point, speed) in enumerate(waypoints[1:] + [(above, rules.MOVE_SPEED_M_S)]):
        if np.linalg.norm(point.pos - start.pos) < 1e-3:
            continue
        tp._add(motion.line(f"transfer {i + 1}", tp.q_arm, start, point, speed))
        start = point
    if guarded:
        tp._add(rules.settle(motion, tp.q_arm))
        tp._add(rules.place(motion, tp.q_arm, above, hand))
    else:
        tp._add(motion.line("put down", tp.q_arm, above, hand))
    return motion


def transfer_waypoints(action: PickPlace, frame: Pose, above: Pose, chunked: bool = True
                       ) -> list[tuple[Pose, float]]:  # fmt: skip
    """The demonstrated transfer's end, chunked by direction and speed (§4), as hand poses
    ending at ``above`` (the put-down's start), each with its chunk's speed; unchunked
    (``chunked=False``, the replay baseline): every resampled point, at the path's speed."""
    tr = np.asarray(action.transfer, dtype=float)
    if len(tr) < 3:
        return [(above, rules.MOVE_SPEED_M_S)]
    points = tr[:, 1:] @ frame.rotation.T  # support axes -> world, from the put-down's start
    near = np.linalg.norm(points, axis=1) <= TRANSFER_REACH_M
    first = int(np.argmax(near)) if near.any() else len(points) - 1
    t, p = tr[first:, 0], points[first:]
    if len(t) < 3:
        return [(above, rules.MOVE_SPEED_M_S)]
    if not chunked:
        t, resampled = rules.resample_path(t, p, REPLAY_STEP_M)
        speeds = np.linalg.norm(np.diff(resampled, axis=0), axis=1) / np.maximum(np.diff(t), 1e-6)
        out = [(Pose(above.pos + resampled[0], above.quat), rules.MOVE_SPEED_M_S)]
        out += [(Pose(above.pos + r, above.quat), float(np.clip(v, 0.03, TRANSFER_SPEED_M_S)))
                for r, v in zip(resampled[1:], speeds, strict=True)]  # fmt: skip
        out[-1] = (above, out[-1][1])
        return out
    resampled, chunks = rules.chunk_transfer(t, p)
    out = [(Pose(above.pos + resampled[0], above.quat), rules.MOVE_SPEED_M_S)]
    for c in chunks:
        out.append((Pose(above.pos + resampled[c.end], above.quat),
                    float(min(max(c.speed_m_s, 0.03), TRANSFER_SPEED_M_S))))  # fmt: skip
    out[-1] = (above, out[-1][1])
    return out


def _upright(pose: Pose) -> Pose:
    return Pose(np.asarray(pose.pos, dtype=float), yaw_quat(quat_yaw(pose.quat)))
