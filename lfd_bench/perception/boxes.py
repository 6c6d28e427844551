"""Object boxes: the box frame and size a tracker reports for each object.

The OIP perception pipeline describes an object by a box centred on the object (its pose and its
full size); program synthesis and contact detection work on those boxes. Our object models put
their origin at the bottom face (where they stand), so each object's box frame is its body frame
shifted to the centre of the axis-aligned bounding box of its colliding geoms. Demonstration
streams, programs and trial estimates all use box frames, converted here in one place.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import mujoco
import numpy as np

from lfd_bench.geometry import Pose, quat_to_mat

_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])


@dataclass(frozen=True)
class ObjectBox:
    """An object's box: its centre in the body frame (same axes) and its full size (m)."""

    centre: np.ndarray
    extent: np.ndarray

    @property
    def in_body(self) -> Pose:
        return Pose(self.centre.copy(), np.array([1.0, 0.0, 0.0, 0.0]))

    def box_pose(self, body_pose: Pose) -> Pose:
        """Box frame of an object standing at ``body_pose``."""
        return body_pose @ self.in_body

    def body_pose(self, box_pose: Pose) -> Pose:
        return box_pose @ self.in_body.inverse()


def object_box(model: mujoco.MjModel, body: str) -> ObjectBox:
    """Bounding box (body frame) of the colliding geoms of ``body`` (e.g. ``"cup/body"``)."""
    bid = model.body(body).id
    points = []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != bid or not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        local = centre + _CORNERS * half
        rot = quat_to_mat(model.geom_quat[g])
        points.append(local @ rot.T + model.geom_pos[g])
    pts = np.concatenate(points)
    low, high = pts.min(axis=0), pts.max(axis=0)
    return ObjectBox((low + high) / 2.0, high - low)


@cache
def _boxes(model: mujoco.MjModel) -> dict[str, ObjectBox]:
    return {}


def boxes_of(model: mujoco.MjModel, names: list[str]) -> dict[str, ObjectBox]:
    """Boxes of named objects (bodies ``<name>/body``), cached per model."""
    cache_ = _boxes(model)
    for name in names:
        if name not in cache_:
            cache_[name] = object_box(model, f"{name}/body")
    return {n: cache_[n] for n in names}


def half_width(box: Pose, extent: np.ndarray, axis: np.ndarray) -> float:
    """Half-width of an oriented box (pose of its centre, full size) along unit ``axis``."""
    return float(np.abs(box.rotation.T @ axis) @ (np.asarray(extent, dtype=float) / 2.0))


def box_separation(
    a: Pose, a_extent: np.ndarray, b: Pose, b_extent: np.ndarray
) -> tuple[float, np.ndarray]:
    """Separation of two oriented boxes (negative: overlap depth) and the face axis it is
    measured along, pointing from ``a`` to ``b``.

    The separating-axis test over both boxes' face normals: the largest gap along any of
    them. Edge-edge axes are left out, so for boxes touching edge to edge the gap is a lower
    bound; objects standing upright on a table meet face to face. World-aligned boxes would
    overlap by a centimetre for two touching boxes turned 20 degrees.
    """
    best, best_axis = -np.inf, np.zeros(3)
    offset = b.pos - a.pos
    for axis in np.vstack([a.rotation.T, b.rotation.T]):
        n = axis if offset @ axis >= 0 else -axis
        gap = float(offset @ n) - half_width(a, a_extent, n) - half_width(b, b_extent, n)
        if gap > best:
            best, best_axis = gap, n
    return best, best_axis


def box_shell(extent: np.ndarray, spacing: float) -> np.ndarray:
    """Points on the surface of a box of size ``extent`` centred at the origin (its own axes),
    at most ``spacing`` apart along each face: an obstacle cloud for a box-shaped region."""
    half = np.asarray(extent, dtype=float) / 2
    axes = [np.linspace(-h, h, max(2, int(np.ceil(2 * h / spacing)) + 1)) for h in half]
    faces = []
    for k in range(3):
        i, j = [a for a in range(3) if a != k]
        u, v = np.meshgrid(axes[i], axes[j], indexing="ij")
        for side in (-half[k], half[k]):
            face = np.empty((u.size, 3))
            face[:, i], face[:, j], face[:, k] = u.ravel(), v.ravel(), side
            faces.append(face)
    return np.unique(np.vstack(faces), axis=0)
