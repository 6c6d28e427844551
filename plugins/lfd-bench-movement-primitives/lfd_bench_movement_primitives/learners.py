"""``mp-dmp`` and ``mp-promp``: lfd-bench's taught-step library with movement_primitives' DMP/ProMP.

Only lfd-bench's public API is used, as any plug-in would: :func:`lfd_bench.learners.taught_steps.
taught_steps` cuts a kinesthetic recording into the spans and gripper buttons the person taught;
:mod:`lfd_bench.planning.goals` turns a span that ends at an object into a joint goal from the
perceived object (the TCP pose relative to the object at the span's end, solved with the robot's
IK warm-started from the demonstrated goal); :func:`lfd_bench.planning.plan.chain` strings the
segments together, each starting where the last ended. A span without a reference object keeps
its demonstrated joint displacement.

The primitives:

* ``mp-dmp``: :class:`movement_primitives.dmp.DMP` fitted with ``imitate`` on the span's joints.
  Its transformation system is ``tau^2 y'' = alpha (beta (g - y) - tau y') + f(z)``: the forcing
  term is *not* scaled by ``g - x0``, so when the goal moves the demonstrated shape is kept as an
  absolute excursion and the spring alone bends the path towards the new goal (lfd-bench's
  ``dmp`` scales each joint's forcing term by its new displacement where the joint's range is
  comparable to it, which stretches the shape with the goal).
* ``mp-promp``: :class:`movement_primitives.promp.ProMP`; its weight mean from the span's joints
  (by ``ProMP.weights``, time normalised), its weight covariance the span-to-span covariance when
  several demonstrations teach the span plus a prior (per joint: a shift of the whole path and
  a smooth bend, squared exponential over the basis centres), so that a single demonstration can
  still be conditioned. At run time the distribution is conditioned on the start joints (t = 0)
  and the goal joints (t = 1) with ``condition_position`` and the mean trajectory is executed.

Weights are saved as JSON lists (never pickle).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np
from movement_primitives.dmp import DMP
from movement_primitives.promp import ProMP

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidDemoFileError, UnknownNameError
from lfd_bench.geometry import Pose
from lfd_bench.learners import capabilities as caps
from lfd_bench.learners.taught_steps import GRIPPER_POSTURES, GripperStep, MotionStep, taught_steps
from lfd_bench.planning.goals import demo_frame, joint_goal, relative_pose
from lfd_bench.planning.plan import ArmSegment, HandSegment, Plan, Segment, chain
from lfd_bench.tasks import TaskSpec

__all__ = ["MpDmpLearner", "MpProMPLearner", "MpDMPPrimitive", "MpProMPPrimitive"]

NEEDS = frozenset(
    {
        caps.JOINT_TRAJECTORY,
        caps.EE_POSES,
        caps.TAUGHT_SEGMENTS,
        caps.GRIPPER_EVENTS,
        caps.OBJECT_POSES,
    }
)
"""What both learners read of a demonstration: the same as lfd-bench's ``dmp``."""

RESAMPLE = 500
"""Samples a taught span is resampled to (time-normalised) before fitting."""


def _resample(spans: Sequence[MotionStep], samples: int = RESAMPLE) -> tuple[np.ndarray, list]:
    """Each span on the same normalised clock: (u in [0, 1], [q (samples, D) per span])."""
    u = np.linspace(0.0, 1.0, samples)
    out = []
    for s in spans:
        tn = s.t / s.t[-1]
        out.append(np.stack([np.interp(u, tn, s.q[:, j]) for j in range(s.q.shape[1])], axis=1))
    return u, out


# ------------------------------------------------------------------------------------------------
# The two primitives: fit from taught spans, roll out from a start to a goal, JSON round trip.
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MpDMPPrimitive:
    """A :class:`movement_primitives.dmp.DMP` over the arm's joints."""

    duration: float
    x0: np.ndarray
    goal: np.ndarray
    weights: np.ndarray
    """The forcing term's weights, ``(D, n_weights_per_dim)``."""
    n_weights_per_dim: int = 50

    @staticmethod
    def fit(spans: Sequence[MotionStep], n_weights_per_dim: int = 50) -> MpDMPPrimitive:
        duration = float(np.mean([s.t[-1] for s in spans]))
        u, qs = _resample(spans)
        q = np.mean(qs, axis=0)
        dmp = DMP(q.shape[1], execution_time=duration, n_weights_per_dim=n_weights_per_dim)
        dmp.imitate(u * duration, q)
        return MpDMPPrimitive(
            duration, q[0].copy(), q[-1].copy(), np.array(dmp.forcing_term.weights_),
            n_weights_per_dim,
        )  # fmt: skip

    def _dmp(self, dt: float) -> DMP:
        dmp = DMP(
            len(self.x0),
            execution_time=self.duration,
            dt=dt,
            n_weights_per_dim=self.n_weights_per_dim,
            int_dt=min(0.001, dt),
        )
        dmp.forcing_term.weights_[:, :] = self.weights
        return dmp

    def rollout(self, x0: np.ndarray, goal: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        dmp = self._dmp(dt)
        dmp.configure(start_y=np.asarray(x0, float), goal_y=np.asarray(goal, float))
        t, y = dmp.open_loop()
        return np.asarray(t), np.asarray(y)

    def to_dict(self) -> dict[str, Any]:
        return {
            "primitive": "movement_primitives.dmp.DMP",
            "duration": self.duration,
            "x0": self.x0.tolist(),
            "goal": self.goal.tolist(),
            "weights": self.weights.tolist(),
            "n_weights_per_dim": self.n_weights_per_dim,
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> MpDMPPrimitive:
        weights = np.asarray(d["weights"], dtype=float)
        x0 = np.asarray(d["x0"], dtype=float)
        n = int(d["n_weights_per_dim"])
        if weights.shape != (len(x0), n):
            raise ValueError(f"DMP weights {weights.shape}, expected {(len(x0), n)}")
        return MpDMPPrimitive(
            float(d["duration"]), x0, np.asarray(d["goal"], dtype=float), weights, n
        )


PRIOR_OFFSET_STD = 1.0
"""Prior standard deviation (rad) of a shift of a joint's whole path (every weight of the joint
moved together: the normalised basis functions sum to one, so that is a constant offset)."""
PRIOR_STD = 0.5
"""Prior standard deviation of a ProMP weight (rad) about that shift: how far conditioning may
bend the path."""
PRIOR_LENGTH = 0.25
"""Correlation length of the bending over the basis centres (normalised time): conditioning the
end spreads the change smoothly over the last quarter or so of the motion, not onto one basis."""
CONDITION_STD = 1e-4
"""Standard deviation (rad) of the start and goal the ProMP is conditioned on."""


def _prior(n_dims: int, n_weights: int) -> np.ndarray:
    """Shift plus smooth bend, per joint. Without the shift term a path conditioned on a moved
    start and an equally moved goal (a pour that begins wherever the bottle was carried) sags
    back to the demonstrated joints in its middle: it pours where the glass was taught."""
    c = np.linspace(0.0, 1.0, n_weights)
    k = PRIOR_STD**2 * np.exp(-((c[:, None] - c[None, :]) ** 2) / (2 * PRIOR_LENGTH**2))
    k += PRIOR_OFFSET_STD**2
    return np.kron(np.eye(n_dims), k)  # ProMP weights are ordered joint by joint


@dataclass(frozen=True)
class MpProMPPrimitive:
    """A :class:`movement_primitives.promp.ProMP` weight distribution over the arm's joints."""

    duration: float
    x0: np.ndarray
    goal: np.ndarray
    mean: np.ndarray
    cov: np.ndarray
    n_weights_per_dim: int = 30

    @staticmethod
    def fit(spans: Sequence[MotionStep], n_weights_per_dim: int = 30) -> MpProMPPrimitive:
        duration = float(np.mean([s.t[-1] for s in spans]))
        u, qs = _resample(spans)
        n_dims = qs[0].shape[1]
        promp = ProMP(n_dims, n_weights_per_dim)
        weights = np.array([promp.weights(u.copy(), q) for q in qs])
        mean = weights.mean(axis=0)
        spread = np.cov(weights.T) if len(qs) > 1 else 0.0
        cov = spread + _prior(n_dims, n_weights_per_dim)
        q = np.mean(qs, axis=0)
        return MpProMPPrimitive(duration, q[0].copy(), q[-1].copy(), mean, cov, n_weights_per_dim)

    def conditioned(self, x0: np.ndarray, goal: np.ndarray) -> ProMP:
        promp = ProMP(len(self.x0), self.n_weights_per_dim)
        promp.from_weight_distribution(self.mean.copy(), self.cov.copy())
        y_cov = CONDITION_STD**2 * np.eye(len(self.x0))
        promp = promp.condition_position(np.asarray(x0, float), y_cov, t=0.0, t_max=1.0)
        return promp.condition_position(np.asarray(goal, float), y_cov, t=1.0, t_max=1.0)

    def rollout(self, x0: np.ndarray, goal: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        n = max(2, int(round(self.duration / dt)) + 1)
        t = np.arange(n) * dt
        # mean_trajectory normalises the times it is given in place: hand it a copy.
        y = self.conditioned(x0, goal).mean_trajectory(t.copy())
        return t, np.asarray(y)

    def to_dict(self) -> dict[str, Any]:
        return {
            "primitive": "movement_primitives.promp.ProMP",
            "duration": self.duration,
            "x0": self.x0.tolist(),
            "goal": self.goal.tolist(),
            "weight_mean": self.mean.tolist(),
            "weight_cov": self.cov.tolist(),
            "n_weights_per_dim": self.n_weights_per_dim,
        }

    @staticmethod
    def from_dict(d: dict[str, Any]) -> MpProMPPrimitive:
        x0 = np.asarray(d["x0"], dtype=float)
        n = int(d["n_weights_per_dim"])
        mean = np.asarray(d["weight_mean"], dtype=float)
        cov = np.asarray(d["weight_cov"], dtype=float)
        size = len(x0) * n
        if mean.shape != (size,) or cov.shape != (size, size):
            raise ValueError(f"ProMP weights {mean.shape}/{cov.shape}, expected {size} weights")
        return MpProMPPrimitive(
            float(d["duration"]), x0, np.asarray(d["goal"], dtype=float), mean, cov, n
        )


Primitive = MpDMPPrimitive | MpProMPPrimitive


# ------------------------------------------------------------------------------------------------
# The skill library (as lfd-bench's dmp builds it) and the two learners.
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TaughtLibrary:
    """The taught steps in order: motion entries (a primitive and its re-targeting) and gripper
    entries."""

    task: TaskSpec
    entries: tuple[dict[str, Any], ...]
    primitive: type

    def plan(self, estimates: dict[str, Pose], ctx: Any, rng: np.random.Generator) -> Plan:
        return chain(
            ctx.q_start,
            [partial(self._segment, i, e, estimates, ctx) for i, e in enumerate(self.entries)],
        )

    def _segment(
        self, i: int, entry: dict[str, Any], estimates: dict[str, Pose], ctx: Any, q: np.ndarray
    ) -> Segment:
        name = f"{i}:{entry['subskill']}"
        if entry["kind"] == "gripper":
            return HandSegment(name, entry["posture"], entry["duration"])
        prim: Primitive = entry["primitive"]
        target = entry["target"]
        if target is None:
            goal = q + (prim.goal - prim.x0)
        else:
            if target not in estimates:
                raise UnknownNameError("perceived object", target, estimates)
            goal = joint_goal(
                ctx.ik(), self.task.object(target), estimates[target], entry["tcp_in_target"],
                prim.goal,
            )  # fmt: skip
        t, x = prim.rollout(q, goal, ctx.dt)
        return ArmSegment(name, t, x)

    def to_dict(self) -> dict[str, Any]:
        out = []
        for e in self.entries:
            if e["kind"] == "gripper":
                out.append(dict(e))
                continue
            rel = e["tcp_in_target"]
            out.append(
                {
                    "kind": "motion",
                    "subskill": e["subskill"],
                    "target": e["target"],
                    "tcp_in_target": None if rel is None else rel.to_array().tolist(),
                    "primitive": e["primitive"].to_dict(),
                }
            )
        return {"entries": out}


class _TaughtPrimitiveLearner:
    """Shared by both learners: one primitive per taught span, gripper buttons as steps."""

    name = ""
    primitive: type = MpDMPPrimitive
    needs = NEEDS
    robots = None  # joint space: the demonstration's robot is the task's

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> TaughtLibrary:
        if not demos:
            raise InvalidDemoFileError("no demonstrations to learn from")
        per_demo = [taught_steps(d, task) for d in demos]
        layout = [(type(s), s.subskill) for s in per_demo[0]]
        for d, steps in zip(demos, per_demo, strict=True):
            if [(type(s), s.subskill) for s in steps] != layout:
                raise InvalidDemoFileError(
                    f"demonstration seed {d.seed} teaches different steps than seed {demos[0].seed}"
                )
        entries: list[dict[str, Any]] = []
        for k, first in enumerate(per_demo[0]):
            if isinstance(first, GripperStep):
                entries.append(
                    {
                        "kind": "gripper",
                        "subskill": first.subskill,
                        "posture": GRIPPER_POSTURES[first.command],
                        "duration": first.duration,
                    }
                )
                continue
            rel = None
            if first.target is not None:
                if first.target_pose is None:
                    raise InvalidDemoFileError(
                        f"{task.id}: sub-skill {first.subskill!r} ends at {first.target!r}, "
                        "but the demonstration has no pose of it"
                    )
                obj = task.object(first.target)
                rel = relative_pose(
                    demo_frame(obj, first.target_pose), Pose.from_array(first.tcp[-1])
                )
            entries.append(
                {
                    "kind": "motion",
                    "subskill": first.subskill,
                    "target": first.target,
                    "tcp_in_target": rel,
                    "primitive": self.primitive.fit([steps[k] for steps in per_demo]),
                }
            )
        return TaughtLibrary(task, tuple(entries), self.primitive)

    def skill_from_dict(self, data: dict[str, Any], task: TaskSpec) -> TaughtLibrary:
        entries: list[dict[str, Any]] = []
        for e in data["entries"]:
            if e["kind"] == "gripper":
                entries.append(
                    {
                        "kind": "gripper",
                        "subskill": str(e["subskill"]),
                        "posture": str(e["posture"]),
                        "duration": float(e["duration"]),
                    }
                )
            elif e["kind"] == "motion":
                rel = e["tcp_in_target"]
                entries.append(
                    {
                        "kind": "motion",
                        "subskill": str(e["subskill"]),
                        "target": e["target"],
                        "tcp_in_target": None
                        if rel is None
                        else Pose.from_array(np.asarray(rel, dtype=float)),
                        "primitive": self.primitive.from_dict(e["primitive"]),
                    }
                )
            else:
                raise ValueError(f"unknown entry kind {e['kind']!r}")
        return TaughtLibrary(task, tuple(entries), self.primitive)


class MpDmpLearner(_TaughtPrimitiveLearner):
    """movement_primitives' DMP (no (g - x0) scaling) as the taught-step primitive."""

    name = "mp-dmp"
    primitive = MpDMPPrimitive


class MpProMPLearner(_TaughtPrimitiveLearner):
    """movement_primitives' ProMP, conditioned on the start and goal joints."""

    name = "mp-promp"
    primitive = MpProMPPrimitive
