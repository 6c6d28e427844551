"""Trials per second on the Ray executor against the worker count: the scaling efficiency.

``lfd-bench --executor ray`` exists to go past one machine; on one machine it should at least
scale like the process pool. Eight kinesthetic pick-place trials (DMP, oracle perception) run on
a local Ray instance of 1 and of 2 CPUs (one instance per round, its start-up untimed); the
benchmark times the 2-CPU run and ``extra_info`` reports both rates and the scaling efficiency
``rate(2) / (2 * rate(1))`` (1.0 is perfect; the process pool on the same trials for reference).
Run with ``pytest benchmarks/bench_ray.py --benchmark-only -n 0``.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")

from lfd_bench.harness.pipeline import prepare_task, trial_specs  # noqa: E402
from lfd_bench.harness.runner import run_trials  # noqa: E402
from lfd_bench.harness.store import TrialStore  # noqa: E402
from lfd_bench.suites import load  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

PICK = "kinesthetic/pick-place-block-v1"
TRIALS = 8


@pytest.fixture(scope="module")
def specs():
    load("kinesthetic")
    with tempfile.TemporaryDirectory() as tmp:
        prepared = prepare_task(get_task(PICK), ["dmp"], 0, Path(tmp))
    return trial_specs(prepared, TRIALS, 0, None)


def _rate(specs, workers: int, executor: str) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        if executor == "ray":
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
        try:
            start = time.perf_counter()
            run_trials(specs, TrialStore(tmp, {}, False), workers, quiet=True, executor=executor)
            return len(specs) / (time.perf_counter() - start)
        finally:
            if executor == "ray":
                ray.shutdown()


def test_ray_scaling(benchmark, specs) -> None:
    one = _rate(specs, 1, "ray")
    two = benchmark.pedantic(_rate, args=(specs, 2, "ray"), rounds=1, iterations=1)
    pool = _rate(specs, 2, "process")
    benchmark.extra_info.update(
        trials_per_s_1=one,
        trials_per_s_2=two,
        scaling_efficiency=two / (2 * one),
        process_pool_trials_per_s_2=pool,
    )
