"""The demonstrator registry: who plays the human for a task, keyed by the task file's name.

A task file says ``demonstrator = "<name>"``; everything that depends on how a task is demonstrated
asks the demonstrator registered under that name, and nothing shared branches on it:

* :meth:`Demonstrator.add_to_scene` puts what the person needs into the task's MJCF (a teacher's
  hand welded to the gripper, a filmed person's two hands and grip welds);
* :meth:`Demonstrator.bind` finds those elements in the compiled model (``Scene.human``), and
  :meth:`Demonstrator.reset` puts them at rest whenever a scene starts;
* :meth:`Demonstrator.count` says how many demonstrations the task's script records, and
  :meth:`Demonstrator.record` records one;
* :meth:`Demonstrator.metrics` and :meth:`Demonstrator.summary` are what tables and the command line
  report of a demonstration (teaching time and button presses, frames and corrected frames ...).

Suites register their demonstrators when they load (:func:`register_demonstrator`); a name that is
asked for before the suites are loaded loads them first.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from lfd_bench.exceptions import UnknownNameError

if TYPE_CHECKING:
    from dm_control import mjcf

    from lfd_bench.demo.record import Demonstration
    from lfd_bench.sim.robots import RobotSpec
    from lfd_bench.sim.scene import Scene
    from lfd_bench.tasks import TaskSpec

__all__ = ["Demonstrator", "demonstrator_names", "get_demonstrator", "register_demonstrator"]


class Demonstrator:
    """Base of every demonstrator: the hooks a scene, the pipeline and the tables call.

    Subclasses set :attr:`name` and :attr:`version` and implement :meth:`record`; the other hooks
    default to "adds nothing to the scene, one demonstration per task, no metrics".
    """

    name: str = ""
    """The name task files give (``demonstrator = "..."``), and every demonstration's header."""
    version: int = 1
    records: frozenset[str] = frozenset()
    """What its demonstrations hold, in the vocabulary of
    :data:`lfd_bench.learners.capabilities.CAPABILITIES` (``joint_trajectory``, ``hand_poses``
    ...): a learner runs a task only where the demonstrator records everything the learner
    ``needs``. Empty by default: a demonstrator that declares nothing satisfies no declared need."""

    def add_to_scene(self, arena: mjcf.RootElement, task: TaskSpec, robot: RobotSpec) -> None:
        """Add the person's bodies (mocap hands, welds) to a task's MJCF before it compiles."""

    def bind(self, scene: Scene) -> Any:
        """Addresses of what :meth:`add_to_scene` added, in the compiled model."""
        return None

    def reset(self, scene: Scene) -> None:
        """Put the person's bodies at rest at every scene start (before objects are placed)."""

    def count(self, task: TaskSpec) -> int:
        """How many demonstrations the task's script records (learners get all of them)."""
        return 1

    def check_script(self, task: TaskSpec) -> None:
        """Raise :class:`~lfd_bench.exceptions.InvalidTaskFileError` if the task's shipped script
        is missing or malformed."""

    def record(self, scene: Scene, seed: int) -> Demonstration:
        """Record one demonstration of the scene's task with the person drawn from ``seed``."""
        raise NotImplementedError

    def metrics(self, demo: Demonstration) -> dict[str, float]:
        """What the tables report of a demonstration (as the paper reported its teaching)."""
        return {}

    def summary(self, demo: Demonstration) -> str:
        """One line for ``lfd-bench demo``."""
        done = demo.meta.get("task_success")
        return f"{demo.duration:.1f} s, task done by the demonstrator: {done}"


_REGISTRY: dict[str, Demonstrator] = {}


def register_demonstrator(demonstrator: Demonstrator) -> Demonstrator:
    """Register a demonstrator under its name; refuses a second one of the same name."""
    name = demonstrator.name
    if not name:
        raise ValueError(f"{type(demonstrator).__name__} has no name")
    if name in _REGISTRY and type(_REGISTRY[name]) is not type(demonstrator):
        raise ValueError(f"demonstrator {name!r} registered twice")
    _REGISTRY[name] = demonstrator
    return demonstrator


def get_demonstrator(name: str) -> Demonstrator:
    if name not in _REGISTRY:
        from lfd_bench.suites import load_all

        load_all()
    try:
        return _REGISTRY[name]
    except KeyError:
        raise UnknownNameError("demonstrator", name, _REGISTRY) from None


def demonstrator_names() -> list[str]:
    from lfd_bench.suites import load_all

    load_all()
    return sorted(_REGISTRY)
