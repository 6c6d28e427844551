"""Bad keyframe demonstrations end as one line on stderr and exit 2 from ``lfd-bench fit``.

A motion-capture file with NaN in a stream or without one of a hand's marker columns, a task
demonstrated without keyframe gestures (Cui et al. 2024, §4.4: the keyframes are what cut it into
actions) and a segment too short to fit: each is the user's input error, not a crash.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from collections.abc import Callable  # noqa: E402
from dataclasses import replace  # noqa: E402
from functools import cache  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lfd_bench.cli import main  # noqa: E402
from lfd_bench.demo.record import Demonstration, Stream  # noqa: E402
from lfd_bench.harness.pipeline import demo_seed, record_demo  # noqa: E402
from lfd_bench.suites import load  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

CIRCLE = "keyframe/draw-circle-v1"


@cache
def circle_demo() -> Demonstration:
    load("keyframe")
    return record_demo(get_task(CIRCLE), demo_seed(991, 0))


def _streams(demo: Demonstration, **changed: Stream | None) -> Demonstration:
    streams = dict(demo.streams)
    for name, s in changed.items():
        name = name.replace("__", "/")
        if s is None:
            streams.pop(name)
        else:
            streams[name] = s
    return replace(demo, streams=streams)


def _nan(d: Demonstration) -> Demonstration:
    s = d.stream("ee/left")
    x = s.x.copy()
    x[100, 0] = np.nan
    return _streams(d, ee__left=Stream(s.t, x))


def _three_columns(d: Demonstration) -> Demonstration:
    s = d.stream("ee/left")
    return _streams(d, ee__left=Stream(s.t, s.x[:, :3]))


def _no_marker(d: Demonstration) -> Demonstration:
    return _streams(d, **{"marker__left_hand_back": None})


def _no_keyframes(d: Demonstration) -> Demonstration:
    s = d.stream("finger_angle/left")
    return _streams(d, finger_angle__left=Stream(s.t, np.full_like(s.x, 80.0)))


def _starts_in_a_keyframe(d: Demonstration) -> Demonstration:
    """The recording starts with the left middle finger closed for 0.15 s: a keyframe whose
    middle is 0.07 s in, so the stretch before it is too short to be an action."""
    s = d.stream("finger_angle/left")
    x = s.x.copy()
    x[s.t < 0.15] = 20.0
    return _streams(d, finger_angle__left=Stream(s.t, x))


@pytest.mark.parametrize(
    "corrupt, message",
    [
        (_nan, "contains NaN"),
        (_three_columns, "stream ee/left has 3 columns per sample, expected 7"),
        (_no_marker, "marker stream marker/left_hand_back missing"),
        (_no_keyframes, "no keyframe gesture"),
        (_starts_in_a_keyframe, "too short to fit"),
    ],
)
def test_bad_demonstration_is_one_line_and_exit_2(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    corrupt: Callable[[Demonstration], Demonstration],
    message: str,
) -> None:
    path = corrupt(circle_demo()).save(tmp_path / "demo.npz")
    for learner in ("gmm-primitives", "segment-replay"):
        rc = main(["fit", str(path), "--learner", learner, "--out", str(tmp_path / "s.json")])
        err = capsys.readouterr().err
        assert rc == 2, err
        assert err.count("\n") == 1 and message in err, err


def test_the_intact_demonstration_fits(tmp_path: Path) -> None:
    path = circle_demo().save(tmp_path / "demo.npz")
    assert main(["fit", str(path), "--learner", "segment-replay", "--out",
                 str(tmp_path / "s.json")]) == 0  # fmt: skip
