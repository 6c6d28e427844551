"""Videos show what happened, including a trial whose plan failed (the scene and the reason)."""

from __future__ import annotations

import os

import cv2
import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

from lfd_bench.exceptions import PlanningError  # noqa: E402
from lfd_bench.harness.media import write_video  # noqa: E402
from lfd_bench.harness.trial import TrialSpec  # noqa: E402
from lfd_bench.learners.base import register  # noqa: E402

PICK = "kinesthetic/pick-place-block-v1"
REASON = "no way round the block"


class _Unplannable:
    """A skill that never finds a plan: what a learner meets when a placement is out of reach."""

    def plan(self, estimates, ctx, rng):
        raise PlanningError(REASON)

    def to_dict(self):
        return {}


@register("test-unplannable")
class _UnplannableLearner:
    name = "test-unplannable"

    def fit(self, demos, task):
        return _Unplannable()

    def skill_from_dict(self, data, task):
        return _Unplannable()


def _frames(path) -> list[np.ndarray]:
    cap = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        frames.append(frame)
    cap.release()
    return frames


def test_a_failed_plan_still_gives_a_video_of_the_scene_with_the_reason(tmp_path):
    spec = TrialSpec(PICK, "test-unplannable", {}, 0, 123, "oracle")
    path, result = write_video(spec, tmp_path / "t.mp4")
    assert not result.success and REASON in result.failure
    frames = _frames(path)
    assert len(frames) >= 25, "a video of a failed plan needs frames, not an empty container"
    # The frame shows the scene (many colours), with the red caption drawn on it.
    frame = frames[-1]
    assert len(np.unique(frame.reshape(-1, 3) // 32, axis=0)) > 10
    red = (frame[..., 2] > 180) & (frame[..., 1] < 90) & (frame[..., 0] < 90)
    assert red[:200].sum() > 200, "the failure caption is missing"


def test_plots_of_any_learner_show_the_trial_even_when_its_plan_failed(tmp_path):
    from lfd_bench.harness.media import write_trial_plots

    spec = TrialSpec(PICK, "test-unplannable", {}, 0, 123, "oracle")
    paths = write_trial_plots(spec, tmp_path)
    assert [p.name for p in paths] == ["joints.png", "paths.png"]
    for path in paths:
        image = cv2.imread(str(path))
        assert image is not None and image.shape[0] > 300


def test_run_plots_writes_the_trial_figures_and_the_suites_own(tmp_path):
    from test_cli import cli

    proc = cli("run", PICK, "--learner", "waypoint-replay", "--trials", "1",
               "--out", str(tmp_path / "r"), "--plots", str(tmp_path / "p"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    written = sorted(p.name for p in (tmp_path / "p").glob("*.png"))
    assert {"joints.png", "paths.png"} <= set(written) and len(written) > 2, written
