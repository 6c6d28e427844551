"""One trial, start to finish: place, perceive, plan, execute, judge.

Everything a trial draws comes from its own seed, split into independent streams (placement,
perception noise, planning), so trial *i* is the same placement for every learner, perception
mode and worker count. A planning failure or unstable physics is a recorded failure, not a crash.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import Any

import mujoco
import numpy as np

from lfd_bench.evaluation.success import evaluate_success
from lfd_bench.exceptions import PhysicsUnstableError, PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.harness.results import TrialResult
from lfd_bench.learners.base import PlanningContext, Skill, get_learner, skill_from_dict
from lfd_bench.perception.localize import Perception, get_perception, pose_errors
from lfd_bench.sim.executor import Executor, Trace
from lfd_bench.sim.placement import demo_placement, object_poses, sample_placement
from lfd_bench.sim.scene import Scene, scene_for
from lfd_bench.tasks import get_task

PLACEMENT, PERCEPTION, PLANNING = 0, 1, 2


def trial_seed(master_seed: int, trial: int) -> int:
    """The seed of trial ``trial``: child ``trial`` of ``SeedSequence(master_seed)``."""
    child = np.random.SeedSequence(master_seed, spawn_key=(trial,))
    return int(child.generate_state(1, dtype=np.uint32)[0])


def stream(seed: int, purpose: int) -> np.random.Generator:
    return np.random.default_rng([seed, purpose])


@dataclass(frozen=True)
class TrialSpec:
    """Everything a worker needs to run one trial (plain data: it crosses process boundaries)."""

    task: str
    learner: str
    skill: dict[str, Any]
    trial: int
    seed: int
    perception: str
    position_noise: float = 0.0
    yaw_noise: float = 0.0
    library: dict[str, Any] | None = None
    """The shared library the skill was fitted with, for learners that fit one per suite."""
    calibration_seed: int | None = None
    """Seed of the camera's calibration error, the same for every trial of a run (the run's
    master seed); ``None``: each trial draws its own from its perception stream."""
    policy: str | None = None
    """``module:callable`` of a policy driving the task's env instead of a learner's skill
    (:mod:`lfd_bench.harness.policy`); ``skill`` is then empty."""


@cache
def _skill(learner: str, task: str, skill_json: str, library_json: str) -> Skill:
    library = json.loads(library_json)
    return skill_from_dict(get_learner(learner), json.loads(skill_json), get_task(task), library)


@cache
def _perception(
    name: str, position_noise: float, yaw_noise: float, calibration_seed: int | None
) -> Perception:
    return get_perception(name, position_noise, yaw_noise, calibration_seed=calibration_seed)


def perceived_qpos(scene: Scene, estimates: dict[str, Pose]) -> np.ndarray:
    """The scene's configuration with the task's objects where they were seen, not where they are.

    What a planner may know of the world: the robot's joints (its encoders) and the objects as
    perception found them. A rigid object's free joint gets its estimate; particles (water) are
    carried along with the container they fill by that container's estimated offset (a planner
    may assume the water is in the cup it saw); anything else of the task left unseen is put
    back at the model's ``qpos0``, so no true pose is left in the vector.
    """
    qpos = scene.data.qpos.copy()
    for obj in scene.task.objects:
        for name in obj.instances:
            h = scene.objects[name]
            where = slice(h.qpos, h.qpos + 7)
            if name in estimates:
                pose = estimates[name]
            elif obj.is_particles and obj.fill in estimates:
                offset = estimates[obj.fill] @ scene.object_pose(obj.fill).inverse()
                pose = offset @ scene.object_pose(name)
            else:
                qpos[where] = scene.model.qpos0[where]
                continue
            qpos[h.qpos : h.qpos + 3] = pose.pos
            qpos[h.qpos + 3 : h.qpos + 7] = pose.quat
    return qpos


def prepare(scene: Scene, seed: int) -> None:
    """Put the scene in the trial's start state."""
    rng = stream(seed, PLACEMENT)
    scene.reset(sample_placement(scene.task, rng), rng)


def run_trial(
    spec: TrialSpec, *, keep_trace: bool = False, on_sample: Callable[[Scene], None] | None = None
) -> tuple[TrialResult, Trace | None]:
    """Run one trial in this process; returns its result (and the execution trace if asked).

    ``on_sample`` is called at every trace sample of the execution (for videos).
    """
    if spec.policy is not None:
        from lfd_bench.harness.policy import run_policy_trial

        return run_policy_trial(spec, on_sample), None
    task = get_task(spec.task)
    scene = scene_for(spec.task)  # compiled once per process: not part of the trial's time
    skill = _skill(
        spec.learner,
        spec.task,
        json.dumps(spec.skill, sort_keys=True),
        json.dumps(spec.library, sort_keys=True),
    )
    perception = _perception(
        spec.perception, spec.position_noise, spec.yaw_noise, spec.calibration_seed
    )
    perception.prepare(scene)
    step_rate = _process_step_rate(spec.task)
    start = time.perf_counter()
    prepare(scene, spec.seed)
    steps = scene.settle_steps  # reset() settles the placed scene
    metrics: dict[str, float] = displacements(scene)
    failure: str | None = None
    success = False
    trace = None
    estimates = perception.localize(scene, stream(spec.seed, PERCEPTION))
    errors = pose_errors(scene, estimates)
    metrics.update(errors)
    positional = [v for k, v in errors.items() if k.startswith("pose_error_mm/")]
    if positional:
        metrics["pose_error_mm"] = max(positional)
        metrics["pose_error_mean_mm"] = float(np.mean(positional))
    angular = [v for k, v in errors.items() if k.startswith("yaw_error_deg/")]
    if angular:
        metrics["yaw_error_deg"] = max(angular)
        metrics["yaw_error_mean_deg"] = float(np.mean(angular))
    missing = [o.name for o in task.rigid_objects if o.name not in estimates]
    try:
        if missing:
            raise PlanningError(f"not detected: {', '.join(missing)}")
        ctx = PlanningContext(
            task,
            scene.arm_q(),
            scene.model.opt.timestep,
            model=scene.model,
            qpos=perceived_qpos(scene, estimates),
            table_z=scene.table_z,
        )
        metrics["plan_found"] = 0.0
        plan = skill.plan(estimates, ctx, stream(spec.seed, PLANNING))
        metrics["plan_found"] = 1.0
        metrics.update({f"plan/{k}": float(v) for k, v in plan.info.items()})
        if plan.duration > task.time_limit_s:
            raise PlanningError(
                f"plan takes {plan.duration:.0f} s, over the {task.time_limit_s:.0f} s limit"
            )
        trace = Executor(scene, on_sample).run(plan)
        steps += trace.sim_steps
        metrics["execution_time_s"] = trace.execution_s
        success, failure, outcome = evaluate_success(scene)
        metrics.update(outcome)
    except PlanningError as exc:
        failure = f"plan failed: {exc}"
    except PhysicsUnstableError:
        failure = "physics unstable"
    result = TrialResult(
        task=spec.task,
        learner=spec.learner,
        trial=spec.trial,
        seed=spec.seed,
        success=bool(success),
        failure=None if success else (failure or "unspecified"),
        metrics=metrics,
        sim_steps=steps,
        wall_s=time.perf_counter() - start,
        raw_step_rate=step_rate,
    )
    return result, (trace if keep_trace else None)


def displacements(scene: Scene) -> dict[str, float]:
    """How far (m, across the table) each object starts from where it was demonstrated: the
    spread of a split, as the OIP paper reports it ("the minimum amount of translation across all
    objects and trials was 1.8 cm, the maximum was 26.7 cm", Huang et al. 2017, §VII-B)."""
    demo = object_poses(demo_placement(scene.task))  # fixtures and the base are no objects
    return {
        f"displacement_m/{name}": float(np.linalg.norm(scene.start_poses[name].pos[:2] - p.pos[:2]))
        for name, p in demo.items()
    }


def run_trial_worker(spec: TrialSpec) -> TrialResult:
    """Process-pool entry point."""
    return run_trial(spec)[0]


@cache
def _process_step_rate(task_id: str) -> float:
    """Raw stepping rate of a task's scene in this process, under this process's CPU share, so a
    trial's overhead is judged against what the same worker could step."""
    return raw_step_rate(task_id)


def raw_step_rate(task_id: str, steps: int = 3000) -> float:
    """Raw ``mj_step`` rate (steps/s) of a task's scene from a trial start state, no harness."""
    scene = scene_for(task_id)
    prepare(scene, 0)
    m, d = scene.model, scene.data
    t0 = time.perf_counter()
    mujoco.mj_step(m, d, nstep=steps)
    return steps / (time.perf_counter() - t0)
