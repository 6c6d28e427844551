"""Suites: a paper's learners, how its demonstrations are recorded, what its table shows.

A suite is data over shared mechanisms: the demonstrator of its modality, the learner names, the
metric columns of its reproduction table, and the frozen seed of its ``paper`` split.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import UnknownNameError
from lfd_bench.harness.tables import MetricColumn
from lfd_bench.sim.scene import Scene

Recorder = Callable[[Scene, int], Demonstration]


def _kinesthetic_recorder(scene: Scene, seed: int) -> Demonstration:
    from lfd_bench.demo.kinesthetic import record_demonstration
    from lfd_bench.demo.script import script_for

    return record_demonstration(scene, script_for(scene.task.id), seed)


def _observed_recorder(scene: Scene, seed: int) -> Demonstration:
    from lfd_bench.demo.observed import record_observed_demonstration
    from lfd_bench.demo.observed_script import observed_script_for

    return record_observed_demonstration(scene, observed_script_for(scene.task.id), seed)


@dataclass(frozen=True)
class SuiteSpec:
    name: str
    learners: tuple[str, ...]
    """Learners of the paper's comparison, the paper's own first."""
    record: Recorder
    columns: tuple[MetricColumn, ...]
    paper_seed: int
    """Master seed of the frozen ``paper`` split behind ``benchmarks/baselines/<suite>.json``."""


SUITES: dict[str, SuiteSpec] = {
    "kinesthetic": SuiteSpec(
        name="kinesthetic",
        learners=("dmp", "waypoint-replay"),
        record=_kinesthetic_recorder,
        columns=(
            MetricColumn("teaching_time_s", "Teaching", "teaching_time_s", ".1f", "s"),
            MetricColumn("execution_time_s", "Execution", "execution_time_s", ".1f", "s"),
            MetricColumn("interactions", "Clicks", None, ".0f"),
            MetricColumn("pose_error_mm", "Pose err", None, ".2f", "mm"),
        ),
        paper_seed=20240501,
    ),
    "oip": SuiteSpec(
        name="oip",
        learners=("oip",),
        record=_observed_recorder,
        columns=(
            MetricColumn("plan_found", "Plans", "plans_found", ".0f"),
            MetricColumn("demo_frames", "Frames", "demo_frames", ".0f"),
            MetricColumn("corrected_frames", "Corrected", "corrected_frames", ".0f"),
            MetricColumn("pose_error_mm", "Pose err", None, ".1f", "mm"),
        ),
        paper_seed=20170529,
    ),
}


def get_suite(name: str) -> SuiteSpec:
    try:
        return SUITES[name]
    except KeyError:
        raise UnknownNameError("suite", name, SUITES) from None
