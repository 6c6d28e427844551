"""The keyframe suite's motion-capture demonstrator: visibility, noise, derived signals, format.

Cui et al. (2024), §4.1-§4.2, Fig. 2-3: a person wearing 18 markers, eight cameras, keyframes
marked by closing the middle finger. Recordings are made once per module (a few seconds each).
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from lfd_bench.demo.demonstrators import get_demonstrator
from lfd_bench.demo.record import load_demonstration
from lfd_bench.exceptions import InvalidTaskFileError
from lfd_bench.suites.keyframe import mocap
from lfd_bench.suites.keyframe.demonstrator import (
    Performance,
    capture,
    on_clock,
    record_script,
    script_path,
)
from lfd_bench.suites.keyframe.learner.keyframes import detect_jaw_events, detect_keyframes
from lfd_bench.suites.keyframe.person import ARMS, MARKERS, pose_arm, torso_capsules
from lfd_bench.suites.keyframe.script import load_mocap_script

ROOT = Path(__file__).resolve().parents[1]
CIRCLE = ROOT / "scripted_demos/keyframe/draw-circle-v1.toml"
PICKING = ROOT / "scripted_demos/keyframe/pick-items-v1.toml"


@pytest.fixture(scope="module")
def circle():
    return record_script(CIRCLE, 0)


@pytest.fixture(scope="module")
def picking():
    return record_script(PICKING, 3)


def _still(n: int, pos: dict[str, list[float]], rot: dict[str, np.ndarray]) -> Performance:
    """A person holding both hands still for ``n`` frames, fingers open, nothing on the table."""
    t = np.arange(n) / mocap.FRAME_HZ
    return Performance(
        t=t,
        pos={a: np.tile(pos[a], (n, 1)) for a in ARMS},
        rot={a: np.tile(rot[a], (n, 1, 1)) for a in ARMS},
        angle_deg={a: np.full(n, 80.0) for a in ARMS},
        jaw_m={a: np.full(n, 0.09) for a in ARMS},
        objects={},
        object_size={},
        keyframes={a: [] for a in ARMS},
        jaw_events={a: [] for a in ARMS},
        speed=1.0,
    )


def test_marker_behind_own_arm_is_a_gap_and_one_in_view_is_measured():
    # The left hand out in front, its back turned towards the person: the left upper arm,
    # forearm and torso stand between the back-of-hand marker and the cameras.
    still = _still(
        20,
        {"left": [0.45, -0.45, -0.3], "right": [-0.3, -0.4, -0.3]},
        # right: fingers forward, back of the hand up (columns: the hand's x, y, z)
        {"left": np.eye(3), "right": np.array([[-1.0, 0, 0], [0, 0, -1], [0, -1, 0]])},
    )
    cap = capture(still, mocap.true_calibration(), np.random.default_rng(0))
    hidden, open_view = "left_hand_back", "left_shoulder"
    assert np.all(cap.cameras[hidden] < mocap.MIN_CAMERAS)
    assert np.all(np.isnan(cap.markers[hidden]))
    # it is the body that hides it, not the cameras' field of view
    posed = pose_arm(
        "left", still.pos["left"], still.rot["left"], still.angle_deg["left"], still.jaw_m["left"]
    )
    assert np.all(mocap.cameras_seeing({hidden: posed.markers[hidden]}, [])[hidden] >= 6)
    assert np.all(cap.cameras[open_view] == len(mocap.CAMERAS))
    err = np.linalg.norm(cap.markers[open_view] - cap.truth_markers[open_view], axis=1)
    assert np.all(err < 0.001)
    assert np.all(err > 0.0)  # measured, with noise: not the truth copied
    # a hand whose rigid markers are hidden has no pose at those frames
    assert np.all(np.isnan(cap.ee["left"]))
    assert not np.isnan(cap.ee["right"]).any()


def test_torso_hides_a_marker_on_the_chest_from_the_cameras_behind_the_person():
    n = 5
    occluders = torso_capsules(n)
    on_chest = {"m": np.tile([0.0, -0.105, -0.3], (n, 1))}
    for cam in mocap.CAMERAS:
        seen = mocap.cameras_seeing(on_chest, occluders, cam[None])["m"]
        assert np.all(seen == (0 if cam[1] > 0.0 else 1)), cam
    in_front = {"m": np.tile([0.0, -0.5, -0.3], (n, 1))}
    assert np.all(mocap.cameras_seeing(in_front, occluders)["m"] == len(mocap.CAMERAS))


def test_marker_on_skin_facing_the_floor_is_seen_by_no_overhead_camera():
    marker = {"m": np.tile([0.0, -0.5, -0.3], (3, 1))}
    down = {"m": np.tile([0.0, 0.0, -1.0], (3, 1))}
    up = {"m": np.tile([0.0, 0.0, 1.0], (3, 1))}
    assert np.all(mocap.cameras_seeing(marker, [], normals=down)["m"] == 0)
    assert np.all(mocap.cameras_seeing(marker, [], normals=up)["m"] == len(mocap.CAMERAS))


def _angle_deg(q: np.ndarray, r: np.ndarray) -> np.ndarray:
    return 2 * np.degrees(np.arccos(np.clip(np.abs(np.sum(q * r, axis=1)), 0.0, 1.0)))


@pytest.mark.parametrize("arm", ARMS)
def test_derived_ee_pose_is_within_a_few_mm_and_a_degree_of_truth(circle, arm):
    ee = on_clock(circle, f"ee/{arm}")
    truth = circle.stream(f"truth/ee/{arm}").x
    ok = ~np.isnan(ee[:, 0])
    assert ok.mean() > 0.9
    pos_err = np.linalg.norm(ee[ok, :3] - truth[ok, :3], axis=1)
    rot_err = _angle_deg(ee[ok, 3:], truth[ok, 3:])
    assert pos_err.mean() < 0.003 and pos_err.max() < 0.005
    assert rot_err.mean() < 1.0 and rot_err.max() < 2.0
    assert pos_err.mean() > 1e-4  # calibration and noise are there


def test_ee_pose_follows_the_script_through_a_b_c(circle):
    truth = circle.stream("truth/ee/left").x[:, :3] * 1000.0
    a, b = np.array([556.348, -550.542, -99.134]), np.array([306.235, -601.328, 105.782])
    assert np.min(np.linalg.norm(truth - a, axis=1)) < 8.0  # via-point jitter: a few mm
    assert np.min(np.linalg.norm(truth - b, axis=1)) < 8.0


@pytest.mark.parametrize("which", ["circle", "picking"])
def test_keyframes_detected_from_recorded_finger_angle_match_script(which, request):
    demo = request.getfixturevalue(which)
    hz = demo.meta["frame_hz"]
    for arm in ARMS:
        angle = on_clock(demo, f"finger_angle/{arm}")
        found = [k.time for k in detect_keyframes(angle, hz)]
        scripted = demo.meta[f"truth/keyframes/{arm}"]
        assert len(found) == len(scripted), (arm, found, scripted)
        assert np.all(np.abs(np.array(found) - np.array(scripted)) < 0.1)
    counts = {arm: len(demo.meta[f"truth/keyframes/{arm}"]) for arm in ARMS}
    assert counts == ({"left": 3, "right": 0} if which == "circle" else {"left": 6, "right": 6})


def test_finger_angle_is_measured_from_markers_not_copied(picking):
    measured = on_clock(picking, "finger_angle/right")
    truth = picking.stream("truth/finger_angle/right").x
    ok = ~np.isnan(measured)
    assert 0.0 < np.abs(measured[ok] - truth[ok]).mean() < 1.0
    # a gap in the middle finger's marker is a gap in the angle
    middle = on_clock(picking, "marker/right_middle_tip")
    assert np.all(np.isnan(measured[np.isnan(middle[:, 0])]))
    t = picking.stream("truth/finger_angle/right").t
    gestures = np.array(picking.meta["truth/keyframes/right"])
    held = np.min(np.abs(t[:, None] - gestures[None, :]), axis=1) > 0.35
    assert np.all((truth[held] > 70.0) & (truth[held] < 90.0))  # Fig. 2: 80 +/- 10 deg
    assert truth.min() < 26.0


def test_jaw_closes_on_the_blocks_at_the_scripted_grasps(picking):
    jaw = on_clock(picking, "jaw/right")
    events = detect_jaw_events(jaw, picking.meta["frame_hz"], close_below=0.07, open_above=0.08)
    scripted = picking.meta["truth/jaw_events/right"]
    assert [e.kind for e in events] == [kind for _, kind, _ in scripted]
    for e, (t, _, _) in zip(events, scripted, strict=True):
        assert abs(e.time - t) < 0.4
    assert not detect_jaw_events(
        on_clock(picking, "jaw/left"), 100.0, close_below=0.07, open_above=0.08
    )


def test_same_seed_same_recording_other_seed_differs(circle):
    again = record_script(CIRCLE, 0)
    other = record_script(CIRCLE, 1)
    assert sorted(again.streams) == sorted(circle.streams)
    for name, s in circle.streams.items():
        np.testing.assert_array_equal(again.streams[name].x, s.x)
        np.testing.assert_array_equal(again.streams[name].t, s.t)
    assert again.meta == circle.meta
    a, b = circle.stream("ee/left"), other.stream("ee/left")
    assert len(a.t) != len(b.t) or not np.allclose(a.x, b.x)
    assert circle.meta["truth/keyframes/left"] != other.meta["truth/keyframes/left"]


def test_saved_recording_round_trips_through_the_loader(circle, tmp_path):
    loaded = load_demonstration(circle.save(tmp_path / "circle.npz"))
    assert (loaded.task, loaded.demonstrator, loaded.seed) == (
        "keyframe/draw-circle-v1",
        "mocap-human",
        0,
    )
    assert sorted(loaded.streams) == sorted(circle.streams)
    for name, s in circle.streams.items():
        np.testing.assert_array_equal(loaded.streams[name].x, s.x)
    assert loaded.meta["truth/keyframes/left"] == circle.meta["truth/keyframes/left"]
    np.testing.assert_array_equal(on_clock(loaded, "ee/left"), on_clock(circle, "ee/left"))


def test_streams_measured_and_truth_are_kept_apart(picking):
    names = set(picking.streams)
    measured = {n for n in names if not n.startswith("truth/")}
    expected = {f"marker/{m}" for m in MARKERS} | {
        f"{kind}/{arm}" for kind in ("ee", "finger_angle", "jaw") for arm in ARMS
    }
    assert measured <= expected and len(measured) >= len(expected) - 2
    assert {f"truth/ee/{arm}" for arm in ARMS} <= names
    assert not any("truth" in n for n in measured)
    assert all(k.startswith("truth/") for k in picking.meta if "keyframe" in k or "jaw" in k)
    for arm in ARMS:
        assert picking.stream(f"ee/{arm}").x.shape[1] == 7
        assert picking.stream(f"truth/ee/{arm}").x.shape == (picking.meta["frames"], 7)
    # measured markers are not the truth copied (noise, calibration)
    m = picking.stream("marker/left_shoulder")
    truth = picking.stream("truth/marker/left_shoulder").x[np.rint(m.t * 100).astype(int)]
    assert 0.0 < np.abs(m.x - truth).max() < 0.005


def test_registered_demonstrator_counts_and_records_by_seed(circle):
    person = get_demonstrator("mocap-human")
    task = SimpleNamespace(script_id="keyframe/draw-circle-v1")
    assert person.count(task) == load_mocap_script(CIRCLE).demonstrations == 5
    # the shipped script (a checkout's, or the wheel's copy under lfd_bench/_data)
    assert script_path(task.script_id).read_bytes() == CIRCLE.read_bytes()
    person.check_script(SimpleNamespace(script_id="keyframe/pick-items-v1"))
    # the pipeline hands record() demonstration k's seed (demo_seed); it is the person's
    demo = person.record(SimpleNamespace(task=task), 0)
    np.testing.assert_array_equal(demo.stream("ee/left").x, circle.stream("ee/left").x)
    assert "marker gap" in person.summary(demo) or "gaps" in person.summary(demo)


GOOD_VIA = "pos = [1.0, 2.0, 3.0]\neuler = [0.0, 0.0, 0.0]\nduration = 0.0\n"
HEAD = 'task = "keyframe/x-v1"\ndemonstrator = "mocap-human"\nversion = 1\n'


@pytest.mark.parametrize(
    ("text", "says"),
    [
        (HEAD + "[[left]]\n" + GOOD_VIA, "'right' needs at least one via point"),
        (HEAD + "[[left]]\neuler = [0, 0, 0]\nduration = 1\n[[right]]\n" + GOOD_VIA, "'pos'"),
        (HEAD + "[[left]]\n" + GOOD_VIA + "speed = 2\n[[right]]\n" + GOOD_VIA, "unknown fields"),
        (HEAD + "[[left]]\n" + GOOD_VIA + 'grasp = "cube"\n[[right]]\n' + GOOD_VIA, "cube"),
        (
            HEAD + "[[left]]\n" + GOOD_VIA + "[[left]]\n" + GOOD_VIA + "[[right]]\n" + GOOD_VIA,
            "'duration' must be > 0",
        ),
        (HEAD.replace("mocap-human", "observed-human") + "[[left]]\n" + GOOD_VIA, "mocap-human"),
        (
            HEAD + "demonstrations = 0\n[[left]]\n" + GOOD_VIA + "[[right]]\n" + GOOD_VIA,
            "demonstrations",
        ),
        (HEAD + "[[left]\n", "malformed TOML"),
    ],
)
def test_malformed_script_gives_one_line_error(tmp_path, text, says):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InvalidTaskFileError) as info:
        load_mocap_script(path)
    message = str(info.value)
    assert says in message and "\n" not in message and str(path) in message
    with pytest.raises(InvalidTaskFileError):
        record_script(path, 0)


def _cameras_seeing_dense(markers, occluders, cameras=mocap.CAMERAS, normals=None):
    """The visibility test without the bounding-sphere cull: every ray against every capsule
    (the implementation before the cull), as the reference the culled one must equal."""
    names = list(markers)
    p = np.stack([markers[n] for n in names], axis=1)[:, :, None, :]
    cam = np.broadcast_to(cameras[None, None], (p.shape[0], len(names), len(cameras), 3))
    ray = p - cam
    dist = np.linalg.norm(ray, axis=-1)
    axis = mocap.WORK_CENTRE - cameras
    axis = axis / np.linalg.norm(axis, axis=1, keepdims=True)
    in_view = np.sum(ray * axis, -1) >= np.cos(np.radians(mocap.HALF_FOV_DEG)) * dist
    if normals is not None:
        nrm = np.stack([normals[n] for n in names], axis=1)[:, :, None, :]
        in_view &= -np.sum(ray * nrm, -1) >= -np.sin(np.radians(mocap.BEYOND_HORIZON_DEG)) * dist
    blocked = mocap._hits_box(p, cam, *mocap.TABLE_BOX)
    for cap in occluders:
        ignore = np.array([mocap._ignored(m, cap.name) for m in names])[None, :, None]
        d = mocap._segment_distance(p, cam, cap.a[:, None, None, :], cap.b[:, None, None, :])
        blocked |= (d < cap.radius) & ~ignore
    counts = np.sum(in_view & ~blocked, axis=-1)
    return {n: counts[:, i] for i, n in enumerate(names)}


@pytest.mark.parametrize("primitive", [0, 6, 13])
def test_culled_visibility_equals_every_ray_against_every_capsule(primitive, monkeypatch):
    """The bounding-sphere cull only skips exact tests that cannot hit: on a real take's
    markers, skin normals and body capsules, the counts equal the dense test's exactly."""
    from lfd_bench.suites.keyframe import action_layer

    calls = []
    culled = mocap.cameras_seeing

    def both(markers, occluders, cameras=mocap.CAMERAS, normals=None, **kw):
        got = culled(markers, occluders, cameras, normals, **kw)
        want = _cameras_seeing_dense(markers, occluders, cameras, normals)
        for name in want:
            np.testing.assert_array_equal(got[name], want[name], err_msg=name)
        unoccluded = _cameras_seeing_dense(markers, [], cameras, normals)
        calls.append(sum(int(np.sum(unoccluded[n] - want[n])) for n in want))
        return got

    monkeypatch.setattr(mocap, "cameras_seeing", both)
    spec = action_layer.load_action_script()
    action_layer.record_take(spec, primitive, 5)
    assert calls and sum(calls) > 0  # the body did hide markers from cameras
