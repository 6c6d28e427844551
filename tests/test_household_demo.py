"""The glove demonstrator of the household suite: streams, determinism, physics, forces, FK.

One lay-table demonstration is recorded once per module (about 6 CPU-seconds); the determinism
tests use a one-action script (the glass) on the same scene.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lfd_bench.demo.record import load_demonstration
from lfd_bench.exceptions import InvalidTaskFileError
from lfd_bench.suites.household import human_hand, sensors
from lfd_bench.suites.household.demonstrator import record_script, script_path
from lfd_bench.suites.household.script import load_glove_script, parse_glove_script
from lfd_bench.suites.household.streams import (
    CAMERA_HZ,
    CUTKOSKY,
    FORCE_HZ,
    GLOVE_HZ,
    TRACKER_HZ,
    TRANSMITTER_META,
)

TASK = "household/lay-table-v1"


@pytest.fixture(scope="module")
def scene():
    from lfd_bench.sim.scene import scene_for

    return scene_for(TASK)


@pytest.fixture(scope="module")
def demo(scene):
    return scene.demonstrator.record(scene, 0)


def _one_action(obj: str = "glass") -> dict:
    import tomllib

    raw = tomllib.loads(script_path(TASK).read_text(encoding="utf-8"))
    raw["action"] = [a for a in raw["action"] if a["object"] == obj]
    return raw


@pytest.fixture(scope="module")
def short_demos(scene):
    script = parse_glove_script(_one_action(), Path("glass-only.toml"))
    return [record_script(scene, script, seed) for seed in (3, 3, 4)]


def test_streams_have_the_contract_shapes_and_rates(demo, tmp_path):
    def rate(name: str) -> float:
        return 1.0 / float(np.median(np.diff(demo.stream(name).t)))

    assert demo.stream("glove/joints").x.shape[1] == 22
    assert demo.stream("glove/forces").x.shape[1] == 5
    assert demo.stream("tracker/wrist").x.shape[1] == 7
    assert demo.stream("camera/hand").x.shape[1] == 3
    assert rate("glove/joints") == pytest.approx(GLOVE_HZ, rel=1e-3)
    assert rate("glove/forces") == pytest.approx(FORCE_HZ, rel=1e-3)
    assert rate("tracker/wrist") == pytest.approx(TRACKER_HZ, rel=1e-3)
    assert rate("camera/hand") == pytest.approx(CAMERA_HZ, rel=1e-3)
    for name in ("plate", "saucer", "cup", "glass"):
        s = demo.stream(f"camera/object/{name}/pose")
        assert s.x.shape[1] == 7
        # Frames are missing (hidden by the hand), never off the camera's clock.
        k = s.t * CAMERA_HZ
        assert np.allclose(k, np.round(k), atol=1e-6)
        assert len(s.t) <= demo.duration * CAMERA_HZ + 1
        assert demo.stream(f"truth/object/{name}/pose").x.shape[1] == 7
    assert demo.stream("truth/fingertips").x.shape[1] == 15
    assert demo.stream("truth/glove").x.shape[1] == 22
    actions = demo.meta["truth/actions"]
    assert [a["object"] for a in actions] == ["plate", "saucer", "cup", "glass"]
    for a in actions:
        assert a["grasp_type"] in CUTKOSKY
        assert a["t_grasp"] < a["t_contact_table"] <= a["t_release"]
    hidden = []
    for a in actions:
        seen = demo.stream(f"camera/object/{a['object']}/pose").t
        held = (seen > a["t_grasp"]) & (seen < a["t_release"])
        hidden.append(held.sum() < (a["t_release"] - a["t_grasp"]) * CAMERA_HZ - 1)
    assert any(hidden), "the hand never hid an object it held"
    assert len(demo.meta[TRANSMITTER_META]) == 3
    back = load_demonstration(demo.save(tmp_path / "d.npz"))
    assert set(back.streams) == set(demo.streams)


def test_the_same_seed_gives_the_same_demonstration_another_differs(short_demos):
    a, b, c = short_demos
    for name in a.streams:
        assert np.array_equal(a.stream(name).x, b.stream(name).x), name
    assert not np.allclose(a.stream("truth/wrist").x[-1], c.stream("truth/wrist").x[-1])
    assert not np.array_equal(a.stream("glove/joints").x[:50], c.stream("glove/joints").x[:50])


@pytest.mark.parametrize("obj", ["plate", "saucer", "cup", "glass"])
def test_every_object_reaches_its_place_upright_in_the_physics(demo, obj):
    action = next(a for a in demo.meta["truth/actions"] if a["object"] == obj)
    pose = demo.stream(f"truth/object/{obj}/pose").x
    start, end = pose[0], pose[-1]
    assert np.linalg.norm(np.array(action["target"]) - start[:3]) > 0.2
    assert np.linalg.norm(end[:2] - start[:2]) > 0.2, "the object did not move"
    assert np.linalg.norm(end[:3] - np.array(action["target"])) < 0.03
    w, x, y, _ = end[3:]
    tilt = np.degrees(np.arccos(np.clip(1 - 2 * (x * x + y * y), -1, 1)))
    assert tilt < 10.0


def test_the_person_lays_the_table_by_the_tasks_own_criterion(demo):
    """The demonstration's own result is judged by the task's predicate on the settled items
    (the cup's contact with its saucer included): all four pieces placed, task done."""
    assert all(a["placed"] for a in demo.meta["truth/actions"])
    assert demo.meta["task_success"] is True, demo.meta["task_failure"]


def test_letting_go_leaves_the_cup_where_it_was_set_down(demo):
    """The release does not sweep the cup: it ends within 1.5 cm of where the person aimed it
    (opening the four fingers while the thumb stayed on the near wall pushed it 3 cm across
    the saucer) and on the saucer as the task's criterion says (centres within 1.5 cm)."""
    cup = next(a for a in demo.meta["truth/actions"] if a["object"] == "cup")
    end = demo.stream("truth/object/cup/pose").x[-1, :3]
    assert np.linalg.norm(end[:2] - np.array(cup["target"])[:2]) < 0.015
    saucer = demo.stream("truth/object/saucer/pose").x[-1, :3]
    assert np.linalg.norm(end[:2] - saucer[:2]) < 0.015


def _placed(demo):
    return [a for a in demo.meta["truth/actions"] if a["placed"]]


def test_fingertip_forces_show_a_plateau_and_a_peak_at_the_landing(demo):
    f = demo.stream("glove/forces")
    total = f.x.sum(axis=1)
    placed = _placed(demo)
    assert placed, "no object was placed"
    for a in placed:
        hold = (f.t > a["t_grasp"] + 0.6) & (f.t < a["t_contact_table"] - 0.3)
        plateau = total[hold]
        assert np.median(plateau) > 1.0, a["object"]
        # Static grasp (Fig. 2 upper): held all the way, without large swings.
        assert plateau.min() > 0.3 * plateau.max(), a["object"]
        spread = np.percentile(plateau, 90) - np.percentile(plateau, 10)
        assert spread < 0.8 * np.median(plateau), a["object"]
    # External forces (Fig. 2 lower): the landing is a peak over the force just before, in the
    # fingertip forces the physics gives. Not asserted on the glove's FSR readings: they
    # saturate at 10-20 N (sensors.FSR_SATURATION_N), which the plate's rim pinch (about 22 N a
    # finger) already reaches before it lands, and which flattens the others' peaks too (the
    # learner's put-down detection on the readings: tests/test_household_analysis.py).
    truth = demo.stream("truth/forces")
    sums = truth.x.sum(axis=1)
    for a in placed:
        before = (truth.t > a["t_contact_table"] - 0.4) & (truth.t < a["t_contact_table"] - 0.05)
        near = (truth.t >= a["t_contact_table"]) & (truth.t < a["t_contact_table"] + 0.35)
        assert sums[near].max() > 1.3 * np.median(sums[before]), a["object"]


def test_no_force_while_the_hand_is_empty(demo):
    f = demo.stream("truth/forces")
    first = demo.meta["truth/actions"][0]["t_grasp"]
    assert np.all(f.x[f.t < first - 1.0] == 0.0)


def test_hand_kinematics_match_the_simulated_fingertips(demo):
    glove = demo.stream("truth/glove").x
    wrist = demo.stream("truth/wrist").x
    sim = demo.stream("truth/fingertips").x.reshape(-1, 5, 3)
    fk = human_hand.fingertip_positions(glove, wrist)
    assert np.abs(fk - sim).max() < 1e-3
    palm = human_hand.palm_pose(wrist[100])
    assert palm.shape == (7,)
    assert np.linalg.norm(palm[:3] - wrist[100, :3]) == pytest.approx(
        np.linalg.norm(human_hand.PALM_CENTRE), abs=1e-9
    )


def test_measured_glove_differs_from_the_truth_by_a_few_degrees(demo):
    err = demo.stream("glove/joints").x - demo.stream("truth/glove").x
    spread = np.degrees(np.abs(err).mean())
    assert 0.5 < spread < 10.0


@pytest.mark.parametrize("grasp", ["claw", "platform"])
def test_an_unknown_grasp_type_is_one_line_naming_the_valid_ones(grasp):
    raw = _one_action()
    raw["action"][0]["grasp"] = grasp
    with pytest.raises(InvalidTaskFileError) as err:
        parse_glove_script(raw, Path("bad.toml"))
    msg = str(err.value)
    assert "\n" not in msg and grasp in msg
    for valid in human_hand.GRASP_TYPES:
        assert valid in msg


def test_shipped_scripts_parse():
    for task in (TASK, "household/unpack-groceries-v1"):
        script = load_glove_script(script_path(task))
        assert script.task == task
        assert all(a.grasp in CUTKOSKY for a in script.actions)


def test_tracker_distortion_is_static_and_grows_with_distance():
    field = sensors.FieldDistortion.draw(np.zeros(3), np.random.default_rng(1))
    near = np.random.default_rng(2).uniform(-0.6, 0.6, (400, 3))
    far = near / np.linalg.norm(near, axis=1, keepdims=True) * 2.2
    dp_near, dr_near = field.error(near)
    dp_far, _ = field.error(far)
    assert np.array_equal(dp_near, field.error(near)[0])
    assert np.linalg.norm(dp_near, axis=1).max() <= sensors.NEAR_ERROR_M * 1.5
    assert np.degrees(np.linalg.norm(dr_near, axis=1)).max() <= sensors.NEAR_ERROR_DEG * 1.5
    assert np.linalg.norm(dp_far, axis=1).mean() > 2 * np.linalg.norm(dp_near, axis=1).mean()


def test_fingertip_sensors_saturate_and_read_normal_force_only():
    t = np.linspace(0.0, 2.0, 201)
    force = np.where(t[:, None] > 0.5, 60.0, 0.0) * np.ones((1, 5))
    out = sensors.fingertip_forces(t, force, t, np.random.default_rng(0))
    assert out[t < 0.4].max() == 0.0
    assert out[t > 1.0].max() <= sensors.FSR_SATURATION_N[1]
    assert out[t > 1.0].min() > 0.5 * sensors.FSR_SATURATION_N[0]


# -- unpacking the groceries ------------------------------------------------------------------

UNPACK = "household/unpack-groceries-v1"


@pytest.fixture(scope="module")
def groceries_scene():
    from lfd_bench.sim.scene import scene_for

    return scene_for(UNPACK)


@pytest.fixture(scope="module")
def groceries(groceries_scene):
    # A seed of our own (not the frozen paper seed): about 4 CPU-seconds.
    return groceries_scene.demonstrator.record(groceries_scene, 11)


def test_the_person_unpacks_the_groceries_by_the_tasks_own_criterion(groceries):
    """Can, box and jar taken out of the tray and stood upright on the shelf, by contact and
    friction (the carry goes round the cupboard's side panel: straight across it knocked every
    item out of the hand)."""
    assert groceries.meta["task_success"], groceries.meta["task_failure"]
    assert [a["placed"] for a in groceries.meta["truth/actions"]] == [True, True, True]


def test_a_box_is_as_wide_as_its_faces_reach_along_the_approach(groceries_scene):
    from lfd_bench.suites.household.demonstrator import stage_of

    stage = stage_of(groceries_scene)
    # hh_box: 6 cm deep along its x, 14 cm wide along y; all round, its half-diagonal. Measured
    # as the box stands now (a demonstration recorded on this scene may have turned it).
    rot = stage.object_pose("box").rotation
    yaw = float(np.arctan2(rot[1, 0], rot[0, 0]))
    for heading in (0.0, np.pi / 2, 1.0):
        c, s = abs(np.cos(heading - yaw)), abs(np.sin(heading - yaw))
        assert stage.size("box", heading)[0] == pytest.approx(0.03 * c + 0.07 * s, abs=1e-3)
    assert stage.size("box", yaw)[0] == pytest.approx(0.03, abs=1e-3)
    assert stage.size("box")[0] == pytest.approx(np.hypot(0.03, 0.07), abs=1e-3)
    assert stage.size("can", 0.0)[0] == pytest.approx(0.033, abs=1e-3)


def test_a_place_via_point_must_be_three_numbers():
    import tomllib

    raw = tomllib.loads(script_path(UNPACK).read_text(encoding="utf-8"))
    script = parse_glove_script(raw, Path("ok.toml"))
    assert all(a.place.via is not None for a in script.actions)
    raw["action"][0]["place"]["via"] = [1.0, 2.0]
    with pytest.raises(InvalidTaskFileError, match="via"):
        parse_glove_script(raw, Path("bad.toml"))
