"""Cost of fitting Table 1's primitive library from the action layer's 140 takes.

Run with ``pytest benchmarks --benchmark-only -n 0 -k keyframe_library``. The takes are recorded
once before timing (the motion-capture person, about 40 s on one core, not counted). Two numbers:

* ``test_keyframe_library_fit_140_takes``: the library itself from the 140 cleaned takes -- 14
  GMMs by EM (K by hand), their GMR trajectories, templates and spreads (Cui et al. 2024, §4.3);
  the target is under 1 s on 2 cores;
* ``test_keyframe_library_from_140_demonstrations``: the same from the recorded demonstrations,
  cleaning (outliers, gaps, low-pass) and event detection of every take included.
"""

from __future__ import annotations

from lfd_bench.suites.keyframe.action_layer import shipped_action_layer
from lfd_bench.suites.keyframe.learner.library import (
    TABLE_1,
    fit_from_demonstrations,
    fit_library,
    take_of,
)


def test_keyframe_library_fit_140_takes(benchmark) -> None:
    demos = shipped_action_layer()
    takes = [take_of(d) for d in demos]
    names = [str(d.meta["truth/primitive"]) for d in demos]
    lib = benchmark(fit_library, takes, names)
    assert lib.primitive_set == TABLE_1


def test_keyframe_library_from_140_demonstrations(benchmark) -> None:
    demos = shipped_action_layer()
    lib = benchmark(fit_from_demonstrations, demos)
    assert lib.primitive_set == TABLE_1
