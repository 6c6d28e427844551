"""The optical motion-capture system that records the keyframe suite's demonstrator.

Cui et al. (2024), §4.2 and Fig. 3b: eight NOKOV-MARS cameras around a 5-20 m^2 capture area
record the 3-D positions of the demonstrator's 18 retroreflective markers (:mod:`.person`).
This module is that system as data and mechanism:

Cameras. :data:`CAMERAS`: eight on a ring of 2.5 m radius, 2.2 m above the floor, every 45 deg
starting 22.5 deg off the person's forward axis (so none stands exactly behind the person or
in front of the table), each looking at the middle of the working area, with a 30 deg half
field of view (Vicon's documentation gives 54 deg horizontal for a T160 camera with an 18 mm
lens; the whole working area is within 20 deg of every camera's axis, so the cone only
matters for markers far outside it).
The paper gives only the count and the area; a ring of evenly spaced, inward-looking cameras
high up is the standard layout.

Visibility. A marker is measured at a frame only when at least two cameras see it (a 3-D
point needs two rays); otherwise the frame is a gap (NaN). A camera sees a marker when the
marker is in its field of view, the camera is in front of the skin the marker is stuck on
(within 10 deg past its tangent plane: a ball on a base), and the segment between them misses
every occluder: the
person's capsules (torso, head, upper arms, forearms, hands, fingers), the table top (a box)
and the task's objects (spheres). The test is analytic (closest distance between the ray
segment and a capsule's axis, slab test for the box), vectorised over frames, markers and
cameras, rather than ``mujoco.mj_ray`` on a MuJoCo model of the body: the body moves every
frame, and ~150 rays x 20 occluders x thousands of frames is one numpy pass here but would
need a model update and a Python call per ray with ``mj_ray``.

Noise. Each measured coordinate gets Gaussian noise of :data:`MARKER_NOISE_M` = 0.2 mm
(standard deviation): Merriaux et al. (2017, "A study of Vicon system positioning
performance", Sensors 17(7):1591) measured a mean absolute error of 0.15 mm for static
markers and below 2 mm in motion; the 1-2 mm of motion error is mostly the calibration's,
modelled below, so the per-frame noise is kept near the static figure.

Calibration. The system reports positions in its own frame (origin on the floor in the middle
of the area, axes turned 90 deg from the robot's); a calibration transform takes them into the
robot's base frame. It is estimated once per session, so each recording draws its own error:
1 mm of translation and 0.2 deg of rotation about the working area's centre, in random
directions (a wand calibration's residual; the error grows away from the calibrated volume).

Rate. :data:`FRAME_HZ` = 100 Hz: typical for optical mocap of arm motion (the NOKOV and Vicon
systems run 100-300 Hz); the learner's keyframe detector and low-pass filter assume it
(:mod:`.learner.keyframes`, :mod:`.learner.preprocess`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from lfd_bench.suites.keyframe.person import (
    DORSAL,
    FINGER_VERTEX,
    HAND_MIRROR,
    HAND_RIG,
    MARKER_IGNORES,
    Capsule,
)
from lfd_bench.suites.keyframe.robot import SHOULDER_HEIGHT, TABLE_TOP_Z

FRAME_HZ = 100.0
MARKER_NOISE_M = 0.0002
MIN_CAMERAS = 2
CALIBRATION_SHIFT_M = 0.001
CALIBRATION_TURN_DEG = 0.2
FLOOR_Z = -SHOULDER_HEIGHT
WORK_CENTRE = np.array([0.0, -0.35, -0.35])
"""Middle of the working area in the base frame: the cameras look here."""
RING_RADIUS = 2.5
RING_HEIGHT = 2.2
HALF_FOV_DEG = 30.0
SPHERE_MARGIN_M = 1e-6
"""Slack on the bounding-sphere cull of the visibility test (far above rounding error)."""
BEYOND_HORIZON_DEG = 10.0
"""A marker ball on its base is seen from its skin's half-space and a little beyond it."""
TABLE_BOX = (np.array([-0.6, -0.8, TABLE_TOP_Z - 0.04]), np.array([0.6, -0.2, TABLE_TOP_Z]))
"""The table top (``assets/scenes/keyframe_table.xml``) as min and max corners (m)."""
BASE_IN_MOCAP_YAW_DEG = 90.0
BASE_IN_MOCAP_POS = np.array([0.35, 0.0, SHOULDER_HEIGHT])
"""The robot base frame in the capture system's frame: a quarter turn, origin on the floor
below the working area's centre."""


def _ring() -> np.ndarray:
    angles = np.radians(22.5 + 45.0 * np.arange(8))
    centre = np.array([WORK_CENTRE[0], WORK_CENTRE[1], FLOOR_Z + RING_HEIGHT])
    return centre + RING_RADIUS * np.stack([np.sin(angles), -np.cos(angles), np.zeros(8)], axis=1)


CAMERAS = _ring()
"""(8, 3) camera positions in the robot's base frame (m)."""


# -- visibility ---------------------------------------------------------------------------


def _segment_distance(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Closest distance between segments p1-q1 and p2-q2 (broadcast arrays, last axis 3).

    Ericson, Real-Time Collision Detection (2005), §5.1.9, vectorised."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = np.sum(d1 * d1, -1)
    e = np.sum(d2 * d2, -1)
    f = np.sum(d2 * r, -1)
    c = np.sum(d1 * r, -1)
    b = np.sum(d1 * d2, -1)
    denom = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(denom > 1e-12, np.clip((b * f - c * e) / denom, 0.0, 1.0), 0.0)
        e_safe = np.where(e > 1e-12, e, 1.0)
        t = np.where(e > 1e-12, (b * s + f) / e_safe, 0.0)
        s = np.where(t < 0.0, np.clip(-c / a, 0.0, 1.0), s)
        s = np.where(t > 1.0, np.clip((b - c) / a, 0.0, 1.0), s)
        t = np.clip(t, 0.0, 1.0)
    gap = p1 + s[..., None] * d1 - (p2 + t[..., None] * d2)
    return np.linalg.norm(gap, axis=-1)


def _hits_box(p: np.ndarray, q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Whether segments p-q cross the axis-aligned box [lo, hi] (slab test)."""
    d = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.where(np.abs(d) > 1e-12, 1.0 / np.where(d == 0, 1.0, d), np.inf)
        t1, t2 = (lo - p) * inv, (hi - p) * inv
        t1 = np.where(np.isnan(t1), -np.inf, t1)
        t2 = np.where(np.isnan(t2), np.inf, t2)
    near = np.max(np.minimum(t1, t2), axis=-1)
    far = np.min(np.maximum(t1, t2), axis=-1)
    return (near <= far) & (far >= 0.0) & (near <= 1.0)


def _ignored(marker: str, capsule: str) -> bool:
    arm, _, site = marker.partition("_")
    return any(capsule == f"{arm}_{seg}" for seg in MARKER_IGNORES.get(site, ()))


def cameras_seeing(
    markers: dict[str, np.ndarray],
    occluders: list[Capsule],
    cameras: np.ndarray = CAMERAS,
    normals: dict[str, np.ndarray] | None = None,
    chunk: int = 500,
) -> dict[str, np.ndarray]:
    """Per marker, the number of cameras that see it at each frame (T,) ints.

    With ``normals`` (the skin's, per marker), a camera more than :data:`BEYOND_HORIZON_DEG`
    behind the marker's skin does not see it (the marker's base and the skin hide it)."""
    names = list(markers)
    pts = np.stack([markers[n] for n in names], axis=1)  # (T, M, 3)
    nrm = None if normals is None else np.stack([normals[n] for n in names], axis=1)
    n_frames = pts.shape[0]
    axis = WORK_CENTRE - cameras
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    cos_fov = np.cos(np.radians(HALF_FOV_DEG))
    ignore = np.array([[_ignored(m, c.name) for c in occluders] for m in names])  # (M, K)
    counts = np.zeros((n_frames, len(names)), dtype=int)
    for start in range(0, n_frames, chunk):
        sl = slice(start, min(start + chunk, n_frames))
        p = pts[sl][:, :, None, :]  # (t, M, 1, 3)
        cam = cameras[None, None, :, :]  # (1, 1, C, 3)
        ray = p - cam
        dist = np.linalg.norm(ray, axis=-1)
        in_view = np.sum(ray * axis, -1) >= cos_fov * dist
        if nrm is not None:
            facing = -np.sum(ray * nrm[sl][:, :, None, :], -1)
            in_view &= facing >= -np.sin(np.radians(BEYOND_HORIZON_DEG)) * dist
        seen = in_view & ~_hits_box(p, np.broadcast_to(cam, ray.shape), *TABLE_BOX)
        # Most rays pass far from most capsules: a ray is tested exactly against a capsule only
        # when the half-line from the marker towards the camera comes within the capsule's
        # bounding sphere (plus 1 um), a superset of the rays that hit it, so the counts are
        # exactly those of testing every ray against every occluder.
        w_all = pts[sl]  # (t, M, 3)
        u = -ray / dist[..., None]  # (t, M, C, 3) unit, marker to camera
        ux, uy, uz = u[..., 0], u[..., 1], u[..., 2]
        for k, cap in enumerate(occluders):
            a, b = cap.a[sl], cap.b[sl]
            centre = (a + b) / 2.0
            bound = np.linalg.norm(b - a, axis=-1) / 2.0 + cap.radius + SPHERE_MARGIN_M
            w = centre[:, None, :] - w_all  # (t, M, 3)
            along = w[..., 0, None] * ux + w[..., 1, None] * uy + w[..., 2, None] * uz
            w2 = np.sum(w * w, -1)[..., None]
            r2 = (bound * bound)[:, None, None]
            near = (along > -bound[:, None, None]) & (w2 - along * along < r2) | (w2 < r2)
            near &= seen & ~ignore[None, :, k, None]
            frame, marker, camera = np.nonzero(near)
            if not len(frame):
                continue
            d = _segment_distance(w_all[frame, marker], cameras[camera], a[frame], b[frame])
            hit = d < cap.radius
            seen[frame[hit], marker[hit], camera[hit]] = False
        counts[sl] = np.sum(seen, axis=-1)
    return {n: counts[:, i] for i, n in enumerate(names)}


# -- calibration and measurement ----------------------------------------------------------


@dataclass(frozen=True)
class Calibration:
    """A rigid transform p -> R p + t: the system's frame to the robot's base frame."""

    rotation: np.ndarray
    translation: np.ndarray

    def apply(self, p: np.ndarray) -> np.ndarray:
        return p @ self.rotation.T + self.translation

    def inverse(self) -> Calibration:
        return Calibration(self.rotation.T, -self.rotation.T @ self.translation)

    def to_dict(self) -> dict[str, list]:
        return {"rotation": self.rotation.tolist(), "translation": self.translation.tolist()}


def true_calibration() -> Calibration:
    """The exact transform from the capture system's frame to the robot's base frame."""
    r = Rotation.from_euler("z", BASE_IN_MOCAP_YAW_DEG, degrees=True).as_matrix()
    return Calibration(r, BASE_IN_MOCAP_POS).inverse()


def _random_unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def draw_calibration(rng: np.random.Generator) -> Calibration:
    """The session's estimated calibration: the true one, off by 1 mm and 0.2 deg (rotated
    about the working area's centre, where the calibration is best)."""
    exact = true_calibration()
    turn = Rotation.from_rotvec(np.radians(CALIBRATION_TURN_DEG) * _random_unit(rng)).as_matrix()
    shift = CALIBRATION_SHIFT_M * _random_unit(rng)
    # error in base coordinates: q -> c + turn (q - c) + shift, after the exact transform
    rotation = turn @ exact.rotation
    translation = turn @ (exact.translation - WORK_CENTRE) + WORK_CENTRE + shift
    return Calibration(rotation, translation)


def measure(
    truth: dict[str, np.ndarray],
    counts: dict[str, np.ndarray],
    calibration: Calibration,
    rng: np.random.Generator,
    noise_m: float = MARKER_NOISE_M,
) -> dict[str, np.ndarray]:
    """What the system reports in the base frame: true positions seen in the system's frame,
    with noise, through the estimated calibration; NaN where fewer than two cameras see."""
    to_mocap = true_calibration().inverse()
    out = {}
    for name, p in truth.items():
        raw = to_mocap.apply(p) + rng.normal(0.0, noise_m, p.shape)
        seen = calibration.apply(raw)
        seen[counts[name] < MIN_CAMERAS] = np.nan
        out[name] = seen
    return out


def drop_bursts(
    counts: dict[str, np.ndarray], fraction: float, rng: np.random.Generator,
    burst_s: tuple[float, float] = (0.05, 0.5),
) -> dict[str, np.ndarray]:  # fmt: skip
    """Extra occlusions for robustness studies: each marker loses about ``fraction`` of its
    frames in bursts of ``burst_s`` seconds (a sleeve, a turned hand, a passer-by), on top of
    the ray-cast gaps. ``fraction`` 0 returns the counts unchanged."""
    if fraction <= 0.0:
        return counts
    out = {}
    for name, c in counts.items():
        c = c.copy()
        n = len(c)
        mean_burst = float(np.mean(burst_s)) * FRAME_HZ
        for _ in range(int(np.ceil(fraction * n / mean_burst))):
            length = int(rng.uniform(*burst_s) * FRAME_HZ)
            start = int(rng.integers(0, max(1, n - length)))
            c[start : start + length] = 0
        out[name] = c
    return out


# -- what the markers give ----------------------------------------------------------------


def fit_hand(arm: str, rig_points: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """End-effector poses (T, 3), (T, 3, 3) fitted to the hand's rigid markers (Kabsch);
    NaN at frames where any of them is a gap (three points are the minimum for a pose)."""
    names = list(HAND_RIG)
    template = np.stack([HAND_RIG[n] * HAND_MIRROR[arm] for n in names])  # (3, 3)
    pts = np.stack([rig_points[n] for n in names], axis=1)  # (T, 3, 3)
    ok = ~np.isnan(pts).any(axis=(1, 2))
    n = len(pts)
    pos = np.full((n, 3), np.nan)
    rot = np.full((n, 3, 3), np.nan)
    if ok.any():
        q = pts[ok]
        tc = template.mean(0)
        qc = q.mean(1)
        h = np.einsum("mi,tmj->tij", template - tc, q - qc[:, None])
        u, _, vt = np.linalg.svd(h)
        sign = np.sign(np.linalg.det(np.einsum("tij,tjk->tik", u, vt)))
        fix = np.broadcast_to(np.eye(3), u.shape).copy()
        fix[:, 2, 2] = sign
        r = np.einsum("tji,tjk,tlk->til", vt, fix, u)  # V diag U^T
        rot[ok] = r
        pos[ok] = qc - np.einsum("tij,j->ti", r, tc)
    return pos, rot


def finger_angle_deg(
    arm: str, pos: np.ndarray, rot: np.ndarray, thumb: np.ndarray, middle: np.ndarray
) -> np.ndarray:
    """Middle finger–thumb angle (deg, Fig. 2b) from the measured nail markers, at the hand's
    finger vertex (placed by the fitted hand pose); NaN where any input is a gap."""
    local = (FINGER_VERTEX + np.array([0.0, DORSAL, 0.0])) * HAND_MIRROR[arm]
    vertex = pos + np.einsum("tij,j->ti", rot, local)
    a, b = thumb - vertex, middle - vertex
    cos = np.sum(a * b, 1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def jaw_m(thumb: np.ndarray, index: np.ndarray) -> np.ndarray:
    """Thumb–index nail distance (m); NaN where either is a gap."""
    return np.linalg.norm(index - thumb, axis=1)
