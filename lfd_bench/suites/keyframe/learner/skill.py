"""The ``gmm-primitives`` skill: per arm a chain of primitives through S, M, E, plus jaw events.

Cui et al. (2024), §4.5 and Table 7: a task is a sequence of matched action primitives, each
planned in Cartesian space as a straight line or a circular arc through its start S, middle M
and end E, at constant or interpolated orientation; the gripper-closing points (B3, F3 of
Table 7) are replaced by the perceived object positions; the plan is sent to the joint drives
as PVT points every 250 ms (§5.2).

A primitive's timing is the demonstrations' own: the GMR mean's arc-length progress against
normalised time (so a hand that passed a keyframe without stopping, the circle's B, passes it
at speed), over the mean of the demonstrations' segment times. The skill's clock is the
demonstration's; a jaw event pauses it while the hand closes or opens.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any, Literal

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

PathKind = Literal["hold", "line", "arc"]


def _vec(data: Any, n: int, what: str) -> np.ndarray:
    a = np.asarray(data, dtype=float)
    if a.shape != (n,) or not np.isfinite(a).all():
        raise ValueError(f"{what} must be {n} finite numbers, got {data!r}")
    return a


@dataclass(frozen=True)
class Primitive:
    """One matched action of one arm (positions in m, world = the paper's base frame)."""

    arm: str
    label: str
    """The action class (Table 1 style), from :func:`.features.classify`."""
    path: PathKind
    points: tuple[np.ndarray, ...]
    """S, M, E (an arc through them, a line from S to E); a closed loop (|SE| small against
    its extent) keeps the quarter points too, S, Q1, M, Q3, E: two arcs."""
    quat_start: np.ndarray
    quat_end: np.ndarray
    t_start: float
    t_end: float
    progress: np.ndarray
    """Arc-length fraction (0..1) at equally spaced normalised times of the segment."""
    matched: str
    """The library primitive the segment was matched to (§4.5 step 4)."""
    deviation: float
    grasp: str | None = None
    """The object whose perceived position replaces E (Table 7's B3, F3), or None."""
    release_over: str | None = None
    """The arm whose container this hand releases its object over at the end of this
    primitive (Table 7's C3, G3, "open the hand over the left hand"): E is moved to above that
    container where the other arm holds it at the release."""

    @property
    def start(self) -> np.ndarray:
        return self.points[0]

    @property
    def end(self) -> np.ndarray:
        return self.points[-1]

    def with_points(self, points: tuple[np.ndarray, ...]) -> Primitive:
        return replace(self, points=points)

    def with_ends(
        self, start: np.ndarray | None = None, end: np.ndarray | None = None
    ) -> Primitive:
        """The primitive with S and/or E moved, its interior points moved by the blend of the two
        displacements at their path fractions (M at 1/2, the quarter points at 1/4 and 3/4): the
        path bends as p(u) + (1 - u) dS + u dE, so that the approach into a moved grasp point
        keeps the demonstrated direction (moving E alone turns the last stretch of an arc)."""
        d_start = np.zeros(3) if start is None else np.asarray(start) - self.points[0]
        d_end = np.zeros(3) if end is None else np.asarray(end) - self.points[-1]
        n = len(self.points) - 1
        return self.with_points(
            tuple(p + (1 - i / n) * d_start + (i / n) * d_end for i, p in enumerate(self.points))
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "arm": self.arm,
            "label": self.label,
            "path": self.path,
            "points": [p.tolist() for p in self.points],
            "quat_start": self.quat_start.tolist(),
            "quat_end": self.quat_end.tolist(),
            "t_start": self.t_start,
            "t_end": self.t_end,
            "progress": self.progress.tolist(),
            "matched": self.matched,
            "deviation": self.deviation,
            "grasp": self.grasp,
            "release_over": self.release_over,
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> Primitive:
        path = d["path"]
        if path not in ("hold", "line", "arc"):
            raise ValueError(f"unknown path {path!r}")
        points = tuple(_vec(p, 3, "a primitive point") for p in d["points"])
        if len(points) not in (3, 5):
            raise ValueError(f"a primitive has 3 or 5 points, got {len(points)}")
        progress = np.asarray(d["progress"], dtype=float)
        if progress.ndim != 1 or len(progress) < 2 or not np.isfinite(progress).all():
            raise ValueError("progress must be a list of at least 2 finite numbers")
        t0, t1 = float(d["t_start"]), float(d["t_end"])
        if not t1 > t0 >= 0.0:
            raise ValueError(f"primitive times must satisfy 0 <= t_start < t_end, got {t0}, {t1}")
        grasp, receive = d["grasp"], d["release_over"]
        if grasp is not None and not isinstance(grasp, str):
            raise ValueError(f"grasp must be an object name or null, got {grasp!r}")
        if receive is not None and receive not in ("left", "right"):
            raise ValueError(f"release_over must be an arm or null, got {receive!r}")
        return Primitive(
            str(d["arm"]), str(d["label"]), path, points,
            _vec(d["quat_start"], 4, "quat_start"), _vec(d["quat_end"], 4, "quat_end"),
            t0, t1, progress, str(d["matched"]), float(d["deviation"]), grasp, receive,
        )  # fmt: skip

    # -- the Cartesian path -----------------------------------------------------------------

    def position(self, u: np.ndarray) -> np.ndarray:
        """Points (N, 3) at path fractions ``u`` (0 at S, 1 at E, by arc length)."""
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        if self.path == "hold":
            return np.broadcast_to(self.start, (len(u), 3)).copy()
        if self.path == "line":
            return self.start + u[:, None] * (self.end - self.start)
        arcs, lengths = self._arcs
        s = u * lengths.sum()
        out = np.empty((len(u), 3))
        edge = 0.0
        for i, arc in enumerate(arcs):
            last = i == len(arcs) - 1
            mask = (s >= edge) & ((s <= edge + arc.length) | last)
            out[mask] = arc.at((s[mask] - edge) / arc.length)
            edge += arc.length
        return out

    @cached_property
    def _arcs(self) -> tuple[list[Arc], np.ndarray]:
        """The path's arcs and their lengths (the planner asks for one point at a time, so they
        are made once per primitive; a primitive is immutable, ``replace`` makes a new one)."""
        arcs = [arc_through(*self.points[i : i + 3]) for i in range(0, len(self.points) - 1, 2)]
        return arcs, np.array([a.length for a in arcs])

    @cached_property
    def _slerp(self) -> Slerp:
        ends = Rotation.from_quat(np.array([self.quat_start, self.quat_end])[:, [1, 2, 3, 0]])
        return Slerp([0.0, 1.0], ends)

    def rotation(self, u: np.ndarray) -> Rotation:
        """Orientation interpolated from start to end (slerp) at path fractions ``u``."""
        return self._slerp(np.clip(np.asarray(u, dtype=float), 0.0, 1.0))

    def fraction(self, t: np.ndarray) -> np.ndarray:
        """Path fraction at skill times ``t``: the demonstrated progress profile."""
        tau = np.clip((np.asarray(t, dtype=float) - self.t_start) / (self.t_end - self.t_start),
                      0.0, 1.0)  # fmt: skip
        grid = np.linspace(0.0, 1.0, len(self.progress))
        return np.interp(tau, grid, self.progress)


@dataclass(frozen=True)
class Arc:
    """A circular arc from ``a`` through ``b`` to ``c`` (or a straight segment when collinear)."""

    centre: np.ndarray
    radius: float
    e1: np.ndarray
    e2: np.ndarray
    angle: float
    """Signed sweep from ``a`` (radians); ``radius`` inf: a line from ``centre`` (= a) to e1."""

    @property
    def length(self) -> float:
        if not np.isfinite(self.radius):
            return float(np.linalg.norm(self.e1))
        return self.radius * abs(self.angle)

    def at(self, v: np.ndarray) -> np.ndarray:
        v = np.asarray(v, dtype=float)[:, None]
        if not np.isfinite(self.radius):
            return self.centre + v * self.e1
        phi = v * self.angle
        return self.centre + self.radius * (np.cos(phi) * self.e1 + np.sin(phi) * self.e2)


def arc_through(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> Arc:
    """The circle through three points, swept from ``a`` over ``b`` to ``c``."""
    u, w = b - a, c - a
    n = np.cross(u, w)
    nn = float(n @ n)
    if nn < 1e-12 * max(float(u @ u) * float(w @ w), 1e-30):  # collinear: the chord a -> c
        return Arc(a.copy(), float("inf"), c - a, np.zeros(3), 0.0)
    centre = a + (np.cross(n, u) * float(w @ w) + np.cross(w, n) * float(u @ u)) / (2.0 * nn)
    r = float(np.linalg.norm(a - centre))
    e1 = (a - centre) / r
    e2 = np.cross(n / np.sqrt(nn), e1)  # in the plane, 90 deg ahead in the sweep direction

    def angle_of(p: np.ndarray) -> float:
        d = p - centre
        return float(np.arctan2(d @ e2, d @ e1)) % (2 * np.pi)

    ang_c = angle_of(c)
    if ang_c < 1e-9:  # c on a: a full turn
        ang_c = 2 * np.pi
    return Arc(centre, r, e1, e2, ang_c)


@dataclass(frozen=True)
class JawCommand:
    """Close or open an arm's hand at a time of the skill clock."""

    t: float
    arm: str
    kind: Literal["close", "open"]

    def to_dict(self) -> dict[str, Any]:
        return {"t": self.t, "arm": self.arm, "kind": self.kind}

    @staticmethod
    def from_dict(d: dict[str, Any]) -> JawCommand:
        if d["kind"] not in ("close", "open"):
            raise ValueError(f"jaw command kind must be close or open, got {d['kind']!r}")
        return JawCommand(float(d["t"]), str(d["arm"]), d["kind"])
