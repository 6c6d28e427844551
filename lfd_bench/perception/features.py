"""Textured-object localisation by local image features (the ``find_object_2d`` analogue).

Cui et al. (2024), §3 and §5.2, find their blocks with a Kinect2 and the ROS package
``find_object_2d``: each object is learnt from a picture, found in the colour image by matching
local features (SIFT-like keypoints and descriptors, then a RANSAC homography), and its 3D
position is read from the registered depth image at the object's pixel. This module is that
pipeline, one small function per step:

``label_templates`` (the pictures, read from the compiled model's textures) ->
``match_labels`` (SIFT, ratio test, RANSAC fits of the picture's image, affine where
find_object_2d fits a homography, several instances of one picture) ->
``place_label`` (depth on the label, the centre's ray onto the label's plane, heading from the
label's outline, the label's offset to the body's origin) -> :class:`FeaturePerception`.

Conventions and assumptions, fixed here once:

* An object's template is the 2D texture on the +z face of a box or cylinder geom of its body
  (a printed label, :mod:`lfd_bench.perception.textures`). MuJoCo stretches such a texture
  once over the face (``_label_picture`` says how), so a template pixel has a known place on
  the object.
* Objects stand upright on a horizontal table (world z up), as every localiser here assumes: the
  label's plane is horizontal, its height is what the depth image says, and the estimate is a
  position and a heading.
* Colour and depth come from one MJCF camera rendered at two sizes (the colour image at the
  Kinect v2's 1920 x 1080, depth at the camera's own ``resolution``), the registered RGB-D pair
  ``kinect2_bridge`` publishes: a pixel maps between them through the two intrinsics alone.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import cv2
import mujoco
import numpy as np

from lfd_bench.geometry import Pose, yaw_quat
from lfd_bench.perception.depth import assign_group_roles, planar_kabsch, render_depth
from lfd_bench.sim.camera import camera_extrinsics, camera_intrinsics, render_rgb
from lfd_bench.sim.camera_noise import (
    CALIBRATION,
    IMAGE_NOISE,
    CalibrationError,
    ImageNoise,
    run_calibration_offset,
)
from lfd_bench.sim.depth_noise import KINECT_V1, DepthNoise
from lfd_bench.sim.placement import demo_placement
from lfd_bench.sim.scene import Scene

TEXTURE_ROLE_RGB = int(mujoco.mjtTextureRole.mjTEXROLE_RGB)


# --------------------------------------------------------------------------------------------
# Templates
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)  # eq on arrays is ambiguous
class LabelTemplate:
    """A printed label: its picture, where it is on its object, and its features.

    ``key`` is the same for labels with the same picture and size (two cubes of one asset): the
    matcher finds the instances of a key together, and which object is which is for the caller
    to settle. ``face`` is the label's face centre in the object's body frame, its x axis the
    picture's right and its y axis the picture's up; ``half_size`` its half extents (m).
    """

    key: str
    image: np.ndarray
    """Grey picture (uint8), row 0 at the label's +y edge, as a camera above sees it."""
    face: Pose
    half_size: tuple[float, float]
    keypoints: np.ndarray
    """(N, 2) keypoint pixels of ``image``."""
    descriptors: np.ndarray
    """(N, D) float32 descriptors of ``keypoints``."""

    def to_face(self, pixels: np.ndarray) -> np.ndarray:
        """Template pixels (N, 2) -> (N, 2) label-face coordinates (m): x right, y up."""
        h, w = self.image.shape
        hx, hy = self.half_size
        px = np.atleast_2d(np.asarray(pixels, dtype=float))
        return np.column_stack(
            [(px[:, 0] + 0.5) / w * 2 * hx - hx, hy - (px[:, 1] + 0.5) / h * 2 * hy]
        )

    def from_face(self, xy: np.ndarray) -> np.ndarray:
        """Label-face coordinates (N, 2, m) -> template pixels (N, 2); inverse of ``to_face``."""
        h, w = self.image.shape
        hx, hy = self.half_size
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        return np.column_stack(
            [(xy[:, 0] + hx) / (2 * hx) * w - 0.5, (hy - xy[:, 1]) / (2 * hy) * h - 0.5]
        )


def make_detector() -> cv2.Feature2D:
    """The feature detector and descriptor: SIFT.

    Why SIFT rather than ORB (``find_object_2d`` offers both): a 4 cm label spans ~50 px of the
    head camera's image, and ORB's 31 px patches and FAST corners leave a handful of keypoints
    on it; SIFT's difference-of-Gaussian blobs give a few dozen, with descriptors that survive
    the ~25 degree foreshortening of the top face. ``contrastThreshold`` is lowered from 0.04 so
    that the blurred, small label keeps its weaker blobs.
    """
    return cv2.SIFT_create(contrastThreshold=0.02)


def _texture_image(model: mujoco.MjModel, tex: int) -> np.ndarray:
    """A 2D texture's pixels as grey uint8, row 0 the picture's top (as the PNG was)."""
    w, h, c = (
        int(v) for v in (model.tex_width[tex], model.tex_height[tex], model.tex_nchannel[tex])
    )
    adr = int(model.tex_adr[tex])
    pixels = np.asarray(model.tex_data[adr : adr + w * h * c], dtype=np.uint8).reshape(h, w, c)
    if c == 1:
        return pixels[:, :, 0].copy()
    return cv2.cvtColor(np.ascontiguousarray(pixels[:, :, :3]), cv2.COLOR_RGB2GRAY)


_LABEL_GEOMS = (int(mujoco.mjtGeom.mjGEOM_BOX), int(mujoco.mjtGeom.mjGEOM_CYLINDER))


def _label_picture(model: mujoco.MjModel, geom: int) -> tuple[np.ndarray, np.ndarray] | None:
    """What a geom's +z face shows, as a camera above sees it (row 0 at the face's +y), and the
    mask of the printed part; ``None`` for a geom with no 2D texture or of another type.

    MuJoCo stretches a 2D texture once over a box's face with the picture's top at +y, and over
    a cylinder's cap (its bounding square) with the picture's top at -y, mirrored as seen from
    above (both measured, and pinned by ``tests/test_features.py``: a mirrored template would
    match nothing, SIFT descriptors are not mirror-invariant). Only a cap's inscribed disc is
    printed.
    """
    kind, mat = int(model.geom_type[geom]), int(model.geom_matid[geom])
    if mat < 0 or kind not in _LABEL_GEOMS:
        return None
    tex = int(model.mat_texid[mat, TEXTURE_ROLE_RGB])
    if tex < 0 or int(model.tex_type[tex]) != int(mujoco.mjtTexture.mjTEXTURE_2D):
        return None
    image = _texture_image(model, tex)
    printed = np.full(image.shape, 255, dtype=np.uint8)
    if kind == int(mujoco.mjtGeom.mjGEOM_CYLINDER):
        image = np.ascontiguousarray(image[::-1])
        h, w = image.shape
        printed[:] = 0
        cv2.ellipse(printed, (((w - 1) / 2, (h - 1) / 2), (w, h), 0.0), 255, -1)
    return image, printed


def _face_half_size(model: mujoco.MjModel, geom: int) -> tuple[tuple[float, float], float]:
    """Half extents (x, y) of a box's or cylinder's +z face, and its height above the centre."""
    size = model.geom_size[geom]
    if int(model.geom_type[geom]) == int(mujoco.mjtGeom.mjGEOM_CYLINDER):
        return (float(size[0]), float(size[0])), float(size[1])
    return (float(size[0]), float(size[1])), float(size[2])


def label_templates(
    model: mujoco.MjModel, body: str, detector: cv2.Feature2D, template_px: int = 128
) -> list[LabelTemplate]:
    """The labels on ``body``: every box or cylinder geom of it with a 2D texture gives one,
    the picture on its +z face (``_label_picture``).

    The picture is taken from the compiled model, so the localiser knows an object by what is
    printed on it, not by its name or asset file. It is resized to ``template_px`` on its
    longer side (about 2.5 texels per camera pixel of a 4 cm label: SIFT's scale space covers
    the rest) before its features are computed, on the printed part only.
    """
    body_id = model.body(body).id
    out = []
    for geom in range(model.ngeom):
        picture = _label_picture(model, geom) if int(model.geom_bodyid[geom]) == body_id else None
        if picture is None:
            continue
        image, printed = picture
        scale = template_px / max(image.shape)
        image = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
        printed = cv2.resize(printed, image.shape[::-1], interpolation=cv2.INTER_NEAREST)
        keypoints, descriptors = detector.detectAndCompute(image, printed)
        half, height = _face_half_size(model, geom)
        geom_pose = Pose(model.geom_pos[geom].copy(), model.geom_quat[geom].copy())
        face = geom_pose @ Pose(np.array([0.0, 0.0, height]), np.array([1.0, 0, 0, 0]))
        digest = hashlib.sha1(image.tobytes() + np.round(half, 6).tobytes()).hexdigest()[:12]
        out.append(
            LabelTemplate(
                key=digest,
                image=image,
                face=face,
                half_size=half,
                keypoints=np.array([k.pt for k in keypoints], dtype=float).reshape(-1, 2),
                descriptors=(
                    descriptors
                    if descriptors is not None
                    else np.zeros((0, detector.descriptorSize()), np.float32)
                ),
            )
        )
    return out


# --------------------------------------------------------------------------------------------
# Matching
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class LabelMatch:
    """One instance of a label in the image: the 3x3 map template pixel -> image pixel (an
    affine fit, kept as a homography matrix so a full one could take its place)."""

    key: str
    homography: np.ndarray
    inliers: int

    def project(self, pixels: np.ndarray) -> np.ndarray:
        """Template pixels (N, 2) -> image pixels (N, 2)."""
        pts = np.asarray(pixels, dtype=np.float64).reshape(-1, 1, 2)
        return cv2.perspectiveTransform(pts, self.homography).reshape(-1, 2)


def _plausible_quad(corners: np.ndarray, min_area_px: float) -> bool:
    """Whether a label's projected outline can be a label seen from the front: convex, not
    mirrored (a camera above sees the printed side, so corners keep their turning sense) and
    at least ``min_area_px`` large. RANSAC on a few wrong matches returns twisted or
    collapsed quadrilaterals; this drops them before any depth is read."""
    quad = corners.astype(np.float32).reshape(-1, 1, 2)
    if not cv2.isContourConvex(quad):
        return False
    # Template corners go TL, TR, BR, BL: OpenCV's oriented area of that order is positive
    # (measured); a mirrored outline's is negative.
    return cv2.contourArea(quad, oriented=True) > 0 and abs(cv2.contourArea(quad)) >= min_area_px


def _inside(corners: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Which ``points`` (N, 2) lie inside the polygon ``corners``."""
    poly = corners.astype(np.float32).reshape(-1, 1, 2)
    return np.array(
        [cv2.pointPolygonTest(poly, (float(x), float(y)), False) >= 0 for x, y in points],
        dtype=bool,
    )


def match_labels(
    grey: np.ndarray,
    templates: Sequence[LabelTemplate],
    detector: cv2.Feature2D,
    instances: dict[str, int],
    *,
    accept: Callable[[LabelMatch], bool] | None = None,
    ratio: float = 0.8,
    min_inliers: int = 5,
    reprojection_px: float = 2.0,
    min_area_px: float = 100.0,
    max_tries: int = 6,
) -> list[LabelMatch]:
    """The labels of ``templates`` found in the grey image, at most ``instances[key]`` each.

    Every image keypoint is matched to its nearest descriptor among *all* templates, and kept
    when that is nearer than ``ratio`` times the second nearest (Lowe's ratio test). Matching
    from the image to the templates, not the other way, matters twice: a keypoint votes for one
    label only, so the cube's label and the cylinder's never share a match; and two copies of
    one label do not spoil each other's ratio test (each image keypoint has one best template
    keypoint, however many copies are in view).

    Per key, label instances are then fitted one at a time by RANSAC (``reprojection_px``) to
    the matches left. The model is affine, not a full homography: a 4 cm label ~0.85 m away is
    seen in weak perspective (its scale changes by ~2 % across it, under a pixel), and the
    3-point affine samples find the ~10 true matches among the false ones far more reliably
    than 4-point homographies, which on so few inliers fit wild outlines (measured on the paper
    split, one frame each: homographies kept 23 of 40 blocks, affine fits with the retries
    below 38 of 40). An instance with ``min_inliers`` or more whose outline is plausible
    (``_plausible_quad``) and that ``accept`` takes (the caller's check, e.g. against depth) is
    kept, and its inliers and every match inside its outline leave the pool; a rejected fit
    gives up only its inliers. At most ``max_tries`` fits per key.
    """
    keypoints, descriptors = detector.detectAndCompute(grey, None)
    if descriptors is None or not templates:
        return []
    points = np.array([k.pt for k in keypoints], dtype=float)
    bank = np.vstack([t.descriptors for t in templates]).astype(np.float32)
    owner = np.concatenate([np.full(len(t.keypoints), i) for i, t in enumerate(templates)])
    start = np.concatenate([[0], np.cumsum([len(t.keypoints) for t in templates])])
    if len(bank) < 2:
        return []
    pairs = cv2.BFMatcher(cv2.NORM_L2).knnMatch(descriptors.astype(np.float32), bank, k=2)
    good = [p[0] for p in pairs if len(p) == 2 and p[0].distance < ratio * p[1].distance]
    found: list[LabelMatch] = []
    for key in dict.fromkeys(t.key for t in templates):
        chosen = [m for m in good if templates[owner[m.trainIdx]].key == key]
        src = np.array(
            [
                templates[owner[m.trainIdx]].keypoints[m.trainIdx - start[owner[m.trainIdx]]]
                for m in chosen
            ]
        ).reshape(-1, 2)
        dst = points[[m.queryIdx for m in chosen]].reshape(-1, 2)
        h, w = next(t for t in templates if t.key == key).image.shape
        outline = np.array([[0, 0], [w - 1, 0], [w - 1, h - 1], [0, h - 1]], dtype=float)
        kept = 0
        for _ in range(max_tries):
            if kept == instances.get(key, 1) or len(src) < max(min_inliers, 3):
                break
            affine, inlier = cv2.estimateAffine2D(
                src, dst, method=cv2.RANSAC, ransacReprojThreshold=reprojection_px,
                maxIters=4000, confidence=0.999,
            )  # fmt: skip
            if affine is None or int(inlier.sum()) < min_inliers:
                break
            inlier = inlier.ravel().astype(bool)
            match = LabelMatch(key, np.vstack([affine, [0.0, 0.0, 1.0]]), int(inlier.sum()))
            corners = match.project(outline)
            if _plausible_quad(corners, min_area_px) and (accept is None or accept(match)):
                found.append(match)
                kept += 1
                inlier |= _inside(corners, dst)
            src, dst = src[~inlier], dst[~inlier]
    return found


# --------------------------------------------------------------------------------------------
# From a match to a pose
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RgbdView:
    """A registered colour/depth pair of one camera: intrinsics of each image, the camera's pose
    (OpenCV convention, ``camera_extrinsics``) and the metric depth image (0: no reading)."""

    K_colour: np.ndarray
    K_depth: np.ndarray
    cam_R: np.ndarray
    cam_p: np.ndarray
    depth: np.ndarray

    def rays(self, colour_px: np.ndarray) -> np.ndarray:
        """World directions (N, 3) of the colour image's pixels (N, 2)."""
        px = np.atleast_2d(np.asarray(colour_px, dtype=float))
        homog = np.column_stack([px, np.ones(len(px))])
        return (np.linalg.solve(self.K_colour, homog.T)).T @ self.cam_R.T

    def to_depth_px(self, colour_px: np.ndarray) -> np.ndarray:
        """Colour pixels (N, 2) -> the depth image's pixels that see the same ray."""
        px = np.atleast_2d(np.asarray(colour_px, dtype=float))
        homog = np.column_stack([px, np.ones(len(px))])
        mapped = (self.K_depth @ np.linalg.solve(self.K_colour, homog.T)).T
        return mapped[:, :2] / mapped[:, 2:3]


@dataclass(frozen=True)
class PlacedLabel:
    """Where a matched label is: its face's pose in the world and the checks it passed."""

    face: Pose
    depth_points: int
    """Depth readings the label's height came from."""
    fit_rms_m: float
    """RMS distance of the label's outline and centre, seen through the homography and put on
    the measured plane, to the label's true shape at the fitted pose."""


def place_label(
    match: LabelMatch,
    template: LabelTemplate,
    view: RgbdView,
    *,
    core: float = 0.6,
    min_depth_points: int = 12,
    plane_band_m: float = 0.006,
    min_on_plane: float = 0.6,
    max_fit_rms_m: float = 0.003,
) -> PlacedLabel | None:
    """The world pose of a matched label's face, or ``None`` when the depth or the shape
    contradicts the match (hidden by something nearer, half out of view, a wrong homography).

    Height: the depth readings inside the label's outline shrunk to ``core`` about its centre
    (the outline's ring reads the block's sides and the table through a noisy sensor's edges)
    are put in the world and their median height taken. At least ``min_depth_points`` readings
    are needed and ``min_on_plane`` of them within ``plane_band_m`` of that median (an arm
    passing over the label makes two populations: no height is trusted then).
    Position and heading: the rays of the label's corners, edge midpoints and centre (through
    the homography) are cut with the horizontal plane at that height, and the label's own shape
    is fitted to the cut points by planar Procrustes. Why not the centre pixel's depth alone:
    a Kinect-class reading is noisy by millimetres and blurred across the label's edge; the
    colour image's ray fixes the direction to a fraction of a pixel and the median of dozens of
    readings fixes the range. A fit worse than ``max_fit_rms_m`` (the homography does not
    describe a label of this size flat at that height) is rejected.
    """
    h, w = template.image.shape
    grid = np.array([[x, y] for y in (0.0, 0.5, 1.0) for x in (0.0, 0.5, 1.0)]) * [w - 1, h - 1]
    image_px = match.project(grid)
    centre = image_px[4]

    core_px = view.to_depth_px(centre + core * (image_px[[0, 2, 8, 6]] - centre))
    mask = np.zeros(view.depth.shape, dtype=np.uint8)
    cv2.fillConvexPoly(mask, np.round(core_px).astype(np.int32), 1)
    rows, cols = np.nonzero(mask & (view.depth > 0))
    if len(rows) < min_depth_points:
        return None
    z = view.depth[rows, cols].astype(float)
    cam_pts = np.column_stack(
        [
            (cols - view.K_depth[0, 2]) / view.K_depth[0, 0] * z,
            (rows - view.K_depth[1, 2]) / view.K_depth[1, 1] * z,
            z,
        ]
    )
    heights = (cam_pts @ view.cam_R.T + view.cam_p)[:, 2]
    top = float(np.median(heights))
    if np.mean(np.abs(heights - top) < plane_band_m) < min_on_plane:
        return None

    rays = view.rays(image_px)
    if np.any(rays[:, 2] >= 0):  # a ray that does not go down cannot meet the label's plane
        return None
    t = (top - view.cam_p[2]) / rays[:, 2]
    on_plane = view.cam_p[None, :2] + t[:, None] * rays[:, :2]
    shape = template.to_face(grid)
    yaw, xy = planar_kabsch(np.column_stack([shape, np.zeros(len(shape))]), on_plane, True)
    c, s = np.cos(yaw), np.sin(yaw)
    fitted = shape @ np.array([[c, s], [-s, c]]) + xy
    rms = float(np.sqrt(np.mean(np.sum((fitted - on_plane) ** 2, axis=1))))
    if rms > max_fit_rms_m:
        return None
    return PlacedLabel(Pose(np.array([xy[0], xy[1], top]), yaw_quat(yaw)), len(rows), rms)


def body_pose_from_label(face_world: Pose, template: LabelTemplate) -> Pose:
    """The body pose that puts the label's face where it was seen (upright: yaw only).

    The label's face lies ``template.face`` from the body's origin: for a 4 cm block with the
    label on top, 2 cm (and the label's 0.2 mm) above its centre, the top-face height
    correction; a label turned on its body turns the body's heading by as much.
    """
    body = face_world @ template.face.inverse()
    return Pose(body.pos, yaw_quat(float(np.arctan2(body.rotation[1, 0], body.rotation[0, 0]))))


# --------------------------------------------------------------------------------------------
# The localiser
# --------------------------------------------------------------------------------------------

COLOUR_SIZE = (1920, 1080)
"""The Kinect v2's colour camera (``kinect2_bridge``'s ``hd`` stream), width x height."""

DEFAULT_DEPTH_SIZE = (512, 424)
"""The Kinect v2's depth camera, for an MJCF camera that declares no ``resolution``."""


class FeaturePerception:
    """``find_object_2d`` on the task's RGB-D camera: labels found by SIFT in the colour image,
    placed with the registered depth (module docstring).

    ``depth_noise`` is the depth sensor's error model and ``image_noise`` the colour camera's
    (defaults: the repository's Kinect-class depth and its blurred, noisy colour image;
    ``None``: exact). ``calibration`` is the error of the camera's pose in the robot's base
    frame (the marker camera's model, :mod:`lfd_bench.sim.camera_noise`: 2 mm, 0.2 degrees
    RMS), drawn once from ``calibration_seed`` for a run, else once per ``localize`` call; the
    images are rendered from the true pose and read with the believed one.

    Objects whose body has no label cannot be found and are left out, as is an object whose
    label is hidden, out of view, or whose match the depth contradicts (``place_label``): not
    found, for the caller to handle, never a guess. Several objects with one label (two
    identical cubes) are found as several instances of it and take the roles of the
    demonstration objects they stand nearest (``assign_group_roles``). A round object (yaw
    symmetry 0) comes back with yaw 0, its heading being no property of the object; any other
    keeps the heading its label gives. ``frames``: how many frames of the stream to look at
    before an object counts as not found (``localize``).
    """

    name = "features"

    def __init__(
        self,
        depth_noise: DepthNoise | None = KINECT_V1,
        image_noise: ImageNoise | None = IMAGE_NOISE,
        frames: int = 3,
        *,
        calibration: CalibrationError | None = CALIBRATION,
        calibration_seed: int | None = None,
    ) -> None:
        self.depth_noise = depth_noise
        self.frames = frames
        self.calibration = calibration
        self.calibration_offset = run_calibration_offset(calibration, calibration_seed)
        """The run's error of the head camera's calibration (camera frame), if drawn per run."""
        self.image_noise = image_noise
        self.detector = make_detector()
        self._renderers: dict[int, tuple[mujoco.Renderer, mujoco.Renderer]] = {}
        self._templates: dict[int, dict[str, LabelTemplate]] = {}

    @staticmethod
    def depth_size(scene: Scene) -> tuple[int, int]:
        """The depth image's size: the MJCF camera's ``resolution`` (the Kinect v2's by default)."""
        cam = scene.model.camera(scene.task.camera).id
        w, h = (int(v) for v in scene.model.cam_resolution[cam])
        return (w, h) if w > 1 and h > 1 else DEFAULT_DEPTH_SIZE

    def prepare(self, scene: Scene) -> None:
        key = id(scene.model)
        if key in self._renderers:
            return
        (cw, ch), (dw, dh) = COLOUR_SIZE, self.depth_size(scene)
        self._renderers[key] = (
            mujoco.Renderer(scene.model, ch, cw),
            mujoco.Renderer(scene.model, dh, dw),
        )
        templates = {}
        for obj in scene.task.rigid_objects:
            labels = label_templates(scene.model, f"{obj.name}/body", self.detector)
            if labels:  # one label an object: the first box with a picture on it
                templates[obj.name] = labels[0]
        self._templates[key] = templates

    def view(
        self, scene: Scene, rng: np.random.Generator, calibration_offset: Pose | None = None
    ) -> tuple[np.ndarray, RgbdView]:
        """The camera's colour image (RGB) and registered RGB-D view, with the sensors' errors;
        the view's extrinsics are the calibration's (true ones moved by ``calibration_offset``)."""
        self.prepare(scene)
        m, d, camera = scene.model, scene.data, scene.task.camera
        colour_r, depth_r = self._renderers[id(m)]
        (cw, ch), (dw, dh) = COLOUR_SIZE, self.depth_size(scene)
        colour = render_rgb(m, d, camera, cw, ch, renderer=colour_r)
        if self.image_noise is not None:
            colour = self.image_noise.apply(colour, rng)
        depth = render_depth(m, d, camera, dw, dh, renderer=depth_r)
        K_depth = camera_intrinsics(m, camera, dw, dh)
        if self.depth_noise is not None:
            depth = self.depth_noise.apply(depth, K_depth, rng)
        cam_R, cam_p = camera_extrinsics(m, d, camera)
        if calibration_offset is not None:
            cam_R, cam_p = CalibrationError.believed(cam_R, cam_p, calibration_offset)
        K_colour = camera_intrinsics(m, camera, cw, ch)
        return colour, RgbdView(K_colour, K_depth, cam_R, cam_p, np.asarray(depth, dtype=float))

    def _find(
        self,
        scene: Scene,
        rng: np.random.Generator,
        counts: dict[str, int],
        calibration_offset: Pose | None,
    ) -> dict[str, list[Pose]]:
        """One frame: label key -> body poses of the instances of it found (``counts`` each)."""
        colour, view = self.view(scene, rng, calibration_offset)
        by_template = {t.key: t for t in self._templates[id(scene.model)].values()}
        placed: dict[int, PlacedLabel] = {}

        def accept(match: LabelMatch) -> bool:  # the depth must agree with the match
            where = place_label(match, by_template[match.key], view)
            if where is not None:
                placed[id(match)] = where
            return where is not None

        grey = cv2.cvtColor(colour, cv2.COLOR_RGB2GRAY)
        templates = [by_template[k] for k in counts]
        matches = match_labels(grey, templates, self.detector, counts, accept=accept)
        return {
            key: [
                body_pose_from_label(placed[id(m)].face, by_template[key])
                for m in matches
                if m.key == key
            ]
            for key in counts
        }

    def localize(self, scene: Scene, rng: np.random.Generator) -> dict[str, Pose]:
        """Up to ``frames`` frames of the camera's stream, until every object is found.

        Why more than one: a label gives only ~5-15 feature matches at the head camera's
        distance, so sensor noise alone loses one in ~20 frames (measured on the paper split)
        while the next frame, with fresh noise, usually finds it; ``find_object_2d`` runs on the
        Kinect2's 30 Hz stream the same way. A key's instances come from one frame (the one
        that found most of them), so one object is never counted twice.
        """
        self.prepare(scene)
        names_by_key: dict[str, list[str]] = {}
        for name, template in self._templates[id(scene.model)].items():
            names_by_key.setdefault(template.key, []).append(name)
        poses_by_key: dict[str, list[Pose]] = {key: [] for key in names_by_key}
        offset = self.calibration_offset
        if offset is None and self.calibration is not None:  # one camera for all the frames
            offset = self.calibration.draw(rng)
        for _ in range(self.frames):
            missing = {
                key: len(names)
                for key, names in names_by_key.items()
                if len(poses_by_key[key]) < len(names)
            }
            if not missing:
                break
            for key, poses in self._find(scene, rng, missing, offset).items():
                if len(poses) > len(poses_by_key[key]):
                    poses_by_key[key] = poses
        found: dict[str, Pose] = {}
        for key, names in names_by_key.items():  # provisional roles, settled below
            found.update(zip(names, poses_by_key[key], strict=False))
        found = assign_group_roles(found, list(names_by_key.values()), demo_placement(scene.task))
        for obj in scene.task.rigid_objects:
            if obj.yaw_symmetry == 0 and obj.name in found:
                found[obj.name] = Pose(found[obj.name].pos, yaw_quat(0.0))
        return found
