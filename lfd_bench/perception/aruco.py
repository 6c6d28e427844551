"""ArUco markers: put them on MJCF bodies, render a camera, and estimate marker poses from images.

The marker modality of the benchmark observes objects the way a real lab does: a printed 4x4 ArUco
marker on each object, a calibrated camera, and OpenCV's detector and PnP solver. Everything here
exists so that the simulated measurement is *physically faithful*:

* the printed label and its exact size come from :mod:`lfd_bench.sim.markers`;
* the camera model (intrinsics from the MJCF camera, OpenCV extrinsics) from
  :mod:`lfd_bench.sim.camera`;
* detection refines OpenCV's corners on the edge profiles, since depth scales with a marker's
  apparent size.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import cv2
import numpy as np

from lfd_bench.sim.markers import (
    BLACK_CELLS,
    _dictionary,
)

_PROFILE_STEP_PX = 0.1
"""Sample spacing of the intensity profiles taken across marker edges (px)."""

_MIN_EDGE_CONTRAST = 30.0
"""Grey levels between black border and quiet zone for a side to count as an edge (rendered
markers under the benchmark's lighting span ~200)."""

_LEVEL_WINDOW = (0.45, 0.75)
"""Where (in cells either side of an edge) the black and white levels are read."""

_AREA_HALF_WINDOW = 0.6
"""Half-width (cells) of the window an edge's area is integrated over: wide enough to hold a
blurred step at ~3 px per cell, narrow enough to stay inside the border and the quiet zone."""

_MIN_CELL_PX = 1.3
"""Cells narrower than this (px) leave no edge profile to fit."""

_MAX_REFINE_SHIFT_PX = 2.0
"""Edge refinement moving a corner further than this has locked onto something else."""

@dataclass(frozen=True, eq=False)  # eq on arrays is ambiguous; compare fields explicitly
class MarkerPose:
    """A detected marker's pose in the world frame.

    ``position`` is the centre of the printed black square, ``rotation`` the marker frame's axes as
    columns (x: towards the marker image's right, y: towards its top, z: out of the face), and
    ``reprojection_error_px`` the RMS distance between the detected and reprojected corners, a
    cheap quality figure for callers that want to drop doubtful detections. ``corners_px`` are
    the image corners the pose was solved from (ArUco order), so a caller can gate on apparent
    size, and ``edge_refined`` says whether ``refine_corners`` succeeded; when it did not (cells
    under ~1.3 px, or a failed fit), the pose rests on OpenCV's corners, whose inward bias puts
    small markers centimetres too far away.
    """

    position: np.ndarray
    rotation: np.ndarray
    reprojection_error_px: float
    corners_px: np.ndarray | None = None
    edge_refined: bool = True


# --------------------------------------------------------------------------------------------
# Detection and pose
# --------------------------------------------------------------------------------------------


@functools.cache
def _detector() -> cv2.aruco.ArucoDetector:
    """The detector, with OpenCV's sub-pixel corner refinement.

    Its corners are only the starting point for ``refine_corners``: depth scales with the
    marker's apparent size, so a tenth of a pixel on a 20-pixel marker is ~5 mm at a metre. The
    window is kept small so that it does not reach across a cell of a small marker.
    """
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    params.cornerRefinementWinSize = 3
    params.cornerRefinementMaxIterations = 100
    params.cornerRefinementMinAccuracy = 0.001
    return cv2.aruco.ArucoDetector(_dictionary(), params)


def _marker_object_points(size: float) -> np.ndarray:
    """Corners of the black square in the marker frame, in the order SOLVEPNP_IPPE_SQUARE wants
    (and ArUco reports): top-left, top-right, bottom-right, bottom-left."""
    h = size / 2
    return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])


def _sample_bilinear(grey: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Sample ``grey`` (float32) at sub-pixel ``points`` (..., 2) by bilinear interpolation."""
    flat = points.reshape(-1, points.shape[-2], 2).astype(np.float32)
    values = cv2.remap(
        grey, flat[..., 0], flat[..., 1], cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE
    )
    return values.reshape(points.shape[:-1])


def _edge_offsets(profiles: np.ndarray, offsets: np.ndarray, cell: float) -> np.ndarray:
    """Locate a dark-to-bright step in each profile (rows; ``offsets`` in px, 0 = current edge).

    The black and white levels are the medians, over all profiles of the side, of the samples
    0.45-0.75 cell inside (black border) and outside (quiet zone). The step then lies where the
    area under the normalised profile says: for a step at ``e``, the integral of the normalised
    intensity over ``[-w, w]`` is ``w - e``. Unlike a mid-level crossing this area is
    conserved by pixel integration and by any symmetric blur, so it does not depend on where the
    edge falls within a pixel (that phase error is what remains for edges aligned with the pixel
    grid). Rows whose step lands outside the window are NaN.
    """
    in_cells = offsets / cell
    inner = (in_cells >= -_LEVEL_WINDOW[1]) & (in_cells <= -_LEVEL_WINDOW[0])
    outer = (in_cells >= _LEVEL_WINDOW[0]) & (in_cells <= _LEVEL_WINDOW[1])
    black = float(np.median(profiles[:, inner]))
    white = float(np.median(profiles[:, outer]))
    if white - black < _MIN_EDGE_CONTRAST:
        return np.full(len(profiles), np.nan)
    window = np.abs(in_cells) <= _AREA_HALF_WINDOW
    normalised = (profiles[:, window] - black) / (white - black)
    step = offsets[1] - offsets[0]
    area = step * (normalised.sum(axis=1) - 0.5 * (normalised[:, 0] + normalised[:, -1]))
    edge = offsets[window][-1] - area
    half = _AREA_HALF_WINDOW * cell
    return np.where(np.abs(edge) < half, edge, np.nan)


def _fit_edge_line(
    grey: np.ndarray, start: np.ndarray, end: np.ndarray, opposite: np.ndarray
) -> np.ndarray | None:
    """Fit the outer edge of the black square between two corner estimates.

    Returns the line as homogeneous ``(a, b, c)`` with ``a*u + b*v + c = 0``, or None. Profiles
    are taken across the edge within 0.75 cell of it: inside lies the 1-cell black border,
    outside the 1-cell quiet zone, so each profile holds one clean step whatever the data bits
    and whatever surrounds the label (the quiet zone may end at the object's edge).
    """
    side = end - start
    length = float(np.linalg.norm(side))
    if length < BLACK_CELLS * _MIN_CELL_PX:
        return None
    along = side / length
    normal = np.array([-along[1], along[0]])
    # Distance of the opposite side's corners across this edge: its sixth is the cell size
    # *across* the edge, which foreshortening can make much smaller than length / 6.
    across = float(np.mean((start - opposite) @ normal))
    if across < 0:
        normal, across = -normal, -across  # point outwards, from black border to quiet zone
    cell = across / BLACK_CELLS
    if cell < _MIN_CELL_PX:
        return None
    fractions = np.linspace(0.15, 0.85, max(8, int(length * 0.7)))  # keep clear of the corners
    reach = _LEVEL_WINDOW[1] * cell
    offsets = np.arange(-reach, reach + 1e-9, _PROFILE_STEP_PX)
    bases = start + np.outer(fractions, side)
    samples = bases[:, None, :] + offsets[None, :, None] * normal
    edge = _edge_offsets(_sample_bilinear(grey, samples), offsets, cell)
    keep = np.isfinite(edge)
    if keep.sum() < 4:
        return None
    edge_points = bases[keep] + edge[keep, None] * normal
    mean = edge_points.mean(axis=0)
    direction = np.linalg.svd(edge_points - mean)[2][0]
    line_normal = np.array([-direction[1], direction[0]])
    return np.array([line_normal[0], line_normal[1], -line_normal @ mean])


def refine_corners(grey: np.ndarray, corners: np.ndarray, iterations: int = 2) -> np.ndarray:
    """Move the four corners (4 x 2, ArUco order) to the intersections of fitted edge lines.

    Why: OpenCV's sub-pixel refinement is meant for chessboard saddles; on the L-shaped outer
    corner of a marker it settles 0.1-0.2 px inside the square, which shrinks the marker, and
    depth being focal length x size / apparent size, puts a 50-pixel marker 4-6 mm and a 20-pixel
    one up to ~30 mm too far away. Straight edges located by their area (``_edge_offsets``)
    meet at nearly unbiased corners: measured on 640x480 renders at ~0.9 m, 0.4 mm mean error
    for a 20-pixel marker and 0.2 mm for a 50-pixel one. If a fit fails, or moves a corner by
    more than 2 px, the input corners are returned unchanged.
    """
    return _refine_corners(grey, corners, iterations)[0]


def _refine_corners(
    grey: np.ndarray, corners: np.ndarray, iterations: int
) -> tuple[np.ndarray, bool]:
    """``refine_corners``, also saying whether the refinement succeeded."""
    grey = np.asarray(grey, dtype=np.float32)
    start = np.asarray(corners, dtype=np.float64)
    current = start
    for _ in range(iterations):
        lines = [
            _fit_edge_line(grey, current[i], current[(i + 1) % 4], current[[(i + 2) % 4, i - 1]])
            for i in range(4)
        ]
        if any(line is None for line in lines):
            return start, False
        meets = [np.cross(lines[i - 1], lines[i]) for i in range(4)]
        if any(abs(meet[2]) < 1e-12 for meet in meets):
            return start, False
        current = np.array([meet[:2] / meet[2] for meet in meets])
    if np.abs(current - start).max() > _MAX_REFINE_SHIFT_PX:
        return start, False
    return current, True


def _solve_marker(
    corners_px: np.ndarray, size: float, K: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float] | None:
    """Return (R_cam_marker, t_cam_marker, rms_px) for one marker, or None if PnP fails."""
    obj = _marker_object_points(size)
    ok, rvec, tvec = cv2.solvePnP(obj, corners_px, K, None, flags=cv2.SOLVEPNP_IPPE_SQUARE)
    if not ok:
        return None
    rvec, tvec = cv2.solvePnPRefineLM(obj, corners_px, K, None, rvec, tvec)
    projected, _ = cv2.projectPoints(obj, rvec, tvec, K, None)
    rms = float(np.sqrt(np.mean(np.sum((projected.reshape(4, 2) - corners_px) ** 2, axis=1))))
    rotation, _ = cv2.Rodrigues(rvec)
    return rotation, tvec.reshape(3), rms


def _to_grey(image: np.ndarray) -> np.ndarray:
    if image.ndim == 2:
        return image
    return cv2.cvtColor(np.ascontiguousarray(image[..., :3]), cv2.COLOR_RGB2GRAY)


def detect_markers(
    rgb: np.ndarray,
    K: np.ndarray,
    marker_sizes: dict[int, float],
    cam_R: np.ndarray,
    cam_p: np.ndarray,
) -> dict[int, MarkerPose]:
    """Detect the markers of ``marker_sizes`` (id -> black-square edge, m) in an RGB image.

    Returns world-frame poses for the ids that were found; ids not seen (or seen but with a failed
    PnP solve) are simply absent, because losing sight of a marker is a normal event for a
    tracker, not an error. ``cam_R``/``cam_p`` are OpenCV-style extrinsics (``camera_extrinsics``).
    If an id appears more than once, the largest appearance (the most precise) wins. The image is
    assumed undistorted, which rendered images are.

    Accuracy (640x480, fovy 45, measured over 30 random placements each): a 3 cm marker at
    0.92 m (~20 px wide) 0.4 mm mean / 1.6 mm worst, a 7.5 cm one 0.2 / 0.4 mm, yaw within
    0.2 degrees. At 1.1 m the 3 cm marker's worst case grows to ~5.5 mm, and at 1.4 m (~12 px)
    it is missed or off by centimetres, with IPPE's mirror solution now and then chosen: keep
    markers at least ~20 px wide, or gate on ``corners_px``/``edge_refined``.
    """
    grey = _to_grey(rgb)
    corners_list, ids, _rejected = _detector().detectMarkers(grey)
    if ids is None:
        return {}
    best: dict[int, tuple[float, MarkerPose]] = {}
    for corners, marker_id in zip(corners_list, ids.ravel().tolist(), strict=True):
        if marker_id not in marker_sizes:
            continue
        corners_px, refined = _refine_corners(grey, corners.reshape(4, 2), iterations=2)
        solved = _solve_marker(corners_px, marker_sizes[marker_id], K)
        if solved is None:
            continue
        area = float(cv2.contourArea(corners_px.astype(np.float32)))
        if marker_id in best and best[marker_id][0] >= area:
            continue
        rotation_cm, t_cm, rms = solved
        pose = MarkerPose(
            position=cam_R @ t_cm + cam_p,
            rotation=cam_R @ rotation_cm,
            reprojection_error_px=rms,
            corners_px=corners_px,
            edge_refined=refined,
        )
        best[marker_id] = (area, pose)
    return {marker_id: pose for marker_id, (_, pose) in best.items()}
