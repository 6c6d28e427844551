"""Grasp segmentation: what happened while the object was held.

Ehrenmann et al. (2002), §3, Fig. 2, step 2: during a grasp "the shape of the force graph
features a relative constant plateau" while no external force acts on the object; "if the
grasped object collides with the environment the force profile will change. The results are
high peaks i.e. both amplitude and frequency are oscillating". Three profiles are told apart:
static grasp, external forces and dynamic grasps (Zöllner et al. 2001 for the details, which
the paper does not give). Ours, sample by sample on the force clock:

* external force: the summed fingertip force minus its running median (:data:`MEDIAN_S`; a
  median keeps the grip's steps and ramps but removes oscillating peaks) has a running RMS
  (:data:`RMS_S`) above :data:`EXTERNAL_MIN_N` and :data:`EXTERNAL_FACTOR` times its own robust
  noise level over the grasp, or the running median itself steps faster than
  :data:`EXTERNAL_SLOPE_N_S` (a landing that the grip answers with a triggered response);
* dynamic grasp: the fingers move relative to each other (the spread of the five fingers'
  flexion rates, plus the abduction rates, above :data:`DYNAMIC_RAD_S`) while the grip force
  changes (running-median force slope above :data:`DYNAMIC_N_S`); where the fingers move so,
  an oscillating force is theirs, not an external one (a knock leaves the fingers still). The
  fingers closing together, more than they move against each other, are no manipulation: that
  is the grip's triggered response to a sudden load change such as the landing (Johansson and
  Westling 1988: 60-80 ms after it), part of the external force's profile;
* static grasp: the rest (the plateau).

Runs shorter than :data:`MIN_PHASE_S` join their neighbour. The put-down is the last
external-force phase: the carried object touching the table (:func:`place_contact`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import median_filter, uniform_filter1d

from lfd_bench.suites.household.learner.preprocess import Preprocessed
from lfd_bench.suites.household.learner.segmentation import GraspInterval
from lfd_bench.suites.household.streams import FINGERS, GLOVE_JOINTS

STATIC, EXTERNAL, DYNAMIC = "static", "external", "dynamic"
MEDIAN_S = 0.15
"""Running-median window: 1.5 periods of the slowest contact oscillation we expect (a table
knock rings at 10-30 Hz through the object and fingers, approx.), so the median removes it;
a fifth of the period of a 1.5 Hz finger manipulation, so the median follows that one."""
RMS_S = 0.1
EXTERNAL_MIN_N = 0.3
"""Least oscillation RMS (N, summed force) that counts as an external force."""
EXTERNAL_FACTOR = 4.0
EXTERNAL_SLOPE_N_S = 50.0
"""A step of the summed grip force faster than this (N/s, running median's slope) is external
too: a person's grip follows a carried object's inertial load smoothly (Flanagan and Wing
1993, grip force modulated in phase with load force during arm movements: a few newtons over
tenths of a second, 10-20 N/s), while a landing changes it within tens of milliseconds, the
fingers' triggered response following 60-80 ms later (Johansson and Westling 1988)."""
LETGO_S = 0.1
"""... and its last 0.1 s may hold the start of the grip's unloading as the fingers open (the
release instant is found from the finger motion, to a few samples)."""
SETTLE_S = 0.25
"""The grasp's first 0.25 s are the grip's loading phase (Johansson and Westling 1984): its
force steps there are the grasp's own, not external."""
DYNAMIC_RAD_S = 0.5
"""Relative finger motion (rad/s) beyond the fingers' common closing or opening that counts as
a dynamic grasp (the smoothed noise of the four abduction sensors' rates alone makes about
0.2-0.3 rad/s)."""
DYNAMIC_N_S = 1.0
"""Grip-force slope (N/s) that counts as changing forces."""
MIN_PHASE_S = 0.08
EXTERNAL_PAD_S = 0.05
"""An external-force run is widened by this each side (the RMS window blurs its edges)."""

_FINGER_FLEX = [
    [i for i, n in enumerate(GLOVE_JOINTS) if n.startswith(f) and not n.endswith("_abd")
     and n != "thumb_cmc_rot"]
    for f in FINGERS
]  # fmt: skip
_ABD = [i for i, n in enumerate(GLOVE_JOINTS) if n.endswith("_abd")]


@dataclass(frozen=True)
class Phase:
    """A labelled stretch of a grasp: ``kind`` one of static, external, dynamic (s)."""

    kind: str
    t0: float
    t1: float

    @property
    def duration(self) -> float:
        return self.t1 - self.t0


def _runs(labels: np.ndarray) -> list[tuple[int, int, int]]:
    """(label, start, end-exclusive) runs of an integer label array."""
    edges = np.nonzero(np.diff(labels))[0] + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [len(labels)]])
    return [(int(labels[a]), int(a), int(b)) for a, b in zip(starts, ends, strict=True)]


def label_samples(pre: Preprocessed, i0: int, i1: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-sample labels (0 static, 1 external, 2 dynamic) for samples i0..i1-1, and where the
    force itself shows an external event (an oscillating peak or a step), for onsets."""
    hz = pre.hz
    f = pre.forces[i0:i1].sum(axis=1)
    n = len(f)
    win = max(3, int(round(MEDIAN_S * hz)) | 1)
    base = median_filter(f, size=win, mode="nearest")
    hf = f - base
    rms = np.sqrt(
        np.maximum(0.0, uniform_filter1d(hf**2, max(1, int(round(RMS_S * hz))), mode="nearest"))
    )
    noise = 1.4826 * float(np.median(np.abs(hf - np.median(hf))))
    threshold = max(EXTERNAL_MIN_N, EXTERNAL_FACTOR * noise)
    slope = np.abs(np.gradient(base, 1.0 / hz)) if n > 1 else np.zeros(n)
    step = slope > EXTERNAL_SLOPE_N_S
    step[: int(round(SETTLE_S * hz))] = False  # the grip still loading
    guard = int(round(LETGO_S * hz))
    if guard:
        step[-guard:] = False  # the grip unloading as the hand lets go
    event = (np.abs(hf) > threshold) | step
    external = (rms > threshold) | step
    pad = int(round(EXTERNAL_PAD_S * hz))
    if pad and external.any():
        external = uniform_filter1d(external.astype(float), 2 * pad + 1, mode="nearest") > 0

    vel = pre.glove_vel[i0:i1]
    rates = np.stack([vel[:, idx].sum(axis=1) for idx in _FINGER_FLEX], axis=1)
    relative = np.sqrt(np.std(rates, axis=1) ** 2 + np.sum(vel[:, _ABD] ** 2, axis=1))
    common = np.abs(rates.mean(axis=1))
    # fingers moving against each other make the forces change in any rhythm; a knock leaves
    # the fingers still, so relative finger motion takes precedence over an oscillating force.
    relative_motion = relative - common > DYNAMIC_RAD_S
    moving = uniform_filter1d(relative_motion.astype(float), win, mode="nearest") > 0
    dynamic = moving & (slope > DYNAMIC_N_S)
    external &= ~moving
    labels = np.zeros(n, dtype=int)
    labels[external] = 1
    labels[dynamic] = 2
    return labels, event


def _merge_short(labels: np.ndarray, min_len: int) -> np.ndarray:
    """Runs shorter than ``min_len`` samples take the label of their longer neighbour."""
    labels = labels.copy()
    changed = True
    while changed:
        changed = False
        runs = _runs(labels)
        if len(runs) < 2:
            break
        for k, (_lab, a, b) in enumerate(runs):
            if b - a >= min_len:
                continue
            left = runs[k - 1] if k > 0 else None
            right = runs[k + 1] if k + 1 < len(runs) else None
            pick = max((r for r in (left, right) if r is not None), key=lambda r: r[2] - r[1])
            labels[a:b] = pick[0]
            changed = True
            break
    return labels


def grasp_phases(pre: Preprocessed, interval: GraspInterval) -> list[Phase]:
    """The static / external / dynamic phases of one grasp interval, in time order."""
    i0 = int(np.searchsorted(pre.t, interval.t_grasp))
    i1 = int(np.searchsorted(pre.t, interval.t_release, side="right"))
    if i1 - i0 < 2:
        return [Phase(STATIC, interval.t_grasp, interval.t_release)]
    raw, event = label_samples(pre, i0, i1)
    labels = _merge_short(raw, max(1, int(round(MIN_PHASE_S * pre.hz))))
    kinds = (STATIC, EXTERNAL, DYNAMIC)
    t = pre.t[i0:i1]
    out: list[Phase] = []
    for lab, a, b in _runs(labels):
        if lab == 1:  # the knock starts at the first peak, not where the RMS window first sees it
            above = np.nonzero(event[a:b])[0]
            if len(above) and out:
                a_new = a + int(above[0])
                out[-1] = Phase(out[-1].kind, out[-1].t0, float(t[a_new]))
                a = a_new
        t_end = float(t[b]) if b < len(t) else float(interval.t_release)
        out.append(Phase(kinds[lab], float(t[a]), t_end))
    return out


def place_contact(phases: list[Phase]) -> float | None:
    """When the carried object touched down: the start of the grasp's last external-force
    phase (None: no external force, the object was put down without a knock or handed over)."""
    ext = [p for p in phases if p.kind == EXTERNAL]
    return ext[-1].t0 if ext else None


def static_window(phases: list[Phase], interval: GraspInterval) -> tuple[float, float]:
    """The longest static phase (where the grasp type is read); the whole interval if none."""
    static = [p for p in phases if p.kind == STATIC]
    if not static:
        return interval.t_grasp, interval.t_release
    best = max(static, key=lambda p: p.duration)
    return best.t0, best.t1
