"""The pinhole model of an MJCF camera, in OpenCV's convention, and RGB rendering.

The camera matrix is derived from the MJCF camera the same way MuJoCo's renderer projects, so a
world point projects with ``K`` onto the pixel where it is drawn; MuJoCo's camera frame (looking
along -z, y up) is converted to OpenCV's (z forward, y down).
"""

from __future__ import annotations

import mujoco
import numpy as np

from lfd_bench.sim.render import scene_option, with_renderer

# MuJoCo camera frame (x right, y up, looking along -z) -> OpenCV (x right, y down, z forward).
_MJ_TO_CV = np.diag([1.0, -1.0, -1.0])


# --------------------------------------------------------------------------------------------
# Camera model
# --------------------------------------------------------------------------------------------


def _camera_id(model: mujoco.MjModel, camera: str | int) -> int:
    if isinstance(camera, str):
        cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if cam_id < 0:
            raise KeyError(f"no camera named {camera!r} in the model")
        return cam_id
    if not 0 <= camera < model.ncam:
        raise KeyError(f"camera index {camera} out of range (model has {model.ncam})")
    return int(camera)


def camera_intrinsics(
    model: mujoco.MjModel, camera: str | int, width: int, height: int
) -> np.ndarray:
    """Return the 3x3 pinhole matrix ``K`` of an MJCF camera rendered at ``width`` x ``height``.

    MuJoCo's ``fovy`` is the *vertical* field of view in degrees and pixels are square, so
    ``fy = fx = (height / 2) / tan(fovy / 2)``. A camera given by ``sensorsize``/``focal``/
    ``principal`` instead uses the frustum MuJoCo's renderer builds from those (fovy is then
    ignored). Pixel coordinates follow OpenCV: integer values are pixel centres, so the image
    centre is ``((width - 1) / 2, (height - 1) / 2)``.
    """
    cam_id = _camera_id(model, camera)
    if int(model.cam_projection[cam_id]) != int(mujoco.mjtProjection.mjPROJ_PERSPECTIVE):
        raise ValueError("only perspective cameras have a pinhole matrix")
    sensor_w, sensor_h = (float(v) for v in model.cam_sensorsize[cam_id])
    if sensor_w > 0 and sensor_h > 0:
        focal_x, focal_y, principal_x, principal_y = (float(v) for v in model.cam_intrinsic[cam_id])
        fx = width * focal_x / sensor_w
        fy = height * focal_y / sensor_h
        # The renderer's frustum spans [p - s/2, p + s/2] (scaled by near/focal) horizontally and
        # [-s/2 - p, s/2 - p] vertically, which puts the principal point here:
        cx = width * (sensor_w / 2 - principal_x) / sensor_w - 0.5
        cy = height * (sensor_h / 2 - principal_y) / sensor_h - 0.5
    else:
        fy = (height / 2) / np.tan(np.deg2rad(float(model.cam_fovy[cam_id])) / 2)
        fx = fy
        cx = (width - 1) / 2
        cy = (height - 1) / 2
    return np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])


def camera_extrinsics(
    model: mujoco.MjModel, data: mujoco.MjData, camera: str | int
) -> tuple[np.ndarray, np.ndarray]:
    """Return ``(R_world_cam, p_world_cam)`` of the camera in OpenCV's convention.

    ``R_world_cam`` has the OpenCV camera axes (x right, y down, z forward) as columns, in world
    coordinates, so a camera-frame point ``x_cam`` is at ``R_world_cam @ x_cam + p_world_cam``.
    Reads ``data.cam_xpos``/``cam_xmat``, so kinematics must be current (``mj_forward``).
    """
    cam_id = _camera_id(model, camera)
    rotation_mj = data.cam_xmat[cam_id].reshape(3, 3)
    return rotation_mj @ _MJ_TO_CV, data.cam_xpos[cam_id].copy()


def project_points(
    points_world: np.ndarray, K: np.ndarray, cam_R: np.ndarray, cam_p: np.ndarray
) -> np.ndarray:
    """Project world points (N x 3) to pixels (N x 2) with ``K`` and OpenCV-style extrinsics.

    Points on or behind the camera plane have no image and come back as NaN.
    """
    points_cam = (np.atleast_2d(points_world) - cam_p) @ cam_R
    uvw = points_cam @ K.T
    depth = uvw[:, 2:3]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(depth > 0, uvw[:, :2] / depth, np.nan)


def render_rgb(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    camera: str | int,
    width: int,
    height: int,
    renderer: mujoco.Renderer | None = None,
) -> np.ndarray:
    """Render an RGB image (height x width x 3, uint8) from ``camera``.

    Pass a ``renderer`` to reuse it: creating one allocates a GL context and buffers, which costs
    more than a frame. A passed renderer must have been made for ``width`` x ``height``.
    """
    return with_renderer(model, width, height, renderer, lambda r: _render(r, data, camera))


def _render(renderer: mujoco.Renderer, data: mujoco.MjData, camera: str | int) -> np.ndarray:
    renderer.update_scene(data, camera=camera, scene_option=scene_option())
    return renderer.render().copy()
