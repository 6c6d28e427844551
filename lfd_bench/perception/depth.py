"""Depth images, point clouds and model-based object re-localisation (the OIP paper's method).

The OIP system (seeds/001, "Object localization and registration") finds objects on a table from a
depth camera: fit a plane to the table top, segment the points above it, match the segments to the
known object models by shape, refine each pose with ICP, and when a model occurs more than once
give each instance the role of the one whose demonstration start pose is nearest. This module is
that pipeline, one small function per step, so that each step can be tested (and swapped) alone:

``render_depth`` -> ``depth_to_points`` -> ``fit_plane_ransac`` -> ``cluster_above_plane`` ->
``match_clusters`` -> ``icp`` -> role assignment; ``localize_objects`` runs them all.

Conventions and assumptions, fixed here once:

* MuJoCo's depth image holds, per pixel, the distance along the camera's optical axis (the camera
  frame's z), not along the pixel's ray: a pixel ``(u, v)`` with depth ``z`` is the point
  ``z * K^-1 (u, v, 1)`` in OpenCV's camera frame (``tests/test_depth.py`` pins this: the table
  re-projects flat to the image corners, where the two readings differ by ~20 %).
* The world's z axis is up and the table top is horizontal, so "objects rest on the table" means
  their roll and pitch are zero and their height is the table's. Objects stand upright in their own
  body frame (body z up), so a model's ``extent[2]`` is its height.
* Poses are body-frame poses (``Pose``, quaternions w, x, y, z), the frame ``model_from_geoms``
  samples points in.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import mujoco
import numpy as np
from scipy.ndimage import minimum_filter
from scipy.optimize import linear_sum_assignment
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from lfd_bench.geometry import Pose, quat_yaw, yaw_quat
from lfd_bench.sim.geom_surface import body_geoms, placed_geom_cloud
from lfd_bench.sim.render import scene_option, with_renderer

MAX_DEPTH_RANGE = 3.0
"""Points farther than this (m) are dropped: pixels that see nothing come back at the far clip
plane (tens of metres), and a tabletop scene lies within ~1.5 m of its camera."""

_INFEASIBLE = 1e9
"""Assignment cost of a pair that must not be matched (``linear_sum_assignment`` wants finite
costs)."""


# --------------------------------------------------------------------------------------------
# Depth image and point cloud
# --------------------------------------------------------------------------------------------


def render_depth(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    camera: str | int,
    width: int,
    height: int,
    renderer: mujoco.Renderer | None = None,
) -> np.ndarray:
    """Render a metric depth image (height x width, float32, metres along the optical axis).

    Pass a ``renderer`` (made for ``width`` x ``height``) to reuse it: creating one allocates a GL
    context, which costs more than a frame (a 640x480 depth frame takes ~16 ms here). The
    renderer's mode (RGB, depth or segmentation) is put back afterwards, so one renderer can serve
    ``render_rgb`` and ``render_depth`` in turn.
    """
    return with_renderer(model, width, height, renderer, lambda r: _render_depth(r, data, camera))


def _render_depth(renderer: mujoco.Renderer, data: mujoco.MjData, camera: str | int) -> np.ndarray:
    # mujoco.Renderer keeps its mode in private flags and has no getter; read them to restore.
    was_depth = bool(getattr(renderer, "_depth_rendering", False))
    was_segmentation = bool(getattr(renderer, "_segmentation_rendering", False))
    renderer.enable_depth_rendering()
    try:
        renderer.update_scene(data, camera=camera, scene_option=scene_option())
        return renderer.render().copy()
    finally:
        if was_segmentation:
            renderer.enable_segmentation_rendering()
        elif not was_depth:
            renderer.disable_depth_rendering()


def depth_to_points(
    depth: np.ndarray,
    K: np.ndarray,
    cam_R: np.ndarray,
    cam_p: np.ndarray,
    max_range: float = MAX_DEPTH_RANGE,
    mask: np.ndarray | None = None,
) -> np.ndarray:
    """Back-project a depth image (or the pixels of ``mask``) to an (N, 3) world point cloud.

    ``K`` is the pinhole matrix (``camera_intrinsics``) and ``cam_R``/``cam_p`` the OpenCV-
    style extrinsics (``camera_extrinsics``). Depth is read as the optical-axis distance
    (MuJoCo's convention, see the module docstring). Pixels with no depth, non-finite depth or depth
    beyond ``max_range`` (the far clip plane: nothing was hit) are dropped.
    """
    depth = np.asarray(depth, dtype=np.float64)
    rows, cols = np.nonzero(np.ones(depth.shape, dtype=bool) if mask is None else mask)
    z = depth[rows, cols]
    keep = np.isfinite(z) & (z > 0) & (z < max_range)
    rows, cols, z = rows[keep], cols[keep], z[keep]
    x = (cols - K[0, 2]) / K[0, 0] * z
    y = (rows - K[1, 2]) / K[1, 1] * z
    return np.stack([x, y, z], axis=1) @ np.asarray(cam_R).T + np.asarray(cam_p)


def drop_depth_edges(depth: np.ndarray, jump: float = 0.01) -> np.ndarray:
    """The depth image with every pixel on the far side of a depth jump of more than ``jump``
    blanked (0): pixels more than ``jump`` behind the nearest of their 3x3 neighbours.

    Why: a real depth sensor's readings at an object's outline are unreliable: a pixel there
    reads one surface, the other, or a depth in between (a *flying pixel*, floating in the air
    behind the object). Those points stretch a cluster's footprint by centimetres and would
    fail the size match. All of them lie behind their nearer neighbour, so dropping the ring
    of pixels behind every jump (the "veil point" filter of laser and depth pipelines) removes
    them and keeps the objects' own outline (dropping both sides cut the rim of a bowl off its
    inside and split it in two clusters). Exact depth loses the same ring, which ICP does not
    need.
    """
    z = np.asarray(depth, dtype=float)
    valid = np.isfinite(z) & (z > 0)
    nearest = minimum_filter(np.where(valid, z, np.inf), size=3, mode="nearest")
    return np.where(valid & (z - nearest <= jump), z, 0.0)


def voxel_downsample(points: np.ndarray, voxel: float) -> np.ndarray:
    """Replace the points of each ``voxel``-sized cube by their mean.

    Why: a 640x480 camera puts ~1.7 mm between neighbouring points at a metre, far denser than a
    4 mm model grid needs; thinning to a few millimetres makes clustering and ICP several times
    faster, and averaging (rather than picking one point) keeps the surface where it was.
    """
    if len(points) == 0 or voxel <= 0:
        return np.asarray(points, dtype=float)
    keys = np.floor(points / voxel).astype(np.int64)
    keys -= keys.min(axis=0)
    dims = keys.max(axis=0) + 1
    flat = (keys[:, 0] * dims[1] + keys[:, 1]) * dims[2] + keys[:, 2]  # 1-D keys sort ~10x faster
    _, inverse, counts = np.unique(flat, return_inverse=True, return_counts=True)
    sums = np.column_stack(
        [np.bincount(inverse, weights=points[:, i], minlength=len(counts)) for i in range(3)]
    )
    return sums / counts[:, None]


# --------------------------------------------------------------------------------------------
# Table plane and segmentation
# --------------------------------------------------------------------------------------------


def fit_plane_ransac(
    points: np.ndarray,
    rng: np.random.Generator,
    threshold: float = 0.005,
    iters: int = 200,
    score_points: int = 4000,
) -> tuple[np.ndarray, float, np.ndarray]:
    """Fit the dominant plane ``normal . p + d = 0`` and return ``(normal, d, inlier_mask)``.

    All ``iters`` three-point hypotheses are scored at once on a random subset of
    ``score_points`` points (scoring each on the full 300,000-point cloud would cost ~100x more
    and pick the same plane), the winner's inliers over the whole cloud are refitted by least
    squares (SVD), and inliers are recomputed with the refined plane. The normal is oriented
    towards world +z, so that ``points @ normal + d`` is the height above the table.
    """
    points = np.asarray(points, dtype=float)
    if len(points) < 3:
        raise ValueError(f"need at least 3 points to fit a plane, got {len(points)}")
    scored = points[rng.choice(len(points), size=min(len(points), score_points), replace=False)]
    triples = points[rng.integers(0, len(points), size=(iters, 3))]
    normals = np.cross(triples[:, 1] - triples[:, 0], triples[:, 2] - triples[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    valid = lengths > 1e-12
    if not valid.any():
        raise ValueError("all plane hypotheses were degenerate (collinear points)")
    normals = normals[valid] / lengths[valid, None]
    offsets = -np.einsum("ij,ij->i", normals, triples[valid, 0])
    counts = (np.abs(scored @ normals.T + offsets) < threshold).sum(axis=0)
    best = int(np.argmax(counts))
    normal, d = normals[best], float(offsets[best])
    for _ in range(2):  # refit on inliers, then re-select inliers with the refined plane
        inliers = np.abs(points @ normal + d) < threshold
        centre = points[inliers].mean(axis=0)
        normal = np.linalg.svd(points[inliers] - centre, full_matrices=False)[2][-1]
        d = -float(normal @ centre)
    if normal[2] < 0:
        normal, d = -normal, -d
    return normal, d, np.abs(points @ normal + d) < threshold


def cluster_above_plane(
    points: np.ndarray,
    normal: np.ndarray,
    d: float,
    min_height: float = 0.005,
    radius: float = 0.01,
    min_points: int = 50,
    max_height: float = 0.5,
) -> list[np.ndarray]:
    """Split the points between ``min_height`` and ``max_height`` above the plane into clusters.

    Two points belong to the same cluster when a chain of points each within ``radius`` of the
    next joins them (Euclidean clustering: the connected components of the ``radius`` graph, built
    with a KD-tree). ``min_height`` leaves out the table itself (and its depth noise), so objects
    standing ``radius`` apart are not joined through the table; ``max_height`` leaves out robot
    links passing above. Clusters of fewer than ``min_points`` points are dropped as specks. The
    clusters come back largest first.
    """
    heights = np.asarray(points) @ normal + d
    above = np.asarray(points)[(heights > min_height) & (heights < max_height)]
    if len(above) == 0:
        return []
    pairs = cKDTree(above).query_pairs(radius, output_type="ndarray")
    graph = coo_matrix(
        (np.ones(len(pairs), dtype=bool), (pairs[:, 0], pairs[:, 1])),
        shape=(len(above), len(above)),
    )
    _, labels = connected_components(graph, directed=False)
    sizes = np.bincount(labels)
    order = [
        int(label) for label in np.argsort(-sizes, kind="stable") if sizes[label] >= min_points
    ]
    return [above[labels == label] for label in order]


# --------------------------------------------------------------------------------------------
# Object models
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)  # eq on arrays is ambiguous
class ObjectModel:
    """A known object: surface points in its body frame and its size.

    ``extent`` is the full size of the points' bounding box along the body's x, y and z (z being
    up when the object rests on the table). ``radially_symmetric`` says the object looks the same
    after any turn about its vertical axis (cups, bowls, cylinders), so it has no heading to
    estimate. Instances with equal ``extent`` and symmetry count as the same model (the size
    matcher cannot tell them apart), which is when roles are given by demonstration start poses.
    """

    name: str
    points: np.ndarray
    extent: np.ndarray
    radially_symmetric: bool

    @functools.cached_property
    def tree(self) -> cKDTree:
        """KD-tree over ``points``, built once and shared by every ICP run on this model."""
        return cKDTree(self.points)

    @functools.cached_property
    def footprint_centre(self) -> np.ndarray:
        """Centre (x, y) of the bounding box in the body frame: where the top view's centre is."""
        return (self.points[:, :2].min(axis=0) + self.points[:, :2].max(axis=0)) / 2

    @functools.cached_property
    def bottom(self) -> float:
        """Lowest body-frame z: the body origin stands ``-bottom`` above the surface it rests on."""
        return float(self.points[:, 2].min())

    @functools.cached_property
    def yaw_symmetry(self) -> int:
        """Order of the model's symmetry about the vertical axis through ``footprint_centre``.

        0 for radially symmetric models (no heading, as in ``geometry.object_frames``), else the
        largest of 4, 3, 2 under which the point set maps onto itself (a square box: 4, a
        rectangular one: 2), else 1. Found by turning the points and measuring how far they land
        from the originals, relative to the sampling spacing.
        """
        if self.radially_symmetric:
            return 0
        spacing = float(np.median(self.tree.query(self.points, k=2)[0][:, 1]))
        for order in (4, 3, 2):
            turned = _turn_about(self.points, self.footprint_centre, 2 * np.pi / order)
            if np.percentile(self.tree.query(turned)[0], 95) < 0.5 * spacing:
                return order
        return 1

    def symmetric_twin(self, k: int) -> Pose:
        """Body-frame transform taking the model onto itself by ``k`` steps of its symmetry."""
        order = self.yaw_symmetry
        if order <= 1:
            return Pose.identity()
        angle = 2 * np.pi * k / order
        c = np.array([*self.footprint_centre, 0.0])
        rotation = yaw_quat(angle)
        return Pose(c - Pose(np.zeros(3), rotation).transform_point(c), rotation)


def _turn_about(points: np.ndarray, centre_xy: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    xy = (points[:, :2] - centre_xy) @ np.array([[c, s], [-s, c]]) + centre_xy
    return np.column_stack([xy, points[:, 2]])


def same_shape(a: ObjectModel, b: ObjectModel, tolerance: float = 0.002) -> bool:
    """Whether two models are interchangeable for the size matcher (equal size and symmetry)."""
    return a.radially_symmetric == b.radially_symmetric and bool(
        np.allclose(a.extent, b.extent, atol=tolerance)
    )


def _is_axial(model: mujoco.MjModel, geom: int, axis_xy: np.ndarray) -> bool:
    """Whether a geom is round about the body's vertical line through ``axis_xy``."""
    kind = int(model.geom_type[geom])
    on_axis = bool(np.allclose(model.geom_pos[geom][:2], axis_xy, atol=1e-6))
    if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        return on_axis
    if kind in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
        z_axis = Pose(np.zeros(3), model.geom_quat[geom].copy()).rotation[:, 2]
        return on_axis and abs(z_axis[2]) > 1 - 1e-9
    return False


def model_from_geoms(
    model: mujoco.MjModel,
    body_name: str,
    spacing: float = 0.004,
    *,
    name: str | None = None,
    radially_symmetric: bool | None = None,
    groups: Sequence[int] = (0, 1, 2),
) -> ObjectModel:
    """Build an ``ObjectModel`` from the primitive geoms of ``body_name`` (in the body frame).

    Each geom's whole surface is sampled about every ``spacing`` metres (box faces on grids,
    cylinder sides on rings plus end discs, spheres on a Fibonacci lattice, capsules as a side and
    two half spheres). That includes faces a camera never sees (the bottom, faces buried inside
    another geom of the same body); they do no harm, because ``icp`` pairs every *scene* point
    with its nearest *model* point, so unseen model points simply go unpaired. Only geoms in
    ``groups`` are used: MuJoCo renders groups 0-2 by default, so collision geoms kept in group 3
    (the Menagerie convention) are invisible to the depth camera and must not shape the model.
    ``radially_symmetric`` is detected when not given: true when every geom is a sphere, or a
    vertical cylinder or capsule, on one common vertical axis. Meshes are not supported.
    """
    geoms = body_geoms(
        model,
        body_name,
        lambda g: int(model.geom_group[g]) in groups and model.geom_rgba[g][3] > 0,
        f"visible geoms in groups {tuple(groups)}",
    )
    # Samples on the edges too: the model's extent must be the object's, for size matching.
    clouds = [placed_geom_cloud(model, g, spacing, edges=True).points for g in geoms]
    points = np.concatenate(clouds)
    if radially_symmetric is None:
        axis_xy = model.geom_pos[geoms[0]][:2]
        radially_symmetric = all(_is_axial(model, g, axis_xy) for g in geoms)
    return ObjectModel(
        name=name if name is not None else body_name,
        points=points,
        extent=points.max(axis=0) - points.min(axis=0),
        radially_symmetric=bool(radially_symmetric),
    )


# --------------------------------------------------------------------------------------------
# Matching clusters to models
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ClusterShape:
    """What the size matcher sees of a cluster: its top-view rectangle and its height."""

    footprint: tuple[float, float]  # sides of the minimum-area rectangle, short then long (m)
    height: float  # highest point above the table (m)
    centre: tuple[float, float]  # rectangle centre, world x, y (m)
    angle: float  # direction of the rectangle's first side, world yaw (rad)


def cluster_shape(
    cluster: np.ndarray, plane: tuple[np.ndarray, float] | None = None
) -> ClusterShape:
    """Measure a cluster from above: minimum-area rectangle of its x, y and its height.

    The footprint is a rotated rectangle (OpenCV's rotating calipers), not an axis-aligned box,
    so a box's size does not depend on its yaw. From a camera above the table, an object's top
    outline bounds its points, so even a one-sided view gives the full footprint of boxes and
    cylinders. The height is measured from the ``plane`` when given; without it, from the
    cluster's lowest point, which sits ``min_height`` above the table and so reads that much short.
    """
    rect = cv2.minAreaRect(np.ascontiguousarray(cluster[:, :2], dtype=np.float32))
    (cx, cy), (w, h), angle = rect
    if plane is None:
        height = float(cluster[:, 2].max() - cluster[:, 2].min())
    else:
        normal, d = plane
        height = float((cluster @ normal + d).max())
    return ClusterShape((min(w, h), max(w, h)), height, (cx, cy), float(np.deg2rad(angle)))


def _size_cost(shape: ClusterShape, model: ObjectModel, abs_tol: float, rel_tol: float) -> float:
    """Sum of size differences in units of tolerance, or ``_INFEASIBLE`` if any is out of it."""
    expected = np.array([*np.sort(model.extent[:2]), model.extent[2]])
    measured = np.array([*shape.footprint, shape.height])
    scaled = np.abs(measured - expected) / np.maximum(abs_tol, rel_tol * expected)
    return float(scaled.sum()) if scaled.max() <= 1.0 else _INFEASIBLE


def match_clusters(
    clusters: Sequence[np.ndarray],
    models: Sequence[ObjectModel],
    *,
    plane: tuple[np.ndarray, float] | None = None,
    abs_tol: float = 0.01,
    rel_tol: float = 0.1,
) -> list[tuple[str, np.ndarray]]:
    """Pair clusters with models by size, each cluster and each model used at most once.

    Sizes compared: the two horizontal sides sorted (so yaw does not matter) and the height kept
    apart (objects stand upright, so a tall thin object never matches a long flat one of the
    same sorted extents). Each difference must be within ``max(abs_tol, rel_tol * size)``, else
    the pair is impossible; a cluster no model fits (a robot part, an unknown object, two objects
    touching) is left unmatched. Among possible pairs the assignment minimising the summed
    differences wins (Hungarian method). A model listed several times under different names (two
    identical cups) takes as many clusters; which instance gets which is arbitrary here and is
    settled by ``localize_objects`` from demonstration poses. Returns ``(model_name, cluster)``
    in the order of ``models``.
    """
    if not clusters or not models:
        return []
    shapes = [cluster_shape(c, plane) for c in clusters]
    cost = np.array([[_size_cost(s, m, abs_tol, rel_tol) for m in models] for s in shapes])
    rows, cols = linear_sum_assignment(cost)
    pairs = sorted(
        (int(j), int(i)) for i, j in zip(rows, cols, strict=True) if cost[i, j] < _INFEASIBLE
    )
    return [(models[j].name, clusters[i]) for j, i in pairs]


# --------------------------------------------------------------------------------------------
# ICP
# --------------------------------------------------------------------------------------------


def _kabsch(src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and translation minimising sum |R src + t - dst|^2 (with reflections excluded)."""
    src_c, dst_c = src.mean(axis=0), dst.mean(axis=0)
    u, _, vt = np.linalg.svd((src - src_c).T @ (dst - dst_c))
    flip = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    rotation = vt.T @ flip @ u.T
    return rotation, dst_c - rotation @ src_c


def planar_kabsch(src: np.ndarray, dst: np.ndarray, rotate: bool) -> tuple[float, np.ndarray]:
    """Yaw and x, y translation minimising the horizontal misfit (closed form of 2D Kabsch)."""
    src_c, dst_c = src[:, :2].mean(axis=0), dst[:, :2].mean(axis=0)
    s, t = src[:, :2] - src_c, dst[:, :2] - dst_c
    yaw = (
        float(np.arctan2(np.sum(s[:, 0] * t[:, 1] - s[:, 1] * t[:, 0]), np.sum(s * t)))
        if rotate
        else 0.0
    )
    c, sn = np.cos(yaw), np.sin(yaw)
    return yaw, dst_c - np.array([[c, -sn], [sn, c]]) @ src_c


def icp(
    model_points: np.ndarray,
    scene_points: np.ndarray,
    init: Pose,
    iters: int = 30,
    planar: bool = True,
    *,
    rotate: bool = True,
    max_distance: float = 0.03,
    tree: cKDTree | None = None,
    tol: float = 1e-6,
) -> tuple[Pose, float]:
    """Point-to-point ICP: the pose putting ``model_points`` (body frame) onto ``scene_points``.

    Each iteration pairs every scene point with its nearest model point (KD-tree over the model,
    built once; pass ``tree`` to share it) and solves the best rigid transform for the pairs in
    closed form (Kabsch/SVD). Pairing in this direction matters for a one-sided view: every
    scene point has a true partner on the full model, whereas most model points (back, bottom)
    have none in the scene. Pairs farther apart than ``max_distance`` are left out of the update.

    ``planar=True`` solves only x, y and yaw, keeping ``init``'s height and taking no roll or
    pitch (``init`` is read as upright, by its yaw). Why: objects rest upright on the table, so
    height, roll and pitch are already known from the table plane, and a camera above sees the
    top and one or two sides only, which constrain tilt and height poorly; a free 6-DoF fit
    trades a small tilt against a shift to fit depth noise on those few side points, and
    converges more slowly. ``rotate=False`` (planar only) also holds the yaw, leaving a
    translation: for radially symmetric objects, whose heading is unobservable and would only
    drift with noise.

    Returns the pose and the RMS distance of *all* scene points to their nearest model points,
    so poses that explain only part of the cluster are not flattered (used to rank yaw seeds).
    """
    model_points = np.asarray(model_points, dtype=float)
    scene = np.asarray(scene_points, dtype=float)
    tree = tree if tree is not None else cKDTree(model_points)
    pos = np.asarray(init.pos, dtype=float).copy()
    if planar:
        yaw = quat_yaw(init.quat)
        rotation = Pose(np.zeros(3), yaw_quat(yaw)).rotation
    else:
        rotation = init.rotation
    for _ in range(iters):
        distance, index = tree.query((scene - pos) @ rotation)
        keep = distance < max_distance
        if keep.sum() < 3:
            keep = np.ones(len(scene), dtype=bool)
        src, dst = model_points[index[keep]], scene[keep]
        if planar:
            # Solve the increment for the model already turned to the current yaw, so that
            # rotate=False keeps that yaw (not yaw 0): world = Rz(step) R src + (xy, z).
            step, xy = planar_kabsch(src @ rotation.T, dst, rotate)
            yaw += step
            new_rotation = Pose(np.zeros(3), yaw_quat(yaw)).rotation
            new_pos = np.array([xy[0], xy[1], pos[2]])
            moved = abs(step)
        else:
            new_rotation, new_pos = _kabsch(src, dst)
            moved = np.linalg.norm(new_rotation - rotation)
        moved += np.linalg.norm(new_pos - pos)
        rotation, pos = new_rotation, new_pos
        if moved < tol:
            break
    distance, _ = tree.query((scene - pos) @ rotation)
    rms = float(np.sqrt(np.mean(distance**2)))
    quat = yaw_quat(yaw) if planar else Pose.from_matrix(rotation, pos).quat
    return Pose(pos, quat), rms


# --------------------------------------------------------------------------------------------
# The pipeline
# --------------------------------------------------------------------------------------------


def _wrap(angle: float) -> float:
    return float((angle + np.pi) % (2 * np.pi) - np.pi)


def _canonical(pose: Pose, model: ObjectModel) -> Pose:
    """Of the poses a symmetric model cannot be told apart in, the one with yaw nearest 0.

    Why: a rectangular box fits equally well turned by half a turn, so which of the two ICP
    lands on is chance; picking by a fixed rule makes the estimate repeatable.
    """
    order = model.yaw_symmetry
    if order <= 1:
        return pose
    twins = [pose @ model.symmetric_twin(k) for k in range(order)]
    return min(twins, key=lambda twin: abs(_wrap(quat_yaw(twin.quat))))


def register(
    model: ObjectModel,
    cluster: np.ndarray,
    plane: tuple[np.ndarray, float],
    rng: np.random.Generator,
    *,
    yaw_seeds: int = 8,
    iters: int = 30,
    seed_iters: int = 10,
    max_points: int = 2000,
) -> tuple[Pose, float]:
    """Pose of ``model`` in ``cluster``: seeded planar ICP, best RMS wins. Returns (pose, rms).

    The start position puts the model's footprint centre on the centre of the cluster's top-view
    rectangle (the cluster's mean would be pulled towards the side facing the camera) and its
    bottom on the table plane. Yaw seeds are ``yaw_seeds`` turns evenly spread from the
    rectangle's direction, so four of them (with the default 8) are aligned with a box's sides;
    each runs ``seed_iters`` ICP iterations on at most ``max_points`` scene points, and the seed
    with the lowest RMS is refined for ``iters`` more. Radially symmetric models get one seed,
    yaw 0, and translation-only ICP: their heading is not observable.
    """
    normal, d = plane
    shape = cluster_shape(cluster, plane)
    cx, cy = shape.centre
    table_z = -(d + normal[0] * cx + normal[1] * cy) / normal[2]
    z = table_z - model.bottom
    if len(cluster) > max_points:
        cluster = cluster[rng.choice(len(cluster), size=max_points, replace=False)]
    symmetric = model.radially_symmetric
    seeds = (
        [0.0] if symmetric else [shape.angle + 2 * np.pi * k / yaw_seeds for k in range(yaw_seeds)]
    )
    best: tuple[Pose, float] | None = None
    for yaw in seeds:
        c, s = np.cos(yaw), np.sin(yaw)
        xy = np.array([cx, cy]) - np.array([[c, -s], [s, c]]) @ model.footprint_centre
        start = Pose(np.array([xy[0], xy[1], z]), yaw_quat(yaw))
        found = icp(model.points, cluster, start, seed_iters, rotate=not symmetric, tree=model.tree)
        if best is None or found[1] < best[1]:
            best = found
    assert best is not None
    pose, rms = icp(model.points, cluster, best[0], iters, rotate=not symmetric, tree=model.tree)
    return _canonical(pose, model), rms


def _shape_groups(models: Sequence[ObjectModel]) -> list[list[str]]:
    """Names of models grouped by ``same_shape`` (groups of one included)."""
    groups: list[list[ObjectModel]] = []
    for model in models:
        for group in groups:
            if same_shape(group[0], model):
                group.append(model)
                break
        else:
            groups.append([model])
    return [[m.name for m in group] for group in groups]


def assign_roles(
    estimates: dict[str, Pose], models: Sequence[ObjectModel], demo_poses: dict[str, Pose]
) -> dict[str, Pose]:
    """Give identical objects the roles of the demonstration objects they now stand nearest.

    The paper's rule for registration ("assign the objects' roles based on closeness to the
    initial object poses in the original demonstration"), for each group of same-shape models
    (``assign_group_roles``).
    """
    return assign_group_roles(estimates, _shape_groups(models), demo_poses)


def assign_group_roles(
    estimates: dict[str, Pose], groups: Sequence[Sequence[str]], demo_poses: dict[str, Pose]
) -> dict[str, Pose]:
    """Within each group of look-alike objects (names), hand the found poses to the roles.

    Within each group whose demonstration start poses are all known, the found poses are
    matched to the roles minimising the summed distances to the roles' demo start positions
    (Hungarian method, so two objects never take one role). Groups of one, and groups with a
    demo pose missing, keep the sensor's assignment. With fewer objects found than roles, the
    roles left without an object are dropped from the result. Shared by every localiser that
    cannot tell look-alikes apart (same size to a depth camera, same label to a colour one).
    """
    out = dict(estimates)
    for group in groups:
        if len(group) < 2 or any(name not in demo_poses for name in group):
            continue
        found = [name for name in group if name in estimates]
        if not found:
            continue
        poses = [estimates[name] for name in found]
        cost = np.array(
            [[np.linalg.norm(p.pos - demo_poses[role].pos) for role in group] for p in poses]
        )
        rows, cols = linear_sum_assignment(cost)
        for name in group:
            out.pop(name, None)
        for i, j in zip(rows, cols, strict=True):
            out[group[j]] = poses[i]
    return out


def localize_objects(
    points: np.ndarray,
    models: Sequence[ObjectModel],
    rng: np.random.Generator,
    demo_poses: dict[str, Pose] | None = None,
    *,
    voxel: float = 0.003,
    plane_threshold: float = 0.005,
    min_height: float = 0.005,
    cluster_radius: float = 0.01,
    min_points: int = 50,
    size_tolerance: float = 0.01,
) -> dict[str, Pose]:
    """Find the ``models`` in a world-frame point cloud of a tabletop scene; name -> body pose.

    The OIP paper's pipeline: fit the table plane (RANSAC), cluster what stands above it, match
    clusters to models by size, register each match by seeded planar ICP (``register``), and
    when a model occurs several times settle the instances' roles by their demonstration start
    poses (``assign_roles``; without ``demo_poses`` the size matcher's arbitrary choice stays).
    The cloud is first thinned to ``voxel`` (see ``voxel_downsample``); ``min_points`` counts
    thinned points; ``size_tolerance`` is the size matcher's ``abs_tol``. Models not found
    (hidden, touching another object, unmatched) are absent from the result, as losing an
    object is an outcome for the caller to handle, not an error.
    Poses are upright (yaw only) and, for models with discrete yaw symmetry, the equivalent yaw
    nearest 0; radially symmetric models come back with yaw 0.

    Measured on the scene of ``tests/test_depth.py`` (640x480 camera ~1 m away, 40 random
    placements of a box, cup, bowl and two identical blocks): x, y error 0.1-0.4 mm mean, 0.9 mm
    worst; yaw 0.1-0.25 degrees mean, 1 degree worst; ~0.3 s a scene, with exact depth. With a
    real sensor's noise (``lfd_bench.sim.depth_noise``) raise ``min_height`` to ~5 sigma (0.01:
    noisy table points above 5 mm otherwise bridge objects into clusters no model fits), drop
    the pixels behind depth edges first (``drop_depth_edges``) and allow ~1.5 cm of size
    mismatch (``DepthPerception`` does all three; its errors are in ``tests/test_depth.py``).
    """
    points = voxel_downsample(np.asarray(points, dtype=float), voxel)
    normal, d, on_table = fit_plane_ransac(points, rng, threshold=plane_threshold)
    clusters = cluster_above_plane(
        points[~on_table],
        normal,
        d,
        min_height=min_height,
        radius=cluster_radius,
        min_points=min_points,
    )
    plane = (normal, d)
    by_name = {model.name: model for model in models}
    estimates = {
        name: register(by_name[name], cluster, plane, rng)[0]
        for name, cluster in match_clusters(clusters, models, plane=plane, abs_tol=size_tolerance)
    }
    return assign_roles(estimates, models, demo_poses) if demo_poses else estimates


def register_nested(
    points: np.ndarray,
    inner: ObjectModel,
    container: ObjectModel,
    container_pose: Pose,
    *,
    voxel: float = 0.003,
    margin: float = 0.008,
    search: float = 0.015,
    step: float = 0.001,
    min_points: int = 15,
) -> Pose | None:
    """Pose of an object nested in ``container`` (a cup in a cup), from the points above its rim.

    To a depth camera the stack is one shape: ``localize_objects`` finds the container by
    matching the whole stack. What sticks out above the container's rim (by more than
    ``margin``, which keeps the rim's own depth noise out) can only be the nested object, so
    its pose is fitted to those points alone: the height by a search over ``search`` either
    side of the height that puts the inner model's top on the highest points (in ``step``
    steps; the score is the mean distance of the points to the model, capped at 1 cm so that
    a stray point does not dominate; the rim's points fix the height, the walls' do not care),
    then x, y by translation-only planar ICP at that height. The inner object is taken as
    upright and round or heading-free (as nested cups and bowls are); its yaw is the
    container's. Returns ``None`` when fewer than ``min_points`` thinned points stand above the
    rim (the nested object is not there, or hidden): not found, for the caller to handle.
    """
    pts = voxel_downsample(np.asarray(points, dtype=float), voxel)
    rotation = Pose(np.zeros(3), container_pose.quat).rotation
    local = (pts - container_pose.pos) @ rotation
    rim = float(container.points[:, 2].max())
    reach = float(np.linalg.norm(container.points[:, :2], axis=1).max()) + 0.02
    above = local[(local[:, 2] > rim + margin) & (np.linalg.norm(local[:, :2], axis=1) < reach)]
    if len(above) < min_points:
        return None
    top = float(inner.points[:, 2].max())
    z0 = float(np.percentile(above[:, 2], 98)) - top
    xy = np.zeros(2)

    def misfit(z: float) -> float:
        distance, _ = inner.tree.query(above - np.array([xy[0], xy[1], z]))
        return float(np.mean(np.minimum(distance, 0.01)))

    heights = z0 + np.arange(-search, search + step / 2, step)
    z = float(min(heights, key=misfit))
    start = Pose(np.array([0.0, 0.0, z]), yaw_quat(0.0))
    local_pose, _ = icp(inner.points, above, start, rotate=False, tree=inner.tree)
    xy = local_pose.pos[:2]
    z = float(min(z + np.arange(-3 * step, 3.5 * step, step), key=misfit))
    return container_pose @ Pose(np.array([xy[0], xy[1], z]), yaw_quat(0.0))
