"""How well the learner finds the demonstrator's keyframes, and how that degrades with the capture.

Cui et al. (2024), §4.4: the "key frame" method "can ensure that the accuracy of the segmentation
reaches 100%". Here that is measured, not assumed: the keyframes the learner's detector
(:func:`.learner.keyframes.detect_keyframes`, on the measured finger angle) finds in a recording
are matched against the times the script made the gestures (the demonstration's ``truth/``
meta, which no learner reads). A found keyframe within :data:`MATCH_S` of a true one, each used
once, is a hit; a true keyframe without one is missed; a found one without one is false.
:func:`sweep` records the same people at growing marker noise and extra occlusion gaps
(:func:`.mocap.drop_bursts`) to show how the detector degrades. Run as a module for the table::

    python -m lfd_bench.suites.keyframe.keyframe_accuracy
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.suites.keyframe import mocap
from lfd_bench.suites.keyframe.demonstrator import on_clock, record
from lfd_bench.suites.keyframe.learner.keyframes import detect_keyframes
from lfd_bench.suites.keyframe.person import ARMS
from lfd_bench.suites.keyframe.script import load_mocap_script

MATCH_S = 0.3
"""A found keyframe counts for a true one within this (s): half the longest gesture (0.6 s,
Fig. 2b), so a hit lies inside the true gesture."""
SHIPPED = ("draw-circle-v1", "pick-items-v1", "sort-desktop-v1")
NOISE_LEVELS: tuple[tuple[float, float], ...] = tuple(
    (n, 0.0) for n in (mocap.MARKER_NOISE_M, 0.001, 0.002, 0.005, 0.010, 0.020)
)
"""(marker noise std (m), extra gap fraction): the system's own 0.2 mm up to 2 cm (a marker
ball's size), no extra gaps."""
GAP_LEVELS: tuple[tuple[float, float], ...] = tuple(
    (mocap.MARKER_NOISE_M, g) for g in (0.0, 0.02, 0.05, 0.10, 0.20, 0.40)
)
"""The system's own noise, each marker losing up to 40 % of its frames in extra bursts (the
finger angle needs five markers, so it loses more)."""


@dataclass(frozen=True)
class KeyframeScore:
    """Counts over the arms of one or more recordings."""

    true: int
    found: int
    hits: int

    @property
    def missed(self) -> int:
        return self.true - self.hits

    @property
    def false(self) -> int:
        return self.found - self.hits

    @property
    def accuracy(self) -> float:
        """Hits over the union of true and found keyframes: 1 only with every true keyframe
        found and no false one (a missed and a false one both lower it)."""
        union = self.true + self.false
        return self.hits / union if union else 1.0

    def __add__(self, other: KeyframeScore) -> KeyframeScore:
        return KeyframeScore(self.true + other.true, self.found + other.found,
                             self.hits + other.hits)  # fmt: skip


def _hits(true_t: list[float], found_t: list[float]) -> int:
    """Greedy one-to-one matching, closest pairs first, within :data:`MATCH_S`."""
    pairs = sorted((abs(a - b), i, j) for i, a in enumerate(true_t) for j, b in enumerate(found_t))
    used_t, used_f, hits = set(), set(), 0
    for d, i, j in pairs:
        if d <= MATCH_S and i not in used_t and j not in used_f:
            used_t.add(i)
            used_f.add(j)
            hits += 1
    return hits


def score(demo: Demonstration) -> KeyframeScore:
    """Found against true keyframes of both hands of one mocap recording."""
    fs = float(demo.meta["frame_hz"])
    total = KeyframeScore(0, 0, 0)
    for arm in ARMS:
        true_t = [float(t) for t in demo.meta[f"truth/keyframes/{arm}"]]
        try:
            angle = on_clock(demo, f"finger_angle/{arm}")
        except KeyError:  # never measured: nothing found
            angle = np.full(int(demo.meta["frames"]), np.nan)
        found_t = [k.time for k in detect_keyframes(angle, fs)]
        total = total + KeyframeScore(len(true_t), len(found_t), _hits(true_t, found_t))
    return total


def script_file(name: str) -> Path:
    """A shipped keyframe script (``scripted_demos/keyframe/<name>.toml``)."""
    from lfd_bench.suites.keyframe.demonstrator import script_path

    return script_path(f"keyframe/{name}")


def sweep(
    names: tuple[str, ...] = SHIPPED,
    seeds: tuple[int, ...] = (0, 1, 2),
    levels: tuple[tuple[float, float], ...] = NOISE_LEVELS,
) -> list[tuple[float, float, KeyframeScore]]:
    """(noise, gap fraction, score summed over the scripts and seeds) per level."""
    scripts = [load_mocap_script(script_file(n)) for n in names]
    out = []
    for noise, gaps in levels:
        total = KeyframeScore(0, 0, 0)
        for script in scripts:
            for seed in seeds:
                total = total + score(record(script, seed, noise, gaps))
        out.append((noise, gaps, total))
    return out


def main() -> int:
    """Print the per-script accuracy at the default capture, then the degradation sweep."""
    for name in SHIPPED:
        script = load_mocap_script(script_file(name))
        s = sum((score(record(script, k)) for k in range(script.demonstrations)),
                KeyframeScore(0, 0, 0))  # fmt: skip
        print(f"{name}: {s.hits}/{s.true} true keyframes found, {s.false} false "
              f"({script.demonstrations} demonstrations)")  # fmt: skip
    print("noise mm | extra gaps | true | found | missed | false | accuracy")
    for noise, gaps, s in sweep(levels=NOISE_LEVELS) + sweep(levels=GAP_LEVELS[1:]):
        print(f"{noise * 1000:8.1f} | {gaps:10.0%} | {s.true:4d} | {s.found:5d} | "
              f"{s.missed:6d} | {s.false:5d} | {s.accuracy:8.1%}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
