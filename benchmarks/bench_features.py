"""One ``features`` localisation (the find_object_2d analogue) of the keyframe desk: render the
head Kinect2's 1920 x 1080 colour image and its depth, add the sensors' noise, SIFT, match, fit
and place both blocks.

Run with ``pytest benchmarks/bench_features.py --benchmark-only -p no:xdist``. Each round is one
``localize`` call on trial 0 of the paper split (a fresh noise draw per round, the placement
fixed); the renderers and the label templates are made in a warm-up round first, as a trial's
``prepare`` makes them outside its timing. ``extra_info`` keeps the rounds' worst position
errors, so a faster but worse change shows.
"""

from __future__ import annotations

import numpy as np

from lfd_bench.harness.trial import PERCEPTION, prepare, stream, trial_seed
from lfd_bench.perception.features import FeaturePerception
from lfd_bench.perception.localize import pose_errors
from lfd_bench.sim.scene import scene_for
from lfd_bench.suites import get_suite

TASK = "keyframe/pick-items-v1"


def test_features_localisation(benchmark) -> None:
    scene = scene_for(TASK)
    seed = trial_seed(get_suite("keyframe").paper_seed, 0)
    prepare(scene, seed)
    perception = FeaturePerception(calibration=None)  # the pipeline's own error, not the camera's
    perception.prepare(scene)
    rounds: list[int] = [0]
    errors: list[float] = []

    def localise() -> None:
        rounds[0] += 1
        found = perception.localize(scene, stream(seed, PERCEPTION + 100 * rounds[0]))
        errs = pose_errors(scene, found)
        positional = [v for k, v in errs.items() if k.startswith("pose_error_mm/")]
        errors.append(max(positional) if len(positional) == 2 else float("inf"))

    benchmark.pedantic(localise, rounds=5, iterations=1, warmup_rounds=1)
    benchmark.extra_info.update(
        worst_error_mm=float(np.max(errors[1:])),
        mean_worst_error_mm=float(np.mean(errors[1:])),
        all_found=bool(np.all(np.isfinite(errors[1:]))),
    )
    assert np.all(np.isfinite(errors)), "a block was not found"
    assert max(errors) < 3.0
