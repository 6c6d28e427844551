"""The keyframe suite end to end: mocap demonstrations -> gmm-primitives skill -> trials.

Cui et al. (2024): the fitted skill must redraw the demonstrated circle (§5.1) within a few mm,
and the picking skill's grasp points must follow the blocks wherever they are perceived (Table
7: B3 and F3 are moved to the objects' positions). Trials repeat exactly for one seed, and a
corrupt skill file is refused with one line. Demonstrations are recorded once per module with a
seed of our own (not the suite's frozen one).
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import json  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from keyframe_runs import fitted_skill, recorded_demos  # noqa: E402

from lfd_bench.demo.record import Demonstration  # noqa: E402
from lfd_bench.evaluation.success import evaluate_success  # noqa: E402
from lfd_bench.exceptions import InvalidSkillFileError  # noqa: E402
from lfd_bench.geometry import Pose  # noqa: E402
from lfd_bench.harness.trial import TrialSpec, perceived_qpos, run_trial, trial_seed  # noqa: E402
from lfd_bench.learners.base import PlanningContext, load_skill, save_skill  # noqa: E402
from lfd_bench.planning.plan import HandSegment  # noqa: E402
from lfd_bench.sim.executor import Executor  # noqa: E402
from lfd_bench.sim.placement import demo_placement  # noqa: E402
from lfd_bench.sim.scene import scene_for  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

SEED = 777
CIRCLE = "keyframe/draw-circle-v1"
PICKING = "keyframe/pick-items-v1"
LEARNER = "gmm-primitives"


def demos(task_id: str) -> tuple[Demonstration, ...]:
    return recorded_demos(task_id, SEED)


def skill(task_id: str):
    return fitted_skill(task_id, LEARNER, SEED)


def context(task_id: str) -> PlanningContext:
    scene = scene_for(task_id)
    scene.home()
    return PlanningContext(get_task(task_id), scene.arm_q(), scene.model.opt.timestep,
                           model=scene.model, qpos=scene.data.qpos.copy(),
                           table_z=scene.table_z)  # fmt: skip


def test_fitted_circle_redraws_the_demonstrated_one() -> None:
    """The plan's left TCP path lies within a few mm of every demonstration's true hand path
    (the person's, which the learner never read: a spline through via points each reached a
    couple of mm off, which an arc through S, M, E cannot follow exactly), and the executed
    circle within 5 mm of the plan."""
    plan = skill(CIRCLE).plan({}, context(CIRCLE), np.random.default_rng(0))
    _, ref = plan.tcp_reference[0]
    for demo in demos(CIRCLE):
        truth = demo.stream("truth/ee/left").x[:, :3]
        # distance of each planned point to the demonstrated path
        d = np.min(np.linalg.norm(ref[:, None, :3] - truth[None, ::2], axis=2), axis=1)
        assert np.mean(d) < 0.004 and np.max(d) < 0.012, (np.mean(d), np.max(d))
    spec = TrialSpec(CIRCLE, LEARNER, skill(CIRCLE).to_dict(), 0, trial_seed(SEED, 0), "oracle")
    result, _ = run_trial(spec)
    assert result.success, result.failure
    assert result.metrics["position_error_mm"] < 5.0
    assert result.metrics["tracked_samples"] > 100


def test_same_seed_same_trial() -> None:
    spec = TrialSpec(CIRCLE, LEARNER, skill(CIRCLE).to_dict(), 3, trial_seed(SEED, 3), "oracle")
    a, _ = run_trial(spec)
    b, _ = run_trial(spec)
    assert (a.success, a.failure, a.sim_steps) == (b.success, b.failure, b.sim_steps)
    for key in ("position_error_mm", "pose_error_deg"):
        assert a.metrics[key] == b.metrics[key]


def test_skill_is_json_and_round_trips(tmp_path) -> None:
    task = get_task(PICKING)
    path = save_skill(skill(PICKING), LEARNER, task, tmp_path / "skill.json")
    again = load_skill(path, LEARNER, task)
    assert json.dumps(again.to_dict(), sort_keys=True) == json.dumps(
        skill(PICKING).to_dict(), sort_keys=True
    )
    grasps = [p.grasp for p in skill(PICKING).primitives["right"] if p.grasp]
    assert grasps == ["cube", "cylinder"]  # Table 7: the cube first, then the cylinder
    kinds = [(j.arm, j.kind) for j in skill(PICKING).jaw]
    assert kinds == [("right", "close"), ("right", "open")] * 2


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d["skill"]["primitives"]["right"][1].update(points=[[0, 0], [1, 1], [2, 2]]),
         "malformed skill"),
        (lambda d: d["skill"]["primitives"]["right"][1].update(grasp="teapot"), "not an object"),
        (lambda d: d["skill"]["primitives"].pop("left"), "malformed skill"),
        (lambda d: d["skill"]["jaw"][0].update(kind="wiggle"), "close or open"),
    ],
)  # fmt: skip
def test_corrupt_skill_file_is_a_one_line_error(tmp_path, edit, message) -> None:
    task = get_task(PICKING)
    path = save_skill(skill(PICKING), LEARNER, task, tmp_path / "skill.json")
    doc = json.loads(path.read_text())
    edit(doc)
    path.write_text(json.dumps(doc))
    with pytest.raises(InvalidSkillFileError) as err:
        load_skill(path, LEARNER, task)
    text = str(err.value)
    assert "\n" not in text and str(path) in text and message in text, text


def _run_with(scene, placement: dict[str, Pose]):
    """Start the scene with ``placement``, perceive exactly, plan and execute; the plan too."""
    scene.reset(placement, np.random.default_rng(0))
    estimates = {n: scene.object_pose(n) for n in placement}
    ctx = PlanningContext(scene.task, scene.arm_q(), scene.model.opt.timestep,
                          model=scene.model, qpos=perceived_qpos(scene, estimates),
                          table_z=scene.table_z)  # fmt: skip
    plan = skill(PICKING).plan(estimates, ctx, np.random.default_rng(0))
    Executor(scene).run(plan)
    return plan, evaluate_success(scene)


def _tcp_at_closes(plan) -> list[np.ndarray]:
    """The right arm's planned TCP position where each right-hand close starts."""
    t_ref, ref = plan.tcp_reference[1]
    clock, out = 0.0, []
    for seg in plan.segments:
        if isinstance(seg, HandSegment) and seg.posture == "closed":
            out.append(ref[np.argmin(np.abs(t_ref - clock)), :3])
        clock += seg.duration
    return out


def test_a_moved_block_is_still_grasped() -> None:
    """Move the cube 3 cm to the right and 2 cm forward of where it was demonstrated (the edge
    of the task's placement range, away from the cylinder): the gripper
    closes on its new place and both blocks still end on the tray."""
    scene = scene_for(PICKING)
    placement = demo_placement(scene.task)
    moved = Pose(placement["cube"].pos + np.array([-0.03, -0.02, 0.0]), placement["cube"].quat)
    yaw = get_task(PICKING).object("cube").yaw[0]
    moved = Pose(moved.pos, np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]))
    placement["cube"] = moved
    plan, (ok, why, metrics) = _run_with(scene, placement)
    closes = _tcp_at_closes(plan)
    assert np.linalg.norm(closes[0] - scene.start_poses["cube"].pos) < 0.002
    assert metrics["grasps"] == 2 and metrics["lift_m/cube"] > 0.1
    assert ok, why
