"""Gymnasium registration of every task: ``gymnasium.make("lfd_bench/<suite>-<task>-vN")``.

Importing this package registers one gymnasium id per task of the registry, so that RL
libraries and users who only know gymnasium can reach every task by name. The task's version
suffix becomes the gymnasium version, so a task revision (``-v2``) gets a new env id as well.
"""

from __future__ import annotations

import gymnasium

from lfd_bench.envs.task_env import LfdTaskEnv
from lfd_bench.tasks import registry

NAMESPACE = "lfd_bench"
_ENTRY_POINT = "lfd_bench.envs.task_env:LfdTaskEnv"


def env_id(task_id: str) -> str:
    """The gymnasium id of a task: ``suite/name-vN`` -> ``lfd_bench/suite-name-vN``."""
    suite, name = task_id.split("/", 1)
    return f"{NAMESPACE}/{suite}-{name}"


def register_envs() -> list[str]:
    """Register every task of the registry with gymnasium; ids already registered are kept.

    Returns the gymnasium ids of all tasks (newly registered or not). Safe to call repeatedly
    (re-imports, or after the registry gained tasks).
    """
    ids = []
    for task_id in registry().ids():
        gym_id = env_id(task_id)
        if gym_id not in gymnasium.registry:
            # No max_episode_steps: the env truncates itself at the task's time limit.
            gymnasium.register(id=gym_id, entry_point=_ENTRY_POINT, kwargs={"task": task_id})
        ids.append(gym_id)
    return ids


register_envs()

__all__ = ["LfdTaskEnv", "env_id", "register_envs"]
