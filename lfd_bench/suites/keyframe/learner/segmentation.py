"""From one motion-capture demonstration to per-arm action segments and jaw events.

Cui et al. (2024), §4.2-§4.4: the recorded end-effector streams are cleaned (:mod:`.preprocess`),
the keyframe gestures of each hand (:mod:`.keyframes`) cut that hand's stream into action
segments, and the thumb-index distance gives the grasp and release events. Choices made here:

- A segment runs from one keyframe's middle to the next's (plus the stretches before the first
  and after the last keyframe). :func:`.keyframes.segment_stream` leaves the gestures out; a
  gesture made while the hand moves (the circle's B, Table 2) would then cut 0.3-0.6 s of path
  out of the task, so the cut is the gesture's middle instant instead.
- The end-effector quaternions are preprocessed like the positions (sign kept continuous by the
  demonstrator) and renormalised.
- Jaw thresholds: the demonstrator's open hand holds thumb and index about 90 mm apart, closed on
  a 4 cm block about 58 mm (the block plus two finger radii); a grasp starts below 70 mm and
  ends above 80 mm, 10 mm of hysteresis against the marker noise of a few mm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.suites.keyframe.demonstrator import on_clock
from lfd_bench.suites.keyframe.learner.keyframes import detect_jaw_events, detect_keyframes
from lfd_bench.suites.keyframe.learner.preprocess import preprocess

ARMS = ("left", "right")
JAW_CLOSE_BELOW_M = 0.070
JAW_OPEN_ABOVE_M = 0.080
MAX_GAP_S = 0.5
"""Gaps up to this long are interpolated: the hand moves < 0.15 m in that time at the
demonstrations' speed, along a smooth path PCHIP follows."""
MIN_SEGMENT_S = 0.1
"""A segment shorter than a keyframe gesture's shortest closed time
(:data:`.keyframes.KEYFRAME_MIN_DURATION_S`) is no action between two gestures: the recording
starts or ends inside one. Nothing can be fitted to it, so it is refused."""
UNMARKED_MOTION_M = 0.01
"""A hand that travels further than this (the learner's hold threshold) without a single
keyframe was demonstrated without the markers §4.4 cuts by: refused, not learned as one stroke."""
SIGNAL_MARKERS = (
    "wrist_radial",
    "wrist_ulnar",
    "hand_back",
    "thumb_tip",
    "index_tip",
    "middle_tip",
)
"""A hand's markers that its pose (:data:`..person.HAND_RIG`) and finger signals come from."""
WIDTHS = {"ee": (7,), "finger_angle": (), "jaw": ()}
"""Per-sample shape of each stream the learner reads: a pose (position, w-x-y-z), two scalars."""


@dataclass(frozen=True)
class ArmRecording:
    """One arm of one demonstration, cleaned: (T, 3) positions (m), (T, 4) w-x-y-z quaternions,
    the cut indices (keyframe middles, first sample 0 and last T - 1 included) and jaw events
    as (sample index, ``close`` / ``open``)."""

    pos: np.ndarray
    quat: np.ndarray
    cuts: list[int]
    jaw: list[tuple[int, str]]


def _clean(x: np.ndarray, fs: float, what: str) -> np.ndarray:
    out = preprocess(x, fs, max_gap=int(MAX_GAP_S * fs)).data
    bad = np.isnan(out).any(axis=1)
    if bad.all():
        raise InvalidDemoFileError(f"{what} was never measured")
    if bad.any():  # gaps at the ends or too long: hold the nearest measured value
        idx = np.flatnonzero(~bad)
        nearest = idx[np.clip(np.searchsorted(idx, np.arange(len(out))), 0, len(idx) - 1)]
        out[bad] = out[nearest[bad]]
    return out


def arm_recording(demo: Demonstration, arm: str, task_layer: bool = True) -> ArmRecording:
    """Clean the end-effector, finger-angle and jaw streams of one arm and segment them.

    ``task_layer``: the demonstration is a task, cut into actions at its keyframes, so a moving
    hand without any keyframe and a segment too short to fit are refused. An action-layer take
    (``task_layer=False``) is one primitive and needs neither."""
    fs = float(demo.meta["frame_hz"])
    try:
        ee = on_clock(demo, f"ee/{arm}")
        angle = on_clock(demo, f"finger_angle/{arm}")
        jaw = on_clock(demo, f"jaw/{arm}")
    except (KeyError, ValueError) as exc:
        raise InvalidDemoFileError(
            f"demonstration of {demo.task} has no motion-capture streams for the {arm} hand "
            f"({exc}); gmm-primitives learns from the mocap-human demonstrator"
        ) from None
    where = f"demonstration of {demo.task} (seed {demo.seed}), {arm} hand"
    never = set(demo.meta.get("never_measured", []))
    for site in SIGNAL_MARKERS:
        name = f"marker/{arm}_{site}"
        if name not in demo.streams and name not in never:
            raise InvalidDemoFileError(
                f"{where}: marker stream {name} missing (and not listed as never measured): "
                "the hand's pose and finger signals are derived from it"
            )
    for name, stream in (("ee", ee), ("finger_angle", angle), ("jaw", jaw)):
        if stream.shape[1:] != WIDTHS[name]:
            want = "x".join(map(str, WIDTHS[name])) or "one number"
            got = "x".join(map(str, stream.shape[1:])) or "one number"
            raise InvalidDemoFileError(
                f"{where}: stream {name}/{arm} has {got} columns per sample, expected {want}"
            )
    pos = _clean(ee[:, :3], fs, f"ee/{arm}")
    quat = _clean(ee[:, 3:], fs, f"ee/{arm}")
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    n = len(pos)
    middles = [int(round((k.start + k.stop - 1) / 2)) for k in detect_keyframes(angle, fs)]
    if task_layer and not middles and _extent(pos) > UNMARKED_MOTION_M:
        raise InvalidDemoFileError(
            f"{where}: no keyframe gesture, but the hand moves {_extent(pos) * 1000:.0f} mm; "
            "the task is cut into actions at keyframes (middle finger closed and opened again)"
        )
    cuts = sorted({0, n - 1, *middles})
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        if task_layer and (b - a) / fs < MIN_SEGMENT_S:
            raise InvalidDemoFileError(
                f"{where}: segment at {a / fs:.2f}-{b / fs:.2f} s is too short to fit "
                f"(under {MIN_SEGMENT_S} s; the recording starts or ends inside a keyframe)"
            )
    events = detect_jaw_events(jaw, fs, close_below=JAW_CLOSE_BELOW_M, open_above=JAW_OPEN_ABOVE_M)
    return ArmRecording(pos, quat, cuts, [(e.index, e.kind) for e in events])


def _extent(pos: np.ndarray) -> float:
    """Largest distance (m) of a stream's positions from its first."""
    return float(np.max(np.linalg.norm(pos - pos[0], axis=1)))
