"""Surface samples of MuJoCo primitive geoms: points with outward normals, in a frame.

Perception (a model cloud for ICP) and grasp planning (antipodal normals) both need the surface
of an object's primitive geoms; this is the one sampler. ``edges=True`` puts samples on face
edges too (exact extents, for size matching); the default samples cell centres, so no point on
an edge carries two normals (what antipodal tests need).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from lfd_bench.geometry import Pose

GRID_SPACING = 0.01
"""Default sample spacing (m): the OIP grasp planner's 1 cm object grid."""


@dataclass(frozen=True, eq=False)  # eq on arrays is ambiguous
class SurfaceCloud:
    """Object surface points (N, 3) with unit outward normals (N, 3), in the object's frame."""

    points: np.ndarray
    normals: np.ndarray

    def __post_init__(self) -> None:
        points = np.asarray(self.points, dtype=float).reshape(-1, 3)
        normals = np.asarray(self.normals, dtype=float).reshape(-1, 3)
        if points.shape != normals.shape:
            raise ValueError(f"{len(points)} points but {len(normals)} normals")
        lengths = np.linalg.norm(normals, axis=1, keepdims=True)
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "normals", normals / np.maximum(lengths, 1e-12))

    def __len__(self) -> int:
        return len(self.points)

    def transformed(self, pose: Pose) -> SurfaceCloud:
        """The cloud moved by ``pose`` (points and normals)."""
        rotation = pose.rotation
        return SurfaceCloud(self.points @ rotation.T + pose.pos, self.normals @ rotation.T)

    def concatenate(self, *others: SurfaceCloud) -> SurfaceCloud:
        clouds = (self, *others)
        return SurfaceCloud(
            np.concatenate([c.points for c in clouds]), np.concatenate([c.normals for c in clouds])
        )


def _cells(half: float, spacing: float, edges: bool = False) -> np.ndarray:
    """Samples across [-half, half]: cell centres (no sample on an edge, so no point has two
    normals) or, with ``edges``, evenly from edge to edge (the extent is exact)."""
    n = max(1, int(np.ceil(2 * half / spacing - 1e-9)))
    if edges:
        return np.linspace(-half, half, n + 1)
    return -half + (np.arange(n) + 0.5) * (2 * half / n)


def _fibonacci(n: int) -> np.ndarray:
    """Near-uniform unit vectors (Fibonacci lattice)."""
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    phi = np.pi * (1 + 5**0.5) * i
    r = np.sqrt(1 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def box_cloud(
    half: Sequence[float], spacing: float = GRID_SPACING, edges: bool = False
) -> SurfaceCloud:
    """Surface of a box of half sizes ``half`` centred at the origin, faces sampled on grids."""
    half = np.asarray(half, dtype=float)
    points, normals = [], []
    for axis in range(3):
        u, v = [i for i in range(3) if i != axis]
        grid = np.stack(
            np.meshgrid(
                _cells(half[u], spacing, edges), _cells(half[v], spacing, edges), indexing="ij"
            ),
            -1,
        ).reshape(-1, 2)
        for sign in (-1.0, 1.0):
            face = np.zeros((len(grid), 3))
            face[:, [u, v]] = grid
            face[:, axis] = sign * half[axis]
            normal = np.zeros((len(grid), 3))
            normal[:, axis] = sign
            points.append(face)
            normals.append(normal)
    return SurfaceCloud(np.concatenate(points), np.concatenate(normals))


def _ring(radius: float, spacing: float, minimum: int) -> np.ndarray:
    n = max(minimum, int(np.ceil(2 * np.pi * radius / spacing)))
    angles = np.arange(n) * 2 * np.pi / n
    return np.column_stack([np.cos(angles), np.sin(angles)])


def cylinder_cloud(
    radius: float,
    half_height: float,
    spacing: float = GRID_SPACING,
    caps: bool = True,
    edges: bool = False,
) -> SurfaceCloud:
    """Surface of a cylinder along z centred at the origin: side rings and (optional) end discs."""
    ring = _ring(radius, spacing, 8)
    heights = _cells(half_height, spacing, edges)
    side_dirs = np.tile(ring, (len(heights), 1))
    points = [np.column_stack([radius * side_dirs, np.repeat(heights, len(ring))])]
    normals = [np.column_stack([side_dirs, np.zeros(len(side_dirs))])]
    if caps:
        radii = _cells(radius / 2, spacing, edges) + radius / 2
        disc = np.concatenate([r * _ring(float(r), spacing, 1) for r in radii if r > 0])
        if edges:
            disc = np.vstack([np.zeros((1, 2)), disc])
        for sign in (-1.0, 1.0):
            points.append(np.column_stack([disc, np.full(len(disc), sign * half_height)]))
            normals.append(np.tile([0.0, 0.0, sign], (len(disc), 1)))
    return SurfaceCloud(np.concatenate(points), np.concatenate(normals))


def sphere_cloud(radius: float, spacing: float = GRID_SPACING) -> SurfaceCloud:
    """Surface of a sphere centred at the origin (Fibonacci lattice)."""
    dirs = _fibonacci(max(20, int(np.ceil(4 * np.pi * radius**2 / spacing**2))))
    return SurfaceCloud(radius * dirs, dirs)


def _capsule_cloud(
    radius: float, half_length: float, spacing: float, edges: bool = False
) -> SurfaceCloud:
    side = cylinder_cloud(radius, half_length, spacing, caps=False, edges=edges)
    ball = sphere_cloud(radius, spacing)
    top, bottom = ball.points[:, 2] >= 0, ball.points[:, 2] < 0
    lift = np.array([0.0, 0.0, half_length])
    return side.concatenate(
        SurfaceCloud(ball.points[top] + lift, ball.normals[top]),
        SurfaceCloud(ball.points[bottom] - lift, ball.normals[bottom]),
    )


def _ellipsoid_cloud(size: np.ndarray, spacing: float) -> SurfaceCloud:
    a, b, c = size
    p = 1.6  # Knud Thomsen's surface-area approximation (within ~1 %)
    area = 4 * np.pi * (((a * b) ** p + (a * c) ** p + (b * c) ** p) / 3) ** (1 / p)
    dirs = _fibonacci(max(20, int(np.ceil(area / spacing**2))))
    return SurfaceCloud(dirs * size, dirs / size)  # gradient of sum (x/a)^2: normal ∝ x/a^2


def geom_cloud(
    model: mujoco.MjModel, geom: int, spacing: float, edges: bool = False
) -> SurfaceCloud:
    """Surface samples of one primitive geom, in the geom's own frame."""
    kind = int(model.geom_type[geom])
    size = model.geom_size[geom]
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        return box_cloud(size, spacing, edges)
    if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        return cylinder_cloud(float(size[0]), float(size[1]), spacing, edges=edges)
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return sphere_cloud(float(size[0]), spacing)
    if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        return _capsule_cloud(float(size[0]), float(size[1]), spacing, edges)
    if kind == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
        return _ellipsoid_cloud(np.asarray(size, dtype=float), spacing)
    raise ValueError(
        f"geom {geom} is a {mujoco.mjtGeom(kind).name}; only box, cylinder, "
        "sphere, capsule and ellipsoid geoms only"
    )


def body_geoms(
    model: mujoco.MjModel, body_name: str, keep: Callable[[int], bool], what: str
) -> list[int]:
    """The geoms of a body that ``keep`` accepts; clear errors for a missing body or none kept."""
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body_name)
    if body < 0:
        raise KeyError(f"no body named {body_name!r} in the model")
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body and keep(g)]
    if not geoms:
        raise ValueError(f"body {body_name!r} has no {what}")
    return geoms


def placed_geom_cloud(
    model: mujoco.MjModel, geom: int, spacing: float, edges: bool = False
) -> SurfaceCloud:
    """A geom's surface samples in its body's frame."""
    placement = Pose(model.geom_pos[geom].copy(), model.geom_quat[geom].copy())
    return geom_cloud(model, geom, spacing, edges).transformed(placement)
