"""Trajectory segmentation: when the hand took hold of an object and when it let go.

Ehrenmann et al. (2002), §3, Fig. 2, step 1: "the time of contact between hand and object has to
[be] determined. This is done by analyzing the force values with a threshold based algorithm. To
improve the reliability of the system the results are fused with a second algorithm, based on
the analysis of trajectories of finger poses, velocity and acceleration w.r.t. to minima."

Ours, on the preprocessed force clock (:mod:`.preprocess`):

1. The summed fingertip force (low-passed at :data:`CONTACT_CUTOFF_HZ`) crosses
   :data:`FORCE_ON_N` upward (contact) and later falls below :data:`FORCE_OFF_N` (release),
   both counted from the pads' noise floor (:func:`force_floor`): a threshold with
   hysteresis, so sensor noise around one level does not chatter. Contacts apart by less than
   :data:`MERGE_S` are one.
2. Each contact is fused with the finger motion. Finger motions are peaks of the flexion
   speed (:func:`finger_speed`); opening motions those while the summed flexion rate
   (:func:`closure_rate`) is negative. The grasp instant is where the first finger motion that
   builds the grip (a force rise across it of at least :data:`GRIP_SHARE` of the largest, of
   those around the onset and during the contact; flexing or not: a rim hook takes hold with
   thumb and index extending) comes to rest: its velocity minimum (the acceleration's sign
   change) or where its speed has died to a tenth of the peak. The release instant is where
   the opening motion starts after which the contact has ended. A contact without a motion
   that builds the grip (a knock, a sensor blip) is no grasp and is dropped; a release without
   an opening motion keeps its force crossing.

:func:`segmentation_accuracy` scores found intervals against the demonstration's truth
(``meta["truth/actions"]``) with a stated tolerance (:data:`TOL_S`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.suites.household.learner.preprocess import Preprocessed, lowpass
from lfd_bench.suites.household.streams import GLOVE_JOINTS

FORCE_ON_N = 1.0
"""Summed fingertip force that starts a contact. Household objects of 0.1-0.5 kg need a few
newtons of grip (grip-force safety margins, Johansson and Westling 1984: grip about 1.5-2 times
the slip limit), so 1 N is reached early in every real grasp while FSR noise (a few 0.01 N per
pad, approx.) stays far below it."""
FORCE_OFF_N = 0.4
"""Summed force below which the contact has ended (hysteresis: 40 % of the onset level)."""
MERGE_S = 0.15
"""Contacts closer than this are one (a force dip while re-gripping is no release)."""
MIN_CONTACT_S = 0.2
"""Shorter contacts are not grasps (no object is picked and placed in 0.2 s)."""
SEARCH_BEFORE_S = 0.6
"""How far before a force onset the closing motion may peak (a reach-to-grasp closes the hand
over roughly its last 0.5 s, Jeannerod 1984)."""
PEAK_SEPARATION_S = 0.3
"""Two closing motions are separate when their speed peaks are this far apart."""
SEARCH_AFTER_S = 0.6
"""How far after a release crossing the opening motion may peak."""
CONTACT_LAG_S = 0.6
"""How long after the force onset the closing motion may peak and, after its peak, come to rest
(the fingertips may touch during the approach, before the hand closes; closing to a stable grip
takes 0.3-0.6 s: Johansson and Westling 1984, preload phase and grip-force rise), and how long
before the force has gone the opening motion may have started (the pads unload while the hand
opens)."""
MIN_PEAK_RAD_S = 0.5
"""Least flexion speed (norm over the flexion sensors, rad/s) that counts as finger motion; the
actual threshold is the larger of this and :data:`NOISE_FACTOR` times the record's median."""
NOISE_FACTOR = 3.0
"""The flexion speed's noise is the norm of 11 nearly independent noisy rates, so its spread is
narrow about its median (a chi distribution with 11 degrees of freedom: its 99.9th percentile is
under twice the median); three times the record's median speed is motion, not noise."""
CONTACT_CUTOFF_HZ = 5.0
"""The summed force is low-passed at this (zero-phase) before the threshold: a grip builds up
over 0.1-0.2 s, so 5 Hz keeps its onset while it takes most of the five pads' summed noise."""
LOW_FRACTION = 0.1
"""A closing or opening motion has come to rest (or not yet started) where the flexion speed is
below a tenth of its peak: the start of the velocity minimum (its lowest sample lies on the
noise floor and is noise)."""
MINIMUM_FRACTION = 0.2
"""... or at a velocity minimum (the acceleration's - to + zero crossing) below a fifth of the
peak, where one motion runs into the next without coming to rest (a wiggle on the flank, above
it, is none)."""
TOL_S = 0.15
"""Tolerance for a found grasp or release instant to count as correct: 15 samples at the force
rate, about the time the fingers take to build up grip after touching (our choice)."""

FLEXION = tuple(
    i
    for i, n in enumerate(GLOVE_JOINTS)
    if n.endswith(("_mcp", "_pip", "_dip", "_ip", "_flex")) and n != "wrist_flex"
)
"""Glove columns that close and open the hand (abduction, palm arch and wrist excluded)."""


@dataclass(frozen=True)
class GraspInterval:
    """One contact: the hand held an object from ``t_grasp`` to ``t_release`` (s).

    ``t_force_on``/``t_force_off`` are the raw threshold crossings; ``refined_grasp`` and
    ``refined_release`` say whether a finger-motion minimum moved them."""

    t_grasp: float
    t_release: float
    t_force_on: float
    t_force_off: float
    refined_grasp: bool = True
    refined_release: bool = True

    @property
    def duration(self) -> float:
        return self.t_release - self.t_grasp

    def to_dict(self) -> dict[str, Any]:
        return {
            "t_grasp": self.t_grasp,
            "t_release": self.t_release,
            "t_force_on": self.t_force_on,
            "t_force_off": self.t_force_off,
            "refined_grasp": self.refined_grasp,
            "refined_release": self.refined_release,
        }


EDGE_S = 0.25
"""The record's first and last 0.25 s of finger speed are not trusted: the zero-phase filter's
start-up transient there looks like motion (about three time constants of the 6 Hz filter)."""


def finger_speed(pre: Preprocessed) -> np.ndarray:
    """Flexion speed (T,): the norm of the flexion sensors' velocity (rad/s), its untrusted
    edges (:data:`EDGE_S`) set to the record's median."""
    s = np.linalg.norm(pre.glove_vel[:, FLEXION], axis=1)
    edge = min(len(s) // 4, int(round(EDGE_S * pre.hz)))
    if edge:
        s[:edge] = s[-edge:] = float(np.median(s))
    return s


def closure_rate(pre: Preprocessed) -> np.ndarray:
    """Sum of the flexion sensors' velocities (T,): positive while the hand closes, negative
    while it opens (the speed alone cannot tell a grasp's closing from a release's opening)."""
    return pre.glove_vel[:, FLEXION].sum(axis=1)


def force_floor(force_sum: np.ndarray) -> float:
    """The summed force's level with nothing held: the median of the samples below
    :data:`FORCE_ON_N` (the pads' noise is clipped at zero, so it adds up to a positive
    floor; the thresholds count from it)."""
    quiet = force_sum[force_sum < FORCE_ON_N]
    return float(np.median(quiet)) if len(quiet) else 0.0


def contacts(force_sum: np.ndarray, t: np.ndarray) -> list[tuple[int, int]]:
    """Sample index pairs (on, off) of the force threshold with hysteresis (both levels above
    the :func:`force_floor`), merged and pruned."""
    floor = force_floor(force_sum)
    on_n, off_n = FORCE_ON_N + floor, FORCE_OFF_N + floor
    out: list[list[int]] = []
    on = None
    for i, f in enumerate(force_sum):
        if on is None and f > on_n:
            on = i
        elif on is not None and f < off_n:
            out.append([on, i])
            on = None
    if on is not None:
        out.append([on, len(force_sum) - 1])
    merged: list[list[int]] = []
    for a, b in out:
        if merged and t[a] - t[merged[-1][1]] < MERGE_S:
            merged[-1][1] = b
        else:
            merged.append([a, b])
    return [(a, b) for a, b in merged if t[b] - t[a] >= MIN_CONTACT_S]


def _local_minima(s: np.ndarray) -> np.ndarray:
    """Indices where the speed stops falling and starts rising (the acceleration's - to +
    zero crossing)."""
    d = np.diff(s)
    return np.nonzero((d[:-1] < 0) & (d[1:] >= 0))[0] + 1


def _level(s: np.ndarray, peak: int, floor: float) -> float:
    """Speed at which a closing or opening motion has died down: a tenth of its peak, but not
    below twice the record's noise floor."""
    return max(LOW_FRACTION * float(s[peak]), 2.0 * floor)


def _rest_after(s: np.ndarray, t: np.ndarray, peak: int, floor: float) -> int | None:
    """Where the motion peaking at ``peak`` comes to rest: the first velocity minimum after it
    (a local minimum below :data:`MINIMUM_FRACTION` of the peak) or where the speed has died
    down to :data:`LOW_FRACTION` of it, whichever comes first."""
    end = min(len(s) - 1, int(np.searchsorted(t, t[peak] + CONTACT_LAG_S)))
    seg = s[peak : end + 1]
    low = np.nonzero(seg <= _level(s, peak, floor))[0]
    minima = _local_minima(seg)
    minima = minima[seg[minima] < MINIMUM_FRACTION * s[peak]]
    found = [int(x[0]) for x in (low, minima) if len(x)]
    return peak + min(found) if found else None


GRIP_SHARE = 0.5
"""A finger motion builds the grip when the summed force rises across it by at least this share
of the largest rise in the contact: the first such is the grasp (a set-down's grip response or
a regrip later in the hold raises the force too, sometimes more)."""


def _grasp_instant(
    s: np.ndarray,
    f: np.ndarray,
    t: np.ndarray,
    on: int,
    off: int,
    peak_min: float,
    floor: float,
) -> int | None:
    """Where the finger motion that builds the grip comes to rest, or None without one.

    Finger motions (speed peaks, §3's minima of finger-joint velocity between them) from
    :data:`SEARCH_BEFORE_S` before the onset to :data:`CONTACT_LAG_S` after it, and later ones
    while the contact lasts (the fingertips may brush the object during the reach's
    pre-shaping before the hand closes on it): the grasp is the first across which the summed
    force rises by :data:`GRIP_SHARE` of the most any does. Not only flexing motions: a rim
    hook closes with the thumb and index extending (their summed flexion rate is -1 to -2.6
    rad/s as they take hold), and a flexing-only search found the plate's grasp at its
    set-down, 5.7 s late."""
    lo = int(np.searchsorted(t, t[on] - SEARCH_BEFORE_S))
    hi = max(int(np.searchsorted(t, t[on] + CONTACT_LAG_S)), off)
    if hi <= lo + 2:
        return None
    moving = s[lo:hi]
    sep = int(round(PEAK_SEPARATION_S * (len(t) - 1) / (t[-1] - t[0])))
    peaks = sorted(lo + int(i) for i in _local_maxima(moving, sep) if moving[i] >= peak_min)
    rises: list[tuple[int, float]] = []
    for peak in peaks:
        rest = _rest_after(s, t, peak, floor)
        if rest is None or rest >= off:
            continue
        before = f[max(0, int(np.searchsorted(t, t[peak] - SEARCH_BEFORE_S / 2)))]
        after = f[min(len(f) - 1, int(np.searchsorted(t, t[rest] + MERGE_S)))]
        rises.append((rest, float(after - before)))
    if not rises:
        return None
    top = max(r for _, r in rises)
    if top <= 0:
        return None
    return next(rest for rest, r in rises if r >= GRIP_SHARE * top)


def _local_maxima(x: np.ndarray, sep: int) -> np.ndarray:
    """Indices of local maxima of ``x`` at least ``sep`` samples from a higher one."""
    d = np.diff(x)
    cand = np.nonzero((np.concatenate([[1.0], d]) > 0) & (np.concatenate([d, [-1.0]]) <= 0))[0]
    cand = cand[np.argsort(-x[cand])]
    kept: list[int] = []
    for i in cand:
        if all(abs(int(i) - k) >= sep for k in kept):
            kept.append(int(i))
    return np.array(sorted(kept), dtype=int)


def _rest_before(s: np.ndarray, t: np.ndarray, peak: int, floor: float) -> int | None:
    """Where the motion peaking at ``peak`` started: the last velocity minimum before it or the
    last sample still below :data:`LOW_FRACTION` of it, whichever is later."""
    start = max(0, int(np.searchsorted(t, t[peak] - CONTACT_LAG_S)))
    seg = s[start : peak + 1]
    low = np.nonzero(seg <= _level(s, peak, floor))[0]
    minima = _local_minima(seg)
    minima = minima[seg[minima] < MINIMUM_FRACTION * s[peak]]
    found = [int(x[-1]) for x in (low, minima) if len(x)]
    return start + max(found) if found else None


def _release_instant(
    s: np.ndarray,
    c: np.ndarray,
    f: np.ndarray,
    t: np.ndarray,
    grasp: int,
    off: int,
    peak_min: float,
    floor: float,
) -> int | None:
    """Where the opening motion that lets go starts, or None without one: of the opening
    motions (speed peaks while the flexion rate is negative) from :data:`CONTACT_LAG_S` before
    the force has gone to :data:`SEARCH_AFTER_S` after, the first after which the contact has
    ended (a fingertip brushing the object as the hand withdraws makes a later one; the grip's
    loosening after a triggered grip response on landing, Johansson and Westling 1988, an
    earlier one that leaves the grip on), else the one across which the force falls most."""
    lo = max(grasp + 1, int(np.searchsorted(t, t[off] - CONTACT_LAG_S)))
    hi = int(np.searchsorted(t, t[off] + SEARCH_AFTER_S))
    if hi <= lo + 2:
        return None
    opening = np.where(c[lo:hi] < 0, s[lo:hi], 0.0)
    sep = int(round(PEAK_SEPARATION_S * (len(t) - 1) / (t[-1] - t[0])))
    peaks = [lo + int(i) for i in _local_maxima(opening, sep) if opening[i] >= peak_min]
    step = int(round(MERGE_S * (len(t) - 1) / (t[-1] - t[0])))
    off_n = force_floor(f) + FORCE_OFF_N
    best, drop_best, ended = None, -np.inf, False
    for peak in peaks:
        start = _rest_before(s, t, peak, floor)
        if start is None or start <= grasp:
            continue
        after = float(f[peak : peak + 2 * step + 1].min())  # where the opening got the force
        drop = f[max(0, start - step)] - after
        if after < off_n:  # the contact ends with this one: the first such is the release
            if not ended or start < (best or 0):
                best, ended = start, True
            if ended:
                break
        elif not ended and drop > drop_best:
            best, drop_best = start, drop
    return best


def segment(pre: Preprocessed, where: str = "demonstration") -> list[GraspInterval]:
    """The grasp intervals of a demonstration (§3 trajectory segmentation), in time order.

    Raises :class:`InvalidDemoFileError` when there is no contact at all: a pick-and-place
    demonstration without one holds nothing to learn."""
    t = pre.t
    fsum = lowpass(pre.forces.sum(axis=1), pre.hz, CONTACT_CUTOFF_HZ)
    found = contacts(fsum, t)
    if not found:
        raise InvalidDemoFileError(
            f"{where} has no contact: the summed fingertip force never exceeds "
            f"{FORCE_ON_N} N for {MIN_CONTACT_S} s (peak {fsum.max():.2f} N)"
        )
    s = finger_speed(pre)
    c = closure_rate(pre)
    floor = float(np.median(s))
    peak_min = max(MIN_PEAK_RAD_S, NOISE_FACTOR * floor)
    out: list[GraspInterval] = []
    for on, off in found:
        g = _grasp_instant(s, fsum, t, on, off, peak_min, floor)
        if g is None:
            continue  # no closing motion, or a contact over before the hand closed: no grasp
        r = _release_instant(s, c, pre.forces.sum(axis=1), t, g, off, peak_min, floor)
        refined_r = r is not None
        r_i = r if r is not None else off
        out.append(
            GraspInterval(
                float(t[g]), float(t[r_i]), float(t[on]), float(t[off]), True, bool(refined_r)
            )  # fmt: skip
        )
    return out


# Scoring against truth --------------------------------------------------------------------


@dataclass(frozen=True)
class SegmentationScore:
    """Found grasp intervals against true ones (one-to-one, nearest grasp instants first).

    ``grasp_errors``/``release_errors`` (s, signed found - true) are of the matched pairs; a
    pair is a hit when both instants are within ``tol_s``."""

    n_true: int
    n_found: int
    matched: int
    hits: int
    grasp_errors: tuple[float, ...]
    release_errors: tuple[float, ...]
    tol_s: float

    @property
    def missed(self) -> int:
        return self.n_true - self.matched

    @property
    def spurious(self) -> int:
        return self.n_found - self.matched

    @property
    def accuracy(self) -> float:
        """Hits over the union of true and found intervals: 1 only with every true grasp found
        within tolerance and nothing spurious."""
        union = self.n_true + self.spurious
        return self.hits / union if union else 1.0

    @property
    def worst_error_s(self) -> float:
        errs = [abs(e) for e in self.grasp_errors + self.release_errors]
        return max(errs) if errs else 0.0


def _times(x: GraspInterval | Mapping[str, Any]) -> tuple[float, float]:
    if isinstance(x, GraspInterval):
        return x.t_grasp, x.t_release
    return float(x["t_grasp"]), float(x["t_release"])


def match(
    found: Sequence[GraspInterval | Mapping[str, Any]],
    truth: Sequence[GraspInterval | Mapping[str, Any]],
    max_gap_s: float = 1.0,
) -> list[tuple[int, int]]:
    """One-to-one (found index, true index) pairs, closest grasp instants first; a pair needs
    its intervals to overlap or their grasp instants within ``max_gap_s``."""
    f = [_times(x) for x in found]
    g = [_times(x) for x in truth]
    pairs = []
    for i, (a0, a1) in enumerate(f):
        for j, (b0, b1) in enumerate(g):
            overlap = min(a1, b1) - max(a0, b0)
            if overlap > 0 or abs(a0 - b0) <= max_gap_s:
                pairs.append((abs(a0 - b0) + abs(a1 - b1), i, j))
    used_f: set[int] = set()
    used_t: set[int] = set()
    out = []
    for _, i, j in sorted(pairs):
        if i not in used_f and j not in used_t:
            used_f.add(i)
            used_t.add(j)
            out.append((i, j))
    return sorted(out)


def segmentation_accuracy(
    found: Iterable[GraspInterval | Mapping[str, Any]],
    truth: Iterable[GraspInterval | Mapping[str, Any]],
    tol_s: float = TOL_S,
) -> SegmentationScore:
    """Score found grasp intervals against the true ones (``meta["truth/actions"]``)."""
    found, truth = list(found), list(truth)
    pairs = match(found, truth)
    ge, re, hits = [], [], 0
    for i, j in pairs:
        (a0, a1), (b0, b1) = _times(found[i]), _times(truth[j])
        ge.append(a0 - b0)
        re.append(a1 - b1)
        hits += abs(a0 - b0) <= tol_s and abs(a1 - b1) <= tol_s
    return SegmentationScore(len(truth), len(found), len(pairs), hits, tuple(ge), tuple(re), tol_s)
