"""From raw glove, force, tracker and camera streams to one clean record on one clock.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002), §3: "the system extracts and smoothes finger
joint movements and hand positions in 3D space. To reduce noise in trajectory information, the
user's hand is additionally observed by the camera system. Both measurements are fused using
confidence factors". The paper does not give its confidence factors; ours come from each
sensor's error model, and the fusion is their inverse-variance weighted average on a common
clock (the fingertip forces' clock, :data:`~lfd_bench.suites.household.streams.FORCE_HZ`, the
rate segmentation works at):

* tracker: its position error grows with the distance from the transmitter because the room's
  metal distorts the field: below 1.2 cm up to 1.2 m and up to 5 cm farther, after calibration
  (Day, Murdoch and Dumas, J. Biomechanics 2000, who measured out to about 2 m).
  :func:`tracker_sigma` is that error as a standard deviation, 1.2 cm out to 1.2 m, rising
  linearly to 5 cm at 2 m and flat beyond.
* camera: a stereo estimate of the wrist point; its own error :data:`CAMERA_SIGMA_M` when seen
  at the instant, growing with the time since the nearest frame at the hand's speed bound
  :data:`HAND_SPEED_MS` (so a frame 100 ms old counts for little, and an occluded stretch for
  nothing).

The tracker's orientation is kept as measured (the camera sees no orientation). Everything is
validated first (:func:`validate`): bad input raises one line of
:class:`~lfd_bench.exceptions.InvalidDemoFileError`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import butter, sosfiltfilt

from lfd_bench.demo.record import Demonstration, Stream
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.suites.household.streams import (
    FINGERS,
    FORCE_HZ,
    GLOVE_JOINTS,
    TRANSMITTER_META,
)

GLOVE = "glove/joints"
FORCES = "glove/forces"
TRACKER = "tracker/wrist"
CAMERA = "camera/hand"
OBJECT_PREFIX = "camera/object/"
OBJECT_SUFFIX = "/pose"

GLOVE_CUTOFF_HZ = 6.0
"""Low-pass corner for the glove angles (zero-phase, 2nd order Butterworth). Voluntary finger
movement has its power below about 5 Hz; the glove's noise is white up to its 50 Hz Nyquist, so
6 Hz keeps the closing and opening motions and their velocity minima (our choice)."""
FORCE_CUTOFF_HZ = 20.0
"""Low-pass corner for the fingertip forces: light, because the table contact's oscillating
peaks (§3, Fig. 2) must survive; it only takes the sensor's white noise above 20 Hz."""
WRIST_CUTOFF_HZ = 4.0
"""Low-pass corner of the fused wrist position (hand transport is slower than finger motion)."""

TRACKER_NEAR_SIGMA_M = 0.012
TRACKER_FAR_SIGMA_M = 0.05
TRACKER_NEAR_M = 1.2
TRACKER_FAR_M = 2.0
"""Tracker error model (Day et al. 2000, after calibration): < 1.2 cm to 1.2 m, up to 5 cm
farther; 2 m, where it reaches 5 cm, is the far end of their measurements."""
CAMERA_SIGMA_M = 0.01
"""Camera-head wrist estimate when the hand is in view: stereo hand tracking at 1-2 m is good
to a few mm up to about 1 cm (approx.; the reason §3 fuses it with the tracker); we take the
upper end, a pessimistic confidence."""
HAND_SPEED_MS = 1.0
"""Bound on hand speed used to age a camera frame: a frame dt old is off by up to 1 m/s * dt."""


@dataclass(frozen=True)
class Preprocessed:
    """One demonstration on the force clock ``t`` (T,).

    ``glove`` (T, 22) smoothed angles, ``glove_vel`` and ``glove_acc`` their time derivatives;
    ``forces`` (T, 5) lightly smoothed fingertip forces in FINGERS order (``forces_raw``
    unsmoothed, resampled); ``wrist`` (T, 7) fused wrist pose; ``tracker_weight`` (T,) the
    tracker's share of the fused position (1: camera ignored); ``objects`` each recognised
    object's raw camera stream (irregular: frames are missing where it was occluded)."""

    t: np.ndarray
    glove: np.ndarray
    glove_vel: np.ndarray
    glove_acc: np.ndarray
    forces: np.ndarray
    forces_raw: np.ndarray
    wrist: np.ndarray
    tracker_weight: np.ndarray
    objects: Mapping[str, Stream] = field(default_factory=dict)

    @property
    def hz(self) -> float:
        return float((len(self.t) - 1) / (self.t[-1] - self.t[0]))


def validate(demo: Demonstration) -> None:
    """Refuse input the analysis cannot read, each with one line naming the problem."""
    where = f"demonstration of {demo.task}"
    glove = demo.stream(GLOVE)
    forces = demo.stream(FORCES)
    tracker = demo.stream(TRACKER)
    if glove.x.ndim != 2 or glove.x.shape[1] != len(GLOVE_JOINTS):
        width = glove.x.shape[1] if glove.x.ndim == 2 else f"shape {glove.x.shape[1:]} of"
        raise InvalidDemoFileError(
            f"{where}: {GLOVE} has {width} sensors; the glove has "
            f"{len(GLOVE_JOINTS)} ({', '.join(GLOVE_JOINTS[:3])}, ...)"
        )
    if forces.x.ndim != 2 or forces.x.shape[1] != len(FINGERS):
        raise InvalidDemoFileError(
            f"{where}: {FORCES} has shape {forces.x.shape}; expected (T, {len(FINGERS)}) "
            f"in the order {', '.join(FINGERS)}"
        )
    if tracker.x.ndim != 2 or tracker.x.shape[1] != 7:
        raise InvalidDemoFileError(
            f"{where}: {TRACKER} must be (T, 7) poses, got {tracker.x.shape}"
        )
    for name, s in demo.streams.items():
        if not (np.all(np.isfinite(s.x)) and np.all(np.isfinite(s.t))):
            raise InvalidDemoFileError(f"{where}: stream {name!r} contains NaN or infinite values")
        if len(s.t) < 2 or np.any(np.diff(s.t) <= 0):
            raise InvalidDemoFileError(f"{where}: stream {name!r} timestamps are not increasing")
    if np.any(forces.x < 0):
        i, j = np.argwhere(forces.x < 0)[0]
        raise InvalidDemoFileError(
            f"{where}: {FORCES} has negative forces ({forces.x[i, j]:.3g} N on the "
            f"{FINGERS[j]} at t={forces.t[i]:.2f} s); a force-sensing resistor reads only "
            "pressure (>= 0)"
        )
    if CAMERA in demo.streams and demo.streams[CAMERA].x.shape[1:] != (3,):
        raise InvalidDemoFileError(
            f"{where}: {CAMERA} must be (T, 3) positions, got {demo.streams[CAMERA].x.shape}"
        )


def lowpass(x: np.ndarray, hz: float, cutoff_hz: float) -> np.ndarray:
    """Zero-phase 2nd-order Butterworth low-pass along axis 0 (no lag, so velocity minima stay
    where they were)."""
    if len(x) < 16 or cutoff_hz >= 0.5 * hz:
        return np.array(x, dtype=float)
    sos = butter(2, cutoff_hz, fs=hz, output="sos")
    return sosfiltfilt(sos, x, axis=0)


def resample(s: Stream, t: np.ndarray) -> np.ndarray:
    """Linear interpolation of every column of ``s`` onto ``t`` (held at the ends)."""
    x = s.x.reshape(len(s.t), -1)
    out = np.stack([np.interp(t, s.t, x[:, k]) for k in range(x.shape[1])], axis=1)
    return out.reshape((len(t),) + s.x.shape[1:])


def tracker_sigma(distance_m: np.ndarray) -> np.ndarray:
    """Tracker position error (m, one sigma) at a distance from the transmitter (Day et al.)."""
    frac = np.clip((distance_m - TRACKER_NEAR_M) / (TRACKER_FAR_M - TRACKER_NEAR_M), 0.0, 1.0)
    return TRACKER_NEAR_SIGMA_M + frac * (TRACKER_FAR_SIGMA_M - TRACKER_NEAR_SIGMA_M)


def camera_on_clock(camera: Stream, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The camera's wrist point on ``t`` and its error (m, one sigma): linear between the two
    frames around each instant, the error growing with the time to the nearer of them."""
    pos = resample(camera, t)
    i = np.clip(np.searchsorted(camera.t, t), 1, len(camera.t) - 1)
    age = np.minimum(np.abs(t - camera.t[i - 1]), np.abs(camera.t[i] - t))
    return pos, CAMERA_SIGMA_M + HAND_SPEED_MS * age


def fuse_positions(
    tracker_pos: np.ndarray,
    tracker_sig: np.ndarray,
    camera_pos: np.ndarray | None,
    camera_sig: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray]:
    """Inverse-variance weighted average of the two position estimates (the confidence factor
    of each is 1/sigma^2); returns the fused positions and the tracker's weight (T,)."""
    if camera_pos is None or camera_sig is None:
        return tracker_pos.copy(), np.ones(len(tracker_pos))
    wt = 1.0 / tracker_sig**2
    wc = 1.0 / camera_sig**2
    w = wt / (wt + wc)
    return w[:, None] * tracker_pos + (1.0 - w[:, None]) * camera_pos, w


def _slerp_stream(s: Stream, t: np.ndarray) -> np.ndarray:
    """Orientation on ``t``: normalised linear interpolation of sign-aligned quaternions (the
    tracker's 60 Hz steps are small, so nlerp equals slerp to well below its 0.15 deg noise)."""
    q = s.x[:, 3:7].copy()
    flip = np.cumprod(np.where(np.sum(q[1:] * q[:-1], axis=1) < 0, -1.0, 1.0))
    q[1:] *= flip[:, None]
    out = resample(Stream(s.t, q), t)
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def preprocess(demo: Demonstration, transmitter: np.ndarray | None = None) -> Preprocessed:
    """Validate, smooth, fuse and resample a demonstration onto the force clock.

    ``transmitter``: the tracker transmitter's world position; by default the demonstration's
    ``meta[TRANSMITTER_META]``; where neither is given the tracker is weighed by its near-range
    error everywhere (it is then trusted as in the best case)."""
    validate(demo)
    forces = demo.stream(FORCES)
    t0 = max(forces.t[0], demo.stream(GLOVE).t[0], demo.stream(TRACKER).t[0])
    t1 = min(forces.t[-1], demo.stream(GLOVE).t[-1], demo.stream(TRACKER).t[-1])
    if t1 - t0 < 0.5:
        raise InvalidDemoFileError(
            f"demonstration of {demo.task}: glove, forces and tracker overlap for only "
            f"{max(t1 - t0, 0.0):.2f} s"
        )
    n = int(np.floor((t1 - t0) * FORCE_HZ + 1e-9)) + 1
    t = t0 + np.arange(n) / FORCE_HZ
    glove = lowpass(resample(demo.stream(GLOVE), t), FORCE_HZ, GLOVE_CUTOFF_HZ)
    vel = np.gradient(glove, t, axis=0)
    acc = np.gradient(vel, t, axis=0)
    f_raw = resample(forces, t)
    f = np.maximum(lowpass(f_raw, FORCE_HZ, FORCE_CUTOFF_HZ), 0.0)

    tracker = demo.stream(TRACKER)
    tpos = resample(Stream(tracker.t, tracker.x[:, :3]), t)
    if transmitter is None and TRANSMITTER_META in demo.meta:
        transmitter = np.asarray(demo.meta[TRANSMITTER_META], dtype=float)
    if transmitter is not None:
        if transmitter.shape != (3,) or not np.all(np.isfinite(transmitter)):
            raise InvalidDemoFileError(
                f"demonstration of {demo.task}: {TRANSMITTER_META} must be 3 finite numbers"
            )
        tsig = tracker_sigma(np.linalg.norm(tpos - transmitter, axis=1))
    else:
        tsig = np.full(n, TRACKER_NEAR_SIGMA_M)
    cam = demo.streams.get(CAMERA)
    cpos, csig = camera_on_clock(cam, t) if cam is not None and len(cam.t) >= 2 else (None, None)
    pos, w = fuse_positions(tpos, tsig, cpos, csig)
    pos = lowpass(pos, FORCE_HZ, WRIST_CUTOFF_HZ)
    wrist = np.concatenate([pos, _slerp_stream(tracker, t)], axis=1)

    objects = {
        name[len(OBJECT_PREFIX) : -len(OBJECT_SUFFIX)]: s
        for name, s in demo.streams.items()
        if name.startswith(OBJECT_PREFIX) and name.endswith(OBJECT_SUFFIX)
    }
    return Preprocessed(t, glove, vel, acc, f, f_raw, wrist, w, objects)
