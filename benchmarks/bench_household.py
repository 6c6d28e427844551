"""Cost of the household macro-ops learner's analysis: one demonstration from raw streams to
mapped grasps and the macro-operator tree.

Run with ``pytest benchmarks/bench_household.py --benchmark-only -n 0``. Each round is
:func:`~lfd_bench.suites.household.learner.analysis.analyse` (validation, smoothing, tracker and
camera fusion, resampling, trajectory and grasp segmentation, grasp types, object and support
identification, grasp mapping through the hand's forward kinematics) followed by
:func:`~lfd_bench.suites.household.learner.macro_ops.build_tree`. The demonstration is a
recorded ``glove-human`` one of the first household task where the demonstrator records, else
the tests' synthetic three-action table setting (about 17 s of streams). Target: under 1 s.
``extra_info`` keeps which demonstration was timed, its length and the actions found.

Measured (2-core machine at load average 10): the recorded lay-table demonstration (35.5 s of
streams, four pick-and-places) 71 ms median; the synthetic one 23 ms.
"""

from __future__ import annotations

import sys
from pathlib import Path

from lfd_bench.demo.record import Demonstration
from lfd_bench.suites.household.learner.analysis import analyse
from lfd_bench.suites.household.learner.macro_ops import build_tree


def _demo() -> tuple[Demonstration, str]:
    from lfd_bench.harness.pipeline import demo_seed, record_demo
    from lfd_bench.tasks import get_task, registry

    ids = registry().ids("household")
    if ids:
        try:
            return record_demo(get_task(ids[0]), demo_seed(0, 0)), ids[0]
        except NotImplementedError:
            pass
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from household_synthetic import TABLE_SETTING, make_demo

    return make_demo(TABLE_SETTING, seed=0), "synthetic"


def test_household_analysis(benchmark) -> None:
    demo, source = _demo()
    analyse(demo)  # warm-up: imports, the hand model's constants

    def run() -> int:
        tree = build_tree(analyse(demo), demo.task)
        return len(tree.operators())

    ops = benchmark.pedantic(run, rounds=5, iterations=1, warmup_rounds=1)
    benchmark.extra_info.update(demo=source, duration_s=demo.duration, operators=ops)
    assert ops >= 2
