"""Keyframe segmentation accuracy (Cui et al. 2024, §4.4: "the accuracy of the segmentation
reaches 100%"): every true keyframe found and no false one in the shipped scripts at the capture
system's own noise, and an accuracy that falls, not rises, as marker noise and gaps grow."""

from __future__ import annotations

import pytest

from lfd_bench.suites.keyframe import mocap
from lfd_bench.suites.keyframe.demonstrator import record
from lfd_bench.suites.keyframe.keyframe_accuracy import (
    SHIPPED,
    KeyframeScore,
    _hits,
    score,
    script_file,
    sweep,
)
from lfd_bench.suites.keyframe.script import load_mocap_script


@pytest.mark.parametrize("name", SHIPPED)
def test_every_keyframe_found_at_default_noise(name: str) -> None:
    script = load_mocap_script(script_file(name))
    s = sum((score(record(script, seed)) for seed in (11, 12)), KeyframeScore(0, 0, 0))
    assert s.true > 0 and s.hits == s.true and s.false == 0, s


def test_matching_is_one_to_one_within_tolerance() -> None:
    assert _hits([1.0, 2.0], [1.1, 1.2, 2.5]) == 1  # 2.5 is 0.5 s off; 1.2 has no partner left
    assert KeyframeScore(true=2, found=3, hits=1).accuracy == pytest.approx(1 / 4)


def test_accuracy_degrades_with_noise_and_gaps() -> None:
    levels = ((mocap.MARKER_NOISE_M, 0.0), (0.002, 0.05), (0.010, 0.20), (0.020, 0.40))
    acc = [s.accuracy for _, _, s in sweep(("draw-circle-v1",), (3, 4), levels)]
    assert acc[0] == 1.0
    assert acc[-1] < 0.8  # at 2 cm of noise and 40 % gaps the detector misses many
    assert all(b <= a + 0.1 for a, b in zip(acc[:-1], acc[1:], strict=True)), acc
