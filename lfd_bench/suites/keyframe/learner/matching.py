"""Action feature matching: which library primitive best describes a segmented action.

Cui et al. (2024), §4.5: every library primitive and every segment X are described by four
parameters, start S, middle M, end E and pose; step (4) computes the differences of |SE| and of
the arc radius R between X and each library member and takes the member of smallest deviation.
Primitives without motion (Table 1: opening jaw, closing jaw, keyframe flag) are recognised
from the event a segment carries, not from its geometry.

The deviation here is a weighted root sum of squares of normalised feature differences:

- |SE| (scale 20 mm) and the arc radius R — the paper's two features. R enters as the bend
  extent / R (:attr:`.ActionFeatures.bend`, 0 for a straight line, at most 2; scale 0.25),
  because R itself is unbounded for straight lines and a few mm of noise on a straight segment
  moves it anywhere between 10^3 mm and infinity. The bend of a segment only a few noise
  amplitudes long is noise, so its term is scaled down by min(1, L / 50 mm), L the shorter
  extent of the two compared.
- the pose change between start and end (scale 10 deg), the paper's step (3) feature.
- the distances between the S points and between the E points (scale 100 mm; Table 1's
  library, :mod:`.library`, uses 200 mm). Our addition: |SE|, R and pose change alone cannot
  tell Table 1's reach-out, large-operation and pull-back straight lines apart, which differ
  only in where they start and end (their "Remark" column: ready pose -> operating front pose,
  operating front -> back, after position -> end).

A library member fitted from several demonstrations carries their :class:`Spread`; each of its
differences is then measured in units of the larger of the scale above and that spread, so a
primitive demonstrated over a range of amplitudes or places accepts a segment anywhere in it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from lfd_bench.suites.keyframe.learner.features import (
    ActionFeatures,
    action_features,
    sme_points,
)

EVENTS = ("open_jaw", "close_jaw", "keyframe")
"""Events carried by segments that match Table 1's motionless primitives."""


@dataclass(frozen=True)
class Spread:
    """One standard deviation of each feature over a library member's own demonstrations
    (|SE| and S, E distances in mm, bend unitless, pose change in degrees). A member whose
    demonstrations range widely in a feature (small to large amplitudes) is not far from a
    segment that differs from its mean in that feature by as much as they do."""

    se: float = 0.0
    bend: float = 0.0
    pose: float = 0.0
    start: float = 0.0
    end: float = 0.0

    def to_dict(self) -> dict[str, float]:
        return {k: float(getattr(self, k)) for k in ("se", "bend", "pose", "start", "end")}


@dataclass(frozen=True)
class Template:
    """A library primitive or a segment to match: S, M, E, start/end pose, optional event."""

    start: np.ndarray
    middle: np.ndarray
    end: np.ndarray
    euler_start: np.ndarray = field(default_factory=lambda: np.zeros(3))
    euler_end: np.ndarray = field(default_factory=lambda: np.zeros(3))
    event: str | None = None
    spread: Spread | None = None
    """For a library member fitted from several demonstrations: how much they vary."""

    def __post_init__(self) -> None:
        if self.event is not None and self.event not in EVENTS:
            raise ValueError(f"unknown event {self.event!r}; expected one of {EVENTS}")

    @property
    def features(self) -> ActionFeatures:
        return action_features(self.start, self.middle, self.end, self.euler_start, self.euler_end)

    @staticmethod
    def from_trajectory(
        positions: np.ndarray, euler: np.ndarray | None = None, event: str | None = None
    ) -> Template:
        """S, M, E of a (T, 3) trajectory (e.g. a GMR output) and its first and last pose."""
        s, m, e = sme_points(positions)
        if euler is None:
            return Template(s, m, e, event=event)
        eu = np.asarray(euler, dtype=float)
        return Template(s, m, e, eu[0], eu[-1], event)


@dataclass(frozen=True)
class MatchWeights:
    """Scales (units of each feature per unit of deviation) and weights of the deviation."""

    se_scale: float = 20.0
    bend_scale: float = 0.25
    bend_min_extent: float = 50.0
    pose_scale: float = 10.0
    position_scale: float = 100.0
    position_weight: float = 1.0


@dataclass(frozen=True)
class MatchResult:
    """The best primitive, its deviation (lower is better) and every candidate's deviation."""

    primitive_id: str
    deviation: float
    deviations: dict[str, float]


def deviation(x: Template, member: Template, w: MatchWeights = MatchWeights()) -> float:
    """Normalised feature deviation between a segment and one library member: each difference
    in units of the weights' scale or, where larger, of the member's own spread."""
    fx, fm = x.features, member.features
    sp = member.spread or Spread()
    terms = [
        (fx.se_distance - fm.se_distance) / max(w.se_scale, sp.se),
        (fx.bend - fm.bend)
        / max(w.bend_scale, sp.bend)
        * min(1.0, min(fx.extent, fm.extent) / w.bend_min_extent),
        (fx.pose_change - fm.pose_change) / max(w.pose_scale, sp.pose),
    ]
    if w.position_weight:
        terms.append(w.position_weight * float(np.linalg.norm(fx.start - fm.start))
                     / max(w.position_scale, sp.start))  # fmt: skip
        terms.append(w.position_weight * float(np.linalg.norm(fx.end - fm.end))
                     / max(w.position_scale, sp.end))  # fmt: skip
    return float(np.sqrt(np.sum(np.square(terms))))


def match(
    x: Template, library: dict[str, Template], weights: MatchWeights = MatchWeights()
) -> MatchResult:
    """The library member of smallest deviation among those with the same event (or none)."""
    candidates = {k: v for k, v in library.items() if v.event == x.event}
    if not candidates:
        raise ValueError(f"no library primitive for event {x.event!r}")
    devs = {k: deviation(x, v, weights) for k, v in candidates.items()}
    best = min(devs, key=devs.__getitem__)
    return MatchResult(best, devs[best], devs)


def match_sequence(
    segments: Sequence[Template],
    library: dict[str, Template],
    weights: MatchWeights = MatchWeights(),
) -> list[MatchResult]:
    """Each segment of a task, in temporal order, as its best-matching primitive."""
    return [match(x, library, weights) for x in segments]
