"""Printed labels for feature-based object recognition: deterministic procedural textures.

``find_object_2d`` (the recogniser Cui et al. 2024 use with their Kinect2, §5.2) learns an object
from a picture of it and finds it again by matching local image features. Flat-coloured blocks
have no features to match, so the keyframe blocks carry a printed label on their top face, and
the label's picture is the template (:mod:`lfd_bench.perception.features`).

A label here is a light background strewn with overlapping filled shapes (circles, triangles and
quadrilaterals) in saturated colours, drawn from a seeded generator. Why this pattern: feature
detectors (SIFT, ORB) fire on corners and blobs, so many sharp-cornered shapes of mixed size give
keypoints at several scales; random placement makes the label look different after any turn
(the homography then fixes the object's heading) and makes two labels of different seeds share
almost no descriptors (a cube is told from a cylinder by its label alone). The shapes are sized
so that most stay several pixels across when the 4 cm label spans ~50 px of the head camera.

The PNGs in ``assets/objects/textures/`` are this module's output, committed so that a model can
be compiled without running it; ``python -m lfd_bench.perception.textures`` rewrites them, and
``tests/test_features.py`` checks the shipped pixels equal the generator's.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

LABELS: dict[str, int] = {"kf_cube": 8, "kf_cylinder": 20}
"""Asset stem -> seed of its label (``assets/objects/textures/<stem>.png``). Seeds differ a lot
in how many features survive at ~50 px: these two were picked from seeds 1-29 as the two with
the most RANSAC inliers when each label, shrunk to 48 px, turned, blurred and noised as the
head camera's image is, was matched against its own template (means 18 and 20 of six views,
the worst seed 4)."""

PIXELS = 128
"""Side of a label image: ~2.5 texels per camera pixel at the head camera, so the rendered
label is not aliased, and a PNG of a few kB."""

SHAPES = 14
"""Shapes per label: enough that a 4 cm label gives a few dozen keypoints at ~50 px."""


def label_image(seed: int, pixels: int = PIXELS, shapes: int = SHAPES) -> np.ndarray:
    """The label of ``seed``: a ``pixels`` x ``pixels`` x 3 uint8 RGB image, the same on every
    machine (integer drawing by OpenCV, no anti-aliasing, coordinates from a seeded generator)."""
    rng = np.random.default_rng(seed)
    image = np.full((pixels, pixels, 3), 235, dtype=np.uint8)
    for _ in range(shapes):
        # Half the shapes near black, half saturated colours: detectors work on the grey image,
        # where a saturated colour on the light ground is only mid-grey, so the dark ones give
        # the strong corners and the colours tell overlapping shapes apart.
        if rng.random() < 0.5:
            channels = rng.integers(0, 70, size=3)
        else:
            channels = rng.permutation(
                [rng.integers(0, 60), rng.integers(150, 256), rng.integers(0, 256)]
            )
        colour = tuple(int(c) for c in channels)
        centre = rng.uniform(0.08, 0.92, size=2) * pixels
        radius = rng.uniform(0.09, 0.22) * pixels
        kind = int(rng.choice(3, p=[0.2, 0.4, 0.4]))  # mostly cornered shapes: corners are features
        if kind == 0:
            cv2.circle(image, tuple(int(v) for v in centre), int(radius), colour, -1, cv2.LINE_8)
            continue
        corners = 3 if kind == 1 else 4
        angles = np.sort(rng.uniform(0, 2 * np.pi, size=corners))
        radii = radius * rng.uniform(0.6, 1.3, size=corners)
        points = centre + np.column_stack([np.cos(angles), np.sin(angles)]) * radii[:, None]
        cv2.fillPoly(image, [np.round(points).astype(np.int32)], colour, cv2.LINE_8)
    cv2.rectangle(image, (0, 0), (pixels - 1, pixels - 1), (20, 20, 20), max(1, pixels // 32))
    return image


def texture_dir() -> Path:
    """Where the shipped label PNGs live."""
    from lfd_bench._resources import data_dir

    return data_dir("assets") / "objects" / "textures"


def write_labels(directory: Path | None = None) -> list[Path]:
    """Write every label of ``LABELS`` as ``<stem>.png`` into ``directory`` (default: the
    shipped ``assets/objects/textures``); returns the paths written."""
    directory = directory if directory is not None else texture_dir()
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for stem, seed in LABELS.items():
        path = directory / f"{stem}.png"
        if not cv2.imwrite(str(path), cv2.cvtColor(label_image(seed), cv2.COLOR_RGB2BGR)):
            raise OSError(f"could not write {path}")
        written.append(path)
    return written


if __name__ == "__main__":
    for written_path in write_labels():
        print(written_path)
