"""Household execution: laser localisation, differential-drive base paths, base poses the arm
reaches from, the §4 force rules as plan segments, and one end-to-end trial of the macro-ops
learner through the harness."""

from __future__ import annotations

import numpy as np
import pytest

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose, mat_to_quat
from lfd_bench.planning.plan import GuardedSegment, HandSegment
from lfd_bench.suites.household.learner import force_rules as rules
from lfd_bench.suites.household.learner.localization import (
    MapRect,
    Scan,
    localize,
    map_segments,
    odometry_command,
    odometry_prior,
    simulated_scan,
)
from lfd_bench.suites.household.learner.mobile import (
    DriveLimits,
    FreeSpace,
    base_candidates,
    choose_base_pose,
    plan_drive,
    sideways_speed,
)

# A 5 x 4 m room with a counter along the north wall, a table and a chair: the shapes of the
# household room, as the planners' data.
ROOM = (
    MapRect(0.0, 2.05, 2.6, 0.05), MapRect(0.0, -2.05, 2.6, 0.05),
    MapRect(2.55, 0.0, 0.05, 2.0), MapRect(-2.55, 0.0, 0.05, 2.0),
    MapRect(0.8, 1.7, 1.0, 0.3), MapRect(-0.7, -0.9, 0.6, 0.4), MapRect(0.2, -0.9, 0.225, 0.225),
)  # fmt: skip
COUNTER, TABLE = ROOM[4], ROOM[5]
BEAMS = np.radians(np.linspace(-90.0, 90.0, 61))  # the robot's 61-beam, 180 deg laser
LIMITS = DriveLimits(max_speed=0.5, max_yaw_rate=1.0, max_accel=0.5, max_yaw_accel=0.5)


# ------------------------------------------------------------------------------------------------
# Localisation.
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(4))
def test_scan_matching_recovers_the_base_pose_from_a_perturbed_start(seed):
    rng = np.random.default_rng(seed)
    segments = map_segments(ROOM)
    true = np.array([rng.uniform(-1.5, 1.5), rng.uniform(0.2, 0.9), rng.uniform(-np.pi, np.pi)])
    scan = simulated_scan(segments, true, BEAMS, rng)  # 1 cm range noise
    prior = odometry_prior(true, rng)
    found = localize(scan, segments, prior)
    assert np.hypot(*(prior[:2] - true[:2])) > 0.005 or abs(prior[2] - true[2]) > 0.002
    assert np.hypot(*(found.pose[:2] - true[:2])) < 0.02
    dyaw = np.arctan2(np.sin(found.pose[2] - true[2]), np.cos(found.pose[2] - true[2]))
    assert abs(np.degrees(dyaw)) < 1.0


def test_a_corrupt_or_short_scan_is_one_line_error():
    segments = map_segments(ROOM)
    scan = simulated_scan(segments, (0.0, 0.0, 0.0), BEAMS, None)
    short = Scan(scan.origins[:10], scan.angles[:10], scan.ranges[:10])
    with pytest.raises(PlanningError, match="laser scan too short: 10 valid returns of 10"):
        localize(short, segments, (0.0, 0.0, 0.0))
    bad = Scan(scan.origins, scan.angles, np.where(np.arange(61) == 3, -np.inf, scan.ranges))
    with pytest.raises(PlanningError, match="corrupt"):
        localize(bad, segments, (0.0, 0.0, 0.0))
    wrong = Scan(scan.origins, scan.angles[:-1], scan.ranges)
    with pytest.raises(PlanningError, match="malformed"):
        localize(wrong, segments, (0.0, 0.0, 0.0))
    far = simulated_scan(segments, (1.0, 0.5, 1.0), BEAMS, None)
    with pytest.raises(PlanningError, match="does not match the room map"):
        localize(far, segments, (-1.0, -1.5, -2.0))  # nowhere near: no fit


def test_the_command_carries_the_localisation_error_into_the_world():
    """Planning in the estimated frame: a base believed 3 cm off ends 3 cm off its target."""
    true = np.array([0.5, 0.2, 0.3])
    believed = true + (0.03, 0.0, 0.0)
    target = np.array([1.0, 1.0, 1.2])
    q_now = true  # the simulated base joints are the world pose
    reached = odometry_command(q_now, believed, target)
    assert np.allclose(odometry_command(q_now, true, target), target)
    assert np.isclose(np.linalg.norm(reached[:2] - target[:2]), 0.03, atol=1e-9)


# ------------------------------------------------------------------------------------------------
# Base paths.
# ------------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def drive():
    space = FreeSpace(ROOM, radius=0.35)
    return space, plan_drive((1.5, 0.5, 0.0), (-1.8, -0.5, np.pi / 2), space, LIMITS)


def test_base_path_never_moves_sideways_and_keeps_its_limits(drive):
    space, d = drive
    assert len(d.waypoints) > 2, "the table is in the way: the drive goes round it"
    assert np.abs(sideways_speed(d.t, d.poses)).max() < 1e-6
    v = np.linalg.norm(np.diff(d.poses[:, :2], axis=0), axis=1) / np.diff(d.t)
    w = np.abs(np.diff(d.poses[:, 2])) / np.diff(d.t)
    assert v.max() <= LIMITS.max_speed + 1e-6 and w.max() <= LIMITS.max_yaw_rate + 1e-6
    acc = np.abs(np.diff(v)) / np.diff(d.t)[1:]
    assert acc.max() <= LIMITS.max_accel * 1.05
    assert (space.clearance_at(d.poses[:, :2]) >= space.clearance - 1e-6).all()
    assert np.allclose(d.poses[-1], (-1.8, -0.5, np.pi / 2))
    assert d.distance_m > np.hypot(3.3, 1.0)  # round, not through


def test_a_drive_into_an_obstacle_is_refused():
    space = FreeSpace(ROOM, radius=0.35)
    with pytest.raises(PlanningError, match="from an obstacle"):
        plan_drive((0.0, 0.0, 0.0), (-0.7, -0.9, 0.0), space, LIMITS)


# ------------------------------------------------------------------------------------------------
# Base poses the arm reaches from (ALBERT's arm, its own IK).
# ------------------------------------------------------------------------------------------------


def test_base_pose_at_the_counter_makes_the_grasp_reachable():
    from lfd_bench.suites.household.learner.learner import _arm_planner
    from lfd_bench.suites.household.robot import HOME_ARM as HOME

    planner = _arm_planner("albert")
    down = mat_to_quat(np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]))  # fingers pointing down
    grasp = Pose(np.array([0.4, 1.6, 0.97]), down)
    pre = Pose(grasp.pos + (0, 0, 0.08), down)
    space = FreeSpace(ROOM, radius=0.35)
    base_adr = [planner.model.jnt_qposadr[planner.model.joint(f"albert/{j}/").id]
                for j in ("base_x", "base_y", "base_yaw")]  # fmt: skip

    def reach(base):
        ref = planner.model.qpos0.copy()
        ref[base_adr] = base
        planner.set_reference(ref)
        try:
            return [planner.solve(p, np.array(HOME)) for p in (pre, grasp)]
        except PlanningError:
            return None

    base, qs = choose_base_pose(COUNTER, np.array([grasp.pos[:2]]), space, np.array([0.6, 0]),
                                reach)  # fmt: skip
    assert space.free(base[:2])[0]
    assert base[1] < COUNTER.cy - COUNTER.hy, "stands in front of the counter, in the room"
    ref = planner.model.qpos0.copy()
    ref[base_adr] = base
    planner.set_reference(ref)
    assert np.linalg.norm(planner.forward(qs[1]).pos - grasp.pos) < 1e-3
    # An object beyond any arm's reach from the room side has no base pose.
    with pytest.raises(PlanningError, match="from none of"):
        choose_base_pose(COUNTER, np.array([[0.4, 2.6]]), space, np.array([0.6, 0]),
                         lambda b: None, max_tries=5)  # fmt: skip


def test_base_poses_out_of_reach_do_not_use_up_the_tries():
    """Ranked by a sweet spot in the plane, the first candidates can all fail the cheap reach
    test (for a tall box at the back of the counter they stood too far back): it passes over
    them, and the tries go to those it lets through (here only the row furthest back
    reaches, ranked last)."""
    space = FreeSpace(ROOM, radius=0.35)
    targets = np.array([[0.4, 1.6]])
    tried = []

    def reach(base):
        tried.append(base)
        return "joints" if base[1] < 0.75 else None

    with pytest.raises(PlanningError, match="from none of"):
        choose_base_pose(COUNTER, targets, space, np.array([0.6, 0]), reach, max_tries=5)
    tried.clear()
    base, found = choose_base_pose(COUNTER, targets, space, np.array([0.6, 0]), reach,
                                   max_tries=5, within=lambda b: b[1] < 0.75)  # fmt: skip
    assert found == "joints" and base[1] < 0.75 and len(tried) == 1
    with pytest.raises(PlanningError, match="out of the arm's reach"):
        choose_base_pose(COUNTER, targets, space, np.array([0.6, 0]), reach,
                         within=lambda b: False)  # fmt: skip


def test_the_shelf_is_reached_from_its_open_side_only():
    """A shelf inside a cupboard is reached through its open front (west), not over the side
    panel nearest the item."""
    from lfd_bench.suites.household.learner.room_map import room_map

    shelf = room_map().supports["shelf"]
    mid, normal = shelf.side()
    assert np.allclose(normal, (-1.0, 0.0))
    assert np.isclose(mid[0], shelf.rect.cx - shelf.rect.hx) and np.isclose(mid[1], shelf.rect.cy)
    assert room_map().supports["counter"].side() is None
    space = FreeSpace(room_map().obstacles, radius=0.35, inside=room_map().floor)
    near_panel = np.array([[2.2, -0.5]])  # nearer the north panel than the open front
    for pose in base_candidates(shelf.rect, near_panel, space, np.array([0.6, 0]),
                                side=shelf.side()):  # fmt: skip
        assert pose[0] < shelf.rect.cx - shelf.rect.hx, pose


# ------------------------------------------------------------------------------------------------
# Force rules.
# ------------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def motion():
    from lfd_bench.suites.household.learner.learner import _arm_planner
    from lfd_bench.suites.household.robot import HOME_ARM as HOME

    planner = _arm_planner("albert")
    planner.set_reference(planner.model.qpos0.copy())
    return rules.ArmMotion(planner, np.zeros(3), 0.8), np.array(HOME)


def test_approach_and_place_are_guarded_on_the_wrist_sensor(motion):
    m, q = motion
    down = mat_to_quat(np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]))
    grasp = Pose(np.array([0.6, 0.0, 0.95]), down)
    pre = Pose(grasp.pos + (0.0, 0.0, 0.08), down)
    q_pre = m.planner.solve(pre, q)
    seg = rules.approach(m, q_pre, pre, grasp)
    assert isinstance(seg, GuardedSegment) and seg.sensor == "wrist_force"
    assert np.allclose(seg.direction, (0.0, 0.0, 1.0)), "pushed back up against a downward move"
    assert seg.threshold == rules.APPROACH_FORCE_N
    end = m.planner.forward(seg.q[-1, 3:]).pos
    assert np.isclose(end[2], grasp.pos[2] - rules.APPROACH_OVERSHOOT_M, atol=1e-3)
    tcp = np.array([m.planner.forward(r[3:]).pos for r in seg.q])
    speed = np.linalg.norm(np.diff(tcp, axis=0), axis=1) / np.diff(seg.t)
    assert speed.max() <= rules.APPROACH_SPEED_M_S * 1.1
    assert np.allclose(seg.q[:, :3], 0.0), "the base stays parked"
    placed = rules.place(m, q_pre, pre, grasp)
    assert isinstance(placed, GuardedSegment) and placed.direction == (0.0, 0.0, 1.0)
    assert placed.threshold == rules.PLACE_FORCE_N
    g = rules.grasp("tripod")
    assert isinstance(g, HandSegment) and g.posture == "tripod"


def test_a_cartesian_move_starts_and_ends_at_rest_on_its_ramp(motion):
    """Timed at its 5 mm points, a line ran its first interval at that interval's mean speed
    from the first step (the velocity feed-forward with it): a kick on the wrist that stopped
    a put-down's guard at once with a heavy jar in hand. Sampled along the trapezoid, the TCP
    speed in the first and last samples is what the ramp gives there."""
    m, q = motion
    down = mat_to_quat(np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]))
    start = Pose(np.array([0.6, 0.0, 1.05]), down)
    goal = Pose(np.array([0.6, 0.0, 0.95]), down)
    seg = m.line("down", m.planner.solve(start, q), start, goal, speed=0.05)
    tcp = np.array([m.planner.forward(r[3:]).pos for r in seg.q])
    speed = np.linalg.norm(np.diff(tcp, axis=0), axis=1) / np.diff(seg.t)
    ramp = rules.CART_ACCEL_M_S2 * rules.TIME_STEP_S
    assert speed[0] <= ramp and speed[-1] <= ramp, (speed[0], speed[-1], ramp)
    assert speed.max() <= 0.05 * 1.02
    assert np.linalg.norm(tcp[-1] - goal.pos) < 1e-3 and np.all(np.diff(seg.t) > 0)


def test_transfer_is_chunked_by_direction_and_speed():
    t = np.linspace(0.0, 3.0, 301)
    up = np.stack([np.zeros(100), np.zeros(100), 0.2 * t[:100]], axis=1)
    across = np.stack([0.5 * (t[100:250] - 1) / 1.5, np.zeros(150), np.full(150, 0.2)], axis=1)
    down = np.stack([np.full(51, 0.5), np.zeros(51), 0.2 - 0.3 * (t[250:] - 2.5)], axis=1)
    path = np.concatenate([up, across, down]) + np.random.default_rng(0).normal(0, 5e-4, (301, 3))
    points, chunks = rules.chunk_transfer(t, path)
    assert 3 <= len(chunks) <= 5, "an up, an across and a down, a corner piece or two at most"
    ends = points[[c.end for c in chunks]]
    assert np.allclose(ends[-1], path[-1], atol=0.02)
    longest = max(chunks, key=lambda c: c.end - c.start)
    assert np.isclose(longest.speed_m_s, 1 / 3, rtol=0.2), "the across move at its speed"
    straight = rules.chunk_transfer(t[:100], up)[1]
    assert len(straight) == 1


# ------------------------------------------------------------------------------------------------
# The chain in the household room: plan, execute, judge (synthetic mapped grasps, so the execution
# is tested apart from the analysis).
# ------------------------------------------------------------------------------------------------


def _glass_action():
    """The glass's grasp as the robot's hand is meant to hold it (robot.py's ``OBJECT_GRASPS``:
    a prismatic grasp from above), standing in for the mapped one, put down at its place in
    the setting."""
    import mujoco

    from lfd_bench.suites.household import robot, room
    from lfd_bench.suites.household.learner.learner import PickPlace, _arm_planner

    planner = _arm_planner("albert")
    data = mujoco.MjData(planner.model)
    mujoco.mj_kinematics(planner.model, data)

    def site(name):
        i = planner.model.site(name).id
        return Pose.from_matrix(data.site_xmat[i].reshape(3, 3), data.site_xpos[i])

    flange_to_tcp = site("albert/attachment_site").inverse() @ site("albert/hand/pinch")
    spec = robot.OBJECT_GRASPS["hh_glass"]
    flange = robot.top_grasp_pose("prismatic", np.zeros(3), spec.size, spec.closing_yaw)
    tcp = flange @ flange_to_tcp
    table = room.table_pose(None)
    target = room.place_setting(table)["glass"]
    local = table.inverse().transform_point(np.array([*target, 0.0]))
    return PickPlace(
        "glass", "medium_wrap", "prismatic", tcp, np.array([0.0, 0.0, -1.0]), "table",
        Pose(np.array([local[0], local[1], 0.0]), np.array([1.0, 0.0, 0.0, 0.0])),
    )  # fmt: skip


@pytest.fixture(scope="module")
def glass_trial():
    """One lay-table trial start, the glass carried by a mapped prismatic grasp to its place."""
    from lfd_bench.harness.trial import perceived_qpos, prepare
    from lfd_bench.learners.base import PlanningContext
    from lfd_bench.perception.localize import get_perception
    from lfd_bench.sim.executor import Executor
    from lfd_bench.sim.scene import Scene
    from lfd_bench.suites.household.learner.learner import MacroOpsSkill
    from lfd_bench.tasks import get_task

    task = get_task("household/lay-table-v1")
    scene = Scene(task)
    prepare(scene, 7)
    est = get_perception("oracle", 0.003, 0.01).localize(scene, np.random.default_rng(7))
    ctx = PlanningContext(task, scene.arm_q(), scene.model.opt.timestep, model=scene.model,
                          qpos=perceived_qpos(scene, est))  # fmt: skip
    plan = MacroOpsSkill({}, [_glass_action()]).plan(est, ctx, np.random.default_rng(7))
    trace = Executor(scene).run(plan)
    return scene, plan, trace


def test_the_plan_drives_drivably_and_guards_the_put_down(glass_trial):
    from lfd_bench.planning.plan import ArmSegment

    scene, plan, trace = glass_trial
    names = [s.name for s in plan.segments]
    assert names.index("drive to counter") < names.index("approach") < names.index("place")
    assert isinstance(plan.segments[names.index("place")], GuardedSegment)
    assert any(n == "place" for n, _ in trace.guard_stops), "the table stopped the put-down"
    for seg in plan.segments:
        if isinstance(seg, ArmSegment) and seg.name.startswith("drive"):
            assert np.abs(sideways_speed(seg.t, seg.q[:, :3])).max() < 1e-6
    assert plan.info["localisation_error_mm"] < 20.0
    assert plan.info["drive_m"] > 1.0


def test_the_glass_is_carried_to_its_place_upright(glass_trial):
    from lfd_bench.suites.household import room
    from lfd_bench.suites.household.predicates import tilt_deg

    scene, _, _ = glass_trial
    target = room.place_setting(scene.fixture_pose("table"))["glass"]
    assert "glass" in {o for g in scene.grasps for o in g.objects}, "grasped, not pushed"
    assert np.linalg.norm(scene.object_pose("glass").pos[:2] - target) < 0.03
    assert scene.object_pose("glass").pos[2] > room.TABLE_TOP - 0.01
    assert tilt_deg(scene, "glass") < 10.0


def test_skills_round_trip_through_json_and_replay_has_no_guards():
    import json

    from lfd_bench.learners.base import get_learner
    from lfd_bench.planning.plan import HandSegment
    from lfd_bench.suites.household.learner.learner import MacroOpsSkill
    from lfd_bench.suites.household.learner.replay import HandReplaySkill, ReplayAction
    from lfd_bench.tasks import get_task

    task = get_task("household/lay-table-v1")
    skill = MacroOpsSkill({"kind": "task"}, [_glass_action()])
    data = json.loads(json.dumps(skill.to_dict()))
    again = get_learner("macro-ops").skill_from_dict(data, task)
    assert again.to_dict() == skill.to_dict()
    replay = HandReplaySkill([ReplayAction("glass", "counter", Pose.identity(), _glass_action())])
    back = get_learner("hand-replay").skill_from_dict(json.loads(json.dumps(replay.to_dict())),
                                                      task)  # fmt: skip
    assert back.to_dict() == replay.to_dict()
    assert isinstance(HandSegment("x", "closed", 1.0), HandSegment)


def test_hand_replay_plans_without_guards_and_with_one_fist():
    """The baseline: the palm where the person's was relative to the counter and the table,
    ``closed`` for every grasp, and no guarded move anywhere."""
    from lfd_bench.harness.trial import perceived_qpos, prepare
    from lfd_bench.learners.base import PlanningContext
    from lfd_bench.planning.plan import HandSegment
    from lfd_bench.sim.scene import Scene
    from lfd_bench.suites.household.learner.learner import IDENTITY_POSE, room_map
    from lfd_bench.suites.household.learner.replay import HandReplaySkill, ReplayAction
    from lfd_bench.tasks import get_task

    scene = Scene(get_task("household/lay-table-v1"))
    prepare(scene, 8)
    glass = scene.object_pose("glass")  # where the person's palm was: a fixed pose on the counter
    counter = room_map().supports["counter"].frame
    action = _glass_action()
    palm = counter.inverse() @ glass @ action.grasp_in_object
    hand_place = type(action)(
        "glass", "replay", "closed", IDENTITY_POSE, np.array([0, 0, 1.0]), "table",
        action.place_in_support @ action.grasp_in_object,
    )  # fmt: skip
    skill = HandReplaySkill([ReplayAction("glass", "counter", palm, hand_place)])
    est = {n: scene.object_pose(n) for n in scene.rigid_names}
    ctx = PlanningContext(scene.task, scene.arm_q(), scene.model.opt.timestep, model=scene.model,
                          qpos=perceived_qpos(scene, est))  # fmt: skip
    plan = skill.plan(est, ctx, np.random.default_rng(8))
    assert not any(isinstance(s, GuardedSegment) for s in plan.segments)
    hands = [s.posture for s in plan.segments if isinstance(s, HandSegment)]
    assert [p for p in hands if p != "open"] == ["closed"]


def test_the_rooms_laser_map_is_what_the_robots_laser_sees():
    """The robot's 61 rangefinders in the composed room, read at the true base pose without
    noise, land on the map's outlines (the walls, counter and cupboard, the table's legs and
    chair bases where the table stands): a map that drifts from the scene file shows here."""
    from lfd_bench.harness.trial import prepare
    from lfd_bench.sim.scene import Scene
    from lfd_bench.suites.household.learner.learner import _planar, room_map
    from lfd_bench.suites.household.learner.localization import (
        _distances,
        _moved_segments,
        _origins,
        scan_from_scene,
    )
    from lfd_bench.tasks import get_task

    scene = Scene(get_task("household/lay-table-v1"))
    prepare(scene, 3)
    base = scene.arm_q()[:3]
    room = room_map(_planar(scene.fixture_pose("table")))
    segments = np.concatenate(
        [map_segments(room.laser), _moved_segments(map_segments(room.table_laser), room.table)]
    )
    scan = scan_from_scene(scene.model, scene.data.qpos, "albert/", "albert", None, 8.0)
    keep = np.isfinite(scan.ranges)
    assert keep.sum() >= 50
    d = _distances(scan.points(base)[keep], segments, _origins(scan, base)[keep])
    assert np.median(d) < 0.002 and np.quantile(d, 0.9) < 0.01


def test_a_prismatic_grasp_is_centred_on_the_objects_axis_across_its_approach() -> None:
    """The person's palm sits off the glass's axis; the Barrett's straight fingers clear an
    8 cm glass only when centred on it: the sideways offset goes, depth and height stay."""
    from lfd_bench.suites.household.learner.learner import centred_on_axis

    q = np.array([0.7, 0.0, 0.0, 0.7]) / np.linalg.norm([0.7, 0.0, 0.0, 0.7])
    side = centred_on_axis(Pose(np.array([-0.023, 0.071, 0.061]), q), np.array([0.0, 1.0, 0.0]))
    assert np.allclose(side.pos, [0.0, 0.071, 0.061]) and np.allclose(side.quat, q)
    slanted = centred_on_axis(Pose(np.array([0.02, 0.05, 0.06]), q), np.array([1.0, 1.0, 0.1]))
    assert np.allclose(slanted.pos, [0.035, 0.035, 0.06])
    above = centred_on_axis(Pose(np.array([0.01, -0.02, 0.12]), q), np.array([0.1, 0.0, -1.0]))
    assert np.allclose(above.pos, [0.0, 0.0, 0.12])


def test_an_object_the_demonstration_left_where_it_stood_is_left_out() -> None:
    """A supervisor may name an object the camera saw stay put (a grasp that never carried it):
    it is reported, not planned (seed 7: a plate 'put back' on the counter, hit with 60 N)."""
    from types import SimpleNamespace as NS

    from lfd_bench.suites.household.learner.learner import actions_from
    from lfd_bench.tasks import get_task

    still = np.array([0.15, 1.70, 0.90, 1.0, 0.0, 0.0, 0.0])
    act = NS(obj="plate", mapped=NS(hand_pose_object=np.array([0, 0, 0, 1.0, 0, 0, 0])),
             pose_before=still, pose_after=still + [0.002, 0.002, 0, 0, 0, 0, 0],
             interval=NS(t_grasp=2.7), support_before="counter",
             support_after="counter")  # fmt: skip
    skipped: list[str] = []
    out = actions_from(NS(pre=None, actions=[act]), get_task("household/lay-table-v1"), skipped)
    assert out == [] and skipped == ["plate: not moved by the demonstration (0.3 cm)"]


def test_the_glass_is_grasped_and_put_down_unbroken(glass_trial):
    """The prismatic wrap (F1 and F2 at half torque against F3, closed at a limited speed) and
    the filtered guards keep every contact force on the glass from anything but the fingers
    under lay-table's "unbroken" limit of 6 weights (4.6 here; 8.6 with the fingers closing at
    full speed)."""
    from lfd_bench.suites.household.predicates import impact_g

    scene, _, _ = glass_trial
    assert impact_g(scene, "glass") < 6.0


def test_a_posture_sets_its_own_finger_torques_and_others_restore_the_hands():
    from lfd_bench.sim.scene import scene_for
    from lfd_bench.suites.household.robot import (
        FINGER_TORQUE,
        OPPOSED_FINGER_TORQUE,
        PAIRED_FINGER_TORQUE,
        RIM_FINGER_TORQUE,
    )

    scene = scene_for("household/lay-table-v1")
    acts = scene.hand_acts[0]
    scene.set_hand(0, "prismatic")
    limits = scene.model.actuator_forcerange[acts, 1]
    assert np.allclose(limits[1:], (PAIRED_FINGER_TORQUE, PAIRED_FINGER_TORQUE, FINGER_TORQUE))
    scene.set_hand(0, "circular")
    limits = scene.model.actuator_forcerange[acts, 1]
    assert np.allclose(limits[1:], (FINGER_TORQUE, FINGER_TORQUE, OPPOSED_FINGER_TORQUE))
    scene.set_hand(0, "tripod")
    limits = scene.model.actuator_forcerange[acts, 1]
    assert np.allclose(limits[1:], (RIM_FINGER_TORQUE, RIM_FINGER_TORQUE, FINGER_TORQUE))
    scene.set_hand(0, "closed")
    assert np.allclose(scene.model.actuator_forcerange[acts, 1][1:], FINGER_TORQUE)
    scene.set_hand(0, "open")


def test_guards_read_a_filtered_force_and_yield_across_the_approach(motion):
    m, q = motion
    m.planner.set_reference(m.planner.model.qpos0.copy())  # a trial may have moved the base
    down = mat_to_quat(np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]))
    grasp = Pose(np.array([0.6, 0.0, 0.95]), down)
    pre = Pose(grasp.pos + (0.0, 0.0, 0.08), down)
    seg = rules.approach(m, m.planner.solve(pre, q), pre, grasp)
    assert seg.filter_s == rules.GUARD_FILTER_S > 0
    assert seg.yield_m_s_per_n == rules.APPROACH_YIELD_M_S_PER_N > 0
    assert rules.grasp("prismatic").speed_rad_s == rules.CLOSE_SPEED_RAD_S > 0
    assert rules.release().speed_rad_s == 0.0


def test_a_mapped_grasp_far_from_its_object_is_left_out() -> None:
    """A mapped grasp with the TCP metres from the object was not a grasp of it (unpack seed
    8128: a jar's, 1.9 m off, put its put-down outside the room): reported, not planned."""
    from types import SimpleNamespace as NS

    from lfd_bench.suites.household.learner.learner import actions_from
    from lfd_bench.tasks import get_task

    before = np.array([0.15, 1.70, 0.90, 1.0, 0.0, 0.0, 0.0])
    far = np.array([-0.46, 1.83, -0.16, 1.0, 0, 0, 0])
    act = NS(obj="jar", mapped=NS(hand_pose_object=far, power=False),
             pose_before=before, pose_after=before + [0.5, 0.0, 0, 0, 0, 0, 0],
             interval=NS(t_grasp=2.7), support_before="counter",
             support_after="shelf")  # fmt: skip
    skipped: list[str] = []
    out = actions_from(NS(pre=None, actions=[act]), get_task("household/unpack-groceries-v1"),
                       skipped)  # fmt: skip
    assert out == [] and len(skipped) == 1 and "1.89 m from it" in skipped[0]


def test_the_base_never_stands_outside_the_rooms_walls() -> None:
    from lfd_bench.suites.household.learner.mobile import FreeSpace
    from lfd_bench.suites.household.learner.room_map import room_map

    room = room_map()
    inside = FreeSpace(room.obstacles, 0.3, inside=room.floor)
    beyond = np.array([[3.35, 0.23], [0.0, -2.6]])  # east of the cupboard's wall, south of all
    assert not inside.free(beyond).any()
    assert FreeSpace(room.obstacles, 0.3).free(beyond).all(), "thin walls alone let it out"
    assert inside.free(np.array([[0.0, 0.0]])).all()


def _trial_planner(seed: int):  # noqa: ANN202 - a TrialPlanner
    """A lay-table trial's planner at its start (trial ``seed``, oracle perception)."""
    from lfd_bench.harness.trial import perceived_qpos, prepare
    from lfd_bench.learners.base import PlanningContext
    from lfd_bench.perception.localize import get_perception
    from lfd_bench.sim.scene import scene_for
    from lfd_bench.suites.household.learner.learner import TrialPlanner
    from lfd_bench.tasks import get_task

    task = get_task("household/lay-table-v1")
    scene = scene_for(task.id)
    prepare(scene, seed)
    est = get_perception("oracle", 0.0, 0.0).localize(scene, np.random.default_rng(seed))
    ctx = PlanningContext(task, scene.arm_q(), scene.model.opt.timestep, model=scene.model,
                          qpos=perceived_qpos(scene, est))  # fmt: skip
    return TrialPlanner(ctx, np.random.default_rng(seed), est)


def test_a_processes_first_reach_plans_as_every_later_one():
    """The IK seeds are computed once per process and set the arm planner's reference on the
    way: computed inside the first reach test, after its base was set, they made that first
    test solve for a base elsewhere (a worker's first trial planned differently)."""
    from collections import Counter

    from lfd_bench.suites.household.learner.arm_model import ik_seeds

    tp = _trial_planner(11)
    down = mat_to_quat(np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]]))
    poses = [Pose(np.array([0.36, 1.5, 1.08]), down), Pose(np.array([0.36, 1.5, 1.0]), down)]
    base, _ = tp.base_for(tp.room.supports["counter"], poses, tp.tuck)
    tp._why = Counter()
    ik_seeds.cache_clear()
    first = tp.reach(base, poses, tp.tuck)
    later = tp.reach(base, poses, tp.tuck)
    assert first is not None and later is not None, dict(tp._why)
    assert np.allclose(first, later)


def test_a_circular_wrap_from_above_is_centred_by_its_circle_site_and_clears_the_support():
    """The mapped cup grasp (seed 303: TCP 1.5 cm off the axis, 8 mm above the foot) put F3's
    tip on the rim; centred, the circle site stands on the axis and the open tips clear the
    counter. A grasp from the side is left alone."""
    from lfd_bench.suites.household.learner.arm_model import site_in_tcp
    from lfd_bench.suites.household.learner.fitting import centred_circular
    from lfd_bench.suites.household.robot import TIP_CLEARANCE

    down = np.array([0.023, -0.005, 1.0, -0.007]) / np.linalg.norm([0.023, -0.005, 1.0, -0.007])
    mapped = Pose(np.array([0.001, -0.015, 0.008]), down)
    grasp = centred_circular(mapped, np.array([0.046, -0.013, -0.999]), "albert")
    circle = grasp @ site_in_tcp("albert", "circle")
    assert np.allclose(circle.pos[:2], 0.0, atol=1e-9)
    assert np.allclose(grasp.quat, mapped.quat)
    tips_below = 0.194 + 0.010 - 0.19  # open fingertip surface past the TCP (robot.py)
    assert grasp.pos[2] - tips_below == pytest.approx(TIP_CLEARANCE, abs=1e-3)
    side = centred_circular(mapped, np.array([1.0, 0.0, 0.0]), "albert")
    assert np.allclose(side.pos, mapped.pos)


def test_a_cups_wrap_turns_about_its_circle_and_puts_the_handle_in_the_wide_gap():
    """The three turns of a circular wrap keep the circle site where it was (turned about the
    TCP they moved it 3.2 cm), and with a preferred closing direction the turn nearest it is
    tried first (the cup's handle, its +x, in the F1-F2 gap: closing along -x)."""
    from lfd_bench.suites.household.learner.arm_model import site_in_tcp
    from lfd_bench.suites.household.learner.pick_place import grasp_variants
    from lfd_bench.suites.household.learner.program import PickPlace

    down = np.array([0.0, 0.0, 1.0, 0.0])  # tool axis down, the hand's y along the cup's +y
    circle = site_in_tcp("albert", "circle")
    grasp = Pose(-(Pose(np.zeros(3), down) @ circle).pos * [1, 1, 0] + [0, 0, 0.02], down)
    action = PickPlace(object="cup", grasp_type="power_sphere", posture="circular",
                       grasp_in_object=grasp, approach_in_object=np.array([0.0, 0.0, -1.0]),
                       target="saucer", place_in_support=Pose(np.zeros(3), down),
                       transfer=np.zeros((0, 4)))  # fmt: skip
    plain = grasp_variants(action, 1, None, circle.pos)
    handled = grasp_variants(action, 1, np.pi, circle.pos)
    assert len(plain) == len(handled) == 6
    for rel, _ in handled:
        assert np.allclose((rel @ circle).pos[:2], 0.0, atol=1e-9)
    assert np.allclose(plain[0][0].rotation[:2, 1], [0.0, 1.0], atol=1e-9)  # as mapped first
    y = handled[0][0].rotation[:2, 1]
    assert y @ np.array([-1.0, 0.0]) > 0.85


def test_a_leaning_grasp_from_above_is_also_tried_levelled():
    """The person's palm leant 13 deg over the box, and the wrist stood out of reach: after the
    mapped grasps come the same grasps turned about their TCP to approach straight down. A
    grasp from the side is not levelled."""
    from lfd_bench.suites.household.learner.pick_place import _levelled, grasp_variants
    from lfd_bench.suites.household.learner.program import PickPlace

    lean = np.radians(13.0)
    rot = np.array([[1.0, 0.0, 0.0], [0.0, -np.cos(lean), -np.sin(lean)],
                    [0.0, np.sin(lean), -np.cos(lean)]])  # fmt: skip
    grasp = Pose(np.array([0.02, 0.0, 0.07]), mat_to_quat(rot))
    action = PickPlace(object="box", grasp_type="power_sphere", posture="prismatic",
                       grasp_in_object=grasp, approach_in_object=rot[:, 2], target="shelf",
                       place_in_support=grasp, transfer=np.zeros((0, 4)))  # fmt: skip
    variants = grasp_variants(action, 1)
    assert len(variants) == 4  # two heights, each as mapped and levelled
    assert np.allclose(variants[0][1], rot[:, 2])  # the mapped grasp first
    levelled, approach = variants[2]
    assert np.allclose(approach, (0.0, 0.0, -1.0))
    assert np.allclose(levelled.rotation[:, 2], approach)
    assert np.allclose(levelled.pos, grasp.pos)
    side = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])  # tool axis along +y
    assert _levelled(Pose(np.zeros(3), mat_to_quat(side)), side[:, 2]) is None
    assert _levelled(grasp, np.array([0.0, 0.0, -1.0])) is None


def test_the_object_model_chooses_the_power_grasp_the_hand_holds_it_with():
    """A box the person held in a spherical grasp maps to the circular wrap, which cannot go
    round it: the box's model (a prismatic grasp across its 6 cm depth) is used, straight down,
    closing along the box's x, either way round. A cup keeps its mapped wrap."""
    from lfd_bench.suites.household.learner.arm_model import site_in_tcp
    from lfd_bench.suites.household.learner.pick_place import model_power_posture, model_variants
    from lfd_bench.suites.household.learner.program import IDENTITY_POSE, PickPlace
    from lfd_bench.suites.household.robot import OBJECT_GRASPS, object_grasp_pose

    def mapped(posture: str) -> PickPlace:
        return PickPlace(object="x", grasp_type="power_sphere", posture=posture,
                         grasp_in_object=IDENTITY_POSE, approach_in_object=np.array([0, 0, -1.0]),
                         target="shelf", place_in_support=IDENTITY_POSE,
                         transfer=np.zeros((0, 4)))  # fmt: skip

    assert model_power_posture(mapped("circular"), OBJECT_GRASPS["hh_box"]) == "prismatic"
    assert model_power_posture(mapped("circular"), OBJECT_GRASPS["hh_cup"]) is None
    assert model_power_posture(mapped("prismatic"), OBJECT_GRASPS["hh_glass"]) is None
    assert model_power_posture(mapped("precision"), OBJECT_GRASPS["hh_plate"]) is None
    assert model_power_posture(mapped("circular"), None) is None
    flange = object_grasp_pose("hh_box", IDENTITY_POSE)
    variants = model_variants(flange, site_in_tcp("albert", "ft"), 1)
    assert len(variants) == 2
    for rel, approach in variants:
        assert np.allclose(approach, (0.0, 0.0, -1.0)) and rel.rotation[2, 2] < -0.999
        assert abs(rel.rotation[0, 1]) > 0.999  # the hand's y (the closing) along the box's x
        assert np.allclose(rel.pos[:2], 0.0, atol=1e-6)


def test_turns_between_drive_legs_keep_the_base_yaw_in_its_servo_range():
    """Drive after drive the short turns add up: a turn between legs that would take the yaw
    past the servo's ±2π goes the long way (seed 303: 'drive to counter' outside its range)."""
    from lfd_bench.suites.household.learner.mobile import MAX_YAW_RAD, drive_legs

    start = 1.4 * np.pi  # the base's yaw, unwrapped, after earlier drives
    for end in ([1.0, 0.0], [1.0, 0.3], [0.7, -0.7], [0.0, 1.0], [-1.0, 0.2]):
        legs = drive_legs([np.array([0.0, 0.0]), np.array(end)], start, 0.0)
        yaws = [p[2] for _, a, b in legs for p in (a, b)]
        assert max(abs(y) for y in yaws) <= MAX_YAW_RAD + 1e-9, end


def test_a_drive_can_leave_and_arrive_head_on_without_turning_beside_the_furniture():
    """With ``head_on_m`` the base backs straight out of its start and drives its last stretch
    straight along the goal's heading: every turn in place happens out in the room, where the
    tucked arm, reaching past the footprint, sweeps nothing (seed 4242: a turn at the counter
    put the fingers into the wall)."""
    space = FreeSpace(ROOM, radius=0.3)
    start = np.array([0.8, 1.0, np.pi / 2])  # facing the counter, 0.4 m off it
    goal = np.array([-0.6, -0.1, -np.pi / 2])  # facing the table from the north
    plain = plan_drive(start, goal, space, LIMITS)
    head_on = plan_drive(start, goal, space, LIMITS, head_on_m=0.4)
    turning = np.abs(np.diff(head_on.poses[:, 2])) > 1e-9
    near_start = np.linalg.norm(head_on.poses[1:, :2] - start[:2], axis=1) < 0.39
    near_goal = np.linalg.norm(head_on.poses[1:, :2] - goal[:2], axis=1) < 0.39
    assert not (turning & (near_start | near_goal)).any()
    assert (np.abs(np.diff(plain.poses[:, 2])) > 1e-9)[
        np.linalg.norm(plain.poses[1:, :2] - goal[:2], axis=1) < 1e-6].any(), \
        "the plain drive turns in place at its goal"  # fmt: skip
    assert np.allclose(head_on.poses[-1][:2], goal[:2])
    assert np.cos(head_on.poses[-1][2] - goal[2]) == pytest.approx(1.0)
    assert np.abs(sideways_speed(head_on.t, head_on.poses)).max() < 1e-6


def test_a_rim_pinch_takes_the_demonstrated_bearing_and_slides_in_level():
    """A plate's precision grasp becomes the hand's rim pinch where the person held the rim:
    the slide-in is horizontal, towards the plate's axis from the mapped grasp centre's
    bearing; the tool axis is tilted down by the rim pose's tilt; F1 and F2's fingertips end
    the rim radius from the axis, just over the support."""
    from lfd_bench.suites.household.learner.arm_model import _hand_sites, site_in_tcp
    from lfd_bench.suites.household.learner.pick_place import rim_variants
    from lfd_bench.suites.household.learner.program import PickPlace
    from lfd_bench.suites.household.robot import RIM_TILT, RIM_TIP_HEIGHT

    bearing = np.radians(-100.0)
    centre = Pose(np.array([0.12 * np.cos(bearing), 0.12 * np.sin(bearing), 0.026]),
                  np.array([1.0, 0.0, 0.0, 0.0]))  # fmt: skip
    action = PickPlace.from_dict({
        **_glass_action().to_dict(), "object": "plate", "posture": "precision",
        "grasp_in_object": [*centre.pos, *centre.quat],
    })  # fmt: skip
    variants = rim_variants(action, "precision", 0.123, 0, site_in_tcp("albert", "ft"))
    assert len(variants) == 8
    rel, approach = variants[0]
    assert approach[2] == 0.0
    assert np.allclose(approach[:2], -np.array([np.cos(bearing), np.sin(bearing)]))
    tool = rel.rotation[:, 2]
    assert np.degrees(np.arcsin(-tool[2])) == pytest.approx(np.degrees(RIM_TILT), abs=1e-6)
    sites = _hand_sites("albert")
    tcp = sites["pinch"]
    tips = [rel @ (tcp.inverse() @ sites[f"f{i}_tip"]) for i in (1, 2)]
    mid = 0.5 * (tips[0].pos + tips[1].pos)
    assert np.hypot(*mid[:2]) == pytest.approx(np.sqrt(0.123**2 - 0.025**2), abs=0.01)
    assert mid[2] == pytest.approx(RIM_TIP_HEIGHT, abs=0.01)
    assert np.arctan2(mid[1], mid[0]) == pytest.approx(bearing, abs=0.05)


def test_a_carried_load_comes_in_over_the_platform_as_level_as_it_was_lifted():
    """Whatever the hand's turn about the vertical at the lift, the carry pose keeps its tilt
    (a level load stays level), is clear of robot and scene, and brings the hand in nearer
    the base's axis."""
    from lfd_bench.geometry import yaw_quat

    tp = _trial_planner(12)
    tp._reference(tp.belief)
    base = Pose(np.array([*tp.belief[:2], 0.0]), yaw_quat(tp.belief[2]))
    tilted = Pose(np.zeros(3), mat_to_quat(np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]])))
    for deg in (0.0, 75.0, 160.0, -110.0):
        turn = Pose(np.zeros(3), yaw_quat(np.radians(deg)))
        lift = base @ Pose(np.array([0.65, 0.05, 1.0]), (turn @ tilted).quat)
        q = tp.carry_pose(lift)
        tp._reference(tp.belief)
        held = tp.planner.forward(q)
        assert held.rotation[2, 2] == pytest.approx(lift.rotation[2, 2], abs=2e-3)
        assert tp.robot_free(tp.belief, q)
        reach = lambda p: np.hypot(*(base.inverse() @ p).pos[:2])  # noqa: E731
        assert reach(held) < reach(lift)


def test_a_rim_objects_precision_grasp_becomes_the_hands_rim_pinch():
    """A mapped precision or tripod grasp of the plate or the saucer closes to the rim pinch
    the object's model names (the saucer's tripod, F1 and F2 spread under its rim); a power
    grasp of them, and any grasp of an object not pinched at its rim, is left as mapped."""
    from lfd_bench.suites.household.learner.pick_place import rim_pinch_posture
    from lfd_bench.suites.household.learner.program import PickPlace
    from lfd_bench.suites.household.robot import OBJECT_GRASPS

    def action(posture: str) -> PickPlace:
        return PickPlace.from_dict({**_glass_action().to_dict(), "posture": posture})

    assert rim_pinch_posture(action("precision"), OBJECT_GRASPS["hh_saucer"]) == "tripod"
    assert rim_pinch_posture(action("tripod"), OBJECT_GRASPS["hh_plate"]) == "precision"
    assert rim_pinch_posture(action("circular"), OBJECT_GRASPS["hh_saucer"]) is None
    assert rim_pinch_posture(action("precision"), None) is None


def test_a_cup_for_its_saucer_is_grasped_high_first():
    """The raised grasp first where the object goes onto another (the cup's fingertips must
    clear the saucer's rim), the demonstrated height first otherwise."""
    from lfd_bench.suites.household.learner.pick_place import GRASP_RAISES_M, grasp_variants

    act = _glass_action()
    low = grasp_variants(act, 1)[0][0]
    high = grasp_variants(act, 1, raises=GRASP_RAISES_M[::-1])[0][0]
    assert high.pos[2] - low.pos[2] == pytest.approx(max(GRASP_RAISES_M) - min(GRASP_RAISES_M))


def test_the_open_hand_keeps_clear_of_crockery_already_put_down():
    """``reach(clear_of=...)``'s check: a glass put down amid the tucked open fingers counts as
    touched, the same glass 0.7 m aside does not, and an object not named never does."""
    from lfd_bench.geometry import yaw_quat

    tp = _trial_planner(13)
    tp._reference(tp.belief)
    tcp = tp.planner.forward(tp.tuck)
    under_hand = Pose(tcp.pos - (0.0, 0.0, 0.1), yaw_quat(0.0))  # its rim amid the open fingers
    tp.put("glass", under_hand)
    assert tp._touches(tp.belief, tp.tuck, ("glass",))
    assert not tp._touches(tp.belief, tp.tuck, ("plate",))
    tp.put("glass", Pose(under_hand.pos + (0.5, 0.5, 0.0), yaw_quat(0.0)))  # aside
    assert not tp._touches(tp.belief, tp.tuck, ("glass",))


def test_base_poses_come_from_a_side_with_room_in_front_of_it():
    """Targets at the back of the counter are nearest its wall side, where no base can stand:
    the poses then come from its front (the room's side), not none at all."""
    from lfd_bench.suites.household.learner.mobile import base_candidates

    space = FreeSpace(ROOM, radius=0.3, inside=MapRect(0.0, 0.0, 2.5, 2.0))
    back = np.array([[0.9, 1.9]])  # nearer the counter's north (wall) side than its front
    poses = base_candidates(COUNTER, back, space, np.array([0.6, 0.0]))
    assert poses, "no base pose"
    assert all(p[1] < COUNTER.cy - COUNTER.hy for p in poses), "a pose behind the counter"
