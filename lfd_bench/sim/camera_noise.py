"""The error of a real colour camera: a noisy, slightly blurred image and an imperfect calibration.

MuJoCo renders a perfect image from a camera whose pose is read exactly from the MJCF. A real
marker-based system has neither:

* **Image noise and blur** (:class:`ImageNoise`). Defocus and a little motion blur a real image
  by about a pixel; a Gaussian point-spread function of ``blur_px`` (0.7 px) stands for both.
  The sensor then adds shot and read noise, a few grey levels at indoor exposure; modelled as
  additive Gaussian noise of ``noise_grey`` (3 of 255) per channel. Both matter to ArUco: the
  detector thresholds the image and refines the corners to sub-pixel precision on the
  gradients, so noise and blur move the corners and with them the PnP pose, most for small,
  distant markers.
* **Extrinsic calibration error** (:class:`CalibrationError`). The camera's pose in the robot's
  frame comes from a hand-eye (here eye-to-hand) calibration, which is accurate to a few
  millimetres and a few tenths of a degree, not exactly: Tsai and Lenz (1989, "A new technique
  for fully autonomous and efficient 3D robotics hand/eye calibration", IEEE Trans. Robotics
  and Automation 5(3), §V) analyse how the error grows with measurement noise and the spread
  of calibration motions, and later comparisons of hand-eye solvers on real robots (e.g. Ali,
  Suominen, Gotchev and Ruiz Morales 2019, "Methods for simultaneous robot-world-hand-eye
  calibration: a comparative study", Sensors 19(12), §5) report errors of that order. The
  error is a fixed rigid offset of the camera frame, drawn once per run (every trial of a run
  uses the same, badly or well calibrated, camera): ``translation_m`` (2 mm) and
  ``rotation_deg`` (0.2 degrees) are RMS magnitudes of the 3-D offset. At a metre, 0.2 degrees
  moves a seen object by 3.5 mm, the size of error that can tip a pour.

Every draw comes from an explicit ``numpy.random.Generator``.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from lfd_bench.geometry import Pose, rotvec_to_quat

__all__ = ["CALIBRATION", "IMAGE_NOISE", "CalibrationError", "ImageNoise"]


@dataclass(frozen=True)
class ImageNoise:
    """Gaussian blur then Gaussian sensor noise on an 8-bit image (see the module docstring)."""

    blur_px: float = 0.7
    """Standard deviation (px) of the Gaussian point-spread function (defocus, motion)."""
    noise_grey: float = 3.0
    """Standard deviation (grey levels of 255) of the additive sensor noise, per channel."""

    def __post_init__(self) -> None:
        if self.blur_px < 0 or self.noise_grey < 0:
            raise ValueError("blur_px and noise_grey must be >= 0")

    def apply(self, image: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The image a real camera would give of the rendered ``image`` (uint8, same shape)."""
        out = np.asarray(image, dtype=np.float32)
        if self.blur_px > 0:
            out = cv2.GaussianBlur(out, (0, 0), sigmaX=self.blur_px, sigmaY=self.blur_px)
        if self.noise_grey > 0:
            out = out + rng.normal(0.0, self.noise_grey, out.shape).astype(np.float32)
        return np.clip(np.rint(out), 0, 255).astype(np.uint8)


@dataclass(frozen=True)
class CalibrationError:
    """A rigid error of a camera's calibrated pose (RMS magnitudes; see the module docstring)."""

    translation_m: float = 0.002
    rotation_deg: float = 0.2

    def __post_init__(self) -> None:
        if self.translation_m < 0 or self.rotation_deg < 0:
            raise ValueError("translation_m and rotation_deg must be >= 0")

    def draw(self, rng: np.random.Generator) -> Pose:
        """An offset of the camera frame (in the camera frame): believed = true @ offset."""
        shift = rng.normal(0.0, self.translation_m / np.sqrt(3.0), 3)
        turn = rng.normal(0.0, np.deg2rad(self.rotation_deg) / np.sqrt(3.0), 3)
        return Pose(shift, rotvec_to_quat(turn))

    @staticmethod
    def believed(
        cam_R: np.ndarray, cam_p: np.ndarray, offset: Pose
    ) -> tuple[np.ndarray, np.ndarray]:
        """The extrinsics ``(R_world_cam, p_world_cam)`` the calibration claims, given the true
        ones and the ``offset`` drawn by :meth:`draw`."""
        believed = Pose.from_matrix(np.asarray(cam_R), np.asarray(cam_p)) @ offset
        return believed.rotation, believed.pos


CALIBRATION_STREAM = 0xCA1
"""Second entry of the seed of a run's calibration error: ``[calibration_seed, this]``."""


def run_calibration_offset(
    calibration: CalibrationError | None, calibration_seed: int | None
) -> Pose | None:
    """The run's calibration error, drawn from ``calibration_seed`` (the run's master seed), so
    every trial of a run sees the world through the same miscalibrated camera; ``None`` when
    there is no error model or no run seed (the caller then draws one per localisation)."""
    if calibration is None or calibration_seed is None:
        return None
    return calibration.draw(np.random.default_rng([calibration_seed, CALIBRATION_STREAM]))


IMAGE_NOISE = ImageNoise()
"""The default image error (frozen, so safe to share as a default argument)."""
CALIBRATION = CalibrationError()
"""The default calibration error model."""
