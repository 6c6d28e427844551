"""The executor: follows a :class:`~lfd_bench.planning.plan.Plan` in the physics, nothing more.

Arm segments are streamed to the position servos at the physics rate with velocity feed-forward,
as industrial servo drives do: the servos are PD loops (force = kp (ctrl - q) - kv qd), so the
set-point is shifted by (kv / kp) qd_desired and the loop tracks the desired velocity instead of
lagging by kv/kp seconds' worth of motion. A robot whose joint controllers are PID (its
``servo_integral``) gets the integral term too, updated at every physics step
(:class:`~lfd_bench.sim.servo.IntegralAction`). Hand segments set the hand's posture and hold
the arm.
Guarded segments stream like arm segments but end early when their (low-pass filtered) force
condition holds, and may give way across their direction to the force (an admittance); the arm
then holds where it stopped, and the next joint segment is shifted to start there (the shift fading
out over that segment), so the plan does not jump back to where the guarded move was headed.
Segments of any other type are refused (:class:`~lfd_bench.exceptions.InvalidPlanError`). After the
plan the scene runs a short settling period so the
success predicate judges objects at rest. At every trace sample the scene logs the trial's events
(:meth:`~lfd_bench.sim.scene.Scene.sample`: peak heights, tilts, visits, arm-arm contact) and at
the end of every hand segment that closes a hand, what it grasped
(:meth:`~lfd_bench.sim.scene.Scene.record_grasp`), for predicates that judge what happened during
the trial, not only where it ended. For a predicate that judges impacts
(:func:`~lfd_bench.evaluation.success.per_step_impacts`) the contact forces on the objects are
logged at every physics step (:meth:`~lfd_bench.sim.scene.Scene.track_impacts`). Divergence
(NaN, MuJoCo's bad-acceleration warning) is raised as
:class:`~lfd_bench.exceptions.PhysicsUnstableError`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from lfd_bench.exceptions import InvalidPlanError, PhysicsUnstableError
from lfd_bench.planning.plan import ArmSegment, GuardedSegment, HandSegment, Plan, Segment
from lfd_bench.sim.scene import Scene
from lfd_bench.sim.servo import IntegralAction

TRACE_HZ = 25.0
SETTLE_S = 1.0
"""Seconds the scene runs after the plan before success is judged (objects come to rest)."""


@dataclass
class Trace:
    """What happened while executing: TCP positions at a few Hz, timings, step count."""

    t: list[float] = field(default_factory=list)
    tcp: list[np.ndarray] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    sim_steps: int = 0
    execution_s: float = 0.0
    guard_stops: list[tuple[str, float]] = field(default_factory=list)
    """(segment name, time) of each guarded move that ended on its force condition."""


_DIVERGENCE = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
)


def _check_stable(scene: Scene) -> None:
    """MuJoCo resets the data when a state goes non-finite and counts a warning: either means the
    physics diverged."""
    d = scene.data
    if any(d.warning[w].number for w in _DIVERGENCE) or not np.isfinite(d.qacc).all():
        raise PhysicsUnstableError("physics unstable")


class Executor:
    """Runs plans on a scene; one executor per scene."""

    def __init__(self, scene: Scene, on_sample: Callable[[Scene], None] | None = None) -> None:
        self.scene = scene
        self.on_sample = on_sample
        """Called at every trace sample (25 Hz): video recording hooks in here."""
        self.dt = scene.model.opt.timestep
        self._trace_every = max(1, int(round(1.0 / (TRACE_HZ * self.dt))))
        self._integral: IntegralAction | None = scene.integral_action()
        self._impacts = scene.logs_impacts
        """Log contact forces on the objects every physics step (the task's predicate judges
        impacts, :func:`~lfd_bench.evaluation.success.per_step_impacts`)."""

    def _check_range(self, segment: ArmSegment | GuardedSegment) -> None:
        """Refuse a segment whose joints leave a servo's range: MuJoCo would clamp the
        set-point and the arm would stop short without a word (a pour that rolled the wrist past
        the servo's range was once "executed" a third of the way)."""
        s = self.scene
        m = s.model
        low, high = m.actuator_ctrlrange[s.arm_act].T
        limited = m.actuator_ctrllimited[s.arm_act].astype(bool)
        beyond = limited & (
            (segment.q.min(axis=0) < low - 1e-6) | (segment.q.max(axis=0) > high + 1e-6)
        )
        if beyond.any():
            j = int(np.flatnonzero(beyond)[0])
            raise InvalidPlanError(
                f"segment {segment.name!r} takes {m.actuator(int(s.arm_act[j])).name} outside its "
                f"servo range [{low[j]:.3f}, {high[j]:.3f}]"
            )

    def _setpoints(
        self, segment: ArmSegment | GuardedSegment, n: int
    ) -> tuple[np.ndarray, np.ndarray]:
        """Servo set-points for each physics step of a segment and their velocity
        feed-forward."""
        t = np.arange(1, n + 1) * self.dt
        qd = np.gradient(segment.q, segment.t, axis=0)
        cols = range(segment.q.shape[1])
        q = np.stack([np.interp(t, segment.t, segment.q[:, j]) for j in cols], axis=1)
        v = np.stack([np.interp(t, segment.t, qd[:, j]) for j in cols], axis=1)
        if self._stopped is not None:  # start where a guarded move stopped, fading to the plan
            q = q + np.outer(1.0 - np.arange(1, n + 1) / n, self._stopped - segment.q[0])
            self._stopped = None
        return q, self.scene.servo_lag * v

    def _step(
        self, trace: Trace, target: np.ndarray, feed_forward: np.ndarray | None = None
    ) -> None:
        """One physics step with the arm servos commanded to ``target``."""
        s = self.scene
        ctrl = target if feed_forward is None else target + feed_forward
        if self._integral is not None:
            ctrl = ctrl + self._integral.shift(target, s.data.qpos[s.arm_qpos])
        s.data.ctrl[s.arm_act] = ctrl
        mujoco.mj_step(s.model, s.data)
        if self._impacts:
            s.track_impacts()
        trace.sim_steps += 1
        if trace.sim_steps % self._trace_every == 0:
            _check_stable(s)
            trace.t.append(float(s.data.time))
            trace.tcp.append(s.data.site_xpos[s.tcp_site].copy())
            trace.q.append(s.arm_q())
            s.sample()
            if self.on_sample is not None:
                self.on_sample(s)

    def _arm(self, segment: ArmSegment, trace: Trace) -> np.ndarray:
        for target, feed_forward in zip(
            *self._setpoints(segment, self._steps(segment)), strict=True
        ):
            self._step(trace, target, feed_forward)
        return segment.q[-1]

    def _hand(self, segment: HandSegment, trace: Trace) -> np.ndarray:
        s = self.scene
        acts = s.hand_acts[segment.arm]
        begin = s.data.ctrl[acts].copy()
        s.set_hand(segment.arm, segment.posture)
        goal = s.data.ctrl[acts].copy()
        # A speed-limited close: the set-points travel towards the posture at this rate, so a
        # finger meets the object at that speed and its grip builds as the set-point passes it.
        travel = segment.speed_rad_s * self.dt if segment.speed_rad_s > 0 else np.inf
        hold = np.array(self._hold, dtype=float)
        ctrl = begin
        for _ in range(self._steps(segment)):
            if np.isfinite(travel):
                ctrl = ctrl + np.clip(goal - ctrl, -travel, travel)
                s.data.ctrl[acts] = ctrl
            self._step(trace, hold)
        s.data.ctrl[acts] = goal  # the posture's own set-points from now on
        if segment.posture != "open":  # a close (or a pre-shape): log what the hand now holds
            s.record_grasp(segment.arm)
        return self._hold

    def _guarded(self, segment: GuardedSegment, trace: Trace) -> np.ndarray:
        s = self.scene
        direction = np.asarray(segment.direction, dtype=float)
        direction = direction / np.linalg.norm(direction)
        start = self._force_world(segment.sensor)
        needed = max(1, int(round(segment.debounce_s / self.dt)))
        gain = 1.0 - np.exp(-self.dt / segment.filter_s) if segment.filter_s > 0 else 1.0
        held = 0
        force = np.zeros(3)
        offset = np.zeros(segment.q.shape[1])
        for target, feed_forward in zip(
            *self._setpoints(segment, self._steps(segment)), strict=True
        ):
            self._step(trace, target + offset, feed_forward)
            raw = self._force_world(segment.sensor) - start
            # First-order low-pass; unfiltered, the raw reading itself (bit for bit).
            force = force + gain * (raw - force) if segment.filter_s > 0 else raw
            pushed = float(force @ direction)
            if segment.yield_m_s_per_n > 0:
                across = force - pushed * direction
                offset += self._yield(across * segment.yield_m_s_per_n * self.dt)
            held = held + 1 if pushed > segment.threshold else 0
            if held >= needed:
                trace.guard_stops.append((segment.name, float(s.data.time)))
                stopped = s.arm_q()
                self._stopped = stopped
                return stopped
        if np.any(offset):  # the next segment starts where the yielding arm ended
            self._stopped = segment.q[-1] + offset
            return self._stopped
        return segment.q[-1]

    def _yield(self, dx: np.ndarray) -> np.ndarray:
        """Joint offsets (plan vector) that move the TCP by ``dx`` (world, m) with the arm's
        joints only (a mobile base stays on its set-point): damped least squares on the TCP's
        positional Jacobian."""
        s = self.scene
        m, d = s.model, s.data
        jac = np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jac, None, s.tcp_site)
        nb = len(s.robot.base_joints)
        j = jac[:, s.arm_dof[nb:]]
        dq = j.T @ np.linalg.solve(j @ j.T + 1e-4 * np.eye(3), dx)
        out = np.zeros(len(s.arm_dof))
        out[nb:] = dq
        return out

    def _force_world(self, sensor: str) -> np.ndarray:
        """A force sensor's reading in world axes (MuJoCo reports it in the site's frame, as
        the force the child side exerts on the parent, so contact pushing the tool up reads
        downward: the sign is flipped to give the force on the tool)."""
        s = self.scene
        return -(s.sensor_frame(sensor) @ s.sensor(sensor))

    def _steps(self, segment: Segment) -> int:
        return int(round(segment.duration / self.dt))

    def run(self, plan: Plan) -> Trace:
        s = self.scene
        trace = Trace()
        start = float(s.data.time)
        self._hold = s.data.ctrl[s.arm_act].copy()
        self._stopped: np.ndarray | None = None
        """Joints where the last guarded move stopped, until the next joint segment starts."""
        if self._integral is not None:
            self._integral.reset()
        s.tcp_reference = {
            arm: (np.asarray(t, dtype=float) + start, np.asarray(poses, dtype=float))
            for arm, (t, poses) in plan.tcp_reference.items()
        }
        for segment in plan.segments:  # refused before anything moves
            if isinstance(segment, (ArmSegment, GuardedSegment)):
                self._check_range(segment)
        for segment in plan.segments:
            follow = self._dispatch.get(type(segment))
            if follow is None:
                raise InvalidPlanError(
                    f"segment {getattr(segment, 'name', '?')!r} is a {type(segment).__name__}; "
                    f"the executor follows {', '.join(t.__name__ for t in self._dispatch)}"
                )
            self._hold = follow(self, segment, trace)
        trace.execution_s = float(s.data.time) - start
        for _ in range(int(round(SETTLE_S / self.dt))):  # at the last set-point, no feed-forward
            self._step(trace, self._hold)
        _check_stable(s)
        return trace

    _dispatch: dict[type, Callable[..., np.ndarray]] = {
        ArmSegment: _arm,
        HandSegment: _hand,
        GuardedSegment: _guarded,
    }
