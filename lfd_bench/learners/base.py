"""The learner contract, the registry, and skill files.

A :class:`Learner` turns demonstrations into a :class:`Skill`; a skill turns object estimates
into a :class:`~lfd_bench.planning.plan.Plan`. Learners register under a name; third-party
learners come in through the ``lfd_bench.learners`` entry-point group (each entry point names a
zero-argument callable returning a learner). Skills are saved as JSON (never pickle) with the
learner, task and format version, and refuse to load for another task.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import mujoco
import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.exceptions import InvalidSkillFileError, UnknownNameError
from lfd_bench.geometry import Pose
from lfd_bench.planning.ik import ArmIK
from lfd_bench.planning.plan import Plan
from lfd_bench.tasks import TaskSpec
from lfd_bench.versions import FORMAT_VERSION, versions

ENTRY_POINT_GROUP = "lfd_bench.learners"


@dataclass(frozen=True)
class PlanningContext:
    """What a skill may use to plan a trial: the robot's IK, its joints now, the task spec."""

    task: TaskSpec
    ik: ArmIK | None
    """IK of a single-arm robot (None for two arms: their skills plan on ``model``)."""
    q_start: np.ndarray
    dt: float = 0.002
    model: mujoco.MjModel | None = None
    """The scene's model, for skills that check collisions or solve IK in the whole scene."""
    qpos: np.ndarray | None = None
    """The robot's configuration now (object entries are stale: plan from the estimates)."""
    table_z: float = 0.0


@runtime_checkable
class Skill(Protocol):
    """A learnt, serialisable skill for one task."""

    def plan(
        self, estimates: dict[str, Pose], ctx: PlanningContext, rng: np.random.Generator
    ) -> Plan:
        """Plan a trial from perceived object poses (never the true ones)."""
        ...

    def to_dict(self) -> dict[str, Any]: ...


@runtime_checkable
class Learner(Protocol):
    """Turns demonstrations of a task into a skill."""

    name: str

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> Skill: ...

    def skill_from_dict(self, data: dict[str, Any], task: TaskSpec) -> Skill: ...


_BUILTIN: dict[str, Callable[[], Learner]] = {}


def register(name: str) -> Callable[[Callable[[], Learner]], Callable[[], Learner]]:
    """Class decorator: register a built-in learner factory under ``name``."""

    def wrap(factory: Callable[[], Learner]) -> Callable[[], Learner]:
        if name in _BUILTIN:
            raise ValueError(f"learner {name!r} registered twice")
        _BUILTIN[name] = factory
        return factory

    return wrap


def _factories() -> dict[str, Callable[[], Learner]]:
    import lfd_bench.learners.dmp  # noqa: F401  (registers built-ins)
    import lfd_bench.learners.oip.learner  # noqa: F401
    import lfd_bench.learners.waypoint  # noqa: F401

    found = dict(_BUILTIN)
    for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
        found.setdefault(ep.name, ep.load)
    return found


def learner_names() -> list[str]:
    return sorted(_factories())


def get_learner(name: str) -> Learner:
    factories = _factories()
    if name not in factories:
        raise UnknownNameError("learner", name, factories)
    return factories[name]()


def save_skill(skill: Skill, learner: str, task: TaskSpec, path: str | Path) -> Path:
    path = Path(path)
    doc = {
        "format": FORMAT_VERSION,
        "learner": learner,
        "task": task.id,
        "versions": versions(),
        "skill": skill.to_dict(),
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(doc, indent=1))
    tmp.replace(path)
    describe = getattr(skill, "describe", None)
    if callable(describe):  # a readable form for people (an OIP's listing), never read back
        path.with_suffix(".txt").write_text(describe() + "\n")
    return path


def load_skill(path: str | Path, learner: str, task: TaskSpec) -> Skill:
    """Read a skill file, checking it was learnt by ``learner`` for ``task``."""
    path = Path(path)
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InvalidSkillFileError(f"{path}: no such skill file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InvalidSkillFileError(f"{path}: not a valid skill file ({exc})") from None
    if not isinstance(doc, dict) or not {"format", "learner", "task", "skill"} <= set(doc):
        raise InvalidSkillFileError(
            f"{path}: not a skill file (needs format, learner, task, skill)"
        )
    if doc["format"] != FORMAT_VERSION:
        raise InvalidSkillFileError(
            f"{path}: skill format {doc['format']}, expected {FORMAT_VERSION}"
        )
    if doc["task"] != task.id:
        raise InvalidSkillFileError(
            f"{path}: skill was learnt for {doc['task']!r}, not {task.id!r}"
        )
    if doc["learner"] != learner:
        raise InvalidSkillFileError(
            f"{path}: skill is from learner {doc['learner']!r}, not {learner!r}"
        )
    try:
        return get_learner(learner).skill_from_dict(doc["skill"], task)
    except (KeyError, TypeError, ValueError) as exc:
        raise InvalidSkillFileError(
            f"{path}: malformed skill ({type(exc).__name__}: {exc})"
        ) from None
