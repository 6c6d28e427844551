"""The learner contract, the registry, skill files and shared libraries.

A :class:`Learner` turns every demonstration of a task into a :class:`Skill`; a skill turns object
estimates into a :class:`~lfd_bench.planning.plan.Plan`. Learners register under a name (suites
import their built-in learners when they load); third-party learners come in through the
``lfd_bench.learners`` entry-point group, each entry point naming a learner class (or any
zero-argument callable returning a learner)::

    [project.entry-points."lfd_bench.learners"]
    my-learner = "my_package.module:MyLearner"

A learner that also has ``fit_library(demos_by_task, tasks) -> dict`` fits one library from the
demonstrations of several tasks of a suite (a primitive library reused across tasks); it then gets
that library in ``fit(demos, task, library=...)`` and ``skill_from_dict(data, task,
library=...)``. The library is saved once per run (:func:`save_library`) with the learner, suite,
demonstrations and versions it was fitted from, and refused on any mismatch.

Skills are saved as JSON (never pickle) with the learner, task and format version, and refuse to
load for another task.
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
from lfd_bench.exceptions import (
    InvalidLibraryFileError,
    InvalidSkillFileError,
    LfdBenchError,
    UnknownNameError,
)
from lfd_bench.geometry import Pose
from lfd_bench.planning.ik import SiteIK, robot_ik
from lfd_bench.planning.plan import Plan
from lfd_bench.sim.robots import RobotSpec, get_robot
from lfd_bench.tasks import TaskSpec
from lfd_bench.versions import FORMAT_VERSION, versions

ENTRY_POINT_GROUP = "lfd_bench.learners"


@dataclass(frozen=True)
class PlanningContext:
    """What a skill may use to plan a trial: the robot and its IK, its joints now, the task."""

    task: TaskSpec
    q_start: np.ndarray
    """The plan vector now: the base's joints, then every arm's."""
    dt: float = 0.002
    model: mujoco.MjModel | None = None
    """The scene's model, for skills that check collisions or solve IK in the whole scene."""
    qpos: np.ndarray | None = None
    """The scene's configuration now as the robot knows it: its joints as measured, and the
    objects' free joints holding the *perceived* poses (``harness.trial.perceived_qpos``), never
    the true ones; a collision model built from it stands objects where they were seen."""
    table_z: float = 0.0

    @property
    def robot(self) -> RobotSpec:
        return get_robot(self.task.robot)

    def ik(self, arm: str | None = None) -> SiteIK:
        """IK of an arm's TCP (the first arm's by default) on the robot alone, the same solver
        for every robot; skills that must avoid the cell's objects plan on ``model`` instead."""
        return robot_ik(self.task.robot, arm)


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

    def fit(self, demos: Sequence[Demonstration], task: TaskSpec) -> Skill:
        """A skill from every demonstration the task's script recorded."""
        ...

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


def _entry_point_factory(ep: metadata.EntryPoint) -> Callable[[], Learner]:
    """A factory of the learner an entry point names: its class (or factory), called."""

    def make() -> Learner:
        try:
            learner = ep.load()()
        except Exception as exc:  # noqa: BLE001 - a broken plug-in must name itself
            raise LfdBenchError(
                f"learner entry point {ep.name!r} ({ep.value}) failed to load: {exc}"
            ) from None
        if not (
            callable(getattr(learner, "fit", None))
            and callable(getattr(learner, "skill_from_dict", None))
        ):
            raise LfdBenchError(
                f"learner entry point {ep.name!r} ({ep.value}) made {learner!r}, which has no "
                "fit() and skill_from_dict()"
            )
        return learner

    return make


def _factories() -> dict[str, Callable[[], Learner]]:
    from lfd_bench.suites import load_all

    load_all()  # suites import (and so register) their built-in learners
    found = dict(_BUILTIN)
    for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
        if ep.name in found:
            raise LfdBenchError(
                f"learner entry point {ep.name!r} ({ep.value}) clashes with a learner of that "
                "name; give it another name"
            )
        found[ep.name] = _entry_point_factory(ep)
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


def _read_json(path: Path, error: type[LfdBenchError], what: str) -> Any:
    """A JSON file's content, or ``error`` with one line saying why it cannot be read."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise error(f"{path}: no such {what} file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise error(f"{path}: not a valid {what} file ({exc})") from None


def load_skill(
    path: str | Path, learner: str, task: TaskSpec, library: dict[str, Any] | None = None
) -> Skill:
    """Read a skill file, checking it was learnt by ``learner`` for ``task``."""
    path = Path(path)
    doc = read_skill_file(path, learner, task)
    try:
        return skill_from_dict(get_learner(learner), doc["skill"], task, library)
    except (KeyError, TypeError, ValueError) as exc:
        raise InvalidSkillFileError(
            f"{path}: malformed skill ({type(exc).__name__}: {exc})"
        ) from None


def read_skill_file(path: str | Path, learner: str, task: TaskSpec) -> dict[str, Any]:
    """A skill file's document, its header checked (format, ``learner``, ``task``): cheap, so a
    run can refuse a wrong file before it records demonstrations or writes anything."""
    path = Path(path)
    doc = _read_json(path, InvalidSkillFileError, "skill")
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
    return doc


# ------------------------------------------------------------------------------------------------
# Shared libraries: one fit from several tasks' demonstrations, reused by each task's skill.
# ------------------------------------------------------------------------------------------------


def fits_library(learner: Learner) -> bool:
    """Does the learner fit one library across a suite's tasks?"""
    return callable(getattr(learner, "fit_library", None))


def fit(
    learner: Learner,
    demos: Sequence[Demonstration],
    task: TaskSpec,
    library: dict[str, Any] | None = None,
) -> Skill:
    """``learner.fit`` with the library for learners that take one."""
    if fits_library(learner):
        return learner.fit(demos, task, library=library)  # type: ignore[call-arg]
    return learner.fit(demos, task)


def skill_from_dict(
    learner: Learner, data: dict[str, Any], task: TaskSpec, library: dict[str, Any] | None = None
) -> Skill:
    if fits_library(learner):
        return learner.skill_from_dict(data, task, library=library)  # type: ignore[call-arg]
    return learner.skill_from_dict(data, task)


def demo_fingerprint(demos: dict[str, Sequence[Demonstration]]) -> dict[str, list[str]]:
    """What a library was fitted from: per task, each demonstration's demonstrator and seed."""
    return {
        task: [f"{d.demonstrator}@{d.demonstrator_version}:{d.seed}" for d in ds]
        for task, ds in sorted(demos.items())
    }


def save_library(
    library: dict[str, Any],
    learner: str,
    suite: str,
    fingerprint: dict[str, list[str]],
    path: str | Path,
) -> Path:
    """Write a shared library once per run, stamped with what it was fitted from."""
    path = Path(path)
    doc = {
        "format": FORMAT_VERSION,
        "kind": "library",
        "learner": learner,
        "suite": suite,
        "demonstrations": fingerprint,
        "versions": versions(),
        "library": library,
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(doc, indent=1))
    tmp.replace(path)
    return path


def load_library(
    path: str | Path, learner: str, suite: str, fingerprint: dict[str, list[str]]
) -> dict[str, Any]:
    """Read a shared library, refusing one of another learner, suite, demonstration set or
    format version."""
    path = Path(path)
    doc = _read_json(path, InvalidLibraryFileError, "library")
    keys = {"format", "kind", "learner", "suite", "demonstrations", "library"}
    if not isinstance(doc, dict) or doc.get("kind") != "library" or not keys <= set(doc):
        raise InvalidLibraryFileError(
            f"{path}: not a library file (needs {', '.join(sorted(keys))})"
        )
    checks = [
        ("format", doc["format"], FORMAT_VERSION),
        ("learner", doc["learner"], learner),
        ("suite", doc["suite"], suite),
        ("demonstration set", doc["demonstrations"], fingerprint),
    ]
    for what, found, wanted in checks:
        if found != wanted:
            raise InvalidLibraryFileError(
                f"{path}: library {what} is {found!r}, this run needs {wanted!r}"
            )
    return doc["library"]
