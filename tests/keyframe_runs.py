"""Recorded keyframe demonstrations and fitted skills, cached per process, for the keyframe
suite's end-to-end tests (recording five motion-capture demonstrations and fitting a skill take
seconds; the test files share one copy per task, learner and seed)."""

from __future__ import annotations

from functools import cache

from lfd_bench.demo.record import Demonstration
from lfd_bench.harness.pipeline import cached_demo, demo_count, demo_seed
from lfd_bench.learners.base import get_learner
from lfd_bench.suites import load
from lfd_bench.tasks import get_task


@cache
def recorded_demos(task_id: str, seed: int) -> tuple[Demonstration, ...]:
    """Every demonstration the task's script records, from the master ``seed``."""
    load("keyframe")
    task = get_task(task_id)
    return tuple(cached_demo(task, demo_seed(seed, k)) for k in range(demo_count(task)))


@cache
def fitted_skill(task_id: str, learner: str, seed: int):
    """``learner``'s skill fitted from :func:`recorded_demos`."""
    return get_learner(learner).fit(list(recorded_demos(task_id, seed)), get_task(task_id))
