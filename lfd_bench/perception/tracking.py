"""What the OIP system perceives of a demonstration: tracked objects, wrists and hand points.

The OIP paper (seeds/001, §IV-A to §IV-D and §VII-C) records the demonstrator with an RGB-D camera
and gets its streams from three imperfect trackers, which a person supervises:

* **Objects** come from a particle-filter tracker that works well on visible objects but drifts
  when the hand hides a small object, and cannot tell two nested cups apart. Whenever the
  tracker "drifts away from the correct answer" the user adjusts the pose, which re-initialises
  the tracker there. The paper counts those frames: 5 of 8 tasks needed object corrections,
  *unstack cups* 74 of 116 frames, tasks with small occluded objects (mug, stirring tool, tennis
  ball) 11.6-31.4 % of their frames.
* **Wrists** come from a skeleton tracker that was "overall very robust": corrections in 3 of 8
  tasks, 1-4 frames each. Here: a few millimetres of noise and rare, short jumps.
* **Hand points** come from a per-pixel hand segmentation projected into 3-D; it loses fine
  detail (IOU 66-73 %): :class:`HandMaskNoise` corrupts the true hand mask to that IOU, and
  the demonstrator back-projects the corrupted mask with the (noisy) depth image, so pixels
  mislabelled hand give points on whatever surface they see. Contact detection counts hand
  points near each tracked object (thresholds in docs/design.md §7: >= 80 points within 5 mm
  make a touch, none within 12.5 mm a release).

This module simulates all three from the true streams of a simulated demonstration, so that
program synthesis (``suites/oip/learner/synthesis.py``) sees perceived streams with realistic
failure and correction, never the truth. Poses are the 7-vectors (x, y, z, qw, qx, qy, qz) of
demonstration streams (``Pose.to_array``); object boxes are full sizes in the object frame,
centred on its origin, as in ``ObservedDemo``.

The object tracker's error model, per object and frame (``dt`` = one frame):

* white noise of ``position_noise`` / ``rotation_noise`` (RMS) on every reported pose;
* an *exposure* ``occlusion * size_factor * nested_factor`` (how much of how small an object
  is hidden) and a *drive* ``max(exposure - occlusion_onset, 0)``: below the onset enough of the
  object is in view and the tracker holds on;
* a drift state (position offset and rotation vector) that grows, per unit of drive, by a
  slowly turning random velocity of ``drift_rate`` and by ``motion_lag`` of the object's own
  frame-to-frame motion (capped at all of it: a lost tracker stands still while the hand carries
  the object away), and decays towards zero with time constant ``recovery_time`` in proportion
  to the visible fraction (the particle filter re-acquires the object, but slowly);
* a supervisor who looks at every frame and, where the reported pose is off by more than the
  tolerance, puts it back on the truth (to within ``correction_noise``); the tracker continues
  from the corrected pose, so a still-hidden object drifts off again and needs another fix.

The lag is what bounds the correction rate the paper saw: a lost tracker falls behind by the
object's own motion, a few millimetres a frame, so the person fixes every few frames while the
object is carried, not every frame. Nested objects are different: their drive is large even at
rest (``nested_factor``, ``nested_occlusion``), so the random drift alone needs fixes nearly
every frame. The defaults were set on synthetic versions of the paper's eight tasks (a palm and
a finger sphere per hand, camera 0.9 m in front of and 0.6 m above the table, 30 Hz; mean over
20 seeds): reposition 0 %, pour cup 11.5 %, drop ball 15 %, stack bowl 0 %, arrange boxes 0 %,
stir and pour 25 %, place setting 5 %, unstack cups 65 % of frames corrected, so 5 of 8 tasks
need corrections — the paper: 5 of 8, small hidden objects 11.6-31.4 %, unstack 64 %. The
numbers depend on how much the hand hides (hand spheres a fifth smaller: pour cup 7 %, unstack
58 %; a fifth larger: stack bowl 3 %, place setting 8 %), so a demonstrator with another hand
model should measure them again.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass, fields

import cv2
import numpy as np
from scipy.signal import lfilter

from lfd_bench.geometry import (
    pose_stream,
    quat_angle,
    quat_conj,
    quat_mul,
    quat_to_rotvec,
    quats_to_matrices,
    rotvec_to_quat,
)

__all__ = [
    "TrackerConfig",
    "TrackingResult",
    "box_surface_distance",
    "hand_contact_signals",
    "hand_point_counts",
    "nearest_hand_distance",
    "HAND_MASK_IOU",
    "HAND_MASK",
    "HandMaskNoise",
    "mask_iou",
    "object_size_factor",
    "occlusion_fraction",
    "track_objects",
    "track_wrists",
]


# --------------------------------------------------------------------------------------------
# Configuration
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TrackerConfig:
    """Error model of the demonstration trackers and of the person who corrects them.

    Noise values are RMS magnitudes of the 3-D error (per-axis standard deviation = value /
    sqrt(3)), so "2 mm of noise" means a typical reported position is about 2 mm off.
    """

    frame_rate: float = 30.0
    """Frames per second of the RGB-D video (the paper's ASUS Xtion records at 30 Hz); used when
    no timestamps are given, and it sets the time step of drift and decay."""

    position_noise: float = 0.002
    """Metres (RMS) of per-frame jitter on a tracked object's position, visible or not."""

    rotation_noise: float = math.radians(1.0)
    """Radians (RMS) of per-frame jitter on a tracked object's orientation."""

    drift_rate: float = 0.10
    """Metres per second, per unit of drive, the tracker wanders off a hidden object at rest:
    the RMS speed of a random velocity that turns over ``drift_correlation_time``."""

    rotation_drift_rate: float = 0.5
    """Radians per second, per unit of drive, the tracked orientation wanders off."""

    motion_lag: float = 8.0
    """Fraction, per unit of drive, of a hidden object's per-frame motion (translation and
    rotation) the tracker fails to follow, capped at 1 (the tracker then stands still): a
    hidden object carried by the hand is left behind. Large, so that an object past the onset
    is soon lost outright, as a particle filter is."""

    drift_correlation_time: float = 0.5
    """Seconds over which the drift velocity's direction decorrelates: a lost particle filter
    slides one way for a while rather than jittering about the truth."""

    recovery_time: float = 2.0
    """Seconds of the exponential decay of the drift once the object is visible again: the
    tracker re-locks onto a visible object, but slowly, so part of the error outlives the
    occlusion."""

    reference_size: float = 0.08
    """Object size (m, geometric mean of the box extents) at which drift is neither amplified
    nor damped: about a hand-sized object, the kind the paper found hard."""

    size_exponent: float = 2.0
    """Power of ``reference_size / object_size`` in the size factor. 1 is the plain length
    ratio; 2 (the default) the ratio of visible areas: the particle filter's evidence is the
    number of object points in view, which goes with area, so a half-hidden box still has
    many times the points of a half-hidden ball."""

    max_size_factor: float = 3.0
    """Cap on the size factor, so a thin tool's factor stays finite."""

    occlusion_onset: float = 0.10
    """Exposure (occlusion x size factor x nested factor) up to which the tracker holds on: a
    particle filter keeps an object while enough of it is in view, so a large object under a
    hand, or a small one barely touched, does not drift at all. Drift grows with the exposure
    beyond this."""

    nested_factor: float = 13.0
    """Drift multiplier while an object sits inside or under another (stacked cups): the
    tracker cannot tell which of two alike, overlapping models a point belongs to."""

    nested_occlusion: float = 0.6
    """Occlusion a nested object has at least, even with no hand near: the other object hides
    most of it, and its points are claimed by the other model."""

    wrist_position_noise: float = 0.005
    """Metres (RMS) of per-frame jitter on the skeleton tracker's wrist positions."""

    wrist_rotation_noise: float = math.radians(3.0)
    """Radians (RMS) of per-frame jitter on the wrist orientations."""

    glitch_rate: float = 0.0013
    """Probability per frame and arm that a skeleton glitch starts (the wrist jumps to a wrong
    place). With ~190-frame two-arm demos this gives a glitch in about 3 of 8 demos, as in the
    paper."""

    glitch_magnitude: float = 0.10
    """Typical size (m) of a skeleton jump; each glitch draws uniformly from 0.5x to 1.5x."""

    glitch_max_frames: int = 4
    """A glitch lasts 1 to this many frames (the paper: skeleton fixes of 1-4 frames)."""

    position_tolerance: float = 0.02
    """Metres of error at which the supervising person corrects a frame (an offset visible in
    the overlay of model and point cloud)."""

    nested_position_tolerance: float = 0.005
    """Metres of error at which the person corrects a *nested* object's frame: two nested cups
    are 3.5 cm apart, so a 2 cm slip swaps them; the paper's supervisor fixed the unstack-cups
    track in 74 of 116 frames, i.e. kept it pinned (our reading)."""

    rotation_tolerance: float = math.radians(10.0)
    """Radians of orientation error at which the person corrects a frame."""

    correction_noise: float = 0.001
    """Metres (RMS) by which a hand-aligned pose misses the truth (clipped to half the
    tolerance, so a corrected frame is always within tolerance)."""

    correction_rotation_noise: float = math.radians(1.0)
    """Radians (RMS) by which a hand-aligned orientation misses the truth (clipped likewise)."""

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Raise ``ValueError`` naming the field if any value is outside its valid range."""
        positive = {"frame_rate", "drift_correlation_time", "recovery_time", "reference_size"}
        positive |= {"position_tolerance", "nested_position_tolerance", "rotation_tolerance"}
        at_least_one = {"max_size_factor", "nested_factor"}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "glitch_max_frames":
                if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                    raise ValueError(f"glitch_max_frames must be an int >= 1, got {value!r}")
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
                raise ValueError(f"{f.name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"{f.name} must be finite, got {value!r}")
            if f.name in positive and value <= 0:
                raise ValueError(f"{f.name} must be > 0, got {value!r}")
            if f.name in at_least_one and value < 1:
                raise ValueError(f"{f.name} must be >= 1, got {value!r}")
            if value < 0:
                raise ValueError(f"{f.name} must be >= 0, got {value!r}")
        for name in ("nested_occlusion", "glitch_rate"):
            if getattr(self, name) > 1:
                raise ValueError(f"{name} must be in [0, 1], got {getattr(self, name)!r}")
        if self.rotation_tolerance > math.pi:
            raise ValueError(f"rotation_tolerance must be <= pi, got {self.rotation_tolerance!r}")

    @property
    def dt(self) -> float:
        """Seconds per frame."""
        return 1.0 / self.frame_rate


def _gaussian(rng: np.random.Generator, shape: tuple[int, ...], rms: float) -> np.ndarray:
    """3-vectors (last axis) whose error magnitude has RMS ``rms``."""
    return rng.normal(0.0, rms / math.sqrt(3.0), size=(*shape, 3))


def _clip_norm(v: np.ndarray, limit: float) -> np.ndarray:
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return v * np.minimum(1.0, limit / np.maximum(norm, 1e-300))


# --------------------------------------------------------------------------------------------
# Occlusion by the hand
# --------------------------------------------------------------------------------------------


def _box_face_samples(
    extent: np.ndarray, per_edge: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points (S, 3), outward normals (S, 3) and areas (S,) of a grid on each face of a box."""
    half = np.asarray(extent, dtype=float) / 2.0
    cells = (np.arange(per_edge) + 0.5) / per_edge * 2.0 - 1.0  # cell centres in (-1, 1)
    u, v = (g.ravel() for g in np.meshgrid(cells, cells, indexing="ij"))
    points, normals, areas = [], [], []
    for axis in range(3):
        a, b = (axis + 1) % 3, (axis + 2) % 3
        for sign in (-1.0, 1.0):
            p = np.zeros((u.size, 3))
            p[:, axis] = sign * half[axis]
            p[:, a] = u * half[a]
            p[:, b] = v * half[b]
            n = np.zeros((u.size, 3))
            n[:, axis] = sign
            points.append(p)
            normals.append(n)
            areas.append(np.full(u.size, 4.0 * half[a] * half[b] / u.size))
    return np.concatenate(points), np.concatenate(normals), np.concatenate(areas)


def occlusion_fraction(
    hand_centres: np.ndarray,
    object_poses: np.ndarray,
    extent: np.ndarray,
    camera_pos: np.ndarray,
    hand_radius: float | np.ndarray = 0.05,
    samples_per_edge: int = 5,
) -> np.ndarray:
    """(T,) fraction of the object's apparent surface the hand hides from the camera.

    The hand is taken as spheres (a palm sphere per hand, optionally more for fingers) rather
    than as its point cloud: a sphere-versus-sight-line test is exact, costs T x S x H distance
    computations instead of rasterising clouds, and is as good as the hand mask it would stand
    in for. The object is its box; on each face a ``samples_per_edge``-square grid is laid, the
    faces turned towards the camera are kept, and each sample is weighted by its area times
    the cosine to the camera (its share of the projected silhouette). A sample is hidden when
    the segment from it to the camera passes through a hand sphere — which includes a sample
    inside the sphere: a small object held in the hand is enclosed by it and counts as hidden.

    ``hand_centres`` is (T, 3) or (T, H, 3); rows with NaN (hand not seen) hide nothing.
    ``hand_radius`` is one radius or one per sphere (H,). ``object_poses`` is (T, 7),
    ``extent`` the box's full size (3,) and ``camera_pos`` the camera's world position (3,).
    """
    poses = pose_stream(object_poses, "object_poses")
    centres = np.asarray(hand_centres, dtype=float)
    if centres.ndim == 2:
        centres = centres[:, None, :]
    if centres.ndim != 3 or centres.shape[0] != poses.shape[0] or centres.shape[2] != 3:
        raise ValueError(
            f"hand_centres must be (T, 3) or (T, H, 3) with T = {poses.shape[0]}, "
            f"got shape {np.shape(hand_centres)}"
        )
    radius = np.broadcast_to(np.asarray(hand_radius, dtype=float), (centres.shape[1],))
    camera = np.asarray(camera_pos, dtype=float).reshape(3)
    local, normals, areas = _box_face_samples(np.asarray(extent, dtype=float), samples_per_edge)

    rot = quats_to_matrices(poses[:, 3:])  # (T, 3, 3)
    points = poses[:, None, :3] + np.einsum("tij,sj->tsi", rot, local)  # (T, S, 3)
    world_normals = np.einsum("tij,sj->tsi", rot, normals)
    to_camera = camera - points  # (T, S, 3)
    length = np.linalg.norm(to_camera, axis=-1)
    cosine = np.sum(world_normals * to_camera, axis=-1) / np.maximum(length, 1e-12)
    weight = np.where(cosine > 0.0, cosine, 0.0) * areas  # back faces weigh nothing

    # closest point on each sight segment to each sphere centre: (T, S, H)
    rel = centres[:, None, :, :] - points[:, :, None, :]
    along = np.einsum("tshk,tsk->tsh", rel, to_camera) / np.maximum(length**2, 1e-24)[..., None]
    along = np.clip(along, 0.0, 1.0)
    closest = points[:, :, None, :] + along[..., None] * to_camera[:, :, None, :]
    dist = np.linalg.norm(closest - centres[:, None, :, :], axis=-1)
    hidden = np.any(dist < radius, axis=-1)  # NaN centres compare False: they hide nothing

    total = weight.sum(axis=1)
    return np.where(total > 0, (weight * hidden).sum(axis=1) / np.maximum(total, 1e-300), 0.0)


# --------------------------------------------------------------------------------------------
# Object tracking with a supervising person
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TrackingResult:
    """Tracked object streams of one demonstration, before and after the person's corrections.

    ``perceived`` is what the program synthesis gets. ``raw`` is, per frame, what the tracker
    reported before the person looked at that frame (it continues from earlier corrections;
    run with infinite tolerances for a never-corrected tracker). ``corrected`` marks the frames
    the person fixed, per object. Errors are of ``perceived`` against the truth.
    """

    perceived: dict[str, np.ndarray]
    raw: dict[str, np.ndarray]
    corrected: dict[str, np.ndarray]
    position_error: dict[str, np.ndarray]
    rotation_error: dict[str, np.ndarray]

    @property
    def n_frames(self) -> int:
        return int(next(iter(self.perceived.values())).shape[0]) if self.perceived else 0

    @property
    def counts(self) -> dict[str, int]:
        """Corrected frames per object."""
        return {k: int(v.sum()) for k, v in self.corrected.items()}

    @property
    def frames_corrected(self) -> int:
        """Frames in which at least one object was corrected: the paper's §VII-C measure."""
        if not self.corrected:
            return 0
        return int(np.any(np.stack(list(self.corrected.values())), axis=0).sum())

    @property
    def corrected_fraction(self) -> float:
        """``frames_corrected`` over the number of frames."""
        return self.frames_corrected / self.n_frames if self.n_frames else 0.0


def object_size_factor(extent: np.ndarray, cfg: TrackerConfig) -> float:
    """Drift multiplier for an object's size: ``(reference_size / size) ** size_exponent``,
    capped at ``max_size_factor``.

    Size is the geometric mean of the box extents, so a thin long tool counts as small (few
    points to track, easily covered by fingers) and a flat large plate as large.
    """
    extent = np.asarray(extent, dtype=float)
    if extent.shape != (3,) or np.any(extent <= 0) or not np.all(np.isfinite(extent)):
        raise ValueError(f"extent must be three positive sizes, got {extent!r}")
    size = float(np.prod(extent) ** (1.0 / 3.0))
    return min((cfg.reference_size / size) ** cfg.size_exponent, cfg.max_size_factor)


def _per_frame(value: object, n: int, name: str, dtype: type) -> np.ndarray:
    arr = np.asarray(value, dtype=dtype)
    if arr.ndim == 0:
        arr = np.full(n, arr, dtype=dtype)
    if arr.shape != (n,):
        raise ValueError(f"{name} must be a scalar or ({n},), got shape {arr.shape}")
    return arr


def _time_steps(t: np.ndarray | None, n: int, cfg: TrackerConfig) -> np.ndarray:
    """(T,) seconds since the previous frame (the first entry is unused)."""
    if t is None:
        return np.full(n, cfg.dt)
    t = np.asarray(t, dtype=float)
    if t.shape != (n,) or (n > 1 and np.any(np.diff(t) <= 0)):
        raise ValueError(f"t must be ({n},) strictly increasing timestamps")
    return np.concatenate([[cfg.dt], np.diff(t)])


def _track_one(
    truth: np.ndarray,
    extent: np.ndarray,
    occlusion: np.ndarray,
    nested: np.ndarray,
    check_rotation: bool | str,
    dts: np.ndarray,
    cfg: TrackerConfig,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Raw and perceived (T, 7) streams and the corrected mask of one object.

    ``check_rotation`` is True (the person checks the whole orientation), False (not at all:
    a ball), or ``"tilt"`` (only the tilt of the object's axis: a cup turned about its own axis
    looks the same, a tipped cup does not)."""
    n = truth.shape[0]
    axes = quats_to_matrices(truth[:, 3:])[:, :, 2] if check_rotation == "tilt" else None
    occ = np.where(nested, np.maximum(occlusion, cfg.nested_occlusion), occlusion)
    exposure = occ * object_size_factor(extent, cfg) * np.where(nested, cfg.nested_factor, 1.0)
    drive = np.maximum(exposure - cfg.occlusion_onset, 0.0)

    # Every random draw up front (fixed order and count), so the loop is pure arithmetic.
    rho = math.exp(-cfg.dt / cfg.drift_correlation_time)
    # Unit-variance AR(1) drift directions (position, rotation), started in their stationary
    # distribution; the correlation uses the nominal frame period.
    white = rng.normal(size=(2, n, 3))
    start = rng.normal(size=(2, 1, 3))
    direction, _ = lfilter([math.sqrt(1 - rho * rho)], [1.0, -rho], white, axis=1, zi=rho * start)
    pos_noise = _gaussian(rng, (n,), cfg.position_noise)
    rot_noise = _gaussian(rng, (n,), cfg.rotation_noise)
    fix_pos = _clip_norm(_gaussian(rng, (n,), cfg.correction_noise), cfg.position_tolerance / 2)
    fix_rot = _clip_norm(
        _gaussian(rng, (n,), cfg.correction_rotation_noise), cfg.rotation_tolerance / 2
    )

    # Frame-to-frame motion of the true object (world frame), which a hidden object's tracker
    # partly misses.
    step_pos = np.diff(truth[:, :3], axis=0, prepend=truth[:1, :3])
    step_rot = quat_to_rotvec(quat_mul(truth[:, 3:], quat_conj(np.roll(truth[:, 3:], 1, 0))))
    step_rot[0] = 0.0
    lag = np.minimum(cfg.motion_lag * drive, 1.0)[:, None]
    scale = (drive * dts / math.sqrt(3.0))[:, None]
    grow_pos = scale * cfg.drift_rate * direction[0] - lag * step_pos
    grow_rot = scale * cfg.rotation_drift_rate * direction[1] - lag * step_rot
    decay = np.exp(-(1.0 - np.minimum(occ, 1.0)) * dts / cfg.recovery_time)

    raw_pos, raw_rot = np.empty((n, 3)), np.empty((n, 3))
    out_pos, out_rot = np.empty((n, 3)), np.empty((n, 3))
    corrected = np.zeros(n, dtype=bool)
    tol_p, tol_r = cfg.position_tolerance, cfg.rotation_tolerance
    # The person aligned the models to the first frame (the paper's initialisation): frame 0
    # starts on the truth to within the alignment error and is not counted as a correction.
    drift_p, drift_r = fix_pos[0].copy(), fix_rot[0].copy()
    raw_pos[0] = out_pos[0] = drift_p
    raw_rot[0] = out_rot[0] = drift_r
    for k in range(1, n):  # sequential: a correction resets the state the next frame grows from
        drift_p = drift_p * decay[k] + grow_pos[k]
        drift_r = drift_r * decay[k] + grow_rot[k]
        rep_p = drift_p + pos_noise[k]
        rep_r = drift_r + rot_noise[k]
        raw_pos[k], raw_rot[k] = rep_p, rep_r
        tol_k = cfg.nested_position_tolerance if nested[k] else tol_p
        rot_err = rep_r
        if axes is not None:  # the turn about the object's own axis is invisible: ignore it
            rot_err = rep_r - np.dot(rep_r, axes[k]) * axes[k]
        off = math.hypot(*rep_p) > tol_k or (bool(check_rotation) and math.hypot(*rot_err) > tol_r)
        if off:
            corrected[k] = True
            drift_p, drift_r = fix_pos[k].copy(), fix_rot[k].copy()
            rep_p, rep_r = drift_p, drift_r
        out_pos[k], out_rot[k] = rep_p, rep_r

    def compose(dp: np.ndarray, dr: np.ndarray) -> np.ndarray:
        quat = quat_mul(rotvec_to_quat(dr), truth[:, 3:])
        quat *= np.where(quat[:, :1] < 0, -1.0, 1.0)
        return np.concatenate([truth[:, :3] + dp, quat], axis=1)

    return compose(raw_pos, raw_rot), compose(out_pos, out_rot), corrected


def track_objects(
    true_poses: Mapping[str, np.ndarray],
    extents: Mapping[str, np.ndarray],
    occlusion: Mapping[str, np.ndarray] | None = None,
    nested: Mapping[str, bool | np.ndarray] | None = None,
    cfg: TrackerConfig | None = None,
    rng: np.random.Generator | None = None,
    *,
    t: np.ndarray | None = None,
    free_rotation: Collection[str] = (),
    axial: Collection[str] = (),
) -> TrackingResult:
    """Perceived object streams: the drifting tracker, supervised and corrected by a person.

    ``true_poses`` are the simulated (T, 7) streams; ``extents`` the full box sizes (3,).
    ``occlusion`` gives per object the (T,) fraction hidden by the hand (see
    :func:`occlusion_fraction`; missing = always visible). ``nested`` marks objects inside or
    under another, for the whole demo (bool) or per frame ((T,) bool); missing = not nested.
    ``t`` are the frame timestamps (default: ``cfg.frame_rate``). Objects in ``free_rotation``
    have no observable orientation (a ball): the person judges their position only, as the
    paper's tracker "cannot correctly determine its orientation". Objects in ``axial`` are
    round about their own axis (a cup): the person checks the axis' tilt, not the turn about it.

    Each object draws from its own child of ``rng`` (children in sorted name order), so the same
    seed gives the same result bit for bit. ``rng`` is required: there is no hidden seed.
    """
    if rng is None:
        raise ValueError("track_objects needs an explicit np.random.Generator")
    cfg = cfg or TrackerConfig()
    occlusion = occlusion or {}
    nested = nested or {}
    names = sorted(true_poses)
    unknown = (set(occlusion) | set(nested) | set(free_rotation) | set(axial)) - set(names)
    if unknown:
        raise ValueError(f"unknown objects {sorted(unknown)}; tracked: {', '.join(names)}")
    if set(extents) < set(names):
        raise ValueError(f"extents missing for {sorted(set(names) - set(extents))}")
    streams = {k: pose_stream(true_poses[k], f"true_poses[{k!r}]") for k in names}
    lengths = {v.shape[0] for v in streams.values()}
    if len(lengths) > 1:
        raise ValueError(f"all pose streams must have the same length, got {sorted(lengths)}")
    n = lengths.pop() if lengths else 0
    dts = _time_steps(t, n, cfg)

    result: dict[str, dict[str, np.ndarray]] = {"perceived": {}, "raw": {}, "corrected": {}}
    errors: dict[str, dict[str, np.ndarray]] = {"position": {}, "rotation": {}}
    for name, child in zip(names, rng.spawn(len(names)), strict=True):
        occ = _per_frame(occlusion.get(name, 0.0), n, f"occlusion[{name!r}]", float)
        if np.any(~np.isfinite(occ)) or np.any((occ < 0) | (occ > 1)):
            raise ValueError(f"occlusion[{name!r}] must lie in [0, 1]")
        nest = _per_frame(nested.get(name, False), n, f"nested[{name!r}]", bool)
        raw, perceived, corrected = _track_one(
            streams[name],
            np.asarray(extents[name], dtype=float),
            occ,
            nest,
            False if name in free_rotation else ("tilt" if name in axial else True),
            dts,
            cfg,
            child,
        )
        result["raw"][name], result["perceived"][name] = raw, perceived
        result["corrected"][name] = corrected
        errors["position"][name] = np.linalg.norm(perceived[:, :3] - streams[name][:, :3], axis=1)
        errors["rotation"][name] = quat_angle(perceived[:, 3:], streams[name][:, 3:])
    return TrackingResult(
        perceived=result["perceived"],
        raw=result["raw"],
        corrected=result["corrected"],
        position_error=errors["position"],
        rotation_error=errors["rotation"],
    )


# --------------------------------------------------------------------------------------------
# Skeleton (wrist) tracking
# --------------------------------------------------------------------------------------------


def track_wrists(
    true_wrists: Mapping[str, np.ndarray],
    cfg: TrackerConfig | None = None,
    rng: np.random.Generator | None = None,
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Perceived wrist streams and, per arm, the (T,) mask of frames the person corrected.

    The skeleton tracker is modelled per frame: white noise of ``wrist_position_noise`` /
    ``wrist_rotation_noise``, plus rare glitches (probability ``glitch_rate`` per frame) that
    displace the wrist by about ``glitch_magnitude`` for 1-``glitch_max_frames`` frames. A frame
    whose error exceeds the correction tolerance is put back on the truth (to within the
    correction noise) — in practice only glitch frames, since the noise is well inside it.
    """
    if rng is None:
        raise ValueError("track_wrists needs an explicit np.random.Generator")
    cfg = cfg or TrackerConfig()
    perceived: dict[str, np.ndarray] = {}
    corrected: dict[str, np.ndarray] = {}
    arms = sorted(true_wrists)
    for arm, child in zip(arms, rng.spawn(len(arms)), strict=True):
        truth = pose_stream(true_wrists[arm], f"true_wrists[{arm!r}]")
        n = truth.shape[0]
        dp = _gaussian(child, (n,), cfg.wrist_position_noise)
        dr = _gaussian(child, (n,), cfg.wrist_rotation_noise)
        starts = np.flatnonzero(child.random(n) < cfg.glitch_rate)
        lengths = child.integers(1, cfg.glitch_max_frames + 1, size=starts.size)
        jumps = child.normal(size=(starts.size, 3))
        jumps *= (cfg.glitch_magnitude * child.uniform(0.5, 1.5, starts.size))[:, None] / (
            np.linalg.norm(jumps, axis=1, keepdims=True) + 1e-300
        )
        glitch = np.zeros((n, 3))
        for start, length, jump in zip(starts, lengths, jumps, strict=True):
            glitch[start : start + length] = jump  # a later glitch overrides an overlapping one
        dp += glitch
        fix_p = _clip_norm(_gaussian(child, (n,), cfg.correction_noise), cfg.position_tolerance / 2)
        fix_r = _clip_norm(
            _gaussian(child, (n,), cfg.correction_rotation_noise), cfg.rotation_tolerance / 2
        )
        off = (np.linalg.norm(dp, axis=1) > cfg.position_tolerance) | (
            np.linalg.norm(dr, axis=1) > cfg.rotation_tolerance
        )
        dp = np.where(off[:, None], fix_p, dp)
        dr = np.where(off[:, None], fix_r, dr)
        quat = quat_mul(rotvec_to_quat(dr), truth[:, 3:])
        quat *= np.where(quat[:, :1] < 0, -1.0, 1.0)
        perceived[arm] = np.concatenate([truth[:, :3] + dp, quat], axis=1)
        corrected[arm] = off
    return perceived, corrected


# --------------------------------------------------------------------------------------------
# Hand points and contact signals
# --------------------------------------------------------------------------------------------


def _points(points: np.ndarray, name: str) -> np.ndarray:
    arr = np.asarray(points, dtype=float)
    if arr.ndim != 3 or arr.shape[2] != 3:
        raise ValueError(f"{name} must be (T, N, 3) points, got shape {arr.shape}")
    return arr


def box_surface_distance(
    points: np.ndarray, object_poses: np.ndarray, extent: np.ndarray
) -> np.ndarray:
    """(T, N) unsigned distance of each point to the surface of the object's box (NaN stays NaN).

    Unsigned, because a hand point "inside" an object is a segmentation error on the object's
    own surface (object pixels labelled hand), and it is exactly as close to the surface as it
    is deep. Pass the *tracked* poses, as the paper does (hand pixels against the tracked model):
    then tracker error shows in contact detection as it would on the real system.
    """
    pts = _points(points, "points")
    poses = pose_stream(object_poses, "object_poses")
    if poses.shape[0] != pts.shape[0]:
        raise ValueError(f"object_poses has {poses.shape[0]} frames, points {pts.shape[0]}")
    half = np.asarray(extent, dtype=float).reshape(3) / 2.0
    rot = quats_to_matrices(poses[:, 3:])
    local = np.einsum("tji,tnj->tni", rot, pts - poses[:, None, :3])  # R^T (p - c)
    q = np.abs(local) - half
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
    inside = np.minimum(np.max(q, axis=-1), 0.0)
    return np.abs(outside + inside)


def hand_point_counts(
    hand_points: np.ndarray,
    object_poses: np.ndarray,
    extent: np.ndarray,
    radius: float = 0.005,
) -> np.ndarray:
    """(T,) number of hand points within ``radius`` of the object's surface (NaN rows ignored).

    The paper's touch signal: the hand is in contact when this reaches a threshold (80 points at
    5 mm in the authors' code).
    """
    return _counts_within(box_surface_distance(hand_points, object_poses, extent), radius)


def nearest_hand_distance(
    hand_points: np.ndarray, object_poses: np.ndarray, extent: np.ndarray
) -> np.ndarray:
    """(T,) distance of the nearest hand point to the object's surface; inf with no points.

    The release signal: a held object is let go once this exceeds 12.5 mm (and the wrist is
    away from it).
    """
    return _nearest(box_surface_distance(hand_points, object_poses, extent))


def hand_contact_signals(
    hand_points: np.ndarray,
    object_poses: np.ndarray,
    extent: np.ndarray,
    radius: float = 0.005,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`hand_point_counts` and :func:`nearest_hand_distance` from one computation of the
    distances (the costly part: every hand point of every frame, 1-2 s for a demonstration)."""
    dist = box_surface_distance(hand_points, object_poses, extent)
    return _counts_within(dist, radius), _nearest(dist)


def _counts_within(dist: np.ndarray, radius: float) -> np.ndarray:
    return np.sum(dist <= radius, axis=1)


def _nearest(dist: np.ndarray) -> np.ndarray:
    return np.min(np.where(np.isnan(dist), np.inf, dist), axis=1, initial=np.inf)


HAND_MASK_IOU = (0.6646, 0.7264)
"""The OIP paper's hand segmentation IOU (seeds/001, §IV-C): 66.46 % from the network, 72.64 %
after a 3x3 erosion. :class:`HandMaskNoise`'s defaults are set to land between the two."""


@dataclass(frozen=True)
class HandMaskNoise:
    """Error model of a per-pixel hand segmentation, calibrated to the paper's IOU.

    A segmentation network's mask is right in the middle of the hand and wrong at its outline,
    in smooth bulges and bites rather than in single pixels (its output is upsampled from a
    coarse map, which "tended to lose fine details like fingers", seeds/001 §IV-C). Modelled on
    the signed distance to the true outline: a pixel is labelled hand where that distance plus
    a smooth random field (white noise blurred by ``correlation_px``, scaled to ``jitter_px``
    RMS) is positive, then a morphological opening with a ``detail_px`` square removes what is
    thinner than that (fingers seen edge-on). The field's amplitude is in pixels, so, as for a
    real network, the IOU falls for a hand seen smaller. ``jitter_px`` = 8 was set on the
    observed demonstrations of the oip suite (640x480 head camera, hands ~0.6-0.9 m away):
    mean IOU over frames with a visible hand about 0.70, between the paper's 66 % and 73 %
    (measured per demonstration by ``hand_mask_iou`` in its meta; ``tests/test_tracking.py``
    checks the band).
    """

    jitter_px: float = 8.0
    correlation_px: float = 4.0
    detail_px: int = 3

    def __post_init__(self) -> None:
        if self.jitter_px < 0 or self.correlation_px <= 0 or self.detail_px < 1:
            raise ValueError("need jitter_px >= 0, correlation_px > 0 and detail_px >= 1")

    def apply(self, mask: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The segmentation's (H, W) bool mask for the true hand ``mask``."""
        truth = np.asarray(mask, dtype=bool)
        if not truth.any():
            return truth.copy()
        pad = int(np.ceil(3 * self.jitter_px + self.detail_px)) + 1
        rows, cols = np.nonzero(truth)
        r0, r1 = max(rows.min() - pad, 0), min(rows.max() + pad + 1, truth.shape[0])
        c0, c1 = max(cols.min() - pad, 0), min(cols.max() + pad + 1, truth.shape[1])
        crop = truth[r0:r1, c0:c1].astype(np.uint8)
        inside = cv2.distanceTransform(crop, cv2.DIST_L2, 5)
        outside = cv2.distanceTransform(1 - crop, cv2.DIST_L2, 5)
        signed = inside - outside
        white = rng.normal(0.0, 1.0, crop.shape).astype(np.float32)
        field = cv2.GaussianBlur(white, (0, 0), self.correlation_px)
        field *= self.jitter_px / max(float(field.std()), 1e-12)
        labelled = (signed + field > 0).astype(np.uint8)
        if self.detail_px > 1:
            kernel = np.ones((self.detail_px, self.detail_px), np.uint8)
            labelled = cv2.morphologyEx(labelled, cv2.MORPH_OPEN, kernel)
        out = np.zeros_like(truth)
        out[r0:r1, c0:c1] = labelled.astype(bool)
        return out


HAND_MASK = HandMaskNoise()
"""The default segmentation error (frozen, so safe to share)."""


def mask_iou(predicted: np.ndarray, truth: np.ndarray) -> float:
    """Intersection over union of two masks (NaN when both are empty), the paper's measure."""
    union = np.logical_or(predicted, truth).sum()
    if union == 0:
        return float("nan")
    return float(np.logical_and(predicted, truth).sum() / union)
