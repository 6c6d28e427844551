"""One demonstration's whole analysis: grasp intervals, their phases, types, objects, mappings.

The stages of Ehrenmann et al. (2002) §3-§4 in order, each in its own module: preprocessing
(:mod:`.preprocess`), trajectory segmentation (:mod:`.segmentation`), grasp segmentation
(:mod:`.grasp_phases`), the grasp type (:mod:`.grasp_types`), which object was moved and what it
stood on (here), and the grasp's mapping onto the Barrett hand (:mod:`.grasp_mapping`). The
result, :class:`Analysis`, is what the macro-operator tree (:mod:`.macro_ops`) is built from and
what the supervisor (:mod:`.supervisor`) reviews; :func:`analyse_intervals` re-runs the
per-grasp stages on corrected intervals, types and objects.

Which object: the one whose recognised pose (``camera/object/<name>/pose``) moved between just
before the grasp and just after the release, by more than :data:`MOVED_M`. What it stood on: an
object under it (a saucer: within :data:`STACK_XY_M` across and up to :data:`STACK_Z_M` below),
else the highest of the given supports' tops under it (:class:`Support`: the room's furniture,
``room.Box`` counter, tray, table top, shelf, passed in by the caller), else ``"unknown"``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from lfd_bench.demo.record import Demonstration, Stream
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.suites.household.learner.grasp_mapping import MappedGrasp, map_demonstrated_grasp
from lfd_bench.suites.household.learner.grasp_phases import (
    Phase,
    grasp_phases,
    place_contact,
    static_window,
)
from lfd_bench.suites.household.learner.grasp_types import (
    PROTOTYPE_CLASSIFIER,
    Classified,
    GraspClassifier,
    contact_pattern,
)
from lfd_bench.suites.household.learner.preprocess import Preprocessed, preprocess
from lfd_bench.suites.household.learner.segmentation import GraspInterval, segment

MOVED_M = 0.03
"""An object moved when its recognised position changed by more than this (the camera's object
recognition is good to about a centimetre, approx.; three times that)."""
LOOK_S = 1.0
"""Window before a grasp and after a release over which an object's rest pose is the median."""
GAP_S = 0.05
"""Samples this close to the grasp or release are left out of the rest windows (the hand is on
the object, occluding or nudging it)."""
STACK_XY_M = 0.06
"""An object stands on another when their centres are within this across (a cup on a saucer:
the saucer's well is about 5 cm across, approx.)."""
STACK_Z_M = 0.1
"""... and the other's origin at most this far below (and no more than 1 cm above)."""
SURFACE_ABOVE_M = 0.02
SURFACE_BELOW_M = 0.3
"""An object's origin may be up to 2 cm below a surface top (recognition error) and up to 30 cm
above it (an origin at the object's centre or top) to stand on it."""
UNKNOWN = "unknown"
GRASP_POSE_S = 0.15
"""The wrist pose of the grasp is its mean over this long after the grasp instant (fingers
closed, the object not yet lifted: a person lifts 0.2-0.4 s after the grip force builds up,
Johansson and Westling 1984)."""


class Support(Protocol):
    """Anything a thing can stand on: a name, a top height (m) and a footprint test. The
    room's furniture (``lfd_bench.suites.household.room.Box``: counter, tray, table top, shelf)
    is one; :class:`Surface` is a plain axis-aligned one."""

    name: str
    top: float

    def contains(self, xy: np.ndarray, margin: float = 0.0) -> bool: ...


@dataclass(frozen=True)
class Surface:
    """A horizontal support: name, top height (m) and its footprint [xmin, xmax] x [ymin, ymax]."""

    name: str
    top: float
    xmin: float
    xmax: float
    ymin: float
    ymax: float

    def contains(self, xy: np.ndarray, margin: float = 0.0) -> bool:
        x, y = float(xy[0]), float(xy[1])
        return bool(self.xmin - margin <= x <= self.xmax + margin
                    and self.ymin - margin <= y <= self.ymax + margin)  # fmt: skip


@dataclass(frozen=True)
class ActionAnalysis:
    """One grasp interval analysed: its phases, type, object, supports and mapping.

    ``obj`` is None when no recognised object moved; ``pose_before``/``pose_after`` the object's
    rest poses (7,) before the grasp and after the release; ``t_contact_table`` the put-down's
    external-force onset (None: none found); ``static`` the window (s) the type and mapping read;
    ``mean_glove`` (22,), ``mean_forces`` (5,) their means there; ``wrist`` (7,) the fused
    wrist just after the grasp instant (:data:`GRASP_POSE_S`)."""

    interval: GraspInterval
    phases: tuple[Phase, ...]
    grasp_type: str
    classified: Classified | None
    contacts: tuple[bool, ...]
    obj: str | None
    support_before: str
    support_after: str
    pose_before: np.ndarray | None
    pose_after: np.ndarray | None
    t_contact_table: float | None
    static: tuple[float, float]
    mean_glove: np.ndarray
    mean_forces: np.ndarray
    wrist: np.ndarray
    mapped: MappedGrasp | None


@dataclass(frozen=True)
class Analysis:
    """A demonstration analysed: the preprocessed record and its actions in time order."""

    pre: Preprocessed
    actions: tuple[ActionAnalysis, ...]
    surfaces: tuple[Support, ...] = field(default_factory=tuple)
    classifier: GraspClassifier = PROTOTYPE_CLASSIFIER
    """What named the grasp types (a re-analysis of corrected segments uses it again)."""


def _rest_pose(s: Stream, t0: float, t1: float, nearest: float) -> np.ndarray | None:
    """Median position (and the orientation nearest the window's middle) of a pose stream over
    [t0, t1]; the sample nearest ``nearest`` where the window holds none."""
    m = (s.t >= t0) & (s.t <= t1)
    if not m.any():
        if len(s.t) == 0:
            return None
        k = int(np.argmin(np.abs(s.t - nearest)))
        return s.x[k].copy()
    x = s.x[m]
    mid = int(np.argmin(np.abs(s.t[m] - 0.5 * (t0 + t1))))
    return np.concatenate([np.median(x[:, :3], axis=0), x[mid, 3:7]])


def object_poses(pre: Preprocessed, t_before: float, t_after: float) -> dict[str, tuple]:
    """Each recognised object's rest pose before ``t_before`` and after ``t_after``."""
    out = {}
    for name, s in pre.objects.items():
        before = _rest_pose(s, t_before - LOOK_S, t_before - GAP_S, t_before)
        after = _rest_pose(s, t_after + GAP_S, t_after + LOOK_S, t_after)
        out[name] = (before, after)
    return out


def moved_object(poses: Mapping[str, tuple]) -> str | None:
    """The object that moved most between the two rest poses, if by more than MOVED_M."""
    best, dist = None, MOVED_M
    for name, (before, after) in poses.items():
        if before is None or after is None:
            continue
        d = float(np.linalg.norm(after[:3] - before[:3]))
        if d > dist:
            best, dist = name, d
    return best


def support_of(
    name: str,
    pos: np.ndarray,
    others: Mapping[str, np.ndarray | None],
    surfaces: Sequence[Support],
) -> str:
    """What an object at ``pos`` stands on: another object right under it, else the highest
    surface top under it, else :data:`UNKNOWN`."""
    for other, p in others.items():
        if other == name or p is None:
            continue
        dz = pos[2] - p[2]
        if np.linalg.norm(pos[:2] - p[:2]) < STACK_XY_M and -0.01 <= dz <= STACK_Z_M:
            return other
    tops = [
        s for s in surfaces
        if s.contains(pos[:2]) and s.top - SURFACE_ABOVE_M <= pos[2] <= s.top + SURFACE_BELOW_M
    ]  # fmt: skip
    if tops:
        return max(tops, key=lambda s: s.top).name
    return UNKNOWN


def _mean(x: np.ndarray, t: np.ndarray, t0: float, t1: float) -> np.ndarray:
    m = (t >= t0) & (t <= t1)
    if not m.any():
        m = np.zeros(len(t), dtype=bool)
        m[int(np.argmin(np.abs(t - 0.5 * (t0 + t1))))] = True
    return x[m].mean(axis=0)


Fk = Callable[[np.ndarray, np.ndarray], np.ndarray]


def analyse_interval(
    pre: Preprocessed,
    interval: GraspInterval,
    surfaces: Sequence[Support] = (),
    grasp_type: str | None = None,
    obj: str | None = None,
    fingertips: Fk | None = None,
    palm_of: Callable[[np.ndarray], np.ndarray] | None = None,
    classifier: GraspClassifier = PROTOTYPE_CLASSIFIER,
) -> ActionAnalysis:
    """The per-grasp stages on one interval; ``grasp_type``/``obj`` override the system's own
    hypotheses (a supervisor's correction); ``classifier`` names the grasp type."""
    phases = tuple(grasp_phases(pre, interval))
    t0, t1 = static_window(list(phases), interval)
    # leave the grip's build-up out: the type is the posture the hand settled in
    margin = min(0.1, 0.25 * (t1 - t0))
    t0, t1 = t0 + margin, t1 - margin
    glove = _mean(pre.glove, pre.t, t0, t1)
    forces = _mean(pre.forces, pre.t, t0, t1)
    # the hand's pose where it took hold, before the lift: the object then still stood at its
    # rest pose before the grasp, so the two give the grasp relative to the object
    wrist = _mean(pre.wrist, pre.t, interval.t_grasp, interval.t_grasp + GRASP_POSE_S)
    wrist[3:] /= np.linalg.norm(wrist[3:])
    contacts = contact_pattern(forces)
    classified = classifier.classify(glove, contacts)
    gtype = grasp_type or classified.grasp_type
    poses = object_poses(pre, interval.t_grasp, interval.t_release)
    name = obj if obj is not None else moved_object(poses)
    before = after = None
    s_before = s_after = UNKNOWN
    if name is not None and name in poses:
        before, after = poses[name]
        if before is not None:
            s_before = support_of(name, before, {k: v[0] for k, v in poses.items()}, surfaces)
        if after is not None:
            s_after = support_of(name, after, {k: v[1] for k, v in poses.items()}, surfaces)
    obj_pose = before
    mapped = None
    if fingertips is not None or palm_of is not None or _has_hand():
        mapped = map_demonstrated_grasp(gtype, glove, wrist, forces, obj_pose,
                                        fingertips, palm_of)  # fmt: skip
    return ActionAnalysis(
        interval, phases, gtype, classified, tuple(bool(c) for c in contacts), name, s_before,
        s_after, before, after, place_contact(list(phases)), (t0, t1), glove, forces, wrist,
        mapped,
    )  # fmt: skip


def _has_hand() -> bool:
    try:
        from lfd_bench.suites.household import human_hand  # noqa: F401
    except ImportError:
        return False
    return True


def analyse_intervals(
    pre: Preprocessed,
    intervals: Sequence[GraspInterval],
    surfaces: Sequence[Support] = (),
    grasp_types: Sequence[str | None] | None = None,
    objects: Sequence[str | None] | None = None,
    fingertips: Fk | None = None,
    palm_of: Callable[[np.ndarray], np.ndarray] | None = None,
    classifier: GraspClassifier = PROTOTYPE_CLASSIFIER,
) -> Analysis:
    """Analyse given intervals (found or corrected), with optional per-interval overrides."""
    n = len(intervals)
    types = list(grasp_types) if grasp_types is not None else [None] * n
    objs = list(objects) if objects is not None else [None] * n
    actions = tuple(
        analyse_interval(pre, iv, surfaces, gt, ob, fingertips, palm_of, classifier)
        for iv, gt, ob in zip(intervals, types, objs, strict=True)
    )
    return Analysis(pre, actions, tuple(surfaces), classifier)


def analyse(
    demo: Demonstration,
    surfaces: Sequence[Support] = (),
    fingertips: Fk | None = None,
    palm_of: Callable[[np.ndarray], np.ndarray] | None = None,
    classifier: GraspClassifier | None = None,
    calibrate: bool = True,
) -> Analysis:
    """Preprocess, segment and analyse a whole demonstration (bad input: one-line
    :class:`~lfd_bench.exceptions.InvalidDemoFileError`).

    Grasp types: by ``classifier`` where given; else, with ``calibrate``, by the classifier
    trained on the demonstrating person's own calibration session
    (:func:`.grasp_calibration.calibration_for`: recorded apart from this demonstration, never
    trained on it), where this code can record one for the record's person; otherwise by the
    hand-written prototypes (:func:`.grasp_types.classify`)."""
    pre = preprocess(demo)
    intervals = segment(pre, f"demonstration of {demo.task}")
    if not intervals:
        raise InvalidDemoFileError(
            f"demonstration of {demo.task} has no grasp: every fingertip contact came without "
            "the fingers closing (a knock or a sensor blip, §3's finger-motion check)"
        )
    if classifier is None:
        classifier = PROTOTYPE_CLASSIFIER
        if calibrate:
            from lfd_bench.suites.household.learner.grasp_calibration import calibration_for

            classifier = calibration_for(demo) or PROTOTYPE_CLASSIFIER
    return analyse_intervals(pre, intervals, surfaces, None, None, fingertips, palm_of, classifier)
