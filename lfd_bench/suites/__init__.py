"""Suites: one package per paper, found through one registry.

A suite is data over the shared mechanisms (the way mjlab keeps each task family in its own folder
and shared code never names a family): the learners of its paper's comparison, the frozen seed of
its ``paper`` split, the metric columns of its table, and the modules that register its
predicates, demonstrators and learners when the suite loads. Its tasks are the task files under
``tasks/<suite>/`` (or the suite's own ``tasks_dir``), its demonstrators' scripts under
``scripted_demos/<suite>/`` (or ``scripts_dir``).

Built-in suites are the packages listed in :data:`BUILTIN`. A suite from another installed package
comes in through the ``lfd_bench.suites`` entry-point group: the entry point names a
:class:`Suite` (or a zero-argument callable returning one)::

    [project.entry-points."lfd_bench.suites"]
    my-suite = "my_package.suite:SUITE"

Loading a suite (:func:`load`) imports its modules, then checks every one of its task files against
what they registered (:func:`check_task`), so a typo in a predicate name fails at load time with the
file's name, not in the middle of a run.
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any

from lfd_bench.exceptions import InvalidTaskFileError, LfdBenchError, UnknownNameError
from lfd_bench.harness.tables import MetricColumn

if TYPE_CHECKING:
    from lfd_bench.tasks import TaskSpec

__all__ = [
    "BUILTIN",
    "ENTRY_POINT_GROUP",
    "MetricColumn",
    "Suite",
    "check_task",
    "get_suite",
    "load",
    "load_all",
    "suite_asset_dirs",
    "suite_names",
    "suite_task_dirs",
    "suites",
]

ENTRY_POINT_GROUP = "lfd_bench.suites"
BUILTIN = (
    "lfd_bench.suites.kinesthetic",
    "lfd_bench.suites.oip",
    "lfd_bench.suites.keyframe",
    "lfd_bench.suites.household",
)
"""Packages of the built-in suites; each defines ``SUITE``."""

Figures = Callable[..., list[Path]]


@dataclass(frozen=True)
class Suite:
    """One paper's experiments, as the harness needs to rerun and tabulate them."""

    name: str
    """The suite's name: the first part of its task ids (``<suite>/<task>-v1``)."""
    title: str
    """The paper, as a citation (authors, year)."""
    learners: tuple[str, ...]
    """Learners of the paper's comparison, the paper's own first."""
    paper_seed: int
    """Master seed of the frozen ``paper`` split behind ``benchmarks/baselines/<suite>.json``."""
    columns: tuple[MetricColumn, ...] = ()
    """Metric columns of its reproduction table."""
    modules: tuple[str, ...] = ()
    """Modules imported when the suite loads: they register its predicates, demonstrators,
    robots and learners."""
    summed_metrics: tuple[str, ...] = ()
    """Per-trial metrics the table adds up over trials instead of averaging (plans found always
    are)."""
    tasks_dir: Path | None = None
    """Folder of its task files; None: the shipped ``tasks/<name>/``."""
    scripts_dir: Path | None = None
    """Folder of its demonstrators' scripts; None: the shipped ``scripted_demos/<name>/``."""
    assets_dir: Path | None = None
    """Folder with ``robots/``, ``objects/``, ``scenes/`` MJCF of its own, searched after the
    shipped ``assets/``."""
    figures: str | None = None
    """``module:function`` writing its figures for ``lfd-bench run --plots``
    (called as ``function(prepared, spec, out_dir) -> list[Path]``)."""
    extra: dict[str, Any] = field(default_factory=dict)
    """Anything else a suite wants to carry (its own documentation, interface names)."""

    def figure_writer(self) -> Figures | None:
        if self.figures is None:
            return None
        module, _, name = self.figures.partition(":")
        return getattr(importlib.import_module(module), name)


def _from_entry_point(ep: metadata.EntryPoint) -> Suite:
    try:
        obj = ep.load()
    except Exception as exc:  # noqa: BLE001 - a broken plug-in must name itself, not crash
        raise LfdBenchError(
            f"suite entry point {ep.name!r} ({ep.value}) failed to load: {exc}"
        ) from None
    if callable(obj) and not isinstance(obj, Suite):
        obj = obj()
    if not isinstance(obj, Suite):
        raise LfdBenchError(f"suite entry point {ep.name!r} ({ep.value}) is not a Suite")
    return obj


@cache
def suites() -> dict[str, Suite]:
    """Every suite, built-in and from entry points; refuses two suites of one name."""
    found: dict[str, Suite] = {}
    candidates = [importlib.import_module(m).SUITE for m in BUILTIN]
    candidates += [
        _from_entry_point(ep) for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)
    ]
    for suite in candidates:
        if suite.name in found:
            raise LfdBenchError(f"two suites are named {suite.name!r}")
        found[suite.name] = suite
    return found


def suite_names() -> list[str]:
    return list(suites())


def get_suite(name: str) -> Suite:
    try:
        return suites()[name]
    except KeyError:
        raise UnknownNameError("suite", name, suites()) from None


def suite_task_dirs() -> list[Path]:
    """Task folders of suites that bring their own (the shipped ones are found by the registry)."""
    return [s.tasks_dir for s in suites().values() if s.tasks_dir is not None]


def suite_asset_dirs() -> list[Path]:
    """Asset folders of suites that bring their own MJCF."""
    return [s.assets_dir for s in suites().values() if s.assets_dir is not None]


_LOADED: set[str] = set()


def load(name: str) -> Suite:
    """Import a suite's modules (registering what they define) and check its task files."""
    suite = get_suite(name)
    if name in _LOADED:
        return suite
    _LOADED.add(name)
    for module in suite.modules:
        importlib.import_module(module)
    from lfd_bench.tasks import registry

    reg = registry()
    for task_id in reg.ids(name):
        check_task(reg.get(task_id))
    return suite


def load_all() -> dict[str, Suite]:
    """Load every suite (what any lookup by name that finds nothing does first)."""
    for name in suites():
        load(name)
    return suites()


def check_task(task: TaskSpec) -> None:
    """The names a task file gives must exist once the suites are loaded: its suite, robot,
    demonstrator, success predicate and the predicate's parameters."""
    from lfd_bench.demo.demonstrators import _REGISTRY as demonstrators
    from lfd_bench.evaluation.success import _PREDICATES as predicates
    from lfd_bench.sim.robots import get_robot

    where = str(task.source)
    if task.suite not in suites():
        raise InvalidTaskFileError(f"{where}: unknown suite {task.suite!r}; valid: "
                                   f"{', '.join(suites())}")  # fmt: skip
    try:
        get_robot(task.robot)
    except UnknownNameError as exc:
        raise InvalidTaskFileError(f"{where}: {exc}") from None
    if task.demonstrator not in demonstrators:
        raise InvalidTaskFileError(
            f"{where}: unknown demonstrator {task.demonstrator!r}; "
            f"valid: {', '.join(sorted(demonstrators))}"
        )
    if task.success not in predicates:
        raise InvalidTaskFileError(
            f"{where}: unknown success predicate {task.success!r}; "
            f"valid: {', '.join(sorted(predicates))}"
        )
    try:
        inspect.signature(predicates[task.success]).bind(None, **task.success_params)
    except TypeError as exc:
        raise InvalidTaskFileError(
            f"{where}: [success] params do not fit {task.success}: {exc}"
        ) from None
