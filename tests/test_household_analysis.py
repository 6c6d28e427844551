"""The household macro-ops learner's analysis (Ehrenmann et al. 2002, §3-§5).

Synthetic glove demonstrations (tests/household_synthetic.py) test each clause where the case
must be constructed (a force blip without finger motion, an injected dynamic grasp, known
geometry); recorded ``glove-human`` demonstrations, where the demonstrator can record, test that
segmentation finds every true grasp and release at the default noise.
"""

from __future__ import annotations

import json
from dataclasses import replace
from functools import cache

import numpy as np
import pytest
from household_synthetic import TABLE_SETTING, SynthConfig, make_demo

from lfd_bench.demo.record import Demonstration, Stream
from lfd_bench.exceptions import InvalidDemoFileError, InvalidSkillFileError
from lfd_bench.suites.household.learner.analysis import Surface, analyse, support_of
from lfd_bench.suites.household.learner.grasp_mapping import (
    MappedGrasp,
    best_grouping,
    coupling,
    fit_plane,
    map_grasp,
)
from lfd_bench.suites.household.learner.grasp_phases import (
    DYNAMIC,
    EXTERNAL,
    grasp_phases,
    place_contact,
)
from lfd_bench.suites.household.learner.grasp_types import (
    PROTOTYPES,
    classify,
    confusion,
    prototype_angles,
)
from lfd_bench.suites.household.learner.macro_ops import MacroOp, build_tree, check
from lfd_bench.suites.household.learner.preprocess import preprocess, tracker_sigma
from lfd_bench.suites.household.learner.segmentation import (
    TOL_S,
    segment,
    segmentation_accuracy,
)
from lfd_bench.suites.household.learner.supervisor import Hypothesis, hypotheses_of, review
from lfd_bench.suites.household.streams import CUTKOSKY, FINGERS

SURFACES = (
    Surface("counter", 0.75, -1.0, 1.0, -0.2, 0.69),
    Surface("table", 0.75, -1.0, 1.0, 0.7, 1.3),
)
PALM = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # human palm frame = world: x palmar


@cache
def synthetic(seed: int = 0, dynamic: bool = False, blips: tuple[float, ...] = ()) -> Demonstration:
    acts = list(TABLE_SETTING)
    if dynamic:
        acts[1] = replace(acts[1], dynamic=True)
    return make_demo(acts, seed=seed, cfg=SynthConfig(blips=list(blips)))


RECORDED_TASK = "household/lay-table-v1"
RECORDED_OBJECTS = ("cup", "glass")
"""The recorded demonstration: the lay-table script's cup and glass actions only (half the
recording time of the whole script; both are carried and put down by the person's hand)."""


@cache
def recorded() -> Demonstration:
    """A real glove-human recording of part of the lay-table script, if the demonstrator
    records (and the whole script through the harness where its script API has changed)."""
    from lfd_bench.tasks import registry

    if RECORDED_TASK not in registry().ids("household"):
        pytest.skip("no lay-table task file yet")
    try:
        demo = _record_part()
    except NotImplementedError:
        pytest.skip("glove-human cannot record yet")
    if "truth/actions" not in demo.meta:
        pytest.skip("the recording holds no truth/actions yet")
    return demo


def _record_part() -> Demonstration:
    from pathlib import Path

    import tomllib

    try:
        from lfd_bench.suites.household.demonstrator import record_script, script_path
        from lfd_bench.suites.household.script import parse_glove_script
    except ImportError:
        from lfd_bench.harness.pipeline import demo_seed, record_demo
        from lfd_bench.tasks import get_task

        return record_demo(get_task(RECORDED_TASK), demo_seed(0, 0))
    from lfd_bench.sim.scene import scene_for

    raw = tomllib.loads(script_path(RECORDED_TASK).read_text(encoding="utf-8"))
    raw["action"] = [a for a in raw["action"] if a["object"] in RECORDED_OBJECTS]
    script = parse_glove_script(raw, Path("lay-table-cup-and-glass.toml"))
    return record_script(scene_for(RECORDED_TASK), script, 0)


def _with(demo: Demonstration, name: str, s: Stream) -> Demonstration:
    return replace(demo, streams={**demo.streams, name: s})


# -- segmentation ------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_segmentation_finds_every_grasp_on_synthetic_streams(seed: int) -> None:
    demo = synthetic(seed)
    found = segment(preprocess(demo))
    score = segmentation_accuracy(found, demo.meta["truth/actions"], TOL_S)
    assert score.missed == 0 and score.spurious == 0
    assert score.hits == len(TABLE_SETTING), (score.grasp_errors, score.release_errors)
    assert score.accuracy == 1.0


@pytest.mark.parametrize(("force_noise", "glove_noise"), [(0.5, 0.005), (0.03, 0.1)])
def test_segmentation_under_heavy_sensor_noise(force_noise: float, glove_noise: float) -> None:
    """Ten times the default pad noise (its clipped floor is 1 N summed) or 6 degrees of glove
    noise per sample: still every grasp, nothing from the two blips."""
    cfg = SynthConfig(force_noise=force_noise, glove_noise=glove_noise, blips=[0.3, 6.2])
    demo = make_demo(TABLE_SETTING, seed=5, cfg=cfg)
    score = segmentation_accuracy(segment(preprocess(demo)), demo.meta["truth/actions"])
    assert (score.hits, score.spurious) == (len(TABLE_SETTING), 0), score


def _carried(demo: Demonstration, action: dict) -> bool:
    """Whether the person's hand really carried the object from grasp to release (the object
    moved with the wrist): where a grasp slipped, the truth's release is not one the forces
    can show, so the recorded demonstrations are scored on the carried actions."""
    obj = demo.stream(f"truth/object/{action['object']}/pose")
    wrist = demo.stream("truth/wrist")

    def at(s: Stream, t: float) -> np.ndarray:
        return np.array([np.interp(t, s.t, s.x[:, k]) for k in range(3)])

    t0, t1 = action["t_grasp"], action["t_release"] - 0.05
    moved = np.linalg.norm(at(obj, t1) - at(obj, t0)) > 0.1
    in_hand = np.linalg.norm(at(obj, t1) - at(wrist, t1)) < 0.2
    return bool(moved and in_hand)


def test_segmentation_on_recorded_demonstration() -> None:
    demo = recorded()
    truth = demo.meta["truth/actions"]
    carried = [a for a in truth if _carried(demo, a)]
    if not carried:
        pytest.skip("the recorded demonstration carried no object (its grasps slipped)")
    found = segment(preprocess(demo))
    score = segmentation_accuracy(found, carried, TOL_S)
    assert score.missed == 0, score
    assert score.hits == len(carried), (score.grasp_errors, score.release_errors)


def test_force_blip_without_finger_motion_is_no_grasp() -> None:
    demo = synthetic(0, blips=(0.3, 6.2))  # before the first reach; during a retreat
    found = segment(preprocess(demo))
    assert len(found) == len(TABLE_SETTING)
    assert not any(g.t_grasp < 0.7 or 6.1 < g.t_grasp < 6.6 for g in found)
    # the blip alone is a contact (it crosses the threshold) ...
    only = make_demo([], cfg=SynthConfig(blips=[1.0]))
    assert segment(preprocess(only)) == []
    # ... so a demonstration of only that is refused, in one line
    with pytest.raises(InvalidDemoFileError, match="no grasp") as err:
        analyse(only)
    assert "\n" not in str(err.value)


def test_scoring_counts_misses_and_spurious_segments() -> None:
    truth = synthetic(0).meta["truth/actions"]
    late = [dict(t, t_grasp=t["t_grasp"] + 2 * TOL_S) for t in truth]
    score = segmentation_accuracy(late[:2] + [{"t_grasp": 30.0, "t_release": 31.0}], truth)
    assert (score.matched, score.missed, score.spurious, score.hits) == (2, 1, 1, 0)
    assert score.accuracy == 0.0


# -- grasp phases ------------------------------------------------------------------------------


def test_grasp_phases_find_the_put_down_and_a_dynamic_grasp() -> None:
    demo = synthetic(1, dynamic=True)
    pre = preprocess(demo)
    truth = demo.meta["truth/actions"]
    for g, t in zip(segment(pre), truth, strict=True):
        phases = grasp_phases(pre, g)
        contact = place_contact(phases)
        assert contact is not None and abs(contact - t["t_contact_table"]) < TOL_S
        # the put-down is the last external phase, near the end of the grasp
        assert phases[-1].kind != EXTERNAL or phases[-1].t1 >= t["t_contact_table"]
    cup = grasp_phases(pre, segment(pre)[1])
    dyn = [p for p in cup if p.kind == DYNAMIC]
    assert len(dyn) == 1
    d0 = truth[1]["t_grasp"] + 0.35 + 0.2  # household_synthetic: settle 0.35 s, then 0.2 s
    assert abs(dyn[0].t0 - d0) < 0.2 and abs(dyn[0].t1 - (d0 + 0.6)) < 0.2
    # no external force is found in the steady carrying of the plate
    plate = grasp_phases(pre, segment(pre)[0])
    assert [p.kind for p in plate if p.kind == EXTERNAL] == [EXTERNAL]


# -- grasp types -------------------------------------------------------------------------------


def test_prototypes_classify_as_themselves_and_confusion_counts() -> None:
    pred = [classify(prototype_angles(n), np.array(PROTOTYPES[n].contacts)).grasp_type
            for n in CUTKOSKY]  # fmt: skip
    assert pred == list(CUTKOSKY)
    m = confusion(pred + ["medium_wrap"], list(CUTKOSKY) + ["small_diameter"])
    assert m.shape == (16, 16) and m.sum() == 17 and np.trace(m) == 16
    assert m[CUTKOSKY.index("small_diameter"), CUTKOSKY.index("medium_wrap")] == 1
    with pytest.raises(ValueError, match="unknown grasp type 'fist'"):
        confusion(["fist"], ["tripod"])


def test_classifier_on_noisy_postures_is_mostly_right() -> None:
    """Prototype postures with 3 degrees of per-sensor offset (a glove re-wearing): the
    classifier is honest, not perfect, but most types survive."""
    rng = np.random.default_rng(4)
    pred, truth = [], []
    for _ in range(5):
        for n in CUTKOSKY:
            a = prototype_angles(n) + np.radians(3.0) * rng.standard_normal(22)
            pred.append(classify(a, np.array(PROTOTYPES[n].contacts)).grasp_type)
            truth.append(n)
    m = confusion(pred, truth)
    assert np.trace(m) / m.sum() > 0.8


# -- grasp mapping -----------------------------------------------------------------------------


def test_force_coupling_of_parallel_and_orthogonal_forces() -> None:
    dc = coupling(np.array([[1.0, 0, 0], [3.0, 0, 0], [0, 2.0, 0], [-1.0, 0, 0]]))
    assert dc[0, 1] == pytest.approx(1.0)
    assert dc[0, 2] == pytest.approx(0.0)
    assert dc[0, 3] == pytest.approx(-1.0)
    assert np.allclose(np.diag(dc), 1.0)


def test_plane_fit_recovers_a_known_plane() -> None:
    rng = np.random.default_rng(0)
    n = np.array([0.3, -0.5, 0.8])
    n /= np.linalg.norm(n)
    u = np.cross(n, [1.0, 0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    centre = np.array([0.4, 0.1, 0.9])
    pts = centre + rng.uniform(-0.05, 0.05, (5, 1)) * u + rng.uniform(-0.05, 0.05, (5, 1)) * v
    pts += 1e-4 * rng.standard_normal(pts.shape)
    normal, g = fit_plane(pts, hint_normal=n)
    assert np.degrees(np.arccos(min(1.0, normal @ n))) < 0.5
    assert np.allclose(g, pts.mean(axis=0))
    # two points: the plane through their line nearest the hint
    normal2, _ = fit_plane(pts[:2], hint_normal=n)
    assert abs(normal2 @ (pts[1] - pts[0])) < 1e-9 and normal2 @ n > 0


def test_prismatic_five_finger_grasp_is_four_fingers_against_the_thumb() -> None:
    tips = np.array([[0.05, 0.04, 0.08], [0.05, -0.04, 0.11], [0.05, -0.04, 0.09],
                     [0.05, -0.04, 0.07], [0.05, -0.04, 0.05]])  # fmt: skip
    m = map_grasp("thumb_4_finger", tips, np.array([4.0, 1.0, 1.0, 1.0, 1.0]), PALM)
    assert sorted(m.groups) == [("index", "middle", "ring", "little"), ("thumb",)]
    assert m.robot_fingers["F3"] == ("thumb",)
    assert m.robot_fingers["F1"] == m.robot_fingers["F2"] == ("index", "middle", "ring", "little")
    assert m.posture == "precision" and m.spread == 0.0
    # precision: TCP at G, approaching along E's normal into the object (palmar, +x here)
    assert np.allclose(m.hand_pose[:3], tips.mean(axis=0))
    from lfd_bench.geometry import quat_to_mat

    R = quat_to_mat(m.hand_pose[3:])
    assert np.allclose(R[:, 2], [1.0, 0, 0], atol=1e-9)  # approach
    assert R[:, 1] @ [0, 1.0, 0] > 0.99  # +y towards F3 (the thumb)


def test_tripod_is_three_groups_at_the_tripod_spread() -> None:
    a = np.radians([90.0, 210.0, 330.0])
    tips = np.zeros((5, 3))
    tips[:3] = np.stack([np.full(3, 0.06), 0.03 * np.cos(a), 0.1 + 0.03 * np.sin(a)], axis=1)
    tips[3:] = [0.0, -0.03, 0.05]  # ring and little curled away, not pressing
    m = map_grasp("tripod", tips, np.array([3.0, 3.0, 3.0, 0.0, 0.0]), PALM)
    assert m.fingers == ("thumb", "index", "middle")
    assert len(m.groups) == 3 and m.posture == "tripod"
    assert np.allclose(m.coupling[np.triu_indices(3, 1)], -0.5)
    assert np.degrees(m.spread) == pytest.approx(60.0, abs=1e-6)
    assert best_grouping(np.array([[1.0, 1.0], [1.0, 1.0]])) == ((0,), (1,))


def test_lateral_pinch_encloses_the_index_its_pad_does_not_sense() -> None:
    tips = np.array([[0.05, 0.0, 0.08], [0.05, -0.03, 0.08], [0.02, -0.03, 0.06],
                     [0.02, -0.03, 0.05], [0.02, -0.03, 0.04]])  # fmt: skip
    m = map_grasp("lateral_pinch", tips, np.array([3.0, 0.0, 0.0, 0.0, 0.0]), PALM)
    assert m.fingers == ("thumb", "index") and m.posture == "precision"
    assert m.robot_fingers["F3"] == ("thumb",) and m.robot_fingers["F1"] == ("index",)


def test_power_grasp_puts_the_robot_palm_at_the_fixed_transform() -> None:
    from lfd_bench.geometry import quat_to_mat
    from lfd_bench.suites.household.learner.grasp_mapping import POWER_PALM_AXES

    tips = np.array([[0.05, 0.04, 0.08], [0.07, -0.04, 0.11], [0.07, -0.04, 0.09],
                     [0.07, -0.04, 0.07], [0.07, -0.04, 0.05]])  # fmt: skip
    palm = np.array([0.3, 0.2, 0.9, np.cos(0.4), 0.0, 0.0, np.sin(0.4)])
    m = map_grasp("medium_wrap", tips, np.full(5, 2.0), palm)
    assert m.power and m.posture == "prismatic"
    assert np.allclose(m.hand_pose[:3], palm[:3])
    assert np.allclose(quat_to_mat(m.hand_pose[3:]), quat_to_mat(palm[3:]) @ POWER_PALM_AXES)
    # a wrap holds its object across the palm along the radial axis: the Barrett closes F3
    # against F1/F2 in the plane the person's fingers curl in (robot +y distal), round the
    # object (robot x radial), not above and below it
    human, robot_r = quat_to_mat(palm[3:]), quat_to_mat(m.hand_pose[3:])
    assert np.allclose(robot_r[:, 0], human[:, 1]) and np.allclose(robot_r[:, 1], human[:, 2])
    assert np.allclose(robot_r[:, 2], human[:, 0])
    back = MappedGrasp.from_dict(m.to_dict())
    assert back.to_dict() == m.to_dict()
    with pytest.raises(ValueError, match="malformed mapped grasp"):
        MappedGrasp.from_dict({**m.to_dict(), "coupling": [[1.0]]})


def test_demonstrated_grasps_map_to_robot_postures() -> None:
    """Through the hand's own forward kinematics on measured glove angles and the fused wrist."""
    from lfd_bench.suites.household.robot import HAND_POSTURES

    an = analyse(synthetic(0), SURFACES)
    for a in an.actions:
        assert a.mapped is not None and a.mapped.posture in HAND_POSTURES
        assert a.mapped.hand_pose_object is not None
        assert np.all(np.isfinite(a.mapped.hand_pose))


# -- objects, tree -----------------------------------------------------------------------------


def test_moved_objects_and_their_supports() -> None:
    demo = synthetic(0)
    an = analyse(demo, SURFACES)
    truth = demo.meta["truth/actions"]
    assert [a.obj for a in an.actions] == [t["object"] for t in truth]
    assert all(a.support_before == "counter" and a.support_after == "table" for a in an.actions)
    saucer = {"saucer": np.array([0.0, 0.9, 0.75])}
    assert support_of("cup", np.array([0.01, 0.9, 0.77]), saucer, SURFACES) == "saucer"
    assert support_of("cup", np.array([0.2, 0.9, 0.77]), saucer, SURFACES) == "table"
    assert support_of("cup", np.array([0.2, 2.9, 0.77]), saucer, SURFACES) == "unknown"


def test_supports_from_the_room_furniture() -> None:
    """The room's boxes are supports as they are: the tray on the counter is the higher top."""
    room = pytest.importorskip("lfd_bench.suites.household.room")
    boxes = (room.COUNTER, room.TRAY, room.TABLE.moved(room.table_pose()))
    tray = np.array([*room.TRAY.center, room.TRAY.top + 0.01])
    counter = np.array([room.COUNTER.center[0] - 0.5, room.COUNTER.center[1], room.COUNTER.top])
    table = np.array([*room.table_pose().pos[:2], room.TABLE.top + 0.05])
    assert support_of("cup", tray, {}, boxes) == "tray"
    assert support_of("cup", counter, {}, boxes) == "counter"
    assert support_of("cup", table, {}, boxes) == "table"


def test_tree_has_pick_and_place_per_action_with_chained_conditions() -> None:
    an = analyse(synthetic(2), SURFACES)
    tree = build_tree(an, "set-table")
    ops = tree.operators()
    assert [o.kind for o in ops] == ["pick", "place"] * len(TABLE_SETTING)
    for pick, place in zip(ops[::2], ops[1::2], strict=True):
        assert pick.add == place.pre == (f"holding({pick.data['object']})",)
        assert [c.kind for c in pick.children] == ["approach", "grasp", "disapproach"]
        assert [c.kind for c in place.children] == ["approach", "ungrasp", "disapproach"]
        assert pick.children[1].children[0].kind == "grasp_op"
        moves = [n for n in pick.walk() if n.kind == "move"]
        assert moves and all(m.t0 <= m.t1 for m in moves)
        assert moves[0].t0 == pytest.approx(pick.t0) and moves[-1].t1 == pytest.approx(pick.t1)
    assert "hand_empty" in check(tree)
    assert "on(cup,table)" in check(tree)
    listing = tree.listing()
    assert listing.splitlines()[1].startswith("  pick(plate,counter)")
    assert "grasp_op(cup,large_diameter)" in listing


def test_tree_round_trips_through_json_and_refuses_malformed_trees() -> None:
    tree = build_tree(analyse(synthetic(0), SURFACES), "set-table")
    text = tree.to_json()
    back = MacroOp.from_json(text)
    assert back.to_dict() == tree.to_dict()
    assert back.listing() == tree.listing()
    d = tree.to_dict()
    bad_kind = {**d, "children": [{**d["children"][0], "kind": "teleport"}] + d["children"][1:]}
    place_first = {**d, "children": d["children"][1:]}
    cases = [
        ("[1, 2", "not JSON"),
        ('{"kind": "task", "name": "x"}', "misses \\['children'\\]"),
        (json.dumps(bad_kind), "unknown kind 'teleport'"),
        (json.dumps(place_first), "precondition holding\\(plate\\) does not hold"),
    ]
    for text, msg in cases:
        with pytest.raises(InvalidSkillFileError, match=msg) as err:
            MacroOp.from_json(text)
        assert "\n" not in str(err.value)


# -- supervisor --------------------------------------------------------------------------------


def test_supervisor_counts_exactly_the_injected_errors() -> None:
    demo = synthetic(0)
    truth = demo.meta["truth/actions"]
    hyps = hypotheses_of(analyse(demo, SURFACES))
    clean = review(hyps, truth)
    assert clean.total == 0 and clean.metrics()["corrections"] == 0.0
    wrong = [
        replace(hyps[0], grasp_type="tripod", obj="cup"),  # one type, one object
        replace(hyps[1], t_grasp=hyps[1].t_grasp - 3 * TOL_S),  # one segment off in time
        Hypothesis(16.5, 17.0, "tripod", "fork"),  # spurious: one segment rejected
    ]  # the fork's true action is missing: one segment added
    rev = review(wrong, truth)
    assert dict(rev.counts) == {"segments": 3, "grasp_types": 1, "objects": 1}
    assert rev.metrics() == {"corrections": 5.0, "corrected_segments": 3.0,
                             "corrected_grasp_types": 1.0, "corrected_objects": 1.0}  # fmt: skip
    assert [(h.obj, h.grasp_type) for h in rev.corrected] == [
        (t["object"], t["grasp_type"]) for t in truth
    ]
    assert all(
        abs(h.t_grasp - t["t_grasp"]) <= TOL_S for h, t in zip(rev.corrected, truth, strict=True)
    )
    assert len(rev.log) == 5


# -- preprocessing and bad input ---------------------------------------------------------------


def test_fusion_trusts_the_tracker_less_far_from_the_transmitter() -> None:
    assert tracker_sigma(np.array([0.5]))[0] == pytest.approx(0.012)
    assert tracker_sigma(np.array([3.0]))[0] == pytest.approx(0.05)
    demo = synthetic(0)
    pre = preprocess(demo)
    truth = demo.stream("truth/wrist")
    tracker = demo.stream("tracker/wrist")
    fused_err = np.linalg.norm(pre.wrist[:, :3] - _interp(truth, pre.t), axis=1)
    tracker_err = np.linalg.norm(_interp(tracker, pre.t) - _interp(truth, pre.t), axis=1)
    assert np.sqrt(np.mean(fused_err**2)) < np.sqrt(np.mean(tracker_err**2))
    assert 0.0 < pre.tracker_weight.min() < pre.tracker_weight.max() <= 1.0


def _interp(s: Stream, t: np.ndarray) -> np.ndarray:
    return np.stack([np.interp(t, s.t, s.x[:, k]) for k in range(3)], axis=1)


def _bad_glove(d: Demonstration) -> Demonstration:
    s = d.stream("glove/joints")
    return _with(d, "glove/joints", Stream(s.t, s.x[:, :18]))


def _nan_force(d: Demonstration) -> Demonstration:
    s = d.stream("glove/forces")
    x = s.x.copy()
    x[50, 2] = np.nan
    return _with(d, "glove/forces", Stream(s.t, x))


def _negative_force(d: Demonstration) -> Demonstration:
    s = d.stream("glove/forces")
    x = s.x.copy()
    x[50, 2] = -0.5
    return _with(d, "glove/forces", Stream(s.t, x))


def _no_contact(d: Demonstration) -> Demonstration:
    s = d.stream("glove/forces")
    return _with(d, "glove/forces", Stream(s.t, np.zeros_like(s.x)))


@pytest.mark.parametrize(
    ("spoil", "message"),
    [
        (_bad_glove, "glove/joints has 18 sensors; the glove has 22"),
        (_nan_force, "'glove/forces' contains NaN"),
        (_negative_force, "negative forces \\(-0.5 N on the middle"),
        (_no_contact, "no contact"),
    ],
)
def test_bad_input_is_one_line(spoil, message: str) -> None:  # noqa: ANN001
    with pytest.raises(InvalidDemoFileError, match=message) as err:
        analyse(spoil(synthetic(0)))
    assert "\n" not in str(err.value)
    assert FINGERS  # the finger order the messages use


def test_interpret_corrects_then_builds_the_tree() -> None:
    from lfd_bench.suites.household.learner.supervisor import interpret

    demo = synthetic(3)
    truth = [dict(t) for t in demo.meta["truth/actions"]]
    truth[2]["grasp_type"] = "tripod"  # the person says the fork was held in a tripod
    result = interpret(replace(demo, meta={**demo.meta, "truth/actions": truth}), SURFACES)
    assert result.review is not None and dict(result.review.counts)["grasp_types"] == 1
    assert result.metrics()["corrections"] == 1.0
    assert result.analysis.actions[2].grasp_type == "tripod"
    assert "grasp_op(fork,tripod)" in result.tree.listing()
    plain = interpret(demo, SURFACES, supervised=False)
    assert plain.review is None and plain.metrics() == {}


def test_grasp_relative_to_the_object_does_not_depend_on_where_it_stood() -> None:
    shift = np.array([0.25, -0.15, 0.0])
    moved = [replace(a, start=tuple(np.add(a.start, shift))) for a in TABLE_SETTING]
    here = analyse(synthetic(0), SURFACES).actions
    there = analyse(make_demo(moved, seed=1), SURFACES).actions
    for a, b in zip(here, there, strict=True):
        assert a.mapped is not None and b.mapped is not None
        assert a.mapped.hand_pose_object is not None and b.mapped.hand_pose_object is not None
        assert np.linalg.norm(b.pose_before[:3] - a.pose_before[:3] - shift) < 0.01
        gap = np.linalg.norm(a.mapped.hand_pose_object[:3] - b.mapped.hand_pose_object[:3])
        assert gap < 0.015  # the fused wrist's error (about 1 cm) is what is left


def test_fusion_on_recorded_demonstration() -> None:
    """The fused wrist is nearer the truth than the tracker alone (the tracker's field
    distortion is static, the camera's noise white: the average takes from both)."""
    demo = recorded()
    pre = preprocess(demo)
    truth = _interp(demo.stream("truth/wrist"), pre.t)
    fused = np.sqrt(np.mean(np.sum((pre.wrist[:, :3] - truth) ** 2, axis=1)))
    tracker = np.sqrt(
        np.mean(np.sum((_interp(demo.stream("tracker/wrist"), pre.t) - truth) ** 2, axis=1))
    )
    assert fused < tracker


def test_recorded_carried_objects_are_identified_and_chained() -> None:
    from lfd_bench.suites.household import room
    from lfd_bench.suites.household.learner.segmentation import match

    demo = recorded()
    truth = [a for a in demo.meta["truth/actions"] if _carried(demo, a)]
    if not truth:
        pytest.skip("the recorded demonstration carried no object (its grasps slipped)")
    supports = (room.COUNTER, room.TRAY, room.TABLE.moved(room.table_pose()), room.SHELF)
    an = analyse(demo, supports)
    pairs = match([a.interval for a in an.actions], truth)
    assert len(pairs) == len(truth)
    for i, j in pairs:
        assert an.actions[i].obj == truth[j]["object"]
        assert an.actions[i].mapped is not None
        # the put-down: the landing's force step and the grip's triggered response (§3, Fig. 2)
        contact = an.actions[i].t_contact_table
        assert contact is not None and abs(contact - truth[j]["t_contact_table"]) <= TOL_S
    tree = build_tree(an, demo.task)
    assert len(tree.operators()) == 2 * len(an.actions)
    assert MacroOp.from_json(tree.to_json()).to_dict() == tree.to_dict()


# -- grasp calibration and the fit's report ----------------------------------------------------


def test_calibrated_classifier_reaches_only_the_calibrated_types() -> None:
    from lfd_bench.suites.household.learner.grasp_types import CalibratedClassifier, Sample

    pinch = np.array([True, True, False, False, False])
    clf = CalibratedClassifier(
        (Sample("tripod", prototype_angles("tripod"), pinch),
         Sample("medium_wrap", prototype_angles("medium_wrap"), np.ones(5, dtype=bool)))
    )  # fmt: skip
    assert clf.covered == ("medium_wrap", "tripod") and clf.counts() == {"medium_wrap": 1,
                                                                          "tripod": 1}  # fmt: skip
    near = clf.classify(prototype_angles("tripod") + np.radians(2.0), pinch)
    assert near.grasp_type == "tripod" and near.source == "calibration"
    # the platform's posture is no sample: the nearest calibrated type, never platform itself
    flat = clf.classify(prototype_angles("platform"), np.zeros(5, dtype=bool))
    assert flat.grasp_type in clf.covered and len(flat.distances) == len(CUTKOSKY)
    assert sum(np.isfinite(flat.distances)) == 2
    with pytest.raises(ValueError, match="at least one"):
        CalibratedClassifier(())
    with pytest.raises(ValueError, match="unknown grasp type 'fist'"):
        CalibratedClassifier((Sample("fist", prototype_angles("tripod"), pinch),))


def test_a_calibration_session_classifies_another_sessions_grasps() -> None:
    """Trained on one calibration session (the recorded demonstration's own, seed 0), the
    classifier names the grasps of another wearing's session (one object per type) mostly
    right; with the labels rotated among the types the same samples get them mostly wrong (the
    check can fail)."""
    from lfd_bench.suites.household.human_hand import GRASP_TYPES
    from lfd_bench.suites.household.learner import grasp_calibration as gc
    from lfd_bench.suites.household.learner.grasp_types import CalibratedClassifier

    trained = gc.calibration_for_seed(gc.calibration_seed(0))
    assert set(trained.covered) == set(GRASP_TYPES), trained.counts()
    firsts = tuple({o.grasp: o for o in reversed(gc.CALIBRATION_OBJECTS)}.values())
    other = gc.samples_of(gc.record_session(gc.calibration_seed(1), firsts))
    assert len(other) >= 3
    right = [trained.classify(s.angles, s.contacts).grasp_type == s.grasp_type for s in other]
    assert sum(right) >= len(other) - 1, right
    turn = dict(zip(GRASP_TYPES, GRASP_TYPES[1:] + GRASP_TYPES[:1], strict=True))
    rotated = CalibratedClassifier(
        tuple(replace(s, grasp_type=turn[s.grasp_type]) for s in trained.samples)
    )
    wrong = [rotated.classify(s.angles, s.contacts).grasp_type == s.grasp_type for s in other]
    assert sum(wrong) <= 1, wrong


def test_the_platter_is_taken_by_the_rim_hook_and_keeps_its_neighbours_clear() -> None:
    """The calibration platter reads to the person as a dish wider than a hand's span (its
    rim's segments set the size estimate), so it is taken by the rim hook, a thumb-index pinch
    that lets it hang; the session's objects keep :data:`GAP` between their sides, the eight
    default ones their old places, and a longer row sets the camera back."""
    import mujoco

    from lfd_bench.suites.household import human_hand
    from lfd_bench.suites.household.demonstrator import Stage
    from lfd_bench.suites.household.learner import grasp_calibration as gc

    objs = (gc.CALIBRATION_OBJECTS[0], gc.PLATTER)
    model = gc.build_model(objs)
    stage = Stage(model, mujoco.MjData(model), [o.name for o in objs])
    radius, height = stage.size("platter")
    assert abs(radius - gc.PLATTER.radius) < 0.005 and 0.025 < height < 0.035, (radius, height)
    g = human_hand.hand_grasp("thumb_index", round(radius, 4), round(height, 4), 0.014)
    assert g.hangs and g.fingers == ("thumb", "index")
    xs = gc._xs(gc.WITH_PLATTER)
    sides = [b - a - o.radius - p.radius for a, b, o, p in
             zip(xs, xs[1:], gc.WITH_PLATTER, gc.WITH_PLATTER[1:], strict=False)]  # fmt: skip
    assert min(sides) >= gc.GAP - 1e-9, sides
    assert gc._xs(gc.CALIBRATION_OBJECTS) == [(k - 3.5) * gc.SPACING for k in range(8)]
    assert gc._person(gc.CALIBRATION_OBJECTS) is gc.PERSON
    assert gc._person(gc.WITH_PLATTER)["camera"][1] > gc.PERSON["camera"][1]


def test_recorded_demonstration_is_classified_by_its_calibration() -> None:
    demo = recorded()
    an = analyse(demo)
    assert all(a.classified is not None and a.classified.source == "calibration"
               for a in an.actions)  # fmt: skip
    # a synthetic person (no calibration session can be recorded for it): the prototypes
    assert {a.classified.source for a in analyse(synthetic(0)).actions} == {"prototypes"}


def test_fit_report_scores_the_analysis_and_writes_the_confusion_matrix(tmp_path) -> None:  # noqa: ANN001
    from lfd_bench.suites.household.learner.fit_report import report
    from lfd_bench.tasks import get_task

    task = get_task("household/lay-table-v1")
    demo = synthetic(0)
    truth = [dict(t) for t in demo.meta["truth/actions"]]
    n = len(truth)
    truth[0]["grasp_type"] = "lateral_pinch"  # the person says: not what the glove suggests
    demo = replace(demo, meta={**demo.meta, "truth/actions": truth})
    r = report(task, "macro-ops", [demo], tmp_path)
    assert r.metrics["fit/segmentation"] == 1.0
    assert r.metrics["fit/grasp_accuracy"] == pytest.approx((n - 1) / n)
    assert r.metrics["fit/corrections"] == 1.0 and r.metrics["fit/corrected_grasp_types"] == 1.0
    data = json.loads((tmp_path / r.files[0]).read_text(encoding="utf-8"))
    m = np.array(data["confusion"])
    assert m.shape == (16, 16) and m.sum() == n and np.trace(m) == n - 1
    assert m[CUTKOSKY.index("lateral_pinch")].sum() == 1
    assert "lateral_pinch:" in (tmp_path / r.files[1]).read_text(encoding="utf-8")
    assert str(tmp_path / r.files[1]) in r.notes[0]
    assert report(task, "hand-replay", [demo], tmp_path) is None


def test_table_shows_the_fit_columns_blank_for_hand_replay() -> None:
    from lfd_bench.harness.tables import table_columns
    from lfd_bench.suites import get_suite

    fit = {"fit/segmentation": 1.0, "fit/grasp_accuracy": 0.75, "fit/corrections": 2.0}
    rows = [
        {"task": "t", "learner": "macro-ops", "successes": 1, "trials": 2, "metrics": fit},
        {"task": "t", "learner": "hand-replay", "successes": 0, "trials": 2, "metrics": {}},
    ]
    headers, columns = table_columns(rows, list(get_suite("household").columns))
    cells = {h: [c.strip() for c in col] for h, col in zip(headers, columns, strict=True)}
    assert cells["Segments"] == ["100%", "–"]
    assert cells["Grasp types"] == ["75%", "–"]
    assert cells["Corrections"] == ["2", "–"]
