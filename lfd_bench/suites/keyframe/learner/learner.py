"""The ``gmm-primitives`` learner (Cui et al. 2024, §4): keyframe segments, GMM/GMR, matching.

The action layer comes first (§4.2-§4.3): Table 1's library of 14 primitives, fitted from the
action layer's 14 x 10 motion-captured takes (:mod:`..action_layer`, :mod:`.library`: per
primitive a GMM over (time, position) by EM with K by hand, its GMR trajectory and its S, M, E
template). :meth:`GmmPrimitivesLearner.fit_library` gives it to the harness, which saves it once
per run beside the skills; ``fit`` without one fits it once per process.

``fit`` then takes every motion-capture demonstration of a task (the task layer, §4.4):

1. each arm's streams are cleaned and cut at the keyframe gestures (:mod:`.segmentation`);
2. segment *k* of an arm, over all demonstrations, is encoded by a GMM over (time, position)
   (K by BIC) and regressed by GMR (§4.3, eq. 1-10): the generalised trajectory of that segment;
3. its template (S, M, E, pose; §4.5) is matched against Table 1's library (§4.5 step 4; a
   left-arm segment through the arms' mirror symmetry), and so is every demonstration's own
   segment k (``match_consistency``: the fraction that names the same primitive);
4. the skill is, per arm, the chain of matched primitives, each planned as a line or an arc by
   the radius rule of §4.5 step 2 (R > 5000 mm: a line), with the grasp and release events of
   the jaw streams; a primitive ending where a hand closes is bound to the object nearest that
   point in the demonstration scene.

Deviation from the paper, said plainly:

- The matched name (``Primitive.matched``) describes a segment; it does not change how it is
  planned: every motion is planned in Cartesian space as a line or arc by §4.5 steps 1-2 from
  its own S, M, E (``Primitive.label`` is that rule's class), and only the move to the first
  start is a joint-space "get ready". Matching adds the S and E positions (in 200 mm units) to
  the paper's |SE|, R and pose change, because with those alone the primitives that differ only
  by where they happen (reach out, large operation and pull back; get ready and back to origin)
  are confused: 67.9 % of held-out action-layer takes matched, against 88.6 % with positions
  (README, keyframe section, for the confusion matrices).
- The action layer's takes are the synthetic person's, scripted from Table 1's remarks and
  Table 5's points (``scripted_demos/keyframe/action-primitives.toml``); the paper does not
  publish its own. The library's names agree with Table 7's for 4 of the picking task's 10
  moves (the right hand's reach, both lifts and its withdrawal) and with Table 2's for both
  halves of the circle; the left hand's container moves, which Table 5's via points bend
  through A2/D2, match arcs or small operations where Table 7 says large straight lines, and
  the descent onto the cylinder (Table 7 step 8, "big operation/arc") matches "pull back/arc":
  the action layer has no large operation that ends low.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import cache
from typing import Any

import mujoco
import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError, PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.learners import capabilities as caps
from lfd_bench.learners.base import PlanningContext, register
from lfd_bench.planning.ik import SiteIK
from lfd_bench.planning.plan import ArmSegment, HandSegment, Plan, Segment
from lfd_bench.sim.motion import minimum_jerk
from lfd_bench.sim.placement import demo_placement
from lfd_bench.suites.keyframe.action_layer import shipped_action_layer
from lfd_bench.suites.keyframe.learner.features import classify
from lfd_bench.suites.keyframe.learner.gmm import fit_primitive
from lfd_bench.suites.keyframe.learner.gmr import generalised_trajectory
from lfd_bench.suites.keyframe.learner.jointspace import joint_move, joint_space_reference
from lfd_bench.suites.keyframe.learner.library import PrimitiveLibrary, fit_from_demonstrations
from lfd_bench.suites.keyframe.learner.matching import Template
from lfd_bench.suites.keyframe.learner.segmentation import ARMS, ArmRecording, arm_recording
from lfd_bench.suites.keyframe.learner.skill import JawCommand, Primitive
from lfd_bench.suites.keyframe.robot import ROBOT_NAME, SORTING_ROBOT_NAME
from lfd_bench.tasks import TaskSpec

PVT_S = 0.25
"""Cui et al. (2024) §5.2: the joint drives take position-velocity-time points every 250 ms."""
DENSE_S = 0.02
"""Spacing of the executed set-points between PVT points (the drive's cubic interpolation)."""
HAND_S = 0.6
WITHDRAW_S = 0.6
IDLE_STEP_S = 0.05
IDLE_SPEED_M_S = 0.002
"""Below 2 mm/s (and 1 deg/s) a hand's target counts as still: the GMR mean of a resting hand
drifts by well under that."""
IDLE_KEEP_S = 0.6
"""Of each stretch where both hands are still, the plan keeps this much: a released block has
settled on the tray (a 3.5 cm fall takes 85 ms) and the servos have caught up."""
"""A jaw close or open: the gripper's travel takes about 0.4 s, plus time for the grip force."""
HOLD_MM = 10.0
"""A segment whose range of motion is under this is a hold (the hand waits), not a motion."""
LOOP_RATIO = 0.2
"""|SE| under this fraction of the range of motion: a closed loop, planned as two arcs."""
CONTAINER_SITE = "tray_centre"
RELEASE_HEIGHT_M = 0.055
"""The releasing TCP (the held block's centre) this far above the container's plate: the 4 cm
block's underside 3.5 cm above it, clear of the 8 mm rims while the tray slides in under it.
Our tray sits 14 cm left of and 18 cm below the paper's release point C3 when the left hand is
at D3 (Table 5), so the release point follows the container (bringing the tray under C3
instead drives the left forearm into the chest)."""
FORWARD_SHIFTS_M = (0.0, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12)
"""Receiving poses tried, moved this far forward from the demonstrated one, until both arms
are collision-free at the release: with the right gripper's 45 deg inward approach (Table 5)
its forearm meets the chest above the tray at D3; 4 cm forward clears it."""
SLOT_SPACING_M = 0.06
"""Objects released onto one container go side by side, this far apart across the jaws (4 cm
blocks, 2 cm between them; the open jaws, 7 cm, straddle the new block clear of the first).
The paper releases both blocks at the same point (C3 and G3 agree within 1 mm, Table 5)
into its container; on our 12 x 13 cm tray the second block would land on the first."""
WITHDRAW_M = 0.06
"""After opening over the container the hand rises this far (straight up) before the arm goes
on, so that the open jaws, which straddle the released block, clear it before the container
moves away (Table 1's withdrawing hand)."""
RECEIVE_RADIUS_M = 0.3
"""A hand opening within this of the other hand's resting point releases onto it."""
GRASP_RADIUS_M = 0.05
"""A hand closing within this of an object's demonstrated position grasps that object."""
GMM_POINTS = 100
GMM_K = range(2, 7)
"""K by BIC over this range: a segment of a minimum-jerk stroke through S, M, E needs a few
Gaussians; more only fit the demonstrators' tremor."""
PROGRESS_POINTS = 51

MOCAP_NEEDS = frozenset(
    {
        caps.EE_POSES,  # ee/<arm>: the hands' poses, cut at the keyframes
        caps.FINGER_SIGNALS,  # finger_angle/<arm> (keyframe gesture), jaw/<arm> (grasps)
        caps.MOCAP_MARKERS,  # the hand markers the signals come from (gaps checked)
    }
)
"""What both keyframe learners read of a demonstration."""
KEYFRAME_ROBOTS = (ROBOT_NAME, SORTING_ROBOT_NAME)
"""The robots their planner drives: two 6-joint arms named left and right, Table 1's "get ready"
pose, and the palm tray (``tray_centre``)."""


def _mean_quat(quats: Sequence[np.ndarray]) -> np.ndarray:
    """w-x-y-z mean (signs aligned to the first), normalised."""
    q = np.array(quats, dtype=float)
    q *= np.where(q @ q[0] < 0, -1.0, 1.0)[:, None]
    m = q.mean(axis=0)
    return m / np.linalg.norm(m)


def _euler_deg(quat_wxyz: np.ndarray) -> np.ndarray:
    return Rotation.from_quat(np.asarray(quat_wxyz)[..., [1, 2, 3, 0]]).as_euler("ZYX", True)


def _progress(traj: np.ndarray) -> np.ndarray:
    """Arc-length fraction along a (N, 3) trajectory at its N equally spaced times, resampled."""
    s = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(traj, axis=0), axis=1))))
    frac = s / s[-1] if s[-1] > 0 else np.linspace(0.0, 1.0, len(s))
    grid = np.linspace(0.0, 1.0, PROGRESS_POINTS)
    return np.interp(grid, np.linspace(0.0, 1.0, len(frac)), frac)


def _extent(traj: np.ndarray) -> float:
    """Largest distance of a trajectory's points from its first (m)."""
    return float(np.max(np.linalg.norm(traj - traj[0], axis=1)))


def _arc_point(traj: np.ndarray, f: float) -> np.ndarray:
    s = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(traj, axis=0), axis=1))))
    return np.array([np.interp(f * s[-1], s, traj[:, j]) for j in range(3)])


@dataclass
class _Fit:
    """One arm's segments over the demonstrations used."""

    arm: str
    recs: list[ArmRecording]
    times: list[np.ndarray]
    """Per demonstration, the cut times (s)."""


def _select(recs: list[ArmRecording], arm: str) -> list[int]:
    """Demonstrations whose segment and jaw-event counts are the most common ones (a missed or
    extra keyframe would pair unlike segments)."""
    key = [(len(r.cuts), len(r.jaw)) for r in recs]
    mode = Counter(key).most_common(1)[0][0]
    return [i for i, k in enumerate(key) if k == mode]


@dataclass
class GmmPrimitivesSkill:
    """Per arm the matched primitives, the jaw commands, and the fit's report."""

    primitives: dict[str, list[Primitive]]
    jaw: list[JawCommand]
    report: dict[str, float]

    # -- serialisation ----------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        return {
            "primitives": {a: [p.to_dict() for p in ps] for a, ps in self.primitives.items()},
            "jaw": [j.to_dict() for j in self.jaw],
            "report": dict(self.report),
        }

    @staticmethod
    def from_dict(data: dict[str, Any], task: TaskSpec) -> GmmPrimitivesSkill:
        return GmmPrimitivesSkill(*skill_parts(data, task, Primitive.from_dict, "primitive"))

    def describe(self) -> str:
        lines = []
        for arm, ps in self.primitives.items():
            lines.append(f"{arm} arm:")
            for p in ps:
                s, e = p.start * 1000, p.end * 1000
                grasp = f"  grasp {p.grasp}" if p.grasp else ""
                lines.append(
                    f"  {p.t_start:6.2f}-{p.t_end:6.2f} s  {p.label:<28} {p.path:<4} "
                    f"S {np.round(s, 1).tolist()} E {np.round(e, 1).tolist()}  "
                    f"[{p.matched}, dev {p.deviation:.2f}]{grasp}"
                )
        for j in self.jaw:
            lines.append(f"{j.t:6.2f} s  {j.arm} jaw {j.kind}")
        return "\n".join(lines)

    # -- planning ---------------------------------------------------------------------------

    def grounded(
        self, estimates: dict[str, Pose], container: Pose | None = None, forward: float = 0.0
    ) -> dict[str, list[Primitive]]:
        """The chains with every grasp point moved to its object's perceived position, every
        receiving pose (the other arm's last move before a release onto its container) moved
        ``forward`` (m, along -y: away from the chest) and every release point moved to
        :data:`RELEASE_HEIGHT_M` above the container (at ``container`` in the receiving arm's
        TCP frame); a primitive starts where the one before it ends."""
        out = {arm: self._chain(arm, estimates) for arm in self.primitives}
        releases = [(arm, k) for arm, ps in self.primitives.items()
                    for k, p in enumerate(ps) if p.release_over is not None]  # fmt: skip
        for slot, (arm, k) in enumerate(releases):
            p = self.primitives[arm][k]
            if container is not None:
                t_open = min((j.t for j in self.jaw if j.arm == arm and j.kind == "open"
                              and j.t >= p.t_end), default=p.t_end)  # fmt: skip
                other = out[p.release_over]
                moves = [i for i, q in enumerate(other) if q.t_end <= t_open and q.path != "hold"]
                if moves and forward:
                    i = moves[-1]
                    end = other[i].end + np.array([0.0, -forward, 0.0])
                    other[i] = other[i].with_ends(end=end)
                    if i + 1 < len(other):
                        other[i + 1] = other[i + 1].with_ends(start=end)
                pos, rot = _target(other, t_open)
                tray = _pose(pos, rot) @ container
                normal = tray.rotation[:, 2]
                jaws = Rotation.from_quat(p.quat_end[[1, 2, 3, 0]]).as_matrix()[:, 0]
                across = np.cross(normal, jaws)
                across /= np.linalg.norm(across)
                shift = (slot - (len(releases) - 1) / 2.0) * SLOT_SPACING_M
                end = tray.pos + RELEASE_HEIGHT_M * normal + shift * across
                ps_out = out[arm]
                ps_out[k] = ps_out[k].with_ends(end=end)
                if k + 1 < len(ps_out) and ps_out[k + 1].path == "hold":
                    ps_out[k + 1] = ps_out[k + 1].with_points((end, end, end))
                    k += 1
                if k + 1 < len(ps_out):
                    up = end + np.array([0.0, 0.0, WITHDRAW_M])
                    ps_out[k + 1] = ps_out[k + 1].with_ends(start=up)
        return out

    def _chain(self, arm: str, estimates: dict[str, Pose]) -> list[Primitive]:
        chain: list[Primitive] = []
        for p in self.primitives[arm]:
            start = chain[-1].end if chain else None
            end = None
            if p.grasp is not None:
                if p.grasp not in estimates:
                    raise PlanningError(f"{p.grasp} not perceived")
                end = np.asarray(estimates[p.grasp].pos, dtype=float)
            if p.path == "hold":
                chain.append(p.with_points((start,) * 3) if start is not None else p)
            else:
                chain.append(p.with_ends(start, end))
        return chain

    def meeting_times(self) -> list[float]:
        """When a hand opens over the other hand's container."""
        return [j.t for j in self.jaw if j.kind == "open"
                and any(p.release_over for p in self.primitives[j.arm])]  # fmt: skip

    def plan(
        self, estimates: dict[str, Pose], ctx: PlanningContext, rng: np.random.Generator
    ) -> Plan:
        del rng  # deterministic given the estimates
        container = container_offset(ctx)
        chains = self.grounded(estimates, container)
        if container is not None and self.meeting_times():
            for forward in FORWARD_SHIFTS_M:
                chains = self.grounded(estimates, container, forward)
                if not any(_meeting_collides(chains, ctx, t) for t in self.meeting_times()):
                    break
            else:
                raise PlanningError("no collision-free pose to hand an object over the container")
        return plan_skill(self, chains, ctx)


def skill_parts(
    data: dict[str, Any],
    task: TaskSpec,
    parse: Callable[[dict[str, Any]], Primitive],
    what: str,
) -> tuple[dict[str, list[Any]], list[JawCommand], dict[str, float]]:
    """A keyframe skill's JSON as (per arm its ``parse``-d primitives, the jaw commands, the fit's
    report), checked against the task: both arms present, every grasp an object of the task,
    every jaw command for a known arm. Shared by every learner whose skill is a chain of
    primitives per arm (``what`` names them in the errors)."""
    prims = {str(a): [parse(p) for p in ps] for a, ps in data["primitives"].items()}
    if set(prims) != set(ARMS):
        raise ValueError(f"{what}s for arms {sorted(prims)}, expected {list(ARMS)}")
    names = {o.name for o in task.rigid_objects}
    bad = [p.grasp for ps in prims.values() for p in ps if p.grasp not in (None, *names)]
    if bad:
        raise ValueError(f"{what} grasps {bad[0]!r}, not an object of {task.id}")
    jaw = [JawCommand.from_dict(j) for j in data["jaw"]]
    if any(j.arm not in ARMS for j in jaw):
        raise ValueError("jaw command for an unknown arm")
    return prims, jaw, {str(k): float(v) for k, v in data["report"].items()}


def container_offset(ctx: PlanningContext, arm: str = "left") -> Pose | None:
    """The pose of the robot's container (the ``tray_centre`` site) in an arm's TCP frame, or
    None for a robot without one. The container and the TCP sit on the same wrist link."""
    ik = ctx.ik(arm)
    site = f"{ctx.robot.prefix}/{CONTAINER_SITE}"
    try:
        ik.model.site(site)
    except KeyError:
        return None
    tcp = ik.forward(np.asarray(ctx.robot.home_array[ctx.robot.arm_slice(arm)]))
    t = ik.configuration.get_transform_frame_to_world(site, "site")
    return tcp.inverse() @ Pose(np.asarray(t.translation()), np.asarray(t.rotation().wxyz))


def _meeting_collides(chains: dict[str, list[Primitive]], ctx: PlanningContext, t: float) -> bool:
    """Do the two arms, solved by IK for their targets at skill time ``t``, touch each other,
    the robot's body or the table in the scene model (at the perceived object poses)?"""
    if ctx.model is None or ctx.qpos is None:
        return False
    m = ctx.model
    d = mujoco.MjData(m)
    d.qpos[:] = ctx.qpos
    robot = ctx.robot
    q = np.asarray(ctx.q_start, dtype=float)
    for arm in ARMS:
        pos, rot = _target(chains[arm], t)
        sl = robot.arm_slice(arm)
        try:
            q[sl] = ctx.ik(arm).solve(_pose(pos, rot), q[sl])
        except PlanningError:
            return True
    adr = [m.jnt_qposadr[m.joint(n).id] for n in robot.joint_names]
    d.qpos[adr] = q
    mujoco.mj_forward(m, d)
    prefix = f"{robot.prefix}/"
    names = [m.body(int(b)).name for b in m.geom_bodyid]
    for c in d.contact[: d.ncon]:
        a, b = names[c.geom1], names[c.geom2]
        robot_a, robot_b = a.startswith(prefix), b.startswith(prefix)
        if c.dist < -1e-4 and (robot_a and robot_b or {a, b} & {"table", "world"}
                                and (robot_a or robot_b)):  # fmt: skip
            return True
    return False


def _target(chain: list[Primitive], t: float) -> tuple[np.ndarray, Rotation]:
    """An arm's Cartesian target at skill time ``t``: on the primitive running then, else
    held where the last one ended (or where the first starts)."""
    pos, rot = _targets(chain, np.array([t], dtype=float))
    return pos[0], rot[0]


def _targets(chain: list[Primitive], ts: np.ndarray) -> tuple[np.ndarray, Rotation]:
    """:func:`_target` at many skill times at once (positions (N, 3), N rotations): the plan's
    clock warp and its TCP reference ask for thousands, and a slerp costs about as much for one
    time as for a thousand. The values are exactly those of one call per time."""
    ts = np.asarray(ts, dtype=float)
    current = np.zeros(len(ts), dtype=int)
    for i, p in enumerate(chain):
        current[p.t_start < ts] = i  # at a boundary the earlier primitive's end: a release
    pos = np.empty((len(ts), 3))
    order, rotations = [], []
    for i in np.unique(current):
        at = np.flatnonzero(current == i)
        u = chain[i].fraction(ts[at])
        u[ts[at] < chain[0].t_start] = 0.0
        pos[at] = chain[i].position(u)
        order.append(at)
        rotations.append(chain[i].rotation(u))
    rot = Rotation.concatenate(rotations)[np.argsort(np.concatenate(order))]
    return pos, rot


def _pose(pos: np.ndarray, rot: Rotation) -> Pose:
    return Pose.from_matrix(rot.as_matrix(), pos)


def _withdraw(
    chain: list[Primitive], j: JawCommand, q: np.ndarray, sl: slice, ik: SiteIK
) -> tuple[ArmSegment, np.ndarray]:
    """Raise the opened hand :data:`WITHDRAW_M` straight up (minimum jerk, 0.6 s), the other arm
    holding still."""
    pos, rot = _target(chain, j.t)
    tt = np.arange(0.0, WITHDRAW_S + 1e-9, PVT_S / 5)
    tt[-1] = WITHDRAW_S
    qs = [q]
    for t in tt[1:]:
        lift = float(minimum_jerk(t / WITHDRAW_S)) * WITHDRAW_M
        nxt = qs[-1].copy()
        nxt[sl] = ik.solve(_pose(pos + np.array([0.0, 0.0, lift]), rot), qs[-1][sl])
        qs.append(nxt)
    return ArmSegment(f"{j.arm} withdraw", tt, np.array(qs)), qs[-1]


def idle_warp(
    chains: dict[str, list[Primitive]], t_begin: float, t_end: float
) -> tuple[np.ndarray, np.ndarray]:
    """The plan's clock against the skill's: (skill times, plan times from 0). Where both hands
    wait (neither target moves more than :data:`IDLE_SPEED_M_S`), the robot waits only
    :data:`IDLE_KEEP_S` of each wait: the demonstrator's long pauses (8 s at A3, Table 5) were
    his, spent holding still while the other hand worked or making keyframe gestures."""
    skill_t = np.arange(t_begin, t_end + IDLE_STEP_S, IDLE_STEP_S)
    skill_t[-1] = t_end
    step = np.diff(skill_t)
    moving = np.zeros(len(step), dtype=bool)
    for a in ARMS:
        pos, rot = _targets(chains[a], skill_t)
        dp = np.linalg.norm(np.diff(pos, axis=0), axis=1)
        dr = (rot[:-1].inv() * rot[1:]).magnitude()
        moving |= (dp > IDLE_SPEED_M_S * step) | (dr > np.radians(1.0) * step)
    kept = np.empty(len(step))
    idle_for = 0.0
    for k, (dt, mv) in enumerate(zip(step, moving, strict=True)):
        idle_for = 0.0 if mv else idle_for + dt
        kept[k] = dt if mv or idle_for <= IDLE_KEEP_S else 1e-6 * dt
    return skill_t, np.concatenate(([0.0], np.cumsum(kept)))


def plan_skill(
    skill: GmmPrimitivesSkill, chains: dict[str, list[Primitive]], ctx: PlanningContext
) -> Plan:
    """Get ready (a joint-space move to the first S of each arm, Table 1's "get ready"), then
    the skill's clock in windows between jaw commands, each window's Cartesian targets solved by
    IK at the PVT points and cubically interpolated between them, then back to origin (joint
    space, to the start configuration; :mod:`.jointspace`) unless objects were handed onto a
    container."""
    robot = ctx.robot
    slices = {a: robot.arm_slice(a) for a in ARMS}
    iks = {a: ctx.ik(a) for a in ARMS}
    q = np.asarray(ctx.q_start, dtype=float).copy()
    segments: list[Segment] = []
    reference: dict[int, tuple[list[float], list[np.ndarray]]] = {i: ([], []) for i in range(2)}
    t_end = max(p.t_end for ps in chains.values() for p in ps)
    t_begin = min(p.t_start for ps in chains.values() for p in ps)

    def solve(t: float, q_prev: np.ndarray) -> np.ndarray:
        out = q_prev.copy()
        for a in ARMS:
            pos, rot = _target(chains[a], t)
            out[slices[a]] = iks[a].solve(_pose(pos, rot), q_prev[slices[a]])
        return out

    # Get ready: joint space, minimum jerk, paced by the robot's joint speed limit.
    q_ready = solve(t_begin, q)
    ready = joint_move("get ready", q, q_ready, robot.max_joint_velocity)
    clock = 0.0 if ready is None else ready.duration
    segments += [ready] if ready is not None else []
    q = q_ready
    events = sorted((j for j in skill.jaw if t_begin < j.t < t_end), key=lambda j: j.t)
    edges = [t_begin, *[j.t for j in events], t_end]
    skill_t, plan_t = idle_warp(chains, t_begin, t_end)
    n_pvt = 0
    for i, (ta, tb) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
        pa, pb = np.interp([ta, tb], skill_t, plan_t)
        if pb - pa > 1e-6:
            knots = np.arange(pa, pb, PVT_S)  # the last PVT interval may run up to 1.5 x PVT_S
            knots = np.append(knots[(knots < pb - PVT_S / 2) | (knots == pa)], pb)
            qs = [q]
            for t in np.interp(knots[1:], plan_t, skill_t):
                qs.append(solve(float(t), qs[-1]))
            n_pvt += len(knots)
            spline = CubicSpline(knots - pa, np.array(qs), axis=0, bc_type="clamped")
            dense = np.arange(0.0, pb - pa, DENSE_S)
            dense = np.append(dense[dense < pb - pa - 1e-6], pb - pa)
            segments.append(ArmSegment(f"window {i}", dense, spline(dense)))
            on_skill = np.interp(dense + pa, plan_t, skill_t)
            for arm_i, a in enumerate(ARMS):
                ts, poses = reference[arm_i]
                pos, rot = _targets(chains[a], on_skill)
                ts.extend(clock + float(t) for t in dense)
                poses.extend(np.concatenate([pos, rot.as_quat()[:, [3, 0, 1, 2]]], axis=1))
            clock += pb - pa
            q = qs[-1]
        if i < len(events):
            j = events[i]
            posture = "closed" if j.kind == "close" else "open"
            segments.append(HandSegment(f"{j.arm} jaw {j.kind}", posture, HAND_S,
                                        arm=ARMS.index(j.arm)))  # fmt: skip
            clock += HAND_S
            if j.kind == "open" and any(p.release_over for p in chains[j.arm]):
                seg, q = _withdraw(chains[j.arm], j, q, slices[j.arm], iks[j.arm])
                segments.append(seg)
                clock += seg.duration
    # Back to origin (Table 1): joint space, to where the arms started; not with objects handed
    # onto a container, which would carry them off (Table 7's 14 steps end at the end pose).
    if not skill.meeting_times():
        home = joint_move("back to origin", q, np.asarray(ctx.q_start, dtype=float),
                          robot.max_joint_velocity)  # fmt: skip
        segments += [home] if home is not None else []
    ref = {i: (np.array(ts), np.array(ps)) for i, (ts, ps) in reference.items() if ts}
    ref.update(joint_space_reference(segments, ctx))
    info = {"pvt_points": float(n_pvt), "idle_skipped_s": float(t_end - t_begin - plan_t[-1])}
    return Plan(tuple(segments), info=info, tcp_reference=ref)


# ------------------------------------------------------------------------------------------------


@cache
def default_library() -> PrimitiveLibrary:
    """Table 1's library fitted from the shipped action layer (recorded once per process)."""
    return fit_from_demonstrations(shipped_action_layer())


@register("gmm-primitives")
class GmmPrimitivesLearner:
    """Keyframe-segmented GMM/GMR action primitives (Cui et al. 2024)."""

    name = "gmm-primitives"
    needs = MOCAP_NEEDS
    robots = KEYFRAME_ROBOTS

    def fit_library(
        self, demos_by_task: dict[str, Sequence[Demonstration]], tasks: Sequence[TaskSpec]
    ) -> dict[str, Any]:
        """Table 1's library from the action layer's 14 x 10 takes (§4.2-§4.3), not from the
        tasks' demonstrations: the paper builds it beforehand and matches every task against
        it. The harness saves it once per run beside the skills."""
        del demos_by_task, tasks
        return default_library().to_dict()

    def fit(
        self,
        demos: Sequence[Demonstration],
        task: TaskSpec,
        library: dict[str, Any] | None = None,
    ) -> GmmPrimitivesSkill:
        if not demos:
            raise InvalidDemoFileError("gmm-primitives needs at least one demonstration")
        lib = default_library() if library is None else PrimitiveLibrary.from_dict(library)
        objects = {n: p.pos for n, p in demo_placement(task).items()}
        primitives: dict[str, list[Primitive]] = {}
        jaw: list[JawCommand] = []
        report: dict[str, float] = {}
        for arm in ARMS:
            recs = [arm_recording(d, arm) for d in demos]
            used = _select(recs, arm)
            recs = [recs[i] for i in used]
            fs = [float(demos[i].meta["frame_hz"]) for i in used]
            report[f"demos_used/{arm}"] = float(len(used))
            prims, consistency = _fit_arm(arm, recs, fs, lib)
            primitives[arm] = prims
            report[f"match_consistency/{arm}"] = consistency
            n_events = len(recs[0].jaw)
            for e in range(n_events):
                t = float(np.mean([r.jaw[e][0] / f for r, f in zip(recs, fs, strict=True)]))
                jaw.append(JawCommand(t, arm, recs[0].jaw[e][1]))  # type: ignore[arg-type]
        _bind_grasps(primitives, jaw, objects)
        _bind_releases(primitives, jaw)
        return GmmPrimitivesSkill(primitives, sorted(jaw, key=lambda j: j.t), report)

    def skill_from_dict(
        self, data: dict[str, Any], task: TaskSpec, library: dict[str, Any] | None = None
    ) -> GmmPrimitivesSkill:
        if library is not None:  # a resumed run's library is checked even though the skill,
            PrimitiveLibrary.from_dict(library)  # holding its matched primitives, needs none
        return GmmPrimitivesSkill.from_dict(data, task)


HOLD_LABEL = "hold"
"""What a segment without motion is matched as: no Table 1 primitive (the hand waits)."""


def _match(template: Template, arm: str, lib: PrimitiveLibrary) -> tuple[str, float]:
    if template.features.extent < HOLD_MM:
        return HOLD_LABEL, 0.0
    result = lib.match(template, arm)
    return result.primitive_id, result.deviation


def _fit_arm(
    arm: str, recs: list[ArmRecording], fs: list[float], lib: PrimitiveLibrary
) -> tuple[list[Primitive], float]:
    """The arm's primitives from its segments over the demonstrations, each matched against
    Table 1's library, and the fraction of the demonstrations' own segments that match the same
    primitive as their generalised segment (every demonstration decomposes the same way)."""
    n_seg = len(recs[0].cuts) - 1
    hits, total = 0, 0
    prims = []
    for k in range(n_seg):
        parts = [r.pos[r.cuts[k] : r.cuts[k + 1] + 1] for r in recs]
        if max(_extent(p) for p in parts) * 1000.0 < HOLD_MM:  # the hand waits: no GMM needed
            traj = np.repeat(np.mean([p.mean(axis=0) for p in parts], axis=0)[None], 3, axis=0)
        else:
            model = fit_primitive(parts, None, n_points=GMM_POINTS, k_range=GMM_K)
            traj = generalised_trajectory(model, GMM_POINTS)
        q0 = _mean_quat([r.quat[r.cuts[k]] for r in recs])
        q1 = _mean_quat([r.quat[r.cuts[k + 1]] for r in recs])
        t0 = float(np.mean([r.cuts[k] / f for r, f in zip(recs, fs, strict=True)]))
        t1 = float(np.mean([r.cuts[k + 1] / f for r, f in zip(recs, fs, strict=True)]))
        template = Template.from_trajectory(traj * 1000.0, np.array([_euler_deg(q0),
                                                                     _euler_deg(q1)]))  # fmt: skip
        name, dev = _match(template, arm, lib)
        for r, part in zip(recs, parts, strict=True):
            if name != HOLD_LABEL and len(part) >= 3:
                eu = _euler_deg(r.quat[[r.cuts[k], r.cuts[k + 1]]])
                own = Template.from_trajectory(part * 1000.0, eu)
                hits += _match(own, arm, lib)[0] == name
                total += 1
        f = template.features
        cls = classify(f)
        s, m, e = template.start / 1000.0, template.middle / 1000.0, template.end / 1000.0
        if f.extent < HOLD_MM:
            path, points = "hold", (s, s, s)
        elif cls.path == "straight":
            path, points = "line", (s, m, e)
        elif f.se_distance < LOOP_RATIO * f.extent:
            path = "arc"
            points = (s, _arc_point(traj, 0.25), m, _arc_point(traj, 0.75), e)
        else:
            path, points = "arc", (s, m, e)
        prims.append(Primitive(arm, cls.label, path, points, q0, q1, t0, t1, _progress(traj),
                               name, dev))  # fmt: skip
    return prims, (hits / total if total else 1.0)


def _bind_grasps(
    primitives: dict[str, list[Primitive]], jaw: list[JawCommand], objects: dict[str, np.ndarray]
) -> None:
    """Bind the primitive an arm was on (or had just finished) when its hand closed to the
    object nearest its end point, if one is within :data:`GRASP_RADIUS_M`."""
    for j in jaw:
        if j.kind != "close" or not objects:
            continue
        chain = primitives[j.arm]
        k = next((i for i, p in enumerate(chain) if p.t_end >= j.t), len(chain) - 1)
        p = chain[k]
        name = min(objects, key=lambda n: float(np.linalg.norm(objects[n] - p.end)))
        if np.linalg.norm(objects[name] - p.end) <= GRASP_RADIUS_M:
            chain[k] = replace(p, grasp=name)


def _bind_releases(primitives: dict[str, list[Primitive]], jaw: list[JawCommand]) -> None:
    """A hand that opens within :data:`RECEIVE_RADIUS_M` of the other hand releases onto
    that hand's container: bind the releasing arm's last move before the release to it, and
    start its next primitive at the release (a hold until then), so that the planner can
    withdraw the open hand before the arm goes on."""
    for j in jaw:
        if j.kind != "open":
            continue
        other = ARMS[1 - ARMS.index(j.arm)]
        chain = primitives[j.arm]
        moves = [i for i, p in enumerate(chain) if p.t_end <= j.t and p.path != "hold"]
        if not moves:
            continue
        k = moves[-1]
        there, _ = _target(primitives[other], j.t)
        if np.linalg.norm(chain[k].end - there) > RECEIVE_RADIUS_M:
            continue
        chain[k] = replace(chain[k], release_over=other)
        if k + 1 < len(chain) and chain[k + 1].t_start < j.t < chain[k + 1].t_end:
            nxt = chain[k + 1]
            tau = (j.t - nxt.t_start) / (nxt.t_end - nxt.t_start)
            grid = np.linspace(0.0, 1.0, len(nxt.progress))
            done = float(np.interp(tau, grid, nxt.progress))
            rest = np.interp(tau + grid * (1.0 - tau), grid, nxt.progress)
            rest = (rest - done) / max(1.0 - done, 1e-9)
            e = chain[k].end
            hold = replace(nxt, label="hold", path="hold", points=(e, e, e), t_end=j.t,
                           quat_start=chain[k].quat_end, quat_end=chain[k].quat_end,
                           progress=np.linspace(0.0, 1.0, len(grid)), grasp=None)  # fmt: skip
            chain[k + 1 : k + 2] = [hold, replace(nxt, t_start=j.t, progress=rest)]
