"""The ``features`` localiser (find_object_2d analogue) on the keyframe desk, with sensor noise.

One compiled item-picking scene serves most tests: the head Kinect2's colour image (blurred,
noisy) and its Kinect-class noisy depth, the 4 cm cube and cylinder with their printed labels.
A placement is localised in ~1-2 s (SIFT on 1920 x 1080), so each test looks at few of them.
Most tests leave the camera's calibration error out, so that they measure the pipeline under
the sensors' noise: tolerances are a few times what was measured so (paper split, 20 trials:
mean 0.31 mm, worst 0.64 mm; heading worst 2.7 degrees), and a wrong label, a mirrored template
or a lost top-face correction is off by centimetres. One test checks the error with the
calibration error (2 mm, 0.2 degrees RMS) in the band it gives.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import dataclasses  # noqa: E402

import cv2  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lfd_bench.geometry import Pose  # noqa: E402
from lfd_bench.harness.trial import PERCEPTION, prepare, stream, trial_seed  # noqa: E402
from lfd_bench.perception import features, textures  # noqa: E402
from lfd_bench.perception.localize import get_perception, pose_errors  # noqa: E402
from lfd_bench.sim.scene import Scene, scene_for  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

TASK = "keyframe/pick-items-v1"
SEED = 20240301  # the keyframe suite's paper seed
POSITION_TOLERANCE_MM = 3.0
YAW_TOLERANCE_DEG = 6.0


@pytest.fixture(scope="module")
def scene() -> Scene:
    return scene_for(TASK)


@pytest.fixture(scope="module")
def perception(scene: Scene) -> features.FeaturePerception:
    """Sensor noise on (colour and depth), calibration exact."""
    p = features.FeaturePerception(calibration=None)
    p.prepare(scene)
    return p


def _at_trial(scene: Scene, trial: int) -> np.random.Generator:
    seed = trial_seed(SEED, trial)
    prepare(scene, seed)
    return stream(seed, PERCEPTION)


def test_shipped_labels_are_the_generators() -> None:
    for stem, seed in textures.LABELS.items():
        shipped = cv2.imread(str(textures.texture_dir() / f"{stem}.png"), cv2.IMREAD_COLOR)
        assert shipped is not None, stem
        np.testing.assert_array_equal(
            cv2.cvtColor(shipped, cv2.COLOR_BGR2RGB), textures.label_image(seed)
        )


def test_labels_differ_and_are_read_from_the_model(scene: Scene, perception) -> None:
    templates = perception._templates[id(scene.model)]
    assert set(templates) == {"cube", "cylinder"}
    assert templates["cube"].key != templates["cylinder"].key
    for t in templates.values():
        assert len(t.keypoints) >= 20
        assert t.face.pos[2] == pytest.approx(0.0202)  # the top face, 2 cm + the label's 0.2 mm


@pytest.mark.parametrize("trial", [0, 5, 13])
def test_finds_each_block_within_millimetres(scene: Scene, perception, trial: int) -> None:
    rng = _at_trial(scene, trial)
    found = perception.localize(scene, rng)
    assert set(found) == {"cube", "cylinder"}
    errors = pose_errors(scene, found)
    for name in found:
        assert errors[f"pose_error_mm/{name}"] < POSITION_TOLERANCE_MM, (name, errors)
    assert errors["yaw_error_deg/cube"] < YAW_TOLERANCE_DEG
    assert found["cylinder"].quat == pytest.approx([1.0, 0.0, 0.0, 0.0])  # round: no heading


def test_calibration_error_dominates_as_on_a_real_robot(scene: Scene) -> None:
    """With the default errors (a run's calibration drawn from its seed) the error is the
    calibration's few millimetres: not the pipeline's sub-millimetre, not absurd."""
    means = []
    for run in (1, 2):
        p = get_perception("features", calibration_seed=run)
        assert isinstance(p, features.FeaturePerception) and p.calibration_offset is not None
        errors = []
        for trial in (0, 7):
            found = p.localize(scene, _at_trial(scene, trial))
            errors += [v for k, v in pose_errors(scene, found).items() if "pose_error_mm" in k]
        assert len(errors) == 4 and max(errors) < 12.0, errors
        means.append(float(np.mean(errors)))
    assert np.mean(means) > 0.7, means  # more than the exact camera's ~0.3 mm


def test_tells_the_cube_from_the_cylinder(scene: Scene, perception) -> None:
    """Swap the blocks' places: each name follows its own label, not where it was demonstrated
    (a size- or place-based rule would keep the demonstrated roles and be ~8 cm off)."""
    rng = _at_trial(scene, 2)
    cube, cylinder = scene.object_pose("cube"), scene.object_pose("cylinder")
    scene.set_object_pose("cube", Pose(cylinder.pos, cube.quat))
    scene.set_object_pose("cylinder", Pose(cube.pos, cylinder.quat))
    mujoco.mj_forward(scene.model, scene.data)
    found = perception.localize(scene, rng)
    for name in ("cube", "cylinder"):
        error = np.linalg.norm(found[name].pos - scene.object_pose(name).pos) * 1000
        assert error < POSITION_TOLERANCE_MM, (name, error)


def test_out_of_view_is_not_found(scene: Scene, perception) -> None:
    rng = _at_trial(scene, 1)
    far = scene.object_pose("cylinder")
    scene.set_object_pose("cylinder", Pose(far.pos + np.array([3.0, 0.0, 0.0]), far.quat))
    mujoco.mj_forward(scene.model, scene.data)
    found = perception.localize(scene, rng)
    assert "cylinder" not in found
    assert np.linalg.norm(found["cube"].pos - scene.object_pose("cube").pos) < 0.003


def test_hidden_label_is_not_found(scene: Scene, perception) -> None:
    """The cylinder stood on the cube hides the cube's label: the cube is not found (no guess
    at its place), and the cylinder is found where it now is, 4 cm higher."""
    rng = _at_trial(scene, 3)
    cube = scene.object_pose("cube")
    scene.set_object_pose("cylinder", Pose(cube.pos + np.array([0.0, 0.0, 0.04]), cube.quat))
    mujoco.mj_forward(scene.model, scene.data)
    found = perception.localize(scene, rng)
    assert "cube" not in found
    assert np.linalg.norm(found["cylinder"].pos - scene.object_pose("cylinder").pos) < 0.003


def test_depth_that_contradicts_the_match_is_rejected(scene: Scene, perception) -> None:
    """Something nearer over half the label (an arm passing over it) leaves no trusted height."""
    rng = _at_trial(scene, 4)
    colour, view = perception.view(scene, rng)
    templates = perception._templates[id(scene.model)]
    grey = cv2.cvtColor(colour, cv2.COLOR_RGB2GRAY)
    counts = {t.key: 1 for t in templates.values()}
    matches = features.match_labels(grey, list(templates.values()), perception.detector, counts)
    cube = templates["cube"]
    match = next(m for m in matches if m.key == cube.key)
    assert features.place_label(match, cube, view) is not None
    centre = view.to_depth_px(match.project(np.array([[63.5, 63.5]])))[0]
    covered = view.depth.copy()
    rows = slice(0, int(round(centre[1])))  # everything above the label's centre row
    covered[rows] = np.where(covered[rows] > 0, covered[rows] - 0.15, 0.0)
    assert features.place_label(match, cube, dataclasses.replace(view, depth=covered)) is None


def test_two_identical_labels_take_their_roles() -> None:
    """Two cubes with one label: both instances are found (image -> template matching keeps
    the copies from spoiling each other's ratio test) and take the roles of the demonstration
    blocks they stand nearest."""
    task = get_task(TASK)
    cube = task.object("cube")
    twin = dataclasses.replace(
        cube, name="cube_b", pos=(cube.pos[0] - 0.03, cube.pos[1] - 0.1, cube.pos[2])
    )
    two = Scene(dataclasses.replace(task, objects=(*task.objects, twin)))
    prepare(two, trial_seed(SEED, 6))
    p = features.FeaturePerception(calibration=None)
    found = p.localize(two, stream(trial_seed(SEED, 6), PERCEPTION))
    assert set(found) == {"cube", "cube_b", "cylinder"}
    for name in found:
        error = np.linalg.norm(found[name].pos - two.object_pose(name).pos) * 1000
        assert error < POSITION_TOLERANCE_MM, (name, error)
