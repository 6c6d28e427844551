"""The paper's own points as data, matched and executed: Cui et al. (2024) Tables 2, 5, 6, 7.

Cui, Kou, Chen, Bao, Qian, Xie and Tang (2024), "Research on LFD System of Humanoid Dual-Arm
Robot", §5: Table 2 (the left arm's circle: start A, mid B, end C, with the paper's |AC|,
R(ABC) and "no change in pose"), Table 5 (the item-picking demonstration: ten S, M, E triples
A-J with the action primitive the paper matched each to), Table 6 (the two blocks' positions)
and Table 7 (the order of the picking steps and the jaw events between them) are held here
exactly as printed: positions in mm in the dual-arm base frame (our world frame, see
:mod:`.robot`), orientations as ZYX Euler angles in degrees, labels with the paper's spelling.
Tables 4 and 8 give the errors the paper measured on its robot.

Two things this module does with them, neither bending our algorithm to the paper's labels:

- :func:`match_paper_segments` runs every triple through our features and §4.5 rule
  (:func:`.learner.features.classify`) and, given Table 1's library, through our matcher; the
  table it prints (``python -m lfd_bench.suites.keyframe.paper_tables``) stands beside the
  paper's labels. They disagree where the paper disagrees with itself: Table 5 labels D, E and
  H "straight line" although the arc through their S, M, E has R of about 141 mm, far under
  the paper's own 5000 mm rule (§4.5 step 2), and Table 2's R = 205.922 mm is not the
  circumradius of its printed A, B, C (236.476 mm; :mod:`.learner.features` says why).
- :func:`run_paper_path` plans the paper's circle and picking path on our robot with the
  learner's own planner (:meth:`.learner.learner.GmmPrimitivesSkill.plan`: every motion a
  Cartesian line or arc by our rule, IK at the 250 ms PVT points, the drive's cubic
  interpolation), executes it in the physics and reports eq. 11-12 beside Tables 4 and 8.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from scipy.spatial.transform import Rotation

from lfd_bench.geometry import Pose
from lfd_bench.learners.base import PlanningContext
from lfd_bench.sim.executor import Executor
from lfd_bench.sim.motion import minimum_jerk
from lfd_bench.sim.scene import scene_for
from lfd_bench.suites import load
from lfd_bench.suites.keyframe.learner.features import ActionClass, ActionFeatures, classify
from lfd_bench.suites.keyframe.learner.learner import (
    HOLD_LABEL,
    PROGRESS_POINTS,
    PVT_S,
    GmmPrimitivesSkill,
)
from lfd_bench.suites.keyframe.learner.library import PrimitiveLibrary
from lfd_bench.suites.keyframe.learner.matching import Template
from lfd_bench.suites.keyframe.learner.segmentation import ARMS
from lfd_bench.suites.keyframe.learner.skill import JawCommand, Primitive
from lfd_bench.suites.keyframe.predicates import tracking_errors
from lfd_bench.suites.keyframe.robot import paper_pose

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class PaperPoint:
    """One tabulated spatial point: position (mm, base frame) and ZYX Euler angles (deg)."""

    name: str
    role: Literal["start", "mid", "end"]
    position_mm: Vec3
    euler_zyx_deg: Vec3


@dataclass(frozen=True)
class PaperSegment:
    """One demonstrated action as the paper tabulates it: S, M, E and the paper's verdict."""

    name: str
    table: str
    arm: Literal["left", "right"]
    points: tuple[PaperPoint, PaperPoint, PaperPoint]
    label: str
    """The action primitive the paper matched it to, as printed."""
    se_mm: float | None = None
    """|SE| as printed (Table 2 only; Table 5 prints none)."""
    radius_mm: float | None = None
    """R of the arc SME as printed (Table 2 only)."""
    pose_changes: bool | None = None
    """"Is there a change in pose?" as printed (Table 2 only)."""

    @property
    def template(self) -> Template:
        """The segment as our matcher sees it (§4.5: S, M, E and the start and end pose)."""
        s, m, e = (np.array(p.position_mm, dtype=float) for p in self.points)
        return Template(s, m, e, np.array(self.points[0].euler_zyx_deg, dtype=float),
                        np.array(self.points[2].euler_zyx_deg, dtype=float))  # fmt: skip


def _segment(
    name: str, arm: Literal["left", "right"], label: str, rows: tuple[tuple[Vec3, Vec3], ...],
    point_names: tuple[str, str, str] | None = None, table: str = "Table 5", **printed: object,
) -> PaperSegment:  # fmt: skip
    names = point_names or (f"{name}1", f"{name}2", f"{name}3")
    roles: tuple[Literal["start", "mid", "end"], ...] = ("start", "mid", "end")
    points = tuple(PaperPoint(n, r, p, e) for n, r, (p, e) in zip(names, roles, rows, strict=True))
    return PaperSegment(name, table, arm, points, label, **printed)  # type: ignore[arg-type]


TABLE_2 = _segment(
    "ABC", "left", "big operation/arc",
    (((556.348, -550.542, -99.134), (1.282, 0.967, 134.922)),
     ((306.235, -601.328, 105.782), (2.764, 0.167, 135.434)),
     ((556.623, -550.246, -101.667), (0.235, 1.115, 132.671))),
    point_names=("A", "B", "C"), table="Table 2", se_mm=2.565, radius_mm=205.922,
    pose_changes=False,
)  # fmt: skip
"""Table 2, "Matching the action characteristics of spatial circle drawing demonstration data":
the left arm's teaching points; its conclusion names "big operation/arc", planned by the
"Cartesian space trajectory planning algorithm"."""

TABLE_5: tuple[PaperSegment, ...] = (
    _segment("A", "left", "Small operation/arc", (
        ((250.050, -399.583, -360.214), (0.031, -44.721, 90.434)),
        ((300.257, -299.746, -350.120), (-0.488, -45.163, 89.662)),
        ((301.068, -250.424, -340.446), (-0.334, -44.898, 89.763)))),
    _segment("B", "right", "Reaching out/arc", (
        ((-250.260, -400.377, -280.316), (-35.131, 44.611, 135.280)),
        ((-215.260, -415.083, -300.450), (-35.404, 44.632, 135.442)),
        ((-179.597, -429.555, -480.009), (-35.265, 44.853, 135.321)))),
    _segment("C", "right", "Big operation/arc", (
        ((-179.755, -430.311, -479.813), (-35.053, 44.806, 135.009)),
        ((-100.316, -415.132, -179.874), (-34.856, 44.879, 135.312)),
        ((-4.720, -400.419, -179.571), (-34.624, 45.050, 135.122)))),
    _segment("D", "left", "Big operation/straight line", (
        ((301.087, -250.292, -340.199), (-0.389, -45.242, 89.909)),
        ((299.971, -300.270, -349.656), (0.211, -45.278, 89.617)),
        ((134.695, -410.274, -360.329), (0.008, -45.414, 89.762)))),
    _segment("E", "left", "Big operation/straight line", (
        ((135.592, -410.803, -360.476), (0.488, -45.000, 89.960)),
        ((299.671, -299.641, -350.727), (0.719, -44.389, 90.153)),
        ((301.442, -250.786, -339.692), (-0.943, -45.020, 89.336)))),
    _segment("F", "right", "Big operation/arc", (
        ((-5.012, -399.442, -179.570), (-34.191, 45.220, 135.235)),
        ((-49.193, -414.218, -180.332), (-35.634, 44.480, 135.773)),
        ((-99.603, -430.604, -480.939), (-34.043, 45.425, 135.001)))),
    _segment("G", "right", "Big operation/straight line", (
        ((-99.555, -430.700, -479.681), (-35.021, 44.679, 135.903)),
        ((-49.963, -414.054, -299.702), (-35.462, 44.846, 135.096)),
        ((-4.399, -400.092, -180.135), (-35.397, 45.402, 135.333)))),
    _segment("H", "left", "Big operation\u2014straight line", (
        ((300.942, -250.881, -339.636), (-0.788, -45.255, 89.396)),
        ((299.085, -300.857, -349.957), (0.841, -45.895, 90.476)),
        ((134.193, -409.364, -359.365), (0.885, -45.165, 90.966)))),
    _segment("I", "left", "Withdrawing hand/straight line", (
        ((135.651, -410.833, -360.734), (0.078, -44.604, 90.333)),
        ((191.347, -405.218, -359.337), (-0.658, -45.935, 90.122)),
        ((250.607, -400.879, -360.201), (-0.262, -45.079, 90.963)))),
    _segment("J", "right", "Withdrawing hand/straight line", (
        ((-4.946, -400.166, -179.686), (-35.644, 44.256, 135.998)),
        ((-174.744, -400.416, -230.137), (-34.236, 45.338, 134.381)),
        ((-250.969, -399.032, -280.666), (-35.687, 45.711, 135.290)))),
)  # fmt: skip
"""Table 5, "Demonstration data for item picking task", in its row order (H's label keeps the
printed dash)."""

TABLE_6: dict[str, Vec3] = {
    "cube": (-183.142, -431.314, -481.442),
    "cylinder": (-100.632, -427.953, -481.192),
}
"""Table 6, "Space coordinate information of items to be picked" (mm, base frame)."""


@dataclass(frozen=True)
class PaperStep:
    """One row of Table 7: a motion through a Table 5 triple or a jaw event at one point."""

    step: int
    primitive: str
    points: tuple[str, ...]
    arm: Literal["left", "right"]
    objective: str

    @property
    def jaw(self) -> Literal["close", "open"] | None:
        """The jaw event of a "Close/Open the gripper" step, None for a motion."""
        if self.primitive.startswith("Close"):
            return "close"
        return "open" if self.primitive.startswith("Open") else None


TABLE_7: tuple[PaperStep, ...] = (
    PaperStep(1, "Small operation/arc", ("A1", "A2", "A3"), "left",
              "Clear workspace for the right arm"),
    PaperStep(2, "Reaching out/arc", ("B1", "B2", "B3"), "right", "Gripper approaches the cube"),
    PaperStep(3, "Close the gripper", ("B3",), "right", "Gripper grasps the cube"),
    PaperStep(4, "Big operation/arc", ("C1", "C2", "C3"), "right", "Right arm picks up the cube"),
    PaperStep(5, "Big operation/straight line", ("D1", "D2", "D3"), "left",
              "The container at the end of the left arm is in position"),
    PaperStep(6, "Open the gripper", ("C3",), "right", "Place the cube into the container"),
    PaperStep(7, "Big operation/straight line", ("E1", "E2", "E3"), "left",
              "Clear workspace for the right arm"),
    PaperStep(8, "Big operation/arc", ("F1", "F2", "F3"), "right",
              "Gripper approaches the cylinder"),
    PaperStep(9, "Close the gripper", ("F3",), "right", "Gripper grasps the cylinder"),
    PaperStep(10, "Big operation/straight line", ("G1", "G2", "G3"), "right",
              "Right arm picks up the cylinder"),
    PaperStep(11, "Big operation/straight line", ("H1", "H2", "H3"), "left",
              "The container at the end of the left arm is in position"),
    PaperStep(12, "Open the gripper", ("G3",), "right", "Place the cylinder into the container"),
    PaperStep(13, "Withdrawing hand/straight line", ("I1", "I2", "I3"), "left",
              "Left arm returns to the end pose"),
    PaperStep(14, "Withdrawing hand/straight line", ("J1", "J2", "J3"), "right",
              "Right arm returns to the end pose"),
)  # fmt: skip
"""Table 7, "Composition form of action primitives for item picking operations": the closing
points B3 and F3 are moved onto Table 6's blocks."""
GRASPED_AT = {"B": "cube", "F": "cylinder"}
"""Table 7: the segments whose end (B3, F3) is replaced by a block's position (Table 6)."""

PAPER_ERRORS: dict[str, tuple[float, float]] = {
    "circle/left": (1.392, 0.683),
    "picking/left": (2.624, 1.893),
    "picking/right": (0.943, 0.537),
}
"""Tables 4 and 8: comprehensive position (mm) and pose (deg) errors, eq. 11-12, between the
planned and the motion-captured executed trajectory."""


def points_of(segments: tuple[PaperSegment, ...]) -> dict[str, tuple[Vec3, Vec3]]:
    """Point name -> (position mm, ZYX Euler deg) over the segments' triples, in order."""
    return {p.name: (p.position_mm, p.euler_zyx_deg) for s in segments for p in s.points}


def table5(arm: str) -> tuple[PaperSegment, ...]:
    """Table 5's segments of one arm, in the table's order."""
    return tuple(s for s in TABLE_5 if s.arm == arm)


# --------------------------------------------------------------------------------------------
# The paper's segments through our features, rule and matcher
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MatchRow:
    """One paper segment beside what our features, §4.5 rule and library make of it."""

    segment: PaperSegment
    features: ActionFeatures
    rule: ActionClass
    matched: str | None
    """Table 1's library member of smallest deviation (§4.5 step 4), None without a library."""
    deviation: float | None

    @property
    def planning(self) -> str:
        """What the planner does with it by §4.5 steps 2-3: joint space, or a Cartesian line
        (R > 5000 mm) or arc."""
        if self.rule.planning == "joint":
            return "joint space"
        return f"Cartesian {'line' if self.rule.path == 'straight' else 'arc'}"


def match_paper_segments(library: PrimitiveLibrary | None = None) -> list[MatchRow]:
    """Table 2's circle and Table 5's ten segments through our features and rule, and through
    ``library``'s matcher when one is given (the learner's :func:`.learner.default_library`
    records the action layer first, about 20 s)."""
    rows = []
    for seg in (TABLE_2, *TABLE_5):
        x = seg.template
        f = x.features
        res = library.match(x, seg.arm) if library is not None else None
        rows.append(MatchRow(seg, f, classify(f), res and res.primitive_id,
                             res and res.deviation))  # fmt: skip
    return rows


def _num(v: float | None, fmt: str = ".1f") -> str:
    if v is None:
        return "-"
    return "inf" if not np.isfinite(v) else format(v, fmt)


def format_match_table(rows: list[MatchRow]) -> str:
    """The rows as a Markdown table (the README's)."""
    head = ("| segment | arm | paper label | paper \\|SE\\| / R (mm) | ours \\|SE\\| / R (mm) "
            "| pose change (deg) | our rule | our library match (deviation) |")  # fmt: skip
    out = [head, "|" + "---|" * 8]
    for r in rows:
        s, f = r.segment, r.features
        paper = f"{_num(s.se_mm, '.3f')} / {_num(s.radius_mm, '.3f')}"
        ours = f"{f.se_distance:.3f} / {_num(f.radius, '.3f')}"
        match = "-" if r.matched is None else f"{r.matched} ({r.deviation:.2f})"
        out.append(f"| {s.table} {s.name} | {s.arm} | {s.label} | {paper} | {ours} "
                   f"| {f.pose_change:.2f} | {r.rule.label}, {r.planning} | {match} |")  # fmt: skip
    return "\n".join(out)


# --------------------------------------------------------------------------------------------
# The paper's circle and picking path planned and executed on our robot
# --------------------------------------------------------------------------------------------

PICKING_S = 250 * PVT_S
"""The picking task's ten motions take 62.5 s: Table 8 averages each arm's errors over "the
251 planned points throughout the entire operation task", 250 PVT steps of 250 ms (§5.2). The
paper gives no other timing; each motion gets a share proportional to its path length."""
PACE_MM_S = 45.0
"""The circle's mean speed: the picking path's (2839 mm of our lines and arcs in 62.5 s, about
45 mm/s); §5.1 does not say how long the circle took."""
CIRCLE_TASK = "keyframe/draw-circle-v1"
"""The scene the paths run in: the desk and the robot without blocks (the circle task's). The
jaws close and open where Table 7 says, on nothing: eq. 11-12 measure how the arm follows the
plan, which a 4 cm block in the gripper hardly changes."""
REACH_MM = 2.0
REACH_DEG = 1.0
"""A planned point is reached when the executed TCP path passes within 2 mm of it with the
orientation within 1 deg of the plan's there: a few times the tracking error the suite's circle
shows (0.4 mm, README), far under the 4 cm blocks' tolerance."""


@dataclass(frozen=True)
class PointReach:
    """How near the executed TCP came to one planned point of the paper's path."""

    arm: str
    name: str
    planned_mm: np.ndarray
    offset_mm: float
    """Planned point's distance from the tabulated one (Table 7's substitution of B3, F3 by the
    blocks; a primitive starts where the one before ended, 0.3-4 mm from the printed S)."""
    miss_mm: float
    """Distance from the planned point to the executed TCP path (25 Hz samples, linearly
    joined)."""
    miss_deg: float
    """Executed orientation at the nearest sample against the planned orientation there."""

    @property
    def reached(self) -> bool:
        return self.miss_mm <= REACH_MM and self.miss_deg <= REACH_DEG


@dataclass(frozen=True)
class PathRun:
    """One of the paper's paths executed: eq. 11-12 per arm, what was planned and executed."""

    name: str
    errors: dict[str, tuple[float, float, int]]
    """arm -> (ΔP mm, ΔO deg, samples compared), over the arm's whole planned path."""
    chains: dict[str, list[Primitive]]
    """The grounded primitives the plan was made from (positions in m)."""
    segments: dict[str, list[PaperSegment]]
    """Per arm, the paper segment of each of its moving primitives, in order."""
    executed: dict[str, np.ndarray]
    """arm -> (N, 7) executed TCP poses at the 25 Hz trace samples (position, w-x-y-z)."""
    arm_contacts: int
    duration_s: float

    @property
    def points(self) -> list[PointReach]:
        return point_reach(self.executed, self.chains, self.segments)

    @property
    def all_reached(self) -> bool:
        return all(p.reached for p in self.points)


def _primitive(
    seg: PaperSegment, t_start: float, duration: float, constant_pose: bool = False
) -> Primitive:
    """A Table 2/5 triple as the learner's primitive: a line or an arc through S, M, E by our
    §4.5 rule (:func:`.learner.features.classify`), orientation slerped from S's to E's (or
    held at S's), minimum-jerk progress (rest to rest, the paper's PVT points give no profile)."""
    f = seg.template.features
    cls = classify(f)
    s, m, e = (np.array(p.position_mm) / 1000.0 for p in seg.points)
    quats = [paper_pose(seg.arm, p.position_mm, p.euler_zyx_deg).quat for p in seg.points]
    q_end = quats[0] if constant_pose else quats[2]
    path = "line" if cls.path == "straight" else "arc"
    progress = np.asarray(minimum_jerk(np.linspace(0.0, 1.0, PROGRESS_POINTS)))
    grasp = GRASPED_AT.get(seg.name) if seg.table == "Table 5" else None
    return Primitive(seg.arm, cls.label, path, (s, m, e), quats[0], q_end, t_start,
                     t_start + duration, progress, f"paper: {seg.label}", 0.0,
                     grasp=grasp)  # fmt: skip


def _hold(pose: Pose, arm: str, t0: float, t1: float) -> Primitive:
    """An arm that waits at ``pose`` from ``t0`` to ``t1``."""
    pts = (pose.pos.copy(),) * 3
    return Primitive(arm, HOLD_LABEL, "hold", pts, pose.quat, pose.quat, t0, t1,
                     np.linspace(0.0, 1.0, PROGRESS_POINTS), HOLD_LABEL, 0.0)  # fmt: skip


def _path_length_mm(seg: PaperSegment) -> float:
    p = _primitive(seg, 0.0, 1.0)
    return float(np.sum(np.linalg.norm(np.diff(p.position(np.linspace(0, 1, 400)), axis=0),
                                       axis=1))) * 1000.0  # fmt: skip


def circle_skill(home: dict[str, Pose]) -> GmmPrimitivesSkill:
    """Table 2 as a skill: the left hand's arc through A, B, C at A's orientation (§5.1: "a
    constant posture"), at :data:`PACE_MM_S`; the right hand holds at ``home``."""
    duration = _path_length_mm(TABLE_2) / PACE_MM_S
    left = _primitive(TABLE_2, 0.0, duration, constant_pose=True)
    return GmmPrimitivesSkill({"left": [left], "right": [_hold(home["right"], "right", 0.0,
                                                                 duration)]}, [], {})  # fmt: skip


def picking_skill() -> GmmPrimitivesSkill:
    """Table 5's triples in Table 7's order, one arm moving at a time, with Table 7's jaw
    events between them; B and F end on Table 6's blocks (through the learner's grounding).
    A primitive starts where the arm's one before ended: in position by the learner's
    grounding, in orientation here (the printed S is the last E measured again, up to 1.9 deg
    off: G1 against F3)."""
    by_name = {s.name: s for s in TABLE_5}
    motions = [by_name[st.points[0][0]] for st in TABLE_7 if st.jaw is None]
    lengths = {s.name: _path_length_mm(s) for s in motions}
    total = sum(lengths.values())
    t = 0.0
    chains: dict[str, list[Primitive]] = {"left": [], "right": []}
    jaw: list[JawCommand] = []
    for st in TABLE_7:
        if st.jaw is not None:
            jaw.append(JawCommand(t, st.arm, st.jaw))
            continue
        seg = by_name[st.points[0][0]]
        duration = PICKING_S * lengths[seg.name] / total
        prim = _primitive(seg, t, duration)
        if chains[seg.arm]:
            prim = replace(prim, quat_start=chains[seg.arm][-1].quat_end)
        chains[seg.arm].append(prim)
        t += duration
    return GmmPrimitivesSkill(chains, jaw, {})


def _polyline_distance(point: np.ndarray, path: np.ndarray) -> tuple[float, int]:
    """Distance from a point to a polyline (N, 3) and the index of the vertex nearest it."""
    a, b = path[:-1], path[1:]
    ab = b - a
    u = np.einsum("ij,ij->i", point - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18)
    u = np.clip(u, 0.0, 1.0)
    d = np.linalg.norm(a + u[:, None] * ab - point, axis=1)
    k = int(np.argmin(d))
    return float(d[k]), k + int(u[k] > 0.5)


def _planned_points(p: Primitive) -> list[tuple[int, np.ndarray, Rotation]]:
    """The points a primitive is planned through, (index in S, M, E; position; orientation
    there): S and E for a line (it ignores M), S, M, E for an arc."""
    grid = np.linspace(0.0, 1.0, 2001)
    path = p.position(grid)
    out = []
    for k in (0, 1, 2) if p.path == "arc" else (0, 2):
        point = p.points[k]
        u = grid[int(np.argmin(np.linalg.norm(path - point, axis=1)))]
        out.append((k, point, p.rotation(np.array([u]))[0]))
    return out


def point_reach(
    executed: dict[str, np.ndarray],
    chains: dict[str, list[Primitive]],
    segments: dict[str, list[PaperSegment]],
) -> list[PointReach]:
    """Each planned point of the grounded chains (``segments``: the paper segment of each of an
    arm's moving primitives, in order) against the executed TCP path."""
    out = []
    for arm, chain in chains.items():
        actual = executed[arm]
        moving = [p for p in chain if p.path != "hold"]
        for p, seg in zip(moving, segments[arm], strict=True):
            for k, point, planned in _planned_points(p):
                miss, i = _polyline_distance(point, actual[:, :3])
                got = Rotation.from_quat(actual[i, [4, 5, 6, 3]])
                printed = np.array(seg.points[k].position_mm) / 1000.0
                out.append(PointReach(
                    arm, seg.points[k].name, point * 1000.0,
                    float(np.linalg.norm(point - printed)) * 1000.0, miss * 1000.0,
                    float(np.degrees((planned.inv() * got).magnitude()))))  # fmt: skip
    return out


def _home_tcp(ctx: PlanningContext) -> dict[str, Pose]:
    q = np.asarray(ctx.q_start, dtype=float)
    return {a: ctx.ik(a).forward(q[ctx.robot.arm_slice(a)]) for a in ARMS}


def paper_path(
    name: Literal["circle", "picking"], ctx: PlanningContext
) -> tuple[GmmPrimitivesSkill, dict[str, list[PaperSegment]]]:
    """The skill for one of the paper's paths and, per arm, the paper segment of each motion."""
    if name == "circle":
        return circle_skill(_home_tcp(ctx)), {"left": [TABLE_2], "right": []}
    by_name = {s.name: s for s in TABLE_5}
    order = [by_name[st.points[0][0]] for st in TABLE_7 if st.jaw is None]
    return picking_skill(), {a: [s for s in order if s.arm == a] for a in ARMS}


def run_paper_path(
    name: Literal["circle", "picking"],
    edit: Callable[[GmmPrimitivesSkill], GmmPrimitivesSkill] | None = None,
) -> PathRun:
    """Plan one of the paper's paths with the learner's planner (``GmmPrimitivesSkill.plan``:
    get ready in joint space, then IK at every 250 ms PVT point, cubic between them), execute
    it in the physics from the robot's home and report eq. 11-12 per arm (``tracking_errors``,
    as the suite's predicates compute them) and every planned point's miss. ``edit`` changes
    the skill before planning (the tests' negative controls). Raises
    :class:`~lfd_bench.exceptions.PlanningError` for a point the arm cannot reach."""
    load("keyframe")
    scene = scene_for(CIRCLE_TASK)
    scene.reset({}, np.random.default_rng(0))
    ctx = PlanningContext(scene.task, scene.arm_q(), scene.model.opt.timestep,
                          model=scene.model, qpos=scene.data.qpos.copy(),
                          table_z=scene.table_z)  # fmt: skip
    skill, names = paper_path(name, ctx)
    if edit is not None:
        skill = edit(skill)
    estimates = {o: Pose(np.array(p) / 1000.0, np.array([1.0, 0.0, 0.0, 0.0]))
                 for o, p in TABLE_6.items()}  # fmt: skip
    chains = skill.grounded(estimates)
    plan = skill.plan(estimates, ctx, np.random.default_rng(0))
    trace = Executor(scene).run(plan)
    arms = [a.name for a in scene.robot.arms]
    errors = {a: tracking_errors(scene, arms.index(a)) for a in ARMS}
    samples = np.asarray(scene.tcp_samples)
    executed = {a: samples[:, arms.index(a)].copy() for a in ARMS}
    return PathRun(name, errors, chains, names, executed, scene.arm_contacts, trace.execution_s)


def format_runs(runs: list[PathRun]) -> str:
    """Eq. 11-12 beside Tables 4 and 8, and the worst planned-point miss per path and arm."""
    out = ["| path | arm | ours ΔP (mm) | ours ΔO (deg) | paper ΔP (mm) | paper ΔO (deg) "
           "| planned points reached | worst miss (mm / deg) |", "|" + "---|" * 8]  # fmt: skip
    for run in runs:
        for arm, (dp, do, _) in run.errors.items():
            paper = PAPER_ERRORS.get(f"{run.name}/{arm}")
            pts = [p for p in run.points if p.arm == arm]
            if paper is None and not pts:
                continue
            ok = sum(p.reached for p in pts)
            worst = (f"{max(p.miss_mm for p in pts):.2f} / {max(p.miss_deg for p in pts):.2f}"
                     if pts else "-")  # fmt: skip
            pp = ("-", "-") if paper is None else (f"{paper[0]:.3f}", f"{paper[1]:.3f}")
            out.append(f"| {run.name} | {arm} | {dp:.3f} | {do:.3f} | {pp[0]} | {pp[1]} "
                       f"| {ok}/{len(pts)} | {worst} |")  # fmt: skip
    return "\n".join(out)


def main() -> None:
    """Print the matching table and the two executed paths (about a minute: the action layer
    is recorded for the library first)."""
    from lfd_bench.suites.keyframe.learner.learner import default_library

    print(format_match_table(match_paper_segments(default_library())))
    print()
    runs = [run_paper_path("circle"), run_paper_path("picking")]
    print(format_runs(runs))
    for run in runs:
        print(f"{run.name}: {run.duration_s:.1f} s executed, {run.arm_contacts} arm-arm contact "
              f"samples; planned points off the printed ones by up to "
              f"{max(p.offset_mm for p in run.points):.1f} mm")  # fmt: skip


if __name__ == "__main__":  # python -m lfd_bench.suites.keyframe.paper_tables
    main()
