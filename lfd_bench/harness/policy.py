"""Any policy (observation -> action) on the benchmark's trials: ``lfd-bench run --policy``.

A behaviour-cloning network trained elsewhere, a scripted controller, anything callable, is
evaluated where the built-in learners are: trial ``i`` of a run starts in the same placement with
the same perception noise (:class:`~lfd_bench.envs.task_env.LfdTaskEnv` resets to the benchmark
trial seed), is judged by the same success predicate, and lands in the same ``trials.jsonl``
records, tables and comparisons, under the learner name ``policy:<module>:<callable>``.

The policy is named ``module:callable`` (``my_pkg.bc:policy``, ``my_pkg.bc:Policy.act``): it is
imported in every worker process, called as ``policy(observation) -> action`` at every env step
(25 Hz), and, if it has a ``reset`` method, ``policy.reset()`` is called at each trial's start.
Observation and action are the env's (documented on :class:`LfdTaskEnv` and per robot in the
README). An episode ends when the predicate first holds (success), at the task's time limit, or
when the physics diverges. A policy that raises, or returns an action of the wrong shape or with
non-finite values, fails that trial with the reason recorded; nothing else is lost.
"""

from __future__ import annotations

import dataclasses
import importlib
import time
from collections.abc import Callable
from functools import cache
from typing import TYPE_CHECKING, Any

import numpy as np

from lfd_bench.exceptions import InvalidArgumentError
from lfd_bench.harness.results import TrialResult

if TYPE_CHECKING:
    from lfd_bench.harness.pipeline import Prepared
    from lfd_bench.harness.trial import TrialSpec
    from lfd_bench.tasks import TaskSpec

__all__ = [
    "POLICY_PREFIX",
    "load_policy",
    "policy_label",
    "policy_trial_specs",
    "prepared_for_policy",
    "run_policy_trial",
]

POLICY_PREFIX = "policy:"
"""Records of a policy's trials carry ``policy:<module>:<callable>`` as their learner."""


def policy_label(target: str) -> str:
    return POLICY_PREFIX + target


def prepared_for_policy(task: TaskSpec, target: str) -> Prepared:
    """A policy learns nothing: no demonstration, no skill; its one "learner" is its label."""
    from lfd_bench.harness.pipeline import Prepared

    return Prepared(task, [], {policy_label(target): {}})


def policy_trial_specs(
    task: TaskSpec,
    target: str,
    trials: int,
    master_seed: int,
    perception: str | None,
    position_noise: float = 0.0,
) -> list[TrialSpec]:
    """The policy's trials: the same trial seeds, placements and perception a learner gets."""
    from lfd_bench.harness.pipeline import trial_specs

    specs = trial_specs(
        prepared_for_policy(task, target), trials, master_seed, perception, position_noise
    )
    return [dataclasses.replace(s, policy=target) for s in specs]


@cache
def load_policy(target: str) -> Callable[[dict[str, np.ndarray]], Any]:
    """Import ``module:callable`` (dots after the colon walk attributes); one-line errors."""
    module_name, sep, attr = target.partition(":")
    if not sep or not module_name or not attr:
        raise InvalidArgumentError(f"--policy {target!r}: expected module:callable")
    try:
        obj: Any = importlib.import_module(module_name)
    except ImportError as exc:
        raise InvalidArgumentError(
            f"--policy {target}: cannot import {module_name} ({exc})"
        ) from None
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise InvalidArgumentError(f"--policy {target}: {module_name} has no {attr}") from None
    if not callable(obj):
        raise InvalidArgumentError(f"--policy {target}: {attr} is not callable")
    return obj


@cache
def _env(task: str, perception: str, position_noise: float, yaw_noise: float):
    """One env per task and perception per process (compiling a scene is not trial time)."""
    from lfd_bench.envs.task_env import LfdTaskEnv

    return LfdTaskEnv(task, perception, position_noise, yaw_noise)


def _action(env, raw: Any) -> np.ndarray:
    action = np.asarray(raw, dtype=np.float64)
    if action.shape != env.action_space.shape:
        raise ValueError(f"action of shape {action.shape}, expected {env.action_space.shape}")
    if not np.isfinite(action).all():
        raise ValueError("action with non-finite values")
    return action


def run_policy_trial(spec, on_sample: Callable[[Any], None] | None = None) -> TrialResult:
    """One benchmark trial driven by ``spec.policy`` through the task's env (``on_sample`` is
    called with the scene after every env step, for videos)."""
    policy = load_policy(spec.policy)
    env = _env(spec.task, spec.perception, spec.position_noise, spec.yaw_noise)
    start = time.perf_counter()
    steps = 0
    failure: str | None = None
    obs, info = env.reset(seed=spec.seed)
    if hasattr(policy, "reset"):
        policy.reset()
    ok = bool(info["is_success"])
    metrics: dict[str, float] = {}
    try:
        while not ok:
            obs, _, terminated, truncated, info = env.step(_action(env, policy(obs)))
            steps += env.n_substeps
            if on_sample is not None:
                on_sample(env.scene)
            ok = bool(terminated)
            if truncated and not ok:
                failure = info["failure"] or "time limit reached"
                break
        metrics = {k: float(v) for k, v in info["metrics"].items()}
    except Exception as exc:  # noqa: BLE001 - a policy's bug fails its trial, not the run
        failure = f"policy error: {type(exc).__name__}: {exc}"
    metrics["execution_time_s"] = float(env.scene.data.time)
    return TrialResult(
        task=spec.task,
        learner=spec.learner,
        trial=spec.trial,
        seed=spec.seed,
        success=ok and failure is None,
        failure=None if ok and failure is None else (failure or "unspecified"),
        metrics=metrics,
        sim_steps=steps,
        wall_s=time.perf_counter() - start,
    )
