"""Task specifications: ``tasks/<suite>/<task>.toml`` files, parsed and validated, in one registry.

A task file is data only: the robot, who demonstrates it, the objects with their placement
distributions, the success predicate by name with its parameters, the time limit, the camera, and
the paper's numbers for the side-by-side table. Parsing imports no simulator: names that live in
code (the predicate and its parameters, the demonstrator, the robot) are checked once the suites
have registered them (:func:`lfd_bench.suites.check_task`). Task files come from the shipped
``tasks/<suite>/`` folders and from the ``tasks_dir`` of suites installed by other packages.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from lfd_bench._resources import data_dir
from lfd_bench.exceptions import InvalidTaskFileError, UnknownNameError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


@dataclass(frozen=True)
class MarkerSpec:
    """A printed ArUco marker on an object (id in DICT_4X4_50, black-square edge in metres)."""

    id: int
    size: float


@dataclass(frozen=True)
class ObjectSpec:
    """One object in the scene and where it is placed at the start of a trial or demonstration."""

    name: str
    """Instance name; bodies are named ``<name>/body`` in the compiled model."""
    asset: str
    """File stem in ``assets/objects/``."""
    pos: tuple[float, float, float]
    """Nominal position of the object's origin in the world (table top is z = 0)."""
    range_x: tuple[float, float] = (0.0, 0.0)
    """Uniform offset range added to ``pos[0]`` per trial."""
    range_y: tuple[float, float] = (0.0, 0.0)
    """Uniform offset range added to ``pos[1]`` per trial."""
    yaw: tuple[float, float] = (0.0, 0.0)
    """Uniform yaw range (rad) per trial."""
    radius: float = 0.05
    """Footprint radius used for the non-overlap test between placed objects."""
    yaw_symmetry: int = 1
    """Order of the object's rotational symmetry about z (4 for a cube, 0 for a cylinder)."""
    marker: MarkerSpec | None = None
    """ArUco marker printed on the object, if vision perception is to find it."""
    fill: str | None = None
    """For particle objects: the container they start inside."""
    count: int = 1
    """For particle objects: how many particles."""
    demo_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Offset from ``pos`` (x, y, yaw) used when the demonstrator sets the scene up."""
    drag: float = 0.0
    """Linear damping (N s/m) on the free joint: the viscous loss of a particle standing in for
    a drop of water (without it, frictionless drops slide out of a tilted bottle as a jet)."""
    rests_in: str | None = None
    """For a nested object (a cup in a cup): the object it starts inside. It is placed on that
    object's ``nest`` site; a depth camera sees the stack as one shape and finds it there."""

    @property
    def is_particles(self) -> bool:
        return self.fill is not None

    @property
    def instances(self) -> list[str]:
        """Model names of its bodies: the name itself, or ``water0``, ``water1`` ... for a count."""
        return [self.name] if self.count == 1 else [f"{self.name}{i}" for i in range(self.count)]


@dataclass(frozen=True)
class FixtureSpec:
    """A static body of the scene file moved per trial (a table set up anew in a room): offsets
    from its pose in the scene file, drawn uniformly like an object's."""

    body: str
    """Name of a body of the scene file (attached to the world, no joints)."""
    range_x: tuple[float, float] = (0.0, 0.0)
    range_y: tuple[float, float] = (0.0, 0.0)
    yaw: tuple[float, float] = (0.0, 0.0)
    """Uniform yaw offset range (rad) about the body's origin."""
    demo_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Offset (x, y, yaw) used when the demonstrator sets the scene up."""


@dataclass(frozen=True)
class BaseStartSpec:
    """Where a mobile robot's base starts (world x, y, yaw), drawn per trial."""

    pos: tuple[float, float, float]
    """Nominal (x, y, yaw) of the base frame in the world (m, m, rad)."""
    range_x: tuple[float, float] = (0.0, 0.0)
    range_y: tuple[float, float] = (0.0, 0.0)
    range_yaw: tuple[float, float] = (0.0, 0.0)
    demo_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class TaskSpec:
    """A task, as loaded from its TOML file."""

    id: str
    suite: str
    title: str
    robot: str
    scene: str
    objects: tuple[ObjectSpec, ...]
    subskills: tuple[str, ...]
    success: str
    success_params: dict[str, Any]
    time_limit_s: float
    camera: str
    perception: str
    paper: dict[str, Any]
    trials_paper: int
    source: Path
    demonstrator: str = ""
    """Who demonstrates the task: a name in the demonstrator registry
    (:mod:`lfd_bench.demo.demonstrators`)."""
    placement: str = "random"
    """``random``: each trial draws the objects from their ranges; ``demonstrated``: every trial
    starts where the demonstration did (a teach pendant's comparison condition)."""
    variant_of: str | None = None
    """The task this one is a variant of: it inherits that file's fields (and its
    demonstrator script) and overrides the ones it gives."""
    changelog: tuple[str, ...] = field(default=())
    position_noise: float = 0.0
    """``[perception] position_noise``: std (m) of the oracle's per-axis position error, for a
    task whose paper's sensor the benchmark does not model (used when no noise is asked for on
    the command line)."""
    fixtures: tuple[FixtureSpec, ...] = ()
    """``[[fixtures]]``: bodies of the scene file placed anew per trial."""
    base_start: BaseStartSpec | None = None
    """``[base_start]``: where a mobile robot's base starts; None: at the robot's home (0, 0, 0
    on its base joints)."""

    def object(self, name: str) -> ObjectSpec:
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise UnknownNameError("object", name, [o.name for o in self.objects])

    @property
    def script_id(self) -> str:
        """Whose demonstrator script this task is taught with: its own, or its base task's."""
        return self.variant_of or self.id

    @property
    def rigid_objects(self) -> tuple[ObjectSpec, ...]:
        return tuple(o for o in self.objects if not o.is_particles)


def _noise_field(perception: dict[str, Any], where: str) -> float:
    value = perception.get("position_noise", 0.0)
    if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
        raise InvalidTaskFileError(f"{where}: [perception] position_noise must be a number >= 0")
    return float(value)


def _require(table: dict[str, Any], key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if key not in table:
        raise InvalidTaskFileError(f"{where}: missing required field {key!r}")
    value = table[key]
    if not isinstance(value, kind):
        names = kind.__name__ if isinstance(kind, type) else "/".join(k.__name__ for k in kind)
        raise InvalidTaskFileError(f"{where}: field {key!r} must be {names}, got {value!r}")
    return value


def _pair(value: Any, where: str, key: str) -> tuple[float, float]:
    if not (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, int | float) for v in value)
    ):
        raise InvalidTaskFileError(f"{where}: {key!r} must be a [low, high] pair of numbers")
    low, high = float(value[0]), float(value[1])
    if low > high:
        raise InvalidTaskFileError(f"{where}: {key!r} has low > high ({low} > {high})")
    return low, high


def _parse_object(table: dict[str, Any], where: str) -> ObjectSpec:
    name = _require(table, "name", str, where)
    where = f"{where} object {name!r}"
    pos = _require(table, "pos", list, where)
    if len(pos) != 3 or not all(isinstance(v, int | float) for v in pos):
        raise InvalidTaskFileError(f"{where}: 'pos' must be [x, y, z]")
    marker = None
    if "marker" in table:
        m = table["marker"]
        marker = MarkerSpec(
            int(_require(m, "id", int, where)), float(_require(m, "size", float, where))
        )
    known = {
        "name",
        "asset",
        "pos",
        "range_x",
        "range_y",
        "yaw",
        "radius",
        "yaw_symmetry",
        "marker",
        "fill",
        "count",
        "demo_offset",
        "drag",
        "rests_in",
    }
    unknown = set(table) - known
    if unknown:
        raise InvalidTaskFileError(
            f"{where}: unknown fields {sorted(unknown)}; valid: {sorted(known)}"
        )
    demo_offset = table.get("demo_offset", [0.0, 0.0, 0.0])
    return ObjectSpec(
        name=name,
        asset=_require(table, "asset", str, where),
        pos=(float(pos[0]), float(pos[1]), float(pos[2])),
        range_x=_pair(table.get("range_x", [0.0, 0.0]), where, "range_x"),
        range_y=_pair(table.get("range_y", [0.0, 0.0]), where, "range_y"),
        yaw=_pair(table.get("yaw", [0.0, 0.0]), where, "yaw"),
        radius=float(table.get("radius", 0.05)),
        yaw_symmetry=int(table.get("yaw_symmetry", 1)),
        marker=marker,
        fill=table.get("fill"),
        count=int(table.get("count", 1)),
        demo_offset=(float(demo_offset[0]), float(demo_offset[1]), float(demo_offset[2])),
        drag=float(table.get("drag", 0.0)),
        rests_in=table.get("rests_in"),
    )


def _triple(value: Any, where: str, key: str) -> tuple[float, float, float]:
    if not (
        isinstance(value, list)
        and len(value) == 3
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
    ):
        raise InvalidTaskFileError(f"{where}: {key!r} must be [x, y, yaw]")
    return float(value[0]), float(value[1]), float(value[2])


def _check_fields(table: dict[str, Any], known: set[str], where: str) -> None:
    unknown = set(table) - known
    if unknown:
        raise InvalidTaskFileError(
            f"{where}: unknown fields {sorted(unknown)}; valid: {sorted(known)}"
        )


def _parse_fixture(table: dict[str, Any], where: str) -> FixtureSpec:
    body = _require(table, "body", str, where + " [[fixtures]]")
    where = f"{where} fixture {body!r}"
    _check_fields(table, {"body", "range_x", "range_y", "yaw", "demo_offset"}, where)
    return FixtureSpec(
        body=body,
        range_x=_pair(table.get("range_x", [0.0, 0.0]), where, "range_x"),
        range_y=_pair(table.get("range_y", [0.0, 0.0]), where, "range_y"),
        yaw=_pair(table.get("yaw", [0.0, 0.0]), where, "yaw"),
        demo_offset=_triple(table.get("demo_offset", [0.0, 0.0, 0.0]), where, "demo_offset"),
    )


def _parse_base_start(table: dict[str, Any], where: str) -> BaseStartSpec:
    where = f"{where} [base_start]"
    _check_fields(table, {"pos", "range_x", "range_y", "range_yaw", "demo_offset"}, where)
    return BaseStartSpec(
        pos=_triple(_require(table, "pos", list, where), where, "pos"),
        range_x=_pair(table.get("range_x", [0.0, 0.0]), where, "range_x"),
        range_y=_pair(table.get("range_y", [0.0, 0.0]), where, "range_y"),
        range_yaw=_pair(table.get("range_yaw", [0.0, 0.0]), where, "range_yaw"),
        demo_offset=_triple(table.get("demo_offset", [0.0, 0.0, 0.0]), where, "demo_offset"),
    )


PERCEPTION_MODES = ("vision", "depth", "features", "oracle")
PLACEMENTS = ("random", "demonstrated")


def _read_toml(path: Path, where: str) -> dict[str, Any]:
    try:
        return tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidTaskFileError(f"{where}: cannot read task file ({exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise InvalidTaskFileError(f"{where}: malformed TOML ({exc})") from None


def _with_base(raw: dict[str, Any], path: Path, where: str) -> dict[str, Any]:
    """A variant's fields over those of the task it names in ``variant_of`` (same folder)."""
    base_id = raw.get("variant_of")
    if base_id is None:
        return raw
    if not isinstance(base_id, str) or "/" not in base_id:
        raise InvalidTaskFileError(f"{where}: 'variant_of' must be a task id like 'suite/name-v1'")
    base_path = Path(path).parent / f"{base_id.split('/', 1)[1]}.toml"
    if not base_path.is_file():
        raise InvalidTaskFileError(f"{where}: variant of {base_id!r}, but {base_path} is missing")
    base = _read_toml(base_path, str(base_path))
    if "variant_of" in base or base.get("id") != base_id:
        raise InvalidTaskFileError(f"{where}: {base_path} is not the task {base_id!r}")
    return {**base, **raw}


def load_task_file(path: Path) -> TaskSpec:
    """Parse and validate one task file; raises :class:`InvalidTaskFileError` with the file name."""
    where = str(path)
    raw = _with_base(_read_toml(path, where), path, where)
    try:
        spec = _task_from_toml(raw, where, Path(path))
    except (TypeError, ValueError, AttributeError, IndexError, KeyError) as exc:
        # A field of the wrong kind (a number where a table belongs, text where a number does).
        raise InvalidTaskFileError(
            f"{where}: malformed field ({type(exc).__name__}: {exc})"
        ) from None
    if spec.perception not in PERCEPTION_MODES:
        raise InvalidTaskFileError(
            f"{where}: unknown perception {spec.perception!r}; valid: {', '.join(PERCEPTION_MODES)}"
        )
    if spec.placement not in PLACEMENTS:
        raise InvalidTaskFileError(
            f"{where}: unknown placement {spec.placement!r}; valid: {', '.join(PLACEMENTS)}"
        )
    for obj in spec.objects:
        if obj.marker is not None and obj.marker.size <= 0:
            raise InvalidTaskFileError(f"{where}: object {obj.name!r} has a marker size <= 0")
    return spec


def _task_from_toml(raw: dict[str, Any], where: str, path: Path) -> TaskSpec:
    success = _require(raw, "success", dict, where)
    perception = _require(raw, "perception", dict, where) if "perception" in raw else {}
    objects = tuple(_parse_object(o, where) for o in _require(raw, "objects", list, where))
    names = [o.name for o in objects]
    if len(set(names)) != len(names):
        raise InvalidTaskFileError(f"{where}: duplicate object names in {names}")
    for obj in objects:
        if obj.fill is not None and obj.fill not in names:
            raise InvalidTaskFileError(f"{where}: object {obj.name!r} fills unknown {obj.fill!r}")
        if obj.rests_in is not None and obj.rests_in not in names:
            raise InvalidTaskFileError(
                f"{where}: object {obj.name!r} rests in unknown {obj.rests_in!r}"
            )
    fixtures = tuple(_parse_fixture(f, where) for f in raw.get("fixtures", []))
    bodies = [f.body for f in fixtures]
    if len(set(bodies)) != len(bodies):
        raise InvalidTaskFileError(f"{where}: duplicate fixture bodies in {bodies}")
    base_start = _parse_base_start(raw["base_start"], where) if "base_start" in raw else None
    task_id = _require(raw, "id", str, where)
    if task_id.count("/") != 1 or not task_id.rsplit("-v", 1)[-1].isdigit():
        raise InvalidTaskFileError(f"{where}: id {task_id!r} must look like 'suite/name-v1'")
    return TaskSpec(
        id=task_id,
        suite=task_id.split("/")[0],
        title=_require(raw, "title", str, where),
        robot=_require(raw, "robot", str, where),
        scene=_require(raw, "scene", str, where),
        objects=objects,
        subskills=tuple(_require(raw, "subskills", list, where)),
        success=_require(success, "predicate", str, where + " [success]"),
        success_params=dict(success.get("params", {})),
        time_limit_s=float(_require(raw, "time_limit_s", (int, float), where)),
        camera=str(perception.get("camera", "overhead")),
        perception=str(perception.get("default", "oracle")),
        position_noise=_noise_field(perception, where),
        paper=dict(raw.get("paper", {})),
        trials_paper=int(raw.get("paper", {}).get("trials", 10)),
        source=path,
        demonstrator=_require(raw, "demonstrator", str, where),
        placement=str(raw.get("placement", "random")),
        variant_of=raw.get("variant_of"),
        changelog=tuple(raw.get("changelog", ())),
        fixtures=fixtures,
        base_start=base_start,
    )


class TaskRegistry:
    """All tasks under one or more directories (``<root>/<suite>/<task>.toml``, or a suite's own
    folder of ``<task>.toml``), keyed by versioned id; refuses duplicate ids."""

    def __init__(self, root: Path, *suite_dirs: Path) -> None:
        self._tasks: dict[str, TaskSpec] = {}
        paths = sorted(Path(root).glob("*/*.toml"))
        for folder in suite_dirs:
            paths += sorted(Path(folder).glob("*.toml"))
        for path in paths:
            spec = load_task_file(path)
            if spec.id in self._tasks:
                raise InvalidTaskFileError(
                    f"{path}: duplicate task id {spec.id!r} (also in {self._tasks[spec.id].source})"
                )
            self._tasks[spec.id] = spec

    def get(self, task_id: str) -> TaskSpec:
        try:
            return self._tasks[task_id]
        except KeyError:
            raise UnknownNameError("task", task_id, self._tasks) from None

    def ids(self, suite: str | None = None) -> list[str]:
        return [t for t, s in self._tasks.items() if suite is None or s.suite == suite]

    def suites(self) -> list[str]:
        return sorted({s.suite for s in self._tasks.values()})


@cache
def registry() -> TaskRegistry:
    """The registry of the shipped task files and those of suites from other packages."""
    from lfd_bench.suites import suite_task_dirs

    return TaskRegistry(data_dir("tasks"), *suite_task_dirs())


def get_task(task_id: str) -> TaskSpec:
    return registry().get(task_id)
