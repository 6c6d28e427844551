"""What the demonstration's sensors make of the truth: published error models, one per sensor.

Ehrenmann et al. (2002), §3 and Fig. 1: a data glove, a magnetic tracker on the hand, force
sensors on the fingertips and an active camera head with view-based object recognition, each
time-stamped into one record. Each model here takes the true signal on the simulation's clock and
returns what the sensor reports at its own rate (:mod:`.streams` for the rates and orders):

* :func:`glove` - a CyberGlove-class 22-sensor glove;
* :func:`tracker` - a Polhemus FASTRAK-class magnetic tracker with its room's static field
  distortion (:class:`FieldDistortion`, drawn once per room and seed);
* :func:`fingertip_forces` - force-sensing resistors on the five fingertip pads;
* :func:`camera_hand` and :func:`camera_objects` - the camera head's hand position and its
  view-based object recognition, with frames missing where the hand hides an object or the hand
  is out of view.

Each model draws from its own generator, so changing one sensor's noise changes nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfd_bench.geometry import quat_mul, rotvec_to_quat

# -- data glove ---------------------------------------------------------------------------------

GLOVE_RESOLUTION_DEG = 0.5
"""Sensor resolution: CyberGlove 22-sensor model, < 1 deg (Immersion/Virtual Technologies
CyberGlove reference manual; Kessler, Hodges and Walker 1995, ACM TOCHI 2(3): 0.5 deg)."""
GLOVE_NOISE_DEG = 0.3
"""White noise per sample (deg): Kessler et al. (1995) report sub-degree sample-to-sample
jitter with the hand held still."""
GLOVE_OFFSET_DEG = 3.0
"""Per-wearing offset, one draw per sensor and demonstration (deg, standard deviation): the
glove sits differently each time it is put on; Dipietro, Sabatini and Dario (2008), IEEE Trans.
SMC-C 38(4), §III: re-donning errors of a few degrees, hence re-calibration per user."""
GLOVE_DRIFT_DEG_PER_MIN = 0.5
"""Slow drift (deg per minute, standard deviation of each sensor's rate): bend sensors creep
as the glove warms on the hand (Dipietro et al. 2008, §III; Kessler et al. 1995 re-calibrated
within sessions for it)."""


def glove(
    t_truth: np.ndarray, angles: np.ndarray, t_out: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """Glove readings (T_out, 22) rad at ``t_out`` from true angles (T, 22) on ``t_truth``."""
    true = _resample(t_truth, angles, t_out)
    n = true.shape[1]
    offset = np.radians(rng.normal(0.0, GLOVE_OFFSET_DEG, n))
    drift = np.radians(rng.normal(0.0, GLOVE_DRIFT_DEG_PER_MIN, n)) / 60.0
    noise = np.radians(rng.normal(0.0, GLOVE_NOISE_DEG, true.shape))
    out = true + offset + np.outer(t_out - t_out[0], drift) + noise
    step = np.radians(GLOVE_RESOLUTION_DEG)
    return np.round(out / step) * step


# -- magnetic tracker -----------------------------------------------------------------------------

TRACKER_NOISE_M = 0.0008
"""Position noise (m RMS per sample): Polhemus FASTRAK specification, 0.03 in (0.76 mm) RMS
static accuracy near the transmitter."""
TRACKER_NOISE_DEG = 0.15
"""Orientation noise (deg RMS per sample): Polhemus FASTRAK specification, 0.15 deg RMS."""
NEAR_RANGE_M = 1.2
"""Within this distance of the transmitter the calibrated distortion stays below
:data:`NEAR_ERROR_M` and :data:`NEAR_ERROR_DEG` (Day, Murdoch and Dumas 2000, 'Calibration of
position and angular data from a magnetic tracking device', J. Biomech. 33(8): errors below
1.2 cm and 1.2 deg up to 1.2 m from a standard transmitter, up to 5 cm and 4 deg farther)."""
NEAR_ERROR_M = 0.012
NEAR_ERROR_DEG = 1.2
FAR_ERROR_M = 0.05
FAR_ERROR_DEG = 4.0
FAR_RANGE_M = 2.0
"""Distance (m) by which the distortion has grown to :data:`FAR_ERROR_M` (Day et al. 2000
measured out to about 2 m)."""
FIELD_WAVELENGTH_M = (0.4, 1.2)
"""Spatial wavelengths of the distortion (m): metal in furniture and walls bends the field
smoothly over tens of centimetres (Day et al. 2000 fit it with low-order polynomials)."""


@dataclass(frozen=True)
class FieldDistortion:
    """The room's static magnetic field distortion: a smooth, repeatable function of position.

    A sum of random plane waves (wave vectors with wavelengths in :data:`FIELD_WAVELENGTH_M`),
    scaled by an envelope of the distance from the transmitter so that its magnitude is at most
    :data:`NEAR_ERROR_M` / :data:`NEAR_ERROR_DEG` within :data:`NEAR_RANGE_M` and grows to
    :data:`FAR_ERROR_M` / :data:`FAR_ERROR_DEG` by :data:`FAR_RANGE_M`. Drawn once per room and
    seed (:meth:`draw`): the same place always reads the same error, as Day et al. (2000) found.
    """

    transmitter: np.ndarray
    k: np.ndarray
    """(W, 3) wave vectors (rad/m)."""
    phase: np.ndarray
    """(W,) phases."""
    amp_pos: np.ndarray
    """(W, 3) unit-scale amplitudes of the position error."""
    amp_rot: np.ndarray
    """(W, 3) unit-scale amplitudes of the rotation error (rotation vector)."""

    @staticmethod
    def draw(transmitter: np.ndarray, rng: np.random.Generator, waves: int = 6) -> FieldDistortion:
        direction = rng.normal(size=(waves, 3))
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        wavelength = rng.uniform(*FIELD_WAVELENGTH_M, waves)
        k = direction * (2 * np.pi / wavelength)[:, None]
        phase = rng.uniform(0.0, 2 * np.pi, waves)
        # A sum of W unit waves has RMS sqrt(W/2) per axis; the envelope is for the peak, so
        # the unit field is scaled to an RMS of 1/2.5 of it (peaks near 1).
        scale = 1.0 / (2.5 * np.sqrt(waves / 2))
        amp_pos = rng.normal(size=(waves, 3)) * scale / np.sqrt(3)
        amp_rot = rng.normal(size=(waves, 3)) * scale / np.sqrt(3)
        return FieldDistortion(np.asarray(transmitter, float), k, phase, amp_pos, amp_rot)

    def _envelope(self, pos: np.ndarray, near: float, far: float) -> np.ndarray:
        r = np.linalg.norm(pos - self.transmitter, axis=-1)
        u = np.clip((r - NEAR_RANGE_M) / (FAR_RANGE_M - NEAR_RANGE_M), 0.0, 1.0)
        inside = near * np.clip(r / NEAR_RANGE_M, 0.0, 1.0) ** 2
        return np.where(r <= NEAR_RANGE_M, inside, near + (far - near) * u * u * (3 - 2 * u))

    def error(self, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Position error (N, 3) m and rotation-vector error (N, 3) rad at positions (N, 3)."""
        pos = np.atleast_2d(pos)
        waves = np.sin(pos @ self.k.T + self.phase)  # (N, W)
        unit_p = waves @ self.amp_pos
        unit_r = waves @ self.amp_rot
        env_p = self._envelope(pos, NEAR_ERROR_M, FAR_ERROR_M)[:, None]
        env_r = self._envelope(pos, np.radians(NEAR_ERROR_DEG), np.radians(FAR_ERROR_DEG))
        return unit_p * env_p, unit_r * env_r[:, None]


def tracker(
    t_truth: np.ndarray,
    poses: np.ndarray,
    t_out: np.ndarray,
    field: FieldDistortion,
    rng: np.random.Generator,
) -> np.ndarray:
    """Tracker readings (T_out, 7) of the receiver's true poses (T, 7): the field distortion at
    the receiver's place, then white noise."""
    pos = _resample(t_truth, poses[:, :3], t_out)
    quat = _resample_quat(t_truth, poses[:, 3:], t_out)
    dp, dr = field.error(pos)
    pos = pos + dp + rng.normal(0.0, TRACKER_NOISE_M / np.sqrt(3), pos.shape)
    noise = rng.normal(0.0, np.radians(TRACKER_NOISE_DEG) / np.sqrt(3), pos.shape)
    quat = quat_mul(rotvec_to_quat(dr + noise), quat)
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    quat *= np.where(quat[:, :1] < 0, -1.0, 1.0)
    return np.concatenate([pos, quat], axis=1)


# -- fingertip force-sensing resistors -------------------------------------------------------------

FSR_SATURATION_N = (10.0, 20.0)
"""Where each sensor saturates (N), one draw per sensor: Interlink FSR 400-series integration
guide, force sensitivity range about 0.2-20 N; with a fingertip's curved pad the upper end is
reached sooner."""
FSR_THRESHOLD_N = 0.2
"""Below this the resistance is off the scale: the reading is 0 (Interlink guide: about 0.2 N
turn-on force)."""
FSR_HYSTERESIS = 0.10
"""Average hysteresis, (R_unloading - R_loading)/R_loading: +10 % (Interlink guide)."""
FSR_DRIFT_PER_DECADE = 0.05
"""Drift under constant load: < 5 % per decade of time (Interlink guide, 1 kg for 35 days);
taken as 5 % per decade of seconds loaded."""
FSR_REPEATABILITY = 0.02
"""Part-to-part and reading-to-reading repeatability: +-2 % (Interlink guide), here a gain
error per sensor and demonstration."""
FSR_NOISE_N = 0.05
"""Electronic noise of the reading (N, standard deviation)."""
FSR_TAU_S = 1.0
"""Time constant of the creep's logarithm (s)."""


def fingertip_forces(
    t_truth: np.ndarray, normal: np.ndarray, t_out: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """FSR readings (T_out, 5) N from the true normal forces on the pads (T, 5).

    The reading is calibrated to newtons with the sensor's nominal curve, so what remains is
    the real part's deviations from it: a saturating response (the conductance of an FSR
    grows about linearly with force until the polymer is fully compressed, so the calibrated
    reading bends over towards the saturation force: ``F_sat tanh(F / F_sat)``), hysteresis (up
    to 10 % more on unloading than on loading at the same force), creep under a held load (5 % per
    decade of seconds), a per-sensor gain error, the turn-on threshold and noise.
    """
    f = np.clip(_resample(t_truth, normal, t_out), 0.0, None)
    n_t, n_f = f.shape
    sat = rng.uniform(*FSR_SATURATION_N, n_f)
    gain = 1.0 + rng.normal(0.0, FSR_REPEATABILITY, n_f)
    dt = np.diff(t_out, prepend=t_out[0])
    out = np.zeros_like(f)
    peak = np.zeros(n_f)
    loaded = np.zeros(n_f)
    for k in range(n_t):
        fk = f[k]
        # Hysteresis: once unloading from a peak, the reading stays up to 10 % high, most at
        # half the peak (the loop's widest point), none at the peak and at zero.
        peak = np.where(fk > peak, fk, np.where(fk < FSR_THRESHOLD_N, 0.0, peak))
        frac = np.where(peak > 0, fk / np.maximum(peak, 1e-9), 0.0)
        hyst = 1.0 + FSR_HYSTERESIS * 4 * frac * (1 - frac)
        loaded = np.where(fk > FSR_THRESHOLD_N, loaded + dt[k], 0.0)
        creep = 1.0 + FSR_DRIFT_PER_DECADE * np.log10(1.0 + loaded / FSR_TAU_S)
        out[k] = sat * np.tanh(gain * fk * hyst * creep / sat)
    out += rng.normal(0.0, FSR_NOISE_N, out.shape)
    out[f < FSR_THRESHOLD_N] = 0.0
    return np.clip(out, 0.0, sat)


# -- camera head ---------------------------------------------------------------------------------

CAMERA_HAND_NOISE_M = 0.006
"""The camera head's hand position (m, standard deviation per axis): stereo skin-colour
tracking at 1-2 m, a few mm to about 1 cm (Ehrenmann et al. 2002, §3 and their ref. [7], which
fuses it with the tracker because of it)."""
CAMERA_OBJECT_NOISE_M = 0.002
"""View-based object recognition (m per axis): mm-level poses at table distance (§3, ref. [5])."""
CAMERA_OBJECT_NOISE_DEG = 1.0
"""... and about a degree in orientation."""
CAMERA_FOV_DEG = 60.0
"""Full field of view of the head's cameras (deg), pointed at the work area."""
HAND_OCCLUSION_M = 0.06
"""The hand occludes whatever lies within this distance of the camera's ray to it (the palm and
curled fingers seen from 1-2 m)."""


def in_view(points: np.ndarray, camera: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Whether each point (N, 3) lies within the camera's field of view."""
    axis = (target - camera) / np.linalg.norm(target - camera)
    rays = points - camera
    cos = rays @ axis / np.maximum(np.linalg.norm(rays, axis=1), 1e-9)
    return cos > np.cos(np.radians(CAMERA_FOV_DEG / 2))


def occluded(objects: np.ndarray, hand: np.ndarray, camera: np.ndarray) -> np.ndarray:
    """Whether the hand (N, K, 3: palm and fingertip points) hides each object point (N, 3):
    some hand point lies within :data:`HAND_OCCLUSION_M` of the camera's ray to the object and
    in front of it."""
    ray = objects - camera
    length = np.linalg.norm(ray, axis=1)
    unit = ray / np.maximum(length, 1e-9)[:, None]
    rel = hand - camera
    along = np.einsum("nkj,nj->nk", rel, unit)
    perp = np.linalg.norm(rel - along[..., None] * unit[:, None, :], axis=-1)
    hides = (perp < HAND_OCCLUSION_M) & (along > 0) & (along < length[:, None] - 0.02)
    return hides.any(axis=1)


def camera_hand(
    t_truth: np.ndarray,
    wrist: np.ndarray,
    t_out: np.ndarray,
    camera: np.ndarray,
    target: np.ndarray,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray]:
    """The camera head's wrist positions: (timestamps, (T', 3)) at the frames the hand is in
    view."""
    pos = _resample(t_truth, wrist[:, :3], t_out)
    seen = in_view(pos, camera, target)
    noisy = pos + rng.normal(0.0, CAMERA_HAND_NOISE_M, pos.shape)
    return t_out[seen], noisy[seen]


def camera_object(
    t_truth: np.ndarray,
    pose: np.ndarray,
    hand_points: np.ndarray,
    t_out: np.ndarray,
    camera: np.ndarray,
    target: np.ndarray,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray]:
    """Recognised poses of one object: (timestamps, (T', 7)) at the frames it is seen (in view
    and not hidden by the hand, ``hand_points`` (T, K, 3) on ``t_truth``)."""
    pos = _resample(t_truth, pose[:, :3], t_out)
    quat = _resample_quat(t_truth, pose[:, 3:], t_out)
    k = np.clip(np.searchsorted(t_truth, t_out), 0, len(t_truth) - 1)
    seen = in_view(pos, camera, target) & ~occluded(pos, hand_points[k], camera)
    pos = pos + rng.normal(0.0, CAMERA_OBJECT_NOISE_M, pos.shape)
    rot = rng.normal(0.0, np.radians(CAMERA_OBJECT_NOISE_DEG) / np.sqrt(3), pos.shape)
    quat = quat_mul(rotvec_to_quat(rot), quat)
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    quat *= np.where(quat[:, :1] < 0, -1.0, 1.0)
    return t_out[seen], np.concatenate([pos, quat], axis=1)[seen]


# -- resampling ---------------------------------------------------------------------------------


def clock(duration: float, hz: float) -> np.ndarray:
    """A sensor's sample times from 0 up to ``duration`` at ``hz``."""
    return np.arange(0.0, duration + 1e-9, 1.0 / hz)


def _resample(t: np.ndarray, x: np.ndarray, t_out: np.ndarray) -> np.ndarray:
    """Sample-and-hold of (T, D) values at ``t_out`` (a sensor reads the latest state)."""
    k = np.clip(np.searchsorted(t, t_out, side="right") - 1, 0, len(t) - 1)
    return np.asarray(x, dtype=float)[k]


def _resample_quat(t: np.ndarray, q: np.ndarray, t_out: np.ndarray) -> np.ndarray:
    return _resample(t, q, t_out)
