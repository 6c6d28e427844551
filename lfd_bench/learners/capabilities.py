"""What a demonstration holds and what a learner needs of one: the cross-evaluation vocabulary.

Demonstrators declare what they record (:attr:`Demonstrator.records
<lfd_bench.demo.demonstrators.Demonstrator.records>`), learners what their ``fit`` reads
(``needs``) and which robots their skills can drive (``robots``). :func:`can_run` compares the
two for a task, so ``lfd-bench list --matrix`` and ``lfd-bench compare`` run every learner wherever
its needs are met and mark the other cells "n/a: needs ...". Nothing here knows a suite: every fact
is data declared by a learner or a demonstrator.

A learner declares, as class attributes::

    needs: frozenset[str] = frozenset({JOINT_TRAJECTORY, TAUGHT_SEGMENTS})
    robots: tuple[str, ...] | None = None

``robots = None`` means any robot whose joints the demonstration's streams are of. Every
demonstrator records on the task's own scene, so a ``joint_trajectory`` is always the task robot's
joints: a joint-space learner with ``robots = None`` runs on any task whose demonstrator records
joint trajectories. A learner that plans for particular robots (their arms, hands, trays) names
them. A third-party learner without ``needs`` is *undeclared*: it is tried everywhere (its cells
say "try (undeclared)"), and a task it cannot learn fails at ``fit`` with the learner's own error.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

__all__ = [
    "CAPABILITIES",
    "Verdict",
    "can_run",
    "check_names",
    "learner_needs",
    "learner_robots",
    "verdict",
]

JOINT_TRAJECTORY = "joint_trajectory"
EE_POSES = "ee_poses"
GRIPPER_EVENTS = "gripper_events"
TAUGHT_SEGMENTS = "taught_segments"
OBJECT_POSES = "object_poses"
OBJECT_TRACKS = "object_tracks"
HAND_POSES = "hand_poses"
HAND_CONTACT = "hand_contact"
GRASP_EVENTS = "grasp_events"
MOCAP_MARKERS = "mocap_markers"
FINGER_SIGNALS = "finger_signals"
GLOVE = "glove"
FINGERTIP_FORCES = "fingertip_forces"

CAPABILITIES: dict[str, str] = {
    JOINT_TRAJECTORY: "the task robot's joint angles over time (``robot/qpos``)",
    EE_POSES: "the tool's or demonstrating hand's end-effector poses over time, in the robot's "
    "base frame (``robot/tcp_pose``, ``ee/<arm>``)",
    GRIPPER_EVENTS: "gripper open/close commands as the person gave them (buttons)",
    TAUGHT_SEGMENTS: "button-marked spans, each a sub-skill with its reference object "
    "(Start Demo ... End Demo)",
    OBJECT_POSES: "where the objects were seen when the demonstration began (``object/<n>/pose``)",
    OBJECT_TRACKS: "objects tracked through every frame, with their sizes and corrected frames",
    HAND_POSES: "an observed person's hands (wrist poses) over time",
    HAND_CONTACT: "per-frame hand-object contact evidence (depth points near each hand, distances)",
    GRASP_EVENTS: "when a person's hand gripped and released which object",
    MOCAP_MARKERS: "motion-capture marker positions (with gaps)",
    FINGER_SIGNALS: "the demonstrator's finger signals: the keyframe gesture's finger angle "
    "and the thumb-index (jaw) distance",
    GLOVE: "a data glove's finger joint angles",
    FINGERTIP_FORCES: "fingertip force sensors",
}
"""Every capability name with what it means. A name outside this vocabulary is refused (a typo
would otherwise make a learner silently n/a everywhere)."""


def check_names(names: Iterable[str], who: str) -> frozenset[str]:
    """``names`` as a frozenset, or ValueError naming ``who`` and the unknown names."""
    out = frozenset(names)
    unknown = sorted(out - set(CAPABILITIES))
    if unknown:
        raise ValueError(
            f"{who} declares unknown capabilities {unknown}; known: {', '.join(CAPABILITIES)}"
        )
    return out


def learner_needs(learner: Any) -> frozenset[str] | None:
    """What a learner's ``fit`` reads, or None for an undeclared (third-party) learner."""
    needs = getattr(learner, "needs", None)
    if needs is None:
        return None
    return check_names(needs, f"learner {getattr(learner, 'name', learner)!r}")


def learner_robots(learner: Any) -> tuple[str, ...] | None:
    robots = getattr(learner, "robots", None)
    return None if robots is None else tuple(robots)


@dataclass(frozen=True)
class Verdict:
    """One matrix cell: ``ok``, ``n/a`` (what is missing, which robots it drives) or ``try``
    (an undeclared learner, tried)."""

    status: str
    missing: tuple[str, ...] = ()
    """Needs the task's demonstrator does not record."""
    records: tuple[str, ...] = ()
    """What the task's demonstrator records."""
    robots: tuple[str, ...] | None = None
    """The robots the learner drives, when the task's is not among them."""

    @property
    def runs(self) -> bool:
        return self.status != "n/a"

    def _parts(self, detail: bool) -> list[str]:
        parts = []
        if self.missing:
            need = f"needs {', '.join(self.missing)}"
            if detail:
                has = ", ".join(self.records) or "nothing declared"
                need += f" (the demonstrator records {has})"
            parts.append(need)
        if self.robots is not None:
            parts.append(f"drives only {', '.join(self.robots)}")
        return parts

    @property
    def reason(self) -> str | None:
        """Why not, in full (None when it runs)."""
        if self.status == "try":
            return None
        return "; ".join(self._parts(detail=True)) or None

    def cell(self) -> str:
        """The matrix cell: "ok", "try (undeclared)" or "n/a: needs ...; drives only ..."."""
        if self.status == "ok":
            return "ok"
        if self.status == "try":
            return "try (undeclared)"
        return "n/a: " + "; ".join(self._parts(detail=False))

    def to_dict(self) -> dict[str, Any]:
        return {"status": self.status, "cell": self.cell(), "reason": self.reason}


def verdict(learner: Any, task: Any) -> Verdict:
    """Can ``learner`` learn ``task`` from the task's demonstrator and drive its robot?"""
    from lfd_bench.demo.demonstrators import get_demonstrator

    robots = learner_robots(learner)
    wrong_robot = robots if robots is not None and task.robot not in robots else None
    needs = learner_needs(learner)
    if needs is None:
        return Verdict("n/a", robots=wrong_robot) if wrong_robot else Verdict("try")
    demonstrator = get_demonstrator(task.demonstrator)
    records = check_names(
        getattr(demonstrator, "records", frozenset()), f"demonstrator {demonstrator.name!r}"
    )
    missing = tuple(sorted(needs - records))
    if missing or wrong_robot:
        return Verdict("n/a", missing, tuple(sorted(records)), wrong_robot)
    return Verdict("ok")


def can_run(learner: Any, task: Any) -> str | None:
    """None if ``learner`` can run ``task`` (or is undeclared, so it is tried), else why not:
    "needs joint_trajectory (the demonstrator records hand_poses, object_poses)" or
    "drives only pr2"."""
    v = verdict(learner, task)
    return None if v.runs else v.reason
