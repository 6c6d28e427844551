"""The ``segment-replay`` baseline, the desktop-sorting and the joint-space tasks end to end.

segment-replay keeps one demonstration's filtered segments (no GMM, no library): its circle must
follow that demonstration's own recorded path, not a fitted arc, its skill must round-trip
through JSON, and its grasp points must still follow the perceived objects. The sorting task
(Cui et al. 2024, §4.4) must succeed with both learners for a seed of our own, and the joint-space
motion task (§5) must track its get-ready and back-to-origin moves.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import json  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from keyframe_runs import fitted_skill, recorded_demos  # noqa: E402

from lfd_bench.demo.record import Demonstration  # noqa: E402
from lfd_bench.exceptions import InvalidSkillFileError  # noqa: E402
from lfd_bench.harness.trial import TrialSpec, run_trial, trial_seed  # noqa: E402
from lfd_bench.learners.base import load_skill, save_skill  # noqa: E402
from lfd_bench.suites.keyframe.learner.segmentation import arm_recording  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

SEED = 778
CIRCLE = "keyframe/draw-circle-v1"
SORTING = "keyframe/sort-desktop-v1"
REPLAY = "segment-replay"


def demos(task_id: str) -> tuple[Demonstration, ...]:
    return recorded_demos(task_id, SEED)


def skill(task_id: str, learner: str = REPLAY):
    return fitted_skill(task_id, learner, SEED)


def test_replay_keeps_the_recorded_path() -> None:
    """Every traced point of the left arm's circle segments is a sample of the replayed
    demonstration's cleaned stream (no smoothing into an arc)."""
    s = skill(CIRCLE)
    rec = arm_recording(demos(CIRCLE)[int(s.report["demo_replayed/left"])], "left")
    traced = [p for p in s.primitives["left"] if p.path == "trace"]
    assert len(traced) == 2  # A -> B and B -> C (Table 2)
    for p in traced:
        pts = np.array(p.points)
        d = np.min(np.linalg.norm(pts[:, None] - rec.pos[None], axis=2), axis=1)
        assert np.max(d) < 1e-9
        assert len(pts) > 20


def test_replay_skill_round_trips_and_refuses_a_bad_trace(tmp_path) -> None:
    task = get_task(CIRCLE)
    path = save_skill(skill(CIRCLE), REPLAY, task, tmp_path / "skill.json")
    again = load_skill(path, REPLAY, task)
    assert json.dumps(again.to_dict(), sort_keys=True) == json.dumps(
        skill(CIRCLE).to_dict(), sort_keys=True
    )
    doc = json.loads(path.read_text())
    seg = next(p for p in doc["skill"]["primitives"]["left"] if p["path"] == "trace")
    seg["quats"] = seg["quats"][:-1]
    path.write_text(json.dumps(doc))
    with pytest.raises(InvalidSkillFileError) as err:
        load_skill(path, REPLAY, task)
    assert "\n" not in str(err.value) and "quaternion" in str(err.value)


def test_replayed_circle_is_drawn() -> None:
    spec = TrialSpec(CIRCLE, REPLAY, skill(CIRCLE).to_dict(), 0, trial_seed(SEED, 0), "oracle")
    result, _ = run_trial(spec)
    assert result.success, result.failure


@pytest.mark.parametrize("learner", ["gmm-primitives", REPLAY])
def test_sorting_succeeds(learner: str) -> None:
    """Both hands grasp (the left sorts the cylinders, the right the cubes), the grasp points
    follow the randomised blocks, and C and D travel together."""
    task = get_task(SORTING)
    s = skill(SORTING, learner)
    grasps = {arm: [p.grasp for p in ps if p.grasp] for arm, ps in s.primitives.items()}
    assert grasps == {"left": ["cylinder_a", "cylinder_c"], "right": ["cube_b", "cube_d"]}
    spec = TrialSpec(SORTING, learner, s.to_dict(), 1, trial_seed(SEED, 1), task.perception,
                     task.position_noise)  # fmt: skip
    result, _ = run_trial(spec)
    assert result.success, result.failure
    assert result.metrics["placements"] == 4 and result.metrics["together_s"] > 0.5


def test_joint_space_motion_is_tracked() -> None:
    """Get ready and back to origin (Table 1) both run, in joint space, within the task's 2 mm
    (§5: 0.364 mm); the arms end where they started."""
    task_id = "keyframe/joint-space-motion-v1"
    s = skill(task_id, "gmm-primitives")
    spec = TrialSpec(task_id, "gmm-primitives", s.to_dict(), 0, trial_seed(SEED, 0), "oracle")
    result, _ = run_trial(spec)
    assert result.success, result.failure
    assert result.metrics["joint_space_moves"] == 2.0
    assert result.metrics["position_error_mm"] < 2.0
