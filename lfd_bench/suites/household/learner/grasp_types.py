"""Which of Cutkosky's 16 grasps the person used, from glove angles and fingertip contacts.

Two classifiers share the 16-type output space. :class:`CalibratedClassifier` is the one the
analysis uses for the suite's glove person: the nearest grasp recorded in the wearer's own
calibration session (:mod:`.grasp_calibration`; Ehrenmann et al. 2002, §3, after Friedrich et
al. 1999: classifiers trained on recorded grasps). It can only name the types the session
recorded. :func:`classify`, below, is the fallback for records no calibration session can be
made for: hand-written prototypes, which this hand's real postures do not match (3 of 70 grasps
of the lay-table and unpack-groceries demonstrations of seeds 1-10 named right by them, against
69 of 70 by the calibrated classifier; scripted_demos/household/grasp_accuracy.py).

The prototype classifier:

Ehrenmann et al. (2002), §4: "The mapping engine accepts 16 different power and precision grasps
of Cutkosky's grasp hierarchy". The paper does not say how it classifies them; this module is our
honest, simple classifier: each type has a prototype posture (per-finger flexion, thumb
opposition and flexion, finger spread, palm arch) and a fingertip contact pattern, written by us
from the descriptions and drawings in Cutkosky (1989), "On grasp choice, grasp models, and the
design of hands for manufacturing tasks", IEEE Trans. Robotics and Automation 5(3), Fig. 4:

* power prismatic (1-5): the fingers wrap, more for smaller diameters; the adducted-thumb grasp
  keeps the thumb along the index; the light-tool grasp has the index less curled;
* precision prismatic (6-9): fingertips oppose the thumb, fingers little flexed, the unused
  fingers curled out of the way (so they touch nothing);
* circular (10-14): fingers spread around the object, more for disks; the tripod uses thumb,
  index and middle;
* platform (15): flat hand, the object lies on the fingers; lateral pinch (16): the thumb's pad
  presses the side of the index (its fingertip pad touches nothing).

The flexion levels (0 open, 1 fully flexed) are scaled by the joints' approximate active ranges
(:data:`FULL_FLEXION_RAD`). A measured grasp is the mean smoothed glove angles over the static
grasp phase and the set of fingertips pressing more than :data:`CONTACT_N`. The distance is the
RMS angle difference plus :data:`CONTACT_WEIGHT_RAD` per mismatched fingertip (not for the
wrapping power grasps, :data:`WRAPS`, whose pads may or may not touch). It will confuse
neighbours (small vs medium wrap, thumb-3 vs thumb-4 finger): :func:`confusion` shows how much.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from lfd_bench.suites.household.streams import CUTKOSKY, FINGERS, GLOVE_JOINTS

CONTACT_N = 0.3
"""A fingertip touches the object when its mean force over the static grasp exceeds this (a
third of the contact onset :data:`~.segmentation.FORCE_ON_N`, well above FSR noise)."""
CONTACT_WEIGHT_RAD = 0.12
"""Distance added per fingertip whose contact disagrees with the prototype: about 7 degrees of
RMS posture difference (our choice: the contact pattern separates the precision types whose
postures are close, without overruling a clearly different posture)."""

FULL_FLEXION_RAD = {
    "mcp": 1.57, "pip": 1.75, "dip": 1.40,
    "thumb_cmc_rot": 1.2, "thumb_cmc_flex": 0.8, "thumb_mcp": 0.9, "thumb_ip": 1.3,
    "thumb_index_abd": 1.0, "finger_abd": 0.35, "palm_arch": 0.5,
}  # fmt: skip
"""Approximate active ranges (rad) a level of 1 means: finger MCP 90, PIP 100, DIP 80 degrees
(the usual clinical ranges of motion, approx.); thumb CMC opposition about 70, CMC flexion 45,
MCP 50, IP 75 degrees; spread between neighbouring fingers about 20 degrees, thumb-index 57."""


@dataclass(frozen=True)
class Prototype:
    """A grasp type's posture levels and fingertip contacts.

    ``flex``: index, middle, ring, little flexion levels (0-1); ``thumb_rot``/``thumb_flex``:
    thumb opposition and flexion levels; ``spread``: finger spread level; ``arch``: palm arch
    level; ``contacts``: FINGERS order."""

    flex: tuple[float, float, float, float]
    thumb_rot: float
    thumb_flex: float
    spread: float
    arch: float
    contacts: tuple[bool, bool, bool, bool, bool]


_ALL = (True, True, True, True, True)
PROTOTYPES: dict[str, Prototype] = {
    "large_diameter": Prototype((0.45, 0.45, 0.45, 0.45), 0.6, 0.4, 0.2, 0.3, _ALL),
    "small_diameter": Prototype((0.85, 0.85, 0.85, 0.85), 0.5, 0.7, 0.1, 0.5, _ALL),
    "medium_wrap": Prototype((0.65, 0.65, 0.65, 0.65), 0.3, 0.5, 0.15, 0.4, _ALL),
    "adducted_thumb": Prototype((0.7, 0.7, 0.7, 0.7), 0.05, 0.2, 0.1, 0.3,
                                (False, True, True, True, True)),
    "light_tool": Prototype((0.45, 0.75, 0.75, 0.75), 0.3, 0.3, 0.1, 0.3, _ALL),
    "thumb_4_finger": Prototype((0.3, 0.3, 0.3, 0.3), 0.9, 0.3, 0.15, 0.2, _ALL),
    "thumb_3_finger": Prototype((0.35, 0.35, 0.35, 0.8), 0.9, 0.35, 0.15, 0.2,
                                (True, True, True, True, False)),
    "thumb_2_finger": Prototype((0.4, 0.4, 0.8, 0.8), 0.9, 0.4, 0.1, 0.2,
                                (True, True, True, False, False)),
    "thumb_index": Prototype((0.45, 0.8, 0.8, 0.8), 0.85, 0.45, 0.1, 0.2,
                             (True, True, False, False, False)),
    "power_disk": Prototype((0.4, 0.4, 0.4, 0.4), 0.8, 0.3, 0.9, 0.4, _ALL),
    "power_sphere": Prototype((0.55, 0.55, 0.55, 0.55), 0.8, 0.45, 0.6, 0.5, _ALL),
    "precision_disk": Prototype((0.25, 0.25, 0.25, 0.25), 1.0, 0.25, 1.0, 0.2, _ALL),
    "precision_sphere": Prototype((0.35, 0.35, 0.35, 0.35), 0.95, 0.35, 0.6, 0.3, _ALL),
    "tripod": Prototype((0.45, 0.45, 0.75, 0.75), 0.95, 0.4, 0.4, 0.2,
                        (True, True, True, False, False)),
    "platform": Prototype((0.05, 0.05, 0.05, 0.05), 0.0, 0.05, 0.1, 0.0,
                          (False, True, True, True, True)),
    "lateral_pinch": Prototype((0.6, 0.75, 0.75, 0.75), 0.1, 0.2, 0.05, 0.1,
                               (True, False, False, False, False)),
}  # fmt: skip
assert tuple(PROTOTYPES) == CUTKOSKY

USED = [i for i, n in enumerate(GLOVE_JOINTS) if n != "wrist_flex"]
"""Glove columns compared (wrist flexion says how the hand is held, not how it grasps)."""


def prototype_angles(name: str) -> np.ndarray:
    """The 22 glove angles (rad, GLOVE_JOINTS order) of a grasp type's prototype."""
    p = PROTOTYPES[name]
    r = FULL_FLEXION_RAD
    a: dict[str, float] = {
        "thumb_cmc_rot": p.thumb_rot * r["thumb_cmc_rot"],
        "thumb_cmc_flex": p.thumb_flex * r["thumb_cmc_flex"],
        "thumb_mcp": p.thumb_flex * r["thumb_mcp"],
        "thumb_ip": p.thumb_flex * r["thumb_ip"],
        "thumb_index_abd": (0.3 + 0.7 * p.thumb_rot) * r["thumb_index_abd"] * 0.8,
        "palm_arch": p.arch * r["palm_arch"],
        "wrist_flex": 0.0,
    }
    for finger, level in zip(FINGERS[1:], p.flex, strict=True):
        for joint in ("mcp", "pip", "dip"):
            a[f"{finger}_{joint}"] = level * r[joint]
    for pair in ("index_middle_abd", "middle_ring_abd", "ring_little_abd"):
        a[pair] = p.spread * r["finger_abd"]
    return np.array([a[n] for n in GLOVE_JOINTS])


WRAPS = frozenset(CUTKOSKY[:5] + ("power_disk", "power_sphere"))
"""Cutkosky's power prismatic (1-5) and power circular (10-11) grasps: the object is held by the
palm and the fingers' inner surfaces, and whether the fingertip pads touch it too depends on its
size (Cutkosky 1989: power grasps are "characterized by large areas of contact between the
grasped object and the surfaces of the fingers and palm"). Their contact pattern is not
compared; the posture decides among them and against the precision grasps, whose contact
patterns are what the fingertips do."""

_PROTO = np.stack([prototype_angles(n) for n in CUTKOSKY])
_CONTACTS = np.array([PROTOTYPES[n].contacts for n in CUTKOSKY], dtype=bool)
_COMPARED = np.array([n not in WRAPS for n in CUTKOSKY])


@dataclass(frozen=True)
class Classified:
    """A classification: the chosen type, its distance, and every type's distance (CUTKOSKY
    order; infinite for a type the classifier cannot choose) so that a caller sees how close
    the runner-up was; ``source`` says what it compared with ("prototypes": the hand-written
    ones above; "calibration": a calibration session's recorded grasps)."""

    grasp_type: str
    distance: float
    distances: tuple[float, ...]
    source: str = "prototypes"

    @property
    def margin(self) -> float:
        """Runner-up distance minus the chosen one (small: an uncertain decision)."""
        d = sorted(self.distances)
        return d[1] - d[0]


def posture_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """RMS difference (rad) of the compared glove angles (:data:`USED`) between ``a`` (..., 22)
    and ``b`` (22,)."""
    return np.sqrt(np.mean((np.asarray(a)[..., USED] - np.asarray(b)[USED]) ** 2, axis=-1))


def contact_pattern(mean_forces: np.ndarray) -> np.ndarray:
    """(5,) bool: the fingertips pressing more than :data:`CONTACT_N`."""
    return np.asarray(mean_forces, dtype=float) > CONTACT_N


def classify(mean_angles: np.ndarray, contacts: np.ndarray) -> Classified:
    """Nearest prototype to the mean static-grasp glove angles (22,) and contact pattern (5,)."""
    a = np.asarray(mean_angles, dtype=float)
    c = np.asarray(contacts, dtype=bool)
    if a.shape != (len(GLOVE_JOINTS),) or c.shape != (len(FINGERS),):
        raise ValueError(f"classify needs (22,) angles and (5,) contacts, got {a.shape}, {c.shape}")
    rms = np.sqrt(np.mean((_PROTO[:, USED] - a[USED]) ** 2, axis=1))
    d = rms + CONTACT_WEIGHT_RAD * np.sum(_CONTACTS != c, axis=1) * _COMPARED
    k = int(np.argmin(d))
    return Classified(CUTKOSKY[k], float(d[k]), tuple(float(x) for x in d))


CALIBRATED_CONTACT_WEIGHT_RAD = 0.02
"""Distance added per disagreeing fingertip by the calibrated classifier: about one degree of
RMS posture, a tie-breaker only. This hand's fingertip contacts in a wrap change from grasp to
grasp of one type (calibration seed 1: a bottle held by thumb and little finger pads, a flask
by the thumb alone; the task's glass by the four fingers, the can by the thumb), while the
postures of the four calibrated types lie 20-40 degrees RMS apart: at :data:`CONTACT_WEIGHT_RAD`
the four mismatching pads of a glass outweighed its posture and made it a power sphere (lay-table
seeds 1-5, 5 of 5)."""


@dataclass(frozen=True)
class Sample:
    """One recorded, labelled grasp of a calibration session: the type the person was asked
    for, the mean static-grasp glove angles (22,) and fingertip contacts (5,), and the object."""

    grasp_type: str
    angles: np.ndarray
    contacts: np.ndarray
    obj: str = ""


@dataclass(frozen=True)
class CalibratedClassifier:
    """Nearest recorded grasp of the wearer's calibration session (Ehrenmann et al. 2002, §3:
    classifiers trained on recorded grasps, after Friedrich et al. 1999).

    Why nearest neighbour: a session holds a few grasps per type (:mod:`.grasp_calibration`:
    four), too few for a per-class covariance, and one type is formed differently on different
    objects (a wrap round a bottle curls the fingers evenly, round a carton's corners the MCPs
    flex and the PIPs stay straight): a class mean would sit between the two and match neither.
    The distance is the RMS glove-angle difference (:func:`posture_distance`) plus
    :data:`CALIBRATED_CONTACT_WEIGHT_RAD` per fingertip whose contact disagrees. A type with
    no recorded sample has an infinite distance: it stays in the 16-type output space but is
    never chosen (only calibrated types are reachable). ``seed`` names the session."""

    samples: tuple[Sample, ...]
    seed: int | None = None

    def __post_init__(self) -> None:
        if not self.samples:
            raise ValueError("a calibrated classifier needs at least one recorded grasp")
        for s in self.samples:
            if s.grasp_type not in CUTKOSKY:
                raise ValueError(
                    f"unknown grasp type {s.grasp_type!r}; valid: {', '.join(CUTKOSKY)}"
                )

    @property
    def covered(self) -> tuple[str, ...]:
        """The types the session recorded (CUTKOSKY order): the only ones it can choose."""
        have = {s.grasp_type for s in self.samples}
        return tuple(n for n in CUTKOSKY if n in have)

    def counts(self) -> dict[str, int]:
        """Recorded samples per covered type."""
        out = dict.fromkeys(self.covered, 0)
        for s in self.samples:
            out[s.grasp_type] += 1
        return out

    def classify(self, mean_angles: np.ndarray, contacts: np.ndarray) -> Classified:
        """The type of the nearest recorded grasp to the mean static-grasp glove angles (22,)
        and contact pattern (5,)."""
        a = np.asarray(mean_angles, dtype=float)
        c = np.asarray(contacts, dtype=bool)
        if a.shape != (len(GLOVE_JOINTS),) or c.shape != (len(FINGERS),):
            raise ValueError(
                f"classify needs (22,) angles and (5,) contacts, got {a.shape}, {c.shape}"
            )
        d = np.full(len(CUTKOSKY), np.inf)
        for s in self.samples:
            k = CUTKOSKY.index(s.grasp_type)
            dist = float(posture_distance(s.angles, a))
            mismatch = int(np.sum(np.asarray(s.contacts, dtype=bool) != c))
            dist += CALIBRATED_CONTACT_WEIGHT_RAD * mismatch
            d[k] = min(d[k], dist)
        k = int(np.argmin(d))
        return Classified(CUTKOSKY[k], float(d[k]), tuple(float(x) for x in d), "calibration")


class GraspClassifier(Protocol):
    """Anything that names a grasp type from mean glove angles and a contact pattern."""

    def classify(self, mean_angles: np.ndarray, contacts: np.ndarray) -> Classified: ...


class PrototypeClassifier:
    """:func:`classify` as a :class:`GraspClassifier` (no calibration: the hand-written
    prototypes)."""

    def classify(self, mean_angles: np.ndarray, contacts: np.ndarray) -> Classified:
        return classify(mean_angles, contacts)


PROTOTYPE_CLASSIFIER = PrototypeClassifier()


def confusion(pred: Sequence[str], truth: Sequence[str]) -> np.ndarray:
    """(16, 16) counts, row = true type, column = predicted type, both in CUTKOSKY order."""
    if len(pred) != len(truth):
        raise ValueError(
            f"confusion needs as many predictions ({len(pred)}) as truths ({len(truth)})"
        )
    index = {n: i for i, n in enumerate(CUTKOSKY)}
    m = np.zeros((len(CUTKOSKY), len(CUTKOSKY)), dtype=int)
    for p, t in zip(pred, truth, strict=True):
        if p not in index or t not in index:
            bad = p if p not in index else t
            raise ValueError(f"unknown grasp type {bad!r}; valid: {', '.join(CUTKOSKY)}")
        m[index[t], index[p]] += 1
    return m


def confusion_listing(m: np.ndarray) -> str:
    """The non-zero rows of a confusion matrix, one line per true type: ``true: pred xN, ...``."""
    lines = []
    for i, name in enumerate(CUTKOSKY):
        if m[i].sum():
            cells = ", ".join(f"{CUTKOSKY[j]} x{m[i, j]}" for j in np.nonzero(m[i])[0])
            lines.append(f"{name}: {cells}")
    return "\n".join(lines)
