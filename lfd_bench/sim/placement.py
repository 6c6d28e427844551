"""Seeded object placement: where each object starts in a trial or demonstration.

Placement draws only from the ``numpy.random.Generator`` it is given, so trial *i* gets the same
placement for every learner and any worker count (docs/design.md §4). Particles are laid out on a
lattice inside the container they fill, with a sub-millimetre jitter from the same generator.
"""

from __future__ import annotations

import numpy as np

from lfd_bench.exceptions import InvalidTaskFileError
from lfd_bench.geometry import Pose, yaw_quat
from lfd_bench.tasks import ObjectSpec, TaskSpec

Placement = dict[str, Pose]
"""Start poses by name: each rigid object's (by its name) and, for a task that moves them, each
fixture's offset from its scene-file pose (``@<body>``, :func:`fixture_key`) and the mobile
base's world pose (:data:`BASE_KEY`). Keys starting with ``@`` are never object names."""
BASE_KEY = "@base"


def fixture_key(body: str) -> str:
    """The placement key of a fixture (a scene body moved per trial)."""
    return f"@{body}"


def object_poses(placement: Placement) -> Placement:
    """Only the objects' start poses (fixtures and the base left out)."""
    return {k: v for k, v in placement.items() if not k.startswith("@")}


def _setup_poses(task: TaskSpec, rng: np.random.Generator | None) -> Placement:
    """Fixture offsets and the base's start pose: drawn (rng given) or the demonstration's."""
    out: Placement = {}
    for fix in task.fixtures:
        if rng is None:
            dx, dy, dyaw = fix.demo_offset
        else:
            dx, dy, dyaw = (rng.uniform(*fix.range_x), rng.uniform(*fix.range_y),
                            rng.uniform(*fix.yaw))  # fmt: skip
        out[fixture_key(fix.body)] = Pose(np.array([dx, dy, 0.0]), yaw_quat(dyaw))
    start = task.base_start
    if start is not None:
        x, y, yaw = start.pos
        if rng is None:
            ox, oy, oyaw = start.demo_offset
        else:
            ox, oy, oyaw = (rng.uniform(*start.range_x), rng.uniform(*start.range_y),
                            rng.uniform(*start.range_yaw))  # fmt: skip
        out[BASE_KEY] = Pose(np.array([x + ox, y + oy, 0.0]), yaw_quat(yaw + oyaw))
    return out
_MAX_DRAWS = 1000
_MAX_RESTARTS = 20
"""Whole placements tried afresh when an object finds no room beside the ones drawn before it
(a wide plate after a bowl drawn in the middle of its range)."""


def _draw(obj: ObjectSpec, rng: np.random.Generator) -> Pose:
    x = obj.pos[0] + rng.uniform(*obj.range_x)
    y = obj.pos[1] + rng.uniform(*obj.range_y)
    yaw = rng.uniform(*obj.yaw)
    return Pose(np.array([x, y, obj.pos[2]]), yaw_quat(yaw))


def _overlaps(pose: Pose, obj: ObjectSpec, placed: list[tuple[Pose, ObjectSpec]]) -> bool:
    return any(
        np.linalg.norm(pose.pos[:2] - other.pos[:2]) < obj.radius + spec.radius
        for other, spec in placed
    )


def sample_placement(task: TaskSpec, rng: np.random.Generator) -> Placement:
    """Draw every rigid object's start pose, rejecting overlapping footprints.

    Nested objects (``rests_in``) are not drawn: the scene puts them in their container. A task
    whose ``placement`` is ``demonstrated`` starts every trial where the demonstration did."""
    if task.placement == "demonstrated":
        return demo_placement(task)
    for _ in range(_MAX_RESTARTS):
        out = _try_placement(task, rng)
        if out is not None:  # fixtures and the base after the objects: older tasks draw as before
            return {**out, **_setup_poses(task, rng)}
    raise InvalidTaskFileError(  # a task file whose ranges cannot be satisfied
        f"{task.source}: cannot place its objects without overlap in {_MAX_RESTARTS} attempts "
        f"of {_MAX_DRAWS} draws each"
    )


def _try_placement(task: TaskSpec, rng: np.random.Generator) -> Placement | None:
    """One attempt: objects in file order, each redrawn until it overlaps none placed before;
    None when one cannot be placed (the earlier ones left it no room: start again)."""
    placed: list[tuple[Pose, ObjectSpec]] = []
    out: Placement = {}
    for obj in task.rigid_objects:
        if obj.rests_in is not None:
            continue
        for _ in range(_MAX_DRAWS):
            pose = _draw(obj, rng)
            if not _overlaps(pose, obj, placed):
                break
        else:
            return None
        placed.append((pose, obj))
        out[obj.name] = pose
    return out


def demo_placement(task: TaskSpec) -> Placement:
    """The scene the demonstrator teaches in: nominal poses shifted by each ``demo_offset``
    (objects, fixtures and the base alike)."""
    objects = {
        o.name: Pose(
            np.array([o.pos[0] + o.demo_offset[0], o.pos[1] + o.demo_offset[1], o.pos[2]]),
            yaw_quat(o.demo_offset[2]),
        )
        for o in task.rigid_objects
        if o.rests_in is None
    }
    return {**objects, **_setup_poses(task, None)}


def particle_lattice(
    count: int, radius: float, inner_radius: float, floor: float, rng: np.random.Generator
) -> np.ndarray:
    """Positions (count, 3) of particles stacked in layers inside a cylinder, container frame."""
    pitch = 2.05 * radius
    ring = []
    for ix in np.arange(-inner_radius, inner_radius + 1e-9, pitch):
        for iy in np.arange(-inner_radius, inner_radius + 1e-9, pitch):
            if np.hypot(ix, iy) <= inner_radius - radius:
                ring.append((ix, iy))
    if not ring:
        raise InvalidTaskFileError("particles do not fit in the container they fill")
    points = []
    layer = 0
    while len(points) < count:
        z = floor + radius + layer * pitch
        for ix, iy in ring:
            if len(points) == count:
                break
            points.append((ix, iy, z))
        layer += 1
    pts = np.asarray(points)
    pts[:, :2] += rng.uniform(-0.2e-3, 0.2e-3, size=(count, 2))
    return pts
