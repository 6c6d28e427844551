"""The ``segment-replay`` baseline: one demonstration's filtered segments, replayed through IK.

What does matching to primitives buy (Cui et al. 2024, §4.5)? This learner does everything the
``gmm-primitives`` learner does except the library: the same cleaning and keyframe cuts
(:mod:`.segmentation`), the same binding of a segment that ends in a grasp to the perceived
object and of a release to the other hand's container, the same planner (get ready in joint
space, then IK at the PVT points, :func:`.learner.plan_skill`). But each segment is the filtered
path of one demonstration as the hand really moved, with its own orientations and timing, not a
GMM/GMR mean over the demonstrations matched to a line or an arc through S, M and E. A moved
grasp point bends the recorded path by the same blend the primitives use (start and end
displacements, weighted by the path fraction), so the two learners differ in the path
representation alone: the demonstrator's tremor, via-point scatter and wobble stay in.

The demonstration replayed is the first of those whose segment and jaw-event counts are the
most common (as ``gmm-primitives`` selects them).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.learners.base import register
from lfd_bench.sim.placement import demo_placement
from lfd_bench.suites.keyframe.learner.learner import (
    HOLD_MM,
    KEYFRAME_ROBOTS,
    MOCAP_NEEDS,
    PROGRESS_POINTS,
    GmmPrimitivesSkill,
    _bind_grasps,
    _bind_releases,
    _extent,
    _select,
    skill_parts,
)
from lfd_bench.suites.keyframe.learner.segmentation import ARMS, ArmRecording, arm_recording
from lfd_bench.suites.keyframe.learner.skill import JawCommand, Primitive

TRACE_HZ = 20.0
"""Samples kept per second of a recorded segment: the 100 Hz stream, filtered at 5 Hz (see
:mod:`.preprocess`), loses nothing at 20 Hz, and the skill file stays small."""
LEARNER = "segment-replay"


def _arc_fraction(points: np.ndarray) -> np.ndarray:
    """Arc-length fraction (0..1) at each point of a polyline (uniform when it has no length)."""
    s = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))))
    return s / s[-1] if s[-1] > 0 else np.linspace(0.0, 1.0, len(points))


@dataclass(frozen=True)
class TracedPrimitive(Primitive):
    """A segment replayed as recorded: ``path`` is ``"trace"`` (``points`` the polyline of the
    filtered positions, ``quats`` the w-x-y-z orientation at each) or ``"hold"`` (as a
    primitive's). Every other field means what it means for a :class:`.skill.Primitive`."""

    quats: np.ndarray | None = None

    def position(self, u: np.ndarray) -> np.ndarray:
        if self.path != "trace":
            return super().position(u)
        pts = np.array(self.points)
        f = _arc_fraction(pts)
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        return np.stack([np.interp(u, f, pts[:, j]) for j in range(3)], axis=1)

    def rotation(self, u: np.ndarray) -> Rotation:
        if self.path != "trace" or self.quats is None:
            return super().rotation(u)
        f = _arc_fraction(np.array(self.points))
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        k = np.clip(np.searchsorted(f, u, side="right") - 1, 0, len(f) - 2)
        span = np.maximum(f[k + 1] - f[k], 1e-12)
        w = np.clip((u - f[k]) / span, 0.0, 1.0)
        r = Rotation.from_quat(self.quats[:, [1, 2, 3, 0]])
        step = (r[k].inv() * r[k + 1]).as_rotvec()
        return r[k] * Rotation.from_rotvec(step * w[:, None])

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        out["quats"] = None if self.quats is None else self.quats.tolist()
        return out

    @staticmethod
    def from_dict(d: dict[str, Any]) -> TracedPrimitive:
        if d.get("path") != "trace":
            base = Primitive.from_dict(d)
            return TracedPrimitive(**{f: getattr(base, f) for f in base.__dataclass_fields__})
        pts = np.asarray(d["points"], dtype=float)
        quats = np.asarray(d["quats"], dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 2 or not np.isfinite(pts).all():
            raise ValueError("a traced segment needs at least 2 finite (x, y, z) points")
        if quats.shape != (len(pts), 4) or not np.isfinite(quats).all():
            raise ValueError("a traced segment needs one finite w-x-y-z quaternion per point")
        # The primitive parser checks the common fields; give it a line through the ends.
        base = Primitive.from_dict({**d, "path": "line", "points": [pts[0], pts[0], pts[-1]]})
        fields = {f: getattr(base, f) for f in base.__dataclass_fields__}
        fields.update(path="trace", points=tuple(pts), quats=quats)
        return TracedPrimitive(**fields)


def _segment(rec: ArmRecording, arm: str, k: int, fs: float) -> TracedPrimitive:
    """Segment ``k`` of one arm's recording, thinned to :data:`TRACE_HZ`."""
    a, b = rec.cuts[k], rec.cuts[k + 1]
    step = max(1, int(round(fs / TRACE_HZ)))
    idx = np.unique(np.append(np.arange(a, b, step), b))
    pos, quat = rec.pos[idx], rec.quat[idx]
    t0, t1 = a / fs, b / fs
    grid = np.linspace(0.0, 1.0, PROGRESS_POINTS)
    progress = np.interp(grid, np.linspace(0.0, 1.0, len(pos)), _arc_fraction(pos))
    common = dict(arm=arm, quat_start=quat[0], quat_end=quat[-1], t_start=t0, t_end=t1,
                  progress=progress, matched="recorded", deviation=0.0)  # fmt: skip
    if _extent(rec.pos[a : b + 1]) * 1000.0 < HOLD_MM:
        centre = rec.pos[a : b + 1].mean(axis=0)
        return TracedPrimitive(label="hold", path="hold", points=(centre,) * 3, **common)
    return TracedPrimitive(label="recorded", path="trace", points=tuple(pos), quats=quat, **common)


@dataclass
class SegmentReplaySkill(GmmPrimitivesSkill):
    """Per arm the recorded segments of one demonstration, the jaw commands, the fit's report;
    grounded and planned as the primitives are (:meth:`GmmPrimitivesSkill.plan`)."""

    @staticmethod
    def from_dict(data: dict[str, Any], task: Any) -> SegmentReplaySkill:
        parts = skill_parts(data, task, TracedPrimitive.from_dict, "segment")
        return SegmentReplaySkill(*parts)  # type: ignore[arg-type]


@register(LEARNER)
class SegmentReplayLearner:
    """Replay of one demonstration's keyframe segments through IK, without the primitive
    library (the ablation of Cui et al. 2024's §4.5 matching)."""

    name = LEARNER
    needs = MOCAP_NEEDS
    robots = KEYFRAME_ROBOTS

    def fit(self, demos: Sequence[Demonstration], task: Any) -> SegmentReplaySkill:
        if not demos:
            raise InvalidDemoFileError(f"{LEARNER} needs at least one demonstration")
        objects = {n: p.pos for n, p in demo_placement(task).items()}
        primitives: dict[str, list[Primitive]] = {}
        jaw: list[JawCommand] = []
        report: dict[str, float] = {}
        for arm in ARMS:
            recs = [arm_recording(d, arm) for d in demos]
            i = _select(recs, arm)[0]
            rec, fs = recs[i], float(demos[i].meta["frame_hz"])
            report[f"demo_replayed/{arm}"] = float(i)
            primitives[arm] = [_segment(rec, arm, k, fs) for k in range(len(rec.cuts) - 1)]
            jaw += [JawCommand(idx / fs, arm, kind) for idx, kind in rec.jaw]  # type: ignore[arg-type]
        _bind_grasps(primitives, jaw, objects)
        _bind_releases(primitives, jaw)
        return SegmentReplaySkill(primitives, sorted(jaw, key=lambda j: j.t), report)

    def skill_from_dict(self, data: dict[str, Any], task: Any) -> SegmentReplaySkill:
        return SegmentReplaySkill.from_dict(data, task)
