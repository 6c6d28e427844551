"""Object localisation at the start of a trial: what a skill is allowed to know.

``vision`` (the paper's method): render the fixed calibrated camera, detect the ArUco markers with
OpenCV, solve each marker's pose with PnP from the camera intrinsics and the *calibrated*
extrinsics, and map marker poses to object poses through where each marker is printed. Objects
rest on the table, so the estimate keeps its heading and drops roll and pitch (a gravity prior
that removes PnP's weakest direction, the tilt of a small square seen from afar). The image is
blurred and noisy and the calibration is off by a per-run rigid error
(:mod:`lfd_bench.sim.camera_noise`).
``depth`` (the OIP paper's method, below): model-based re-localisation from a depth image with a
structured-light sensor's noise, quantisation and missing returns
(:mod:`lfd_bench.sim.depth_noise`).
``features`` (Cui et al. 2024's ``find_object_2d`` on a Kinect2): printed labels found by SIFT
and a RANSAC homography in the colour image, placed with the registered, noisy depth
(:mod:`lfd_bench.perception.features`).
``oracle``: the true pose plus configurable Gaussian noise, for fast runs and ablations.

Sensor errors are on by default; pass ``sensor_noise=False`` (or ``None`` models) for exact
images, as tests of the geometry do. Every draw comes from the ``rng`` given to ``localize``
(the trial's perception stream), except the calibration error, which belongs to the run: it is
drawn from ``calibration_seed`` (the run's master seed), so every trial of a run sees the world
through the same miscalibrated camera.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from lfd_bench.exceptions import UnknownNameError
from lfd_bench.geometry import Pose, quat_yaw, yaw_quat
from lfd_bench.perception.aruco import detect_markers
from lfd_bench.perception.depth import (
    ObjectModel,
    depth_to_points,
    drop_depth_edges,
    localize_objects,
    model_from_geoms,
    register_nested,
    render_depth,
)
from lfd_bench.perception.features import FeaturePerception
from lfd_bench.sim.camera import camera_extrinsics, camera_intrinsics, render_rgb
from lfd_bench.sim.camera_noise import (
    CALIBRATION,
    IMAGE_NOISE,
    CalibrationError,
    ImageNoise,
    run_calibration_offset,
)
from lfd_bench.sim.depth_noise import KINECT_V1, DepthNoise
from lfd_bench.sim.placement import demo_placement, fixture_key
from lfd_bench.sim.scene import Scene
from lfd_bench.tasks import PERCEPTION_MODES

IMAGE_SIZE = (1280, 960)
"""Camera resolution: a 3 cm marker ~1 m away spans ~30 px, enough for millimetre poses."""


class Perception(Protocol):
    name: str

    def prepare(self, scene: Scene) -> None:
        """One-off set-up for a scene (e.g. a renderer), kept out of per-trial timings."""
        ...

    def localize(self, scene: Scene, rng: np.random.Generator) -> dict[str, Pose]:
        """Estimated poses of the task's rigid objects (missing: not found)."""
        ...


def _upright(pose: Pose) -> Pose:
    return Pose(pose.pos, yaw_quat(quat_yaw(pose.quat)))


@dataclass
class OraclePerception:
    """Ground truth plus noise (std in metres and radians)."""

    position_noise: float = 0.0
    yaw_noise: float = 0.0
    name: str = "oracle"

    def prepare(self, scene: Scene) -> None:
        pass

    def localize(self, scene: Scene, rng: np.random.Generator) -> dict[str, Pose]:
        """Every rigid object's pose, then every fixture's (a table the task moves per trial,
        under its placement key ``@<body>``), each with the same noise."""
        out = {}
        for obj in scene.task.rigid_objects:
            out[obj.name] = self._noisy(scene.object_pose(obj.name), rng)
        for fixture in scene.task.fixtures:
            out[fixture_key(fixture.body)] = self._noisy(scene.fixture_pose(fixture.body), rng)
        return out

    def _noisy(self, true: Pose, rng: np.random.Generator) -> Pose:
        noise = rng.normal(0.0, self.position_noise, size=3) if self.position_noise else np.zeros(3)
        dyaw = rng.normal(0.0, self.yaw_noise) if self.yaw_noise else 0.0
        return Pose(true.pos + noise, (Pose(np.zeros(3), yaw_quat(dyaw)) @ true).quat)


class VisionPerception:
    """ArUco markers seen by the scene's calibrated camera.

    ``image_noise`` blurs and speckles the rendered image; ``calibration`` is the error model
    of the camera's extrinsic calibration, drawn once from ``calibration_seed`` (one camera,
    calibrated once, for every trial of a run; ``None``: drawn from each ``localize`` call's
    rng, a camera recalibrated for every trial). ``None`` models give an exact camera.
    """

    name = "vision"

    def __init__(
        self,
        image_noise: ImageNoise | None = IMAGE_NOISE,
        calibration: CalibrationError | None = CALIBRATION,
        calibration_seed: int | None = None,
    ) -> None:
        self._renderers: dict[int, mujoco.Renderer] = {}
        self.image_noise = image_noise
        self.calibration = calibration
        self.calibration_offset = run_calibration_offset(calibration, calibration_seed)
        """The run's calibration error (camera frame), when drawn from ``calibration_seed``."""

    def prepare(self, scene: Scene) -> None:
        self._renderer(scene)

    def _renderer(self, scene: Scene) -> mujoco.Renderer:
        key = id(scene.model)
        if key not in self._renderers:
            self._renderers[key] = mujoco.Renderer(scene.model, IMAGE_SIZE[1], IMAGE_SIZE[0])
        return self._renderers[key]

    def image(self, scene: Scene, rng: np.random.Generator | None = None) -> np.ndarray:
        """The camera's image: rendered, then blurred and noisy when ``rng`` is given."""
        w, h = IMAGE_SIZE
        image = render_rgb(
            scene.model, scene.data, scene.task.camera, w, h, renderer=self._renderer(scene)
        )
        if rng is not None and self.image_noise is not None:
            image = self.image_noise.apply(image, rng)
        return image

    def extrinsics(
        self, scene: Scene, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        """The camera pose the calibration gives (the true one when there is no error model)."""
        cam_R, cam_p = camera_extrinsics(scene.model, scene.data, scene.task.camera)
        if self.calibration is None:
            return cam_R, cam_p
        offset = self.calibration_offset
        if offset is None:
            offset = self.calibration.draw(rng)
        return CalibrationError.believed(cam_R, cam_p, offset)

    def localize(self, scene: Scene, rng: np.random.Generator) -> dict[str, Pose]:
        m, task = scene.model, scene.task
        w, h = IMAGE_SIZE
        K = camera_intrinsics(m, task.camera, w, h)
        cam_R, cam_p = self.extrinsics(scene, rng)
        markers = {o.marker.id: o for o in task.rigid_objects if o.marker is not None}
        found = detect_markers(
            self.image(scene, rng), K, {i: o.marker.size for i, o in markers.items()}, cam_R, cam_p
        )
        out = {}
        for marker_id, seen in found.items():
            obj = markers[marker_id]
            site = m.site(f"{obj.name}/marker").id
            marker_in_object = Pose(m.site_pos[site].copy(), m.site_quat[site].copy())
            marker_world = Pose.from_matrix(seen.rotation, seen.position)
            out[obj.name] = _upright(marker_world @ marker_in_object.inverse())
        return out


DEPTH_SIZE = (640, 480)
"""The OIP paper's RGB-D camera (ASUS Xtion PRO Live)."""


class DepthPerception:
    """The OIP system's re-localisation: the head camera's depth image, table plane, clusters,
    size matching and ICP (:func:`lfd_bench.perception.depth.localize_objects`). Identical objects
    take the roles of the demonstration objects they stand nearest. A nested object (a cup in a
    cup) is one shape to a depth camera: the stack is matched as one model (built with the
    nested object on its container's ``nest`` site, the shape a stack has), and the nested
    object is then fitted to the points above the container's rim
    (:func:`~lfd_bench.perception.depth.register_nested`).

    ``noise`` is the depth sensor's error model (default: the Kinect v1 / Xtion model of
    :class:`~lfd_bench.sim.depth_noise.DepthNoise`; ``None``: exact depth). With noise, points
    less than ``NOISY_MIN_HEIGHT`` above the table are left out of the clusters (see
    ``localize_objects``: noisy table points would bridge objects).
    """

    name = "depth"

    NOISY_MIN_HEIGHT = 0.01
    """Metres: about 5 sigma of the sensor's noise on the table at the head camera's ~0.8 m."""
    NOISY_SIZE_TOLERANCE = 0.015
    """Metres of size mismatch the matcher accepts with noise: a round object's limb is seen at
    grazing incidence and lost, so a 6.6 cm ball measures ~5.4 cm across (measured), and noise
    at the outline adds a few millimetres to boxes."""

    def __init__(self, noise: DepthNoise | None = KINECT_V1) -> None:
        self._renderers: dict[int, mujoco.Renderer] = {}
        self._models: dict[int, list[ObjectModel]] = {}
        self._nested: dict[int, dict[str, tuple[ObjectModel, ObjectModel]]] = {}
        self.noise = noise

    def prepare(self, scene: Scene) -> None:
        key = id(scene.model)
        if key in self._renderers:
            return
        self._renderers[key] = mujoco.Renderer(scene.model, DEPTH_SIZE[1], DEPTH_SIZE[0])
        nested = {o.rests_in: o.name for o in scene.task.rigid_objects if o.rests_in}
        models = []
        self._nested[key] = {}
        for obj in scene.task.rigid_objects:
            if obj.rests_in is not None:
                continue
            round_ = obj.yaw_symmetry == 0  # a ring of wall boxes is round, if not axial
            model = model_from_geoms(
                scene.model, f"{obj.name}/body", name=obj.name, radially_symmetric=round_
            )
            if obj.name in nested:  # the stack, as the camera sees it
                inner = model_from_geoms(
                    scene.model, f"{nested[obj.name]}/body", name=nested[obj.name]
                )
                self._nested[key][nested[obj.name]] = (inner, model)
                on = scene.nest_pose(Pose.identity(), nested[obj.name])
                points = np.vstack([model.points, inner.points @ on.rotation.T + on.pos])
                extent = points.max(axis=0) - points.min(axis=0)
                model = ObjectModel(obj.name, points, extent, model.radially_symmetric)
            models.append(model)
        self._models[key] = models

    def localize(self, scene: Scene, rng: np.random.Generator) -> dict[str, Pose]:
        self.prepare(scene)
        m, d, task = scene.model, scene.data, scene.task
        w, h = DEPTH_SIZE
        depth = render_depth(m, d, task.camera, w, h, renderer=self._renderers[id(m)])
        K = camera_intrinsics(m, task.camera, w, h)
        if self.noise is not None:
            depth = self.noise.apply(depth, K, rng)
        cam_R, cam_p = camera_extrinsics(m, d, task.camera)
        points = depth_to_points(drop_depth_edges(depth), K, cam_R, cam_p)
        found = localize_objects(
            points,
            self._models[id(m)],
            rng,
            demo_placement(task),
            min_height=0.005 if self.noise is None else self.NOISY_MIN_HEIGHT,
            size_tolerance=0.01 if self.noise is None else self.NOISY_SIZE_TOLERANCE,
        )
        for obj in task.rigid_objects:  # a round object has no heading: it takes the world's
            if obj.yaw_symmetry == 0 and obj.name in found:
                found[obj.name] = Pose(found[obj.name].pos, yaw_quat(0.0))
        for obj in task.rigid_objects:
            if obj.rests_in is not None and obj.rests_in in found:
                inner, container = self._nested[id(m)][obj.name]
                pose = register_nested(points, inner, container, found[obj.rests_in])
                if pose is not None:
                    found[obj.name] = pose
        return found


def get_perception(
    name: str,
    position_noise: float = 0.0,
    yaw_noise: float = 0.0,
    *,
    sensor_noise: bool = True,
    calibration_seed: int | None = None,
) -> Perception:
    """A perception mode by name. ``sensor_noise=False`` gives exact images and calibration
    (for tests of the geometry); ``calibration_seed`` fixes the run's camera calibration error
    (``VisionPerception``, ``FeaturePerception``)."""
    if name == "vision":
        if not sensor_noise:
            return VisionPerception(None, None)
        return VisionPerception(calibration_seed=calibration_seed)
    if name == "depth":
        return DepthPerception(KINECT_V1 if sensor_noise else None)
    if name == "features":
        if not sensor_noise:
            return FeaturePerception(None, None, calibration=None)
        return FeaturePerception(calibration_seed=calibration_seed)
    if name == "oracle":
        return OraclePerception(position_noise, yaw_noise)
    raise UnknownNameError("perception", name, list(PERCEPTION_MODES))


def pose_errors(scene: Scene, estimates: dict[str, Pose]) -> dict[str, float]:
    """Per-object position error (mm) and heading error (deg) of the estimates, for reporting."""
    out = {}
    for obj in scene.task.rigid_objects:
        if obj.name not in estimates:
            continue
        true = scene.object_pose(obj.name)
        est = estimates[obj.name]
        out[f"pose_error_mm/{obj.name}"] = float(np.linalg.norm(true.pos - est.pos) * 1000)
        if obj.yaw_symmetry != 0:
            period = 2 * np.pi / max(obj.yaw_symmetry, 1)
            dyaw = (quat_yaw(est.quat) - quat_yaw(true.quat) + period / 2) % period - period / 2
            out[f"yaw_error_deg/{obj.name}"] = float(abs(np.degrees(dyaw)))
    return out
