"""Grasp mapping: from the person's fingertips and forces to a Barrett hand's posture and pose.

Ehrenmann et al. (2002), §4, Figs. 4-6, eq. 1. Only the fingers enclosed in the grasp are used
("the symbolic representation of performed grasps include information about inclosed fingers"):
here the fingertips that press (:data:`~.grasp_types.CONTACT_N`) during the static grasp, else
the recognised type's prototype contacts.

1. The grasp plane E: least squares through the enclosed fingertips (the smallest singular
   vector of the centred points; with two fingertips the line's plane containing the palm
   normal), and G, their centre of gravity (Fig. 4).
2. Finger forces: "For prismatic grasps all finger forces are assumed to act against the
   thumb" (Fig. 5): each finger's force along its fingertip-to-thumb direction in E, the thumb's
   towards the other fingertips' centre; "for circular grasps the direction of forces are
   assumed to act against the finger tip's center of gravity G" (Fig. 6). Each is scaled by
   the fingertip's measured force.
3. The degree of force coupling Dc(i, j) = F_i . F_j / (|F_i| |F_j|) (eq. 1).
4. Virtual fingers (Arbib, Iberall and Lyons 1985): the enclosed fingers are split into two or
   three groups, every partition enumerated (n <= 5: at most 25 of them), keeping the one with
   the largest within-group coupling minus between-group coupling (our objective: the paper
   names Arbib's method without a formula; this one rewards fingers pushing together and
   opposing fingers apart, so four fingers against the thumb is two groups, a tripod three).
5. Robot fingers (Barrett: F3 opposite F1 and F2, which spread symmetrically): the group with
   the thumb is F3; with three groups the other two are F1 (the more radial) and F2, with two
   groups F1 and F2 act as one ("two arbitrary robot fingers are selected for being treated as
   one finger"). The spread is the mean angle between the F1/F2 forces and F3's opposite (0
   with two groups).
6. The hand pose. Precision grasps: the TCP at G, approaching along E's normal (pointing from
   the back of the hand into the object), the hand's +y from F1/F2 towards F3 ("the center of
   gravity G ... serves as reference point"). Power grasps: the robot palm at a fixed
   transform from the demonstrated palm (:data:`POWER_PALM_AXES`, no offset): "the robot's palm
   is positioned with a fixed tranformation with respect to this point".

The robot's frames are :mod:`lfd_bench.suites.household.robot`'s (z out of the palm, F3 on +y);
the human's are :mod:`lfd_bench.suites.household.human_hand`'s (x palmar, y radial, z distal).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from itertools import product
from typing import Any

import numpy as np

from lfd_bench.geometry import Pose, quat_to_mat
from lfd_bench.suites.household.learner.grasp_types import PROTOTYPES, contact_pattern
from lfd_bench.suites.household.streams import CIRCULAR, FINGERS, POWER

POWER_PALM_AXES = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
"""Robot palm axes (columns x, y, z) in the human palm frame for power grasps: the robot's z
(out of its palm) is the human palm's normal (x, palmar); its x the human's radial axis (y),
the axis of the handle or glass a power grip holds across the palm (Napier 1956: the object
lies obliquely across the palm, thumb side to little-finger side); its +y (towards F3) the
human's distal axis (z), so the Barrett's closing plane (its y-z plane: F3 against F1/F2) is
the plane the person's fingers curl in, round the object and not along it. The origins
coincide: the robot palm's centre goes where the demonstrated palm's centre was.

(Until 2026-12 robot +y was the human radial axis: a side wrap of the glass, radial axis up
along the glass, put the Barrett's F1 below the palm and F3 above it, and the straight
pre-shaped F1 struck the glass's front 12 cm before the grasp pose, 13.6 N at the touch and
19 N pushing it 8 cm along the counter; seed 7.)"""

PRECISION_POSTURE = {2: "precision", 3: "tripod"}
"""Barrett closing posture by number of virtual fingers for precision grasps (robot.py names)."""
POWER_POSTURE = {True: "circular", False: "prismatic"}
"""Barrett closing posture for power grasps, by whether the grasp is circular."""
PLATFORM_POSTURE = "open"
"""The platform grasp presses no fingertip against another: the flat hand (robot.py's open)."""


def fit_plane(
    points: np.ndarray, hint_normal: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares plane (unit normal, centre G) through (n, 3) points, n >= 2.

    With two points (or collinear ones) the plane is the one through their line whose normal
    is nearest ``hint_normal`` (the palm normal), so the result is defined. The normal's sign
    follows ``hint_normal`` where given."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        raise ValueError(f"fit_plane needs (n >= 2, 3) points, got {p.shape}")
    g = p.mean(axis=0)
    _, s, vt = np.linalg.svd(p - g)
    normal = vt[-1]
    degenerate = len(p) < 3 or s[1] < 1e-3 * max(s[0], 1e-12)
    if degenerate and hint_normal is not None:
        line = vt[0]
        h = np.asarray(hint_normal, dtype=float)
        off_line = h - np.dot(h, line) * line  # the normal nearest the hint that holds the line
        if np.linalg.norm(off_line) > 1e-9:
            normal = off_line / np.linalg.norm(off_line)
    if hint_normal is not None and np.dot(normal, hint_normal) < 0:
        normal = -normal
    return normal / np.linalg.norm(normal), g


def _in_plane(v: np.ndarray, normal: np.ndarray) -> np.ndarray:
    v = v - np.outer(v @ normal, normal) if v.ndim == 2 else v - (v @ normal) * normal
    return v


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.maximum(n, 1e-12)


def finger_forces(
    tips: np.ndarray,
    magnitudes: np.ndarray,
    fingers: Sequence[str],
    circular: bool,
    normal: np.ndarray,
    centre: np.ndarray,
) -> np.ndarray:
    """(n, 3) force vectors of the enclosed fingers (Figs. 5-6), in the plane E."""
    tips = np.asarray(tips, dtype=float)
    if circular or "thumb" not in fingers:
        d = _in_plane(centre - tips, normal)
    else:
        k = list(fingers).index("thumb")
        others = [i for i in range(len(fingers)) if i != k]
        d = _in_plane(tips[k] - tips, normal)
        d[k] = _in_plane(tips[others].mean(axis=0) - tips[k], normal)
    return _unit(d) * np.maximum(np.asarray(magnitudes, dtype=float), 1e-6)[:, None]


def coupling(forces: np.ndarray) -> np.ndarray:
    """Degree of force coupling Dc (n, n), eq. 1: cosines between the finger forces."""
    u = _unit(np.asarray(forces, dtype=float))
    return np.clip(u @ u.T, -1.0, 1.0)


def _partitions(n: int, k: int) -> list[tuple[int, ...]]:
    """Labelings of n items into exactly k non-empty groups, each partition once (restricted
    growth strings: item 0 in group 0, a new group opens only at the next number)."""
    out = []
    for labels in product(range(k), repeat=n):
        if len(set(labels)) != k:
            continue
        seen = -1
        ok = True
        for lab in labels:
            if lab > seen + 1:
                ok = False
                break
            seen = max(seen, lab)
        if ok:
            out.append(labels)
    return out


def group_score(dc: np.ndarray, labels: Sequence[int]) -> float:
    """Within-group coupling minus between-group coupling of a partition."""
    lab = np.asarray(labels)
    same = lab[:, None] == lab[None, :]
    iu = np.triu_indices(len(lab), 1)
    signs = np.where(same[iu], 1.0, -1.0)
    return float(np.sum(signs * dc[iu]))


def best_grouping(dc: np.ndarray) -> tuple[tuple[int, ...], ...]:
    """The enclosed fingers' optimal split into two or three virtual fingers (index groups,
    in order of first member); ties go to fewer groups."""
    n = len(dc)
    if n < 2:
        return (tuple(range(n)),)
    best: tuple[float, tuple[int, ...]] | None = None
    for k in (2, 3):
        if k > n:
            continue
        for labels in _partitions(n, k):
            s = group_score(dc, labels)
            if best is None or s > best[0] + 1e-9:
                best = (s, labels)
    assert best is not None
    labels = best[1]
    return tuple(tuple(i for i in range(n) if labels[i] == g) for g in range(max(labels) + 1))


@dataclass(frozen=True)
class MappedGrasp:
    """A demonstrated grasp mapped onto the Barrett hand.

    ``posture``: a closing posture of robot.py's ``HAND_POSTURES`` (its pre-shape is
    ``<posture>_pre``); ``spread`` (rad) the spread the finger groups ask for; ``groups`` the
    virtual fingers (finger names); ``robot_fingers`` Barrett finger -> the human fingers it
    stands for; ``coupling`` Dc over ``fingers`` (the enclosed ones, FINGERS order);
    ``hand_pose`` (7,) the robot hand frame in the world at the grasp, ``hand_pose_object``
    the same relative to the grasped object's recognised pose (None: no object pose);
    ``centre``/``normal`` G and E's normal in the world."""

    grasp_type: str
    posture: str
    spread: float
    fingers: tuple[str, ...]
    groups: tuple[tuple[str, ...], ...]
    robot_fingers: Mapping[str, tuple[str, ...]]
    coupling: np.ndarray
    centre: np.ndarray
    normal: np.ndarray
    hand_pose: np.ndarray
    hand_pose_object: np.ndarray | None
    power: bool

    def to_dict(self) -> dict[str, Any]:
        return {
            "grasp_type": self.grasp_type,
            "posture": self.posture,
            "spread": float(self.spread),
            "fingers": list(self.fingers),
            "groups": [list(g) for g in self.groups],
            "robot_fingers": {k: list(v) for k, v in self.robot_fingers.items()},
            "coupling": np.asarray(self.coupling).tolist(),
            "centre": np.asarray(self.centre).tolist(),
            "normal": np.asarray(self.normal).tolist(),
            "hand_pose": np.asarray(self.hand_pose).tolist(),
            "hand_pose_object": None
            if self.hand_pose_object is None
            else np.asarray(self.hand_pose_object).tolist(),
            "power": bool(self.power),
        }

    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> MappedGrasp:
        """Inverse of :meth:`to_dict`; raises ValueError (one line) on a malformed dict."""
        try:
            hp_obj = d["hand_pose_object"]
            out = MappedGrasp(
                grasp_type=str(d["grasp_type"]),
                posture=str(d["posture"]),
                spread=float(d["spread"]),
                fingers=tuple(str(f) for f in d["fingers"]),
                groups=tuple(tuple(str(f) for f in g) for g in d["groups"]),
                robot_fingers={
                    str(k): tuple(str(f) for f in v) for k, v in dict(d["robot_fingers"]).items()
                },  # fmt: skip
                coupling=np.asarray(d["coupling"], dtype=float),
                centre=np.asarray(d["centre"], dtype=float),
                normal=np.asarray(d["normal"], dtype=float),
                hand_pose=np.asarray(d["hand_pose"], dtype=float),
                hand_pose_object=None if hp_obj is None else np.asarray(hp_obj, dtype=float),
                power=bool(d["power"]),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"malformed mapped grasp ({type(exc).__name__}: {exc})") from None
        n = len(out.fingers)
        if (out.coupling.shape != (n, n) or out.hand_pose.shape != (7,)
                or out.centre.shape != (3,) or out.normal.shape != (3,)):  # fmt: skip
            raise ValueError("malformed mapped grasp (array shapes do not match its fingers)")
        if out.hand_pose_object is not None and out.hand_pose_object.shape != (7,):
            raise ValueError("malformed mapped grasp (hand_pose_object is not a 7-vector pose)")
        return out


SIDE_CONTACTS: dict[str, tuple[str, ...]] = {"lateral_pinch": ("index",)}
"""Fingers a grasp type encloses without pressing on their fingertip pad (so no fingertip
sensor sees them): the lateral pinch presses the thumb against the side of the index's middle
phalanx (Cutkosky 1989, Fig. 4)."""


def enclosed_fingers(grasp_type: str, mean_forces: np.ndarray) -> tuple[str, ...]:
    """Fingers in the grasp: those pressing, with the type's side contacts
    (:data:`SIDE_CONTACTS`); the type's prototype contacts if fewer than two press (a weak
    sensor must not turn a tripod into a one-finger grasp)."""
    measured = set(np.asarray(FINGERS)[contact_pattern(mean_forces)])
    measured |= set(SIDE_CONTACTS.get(grasp_type, ()))
    if len(measured) < 2:
        proto = PROTOTYPES[grasp_type].contacts
        measured |= {f for f, c in zip(FINGERS, proto, strict=True) if c}
    return tuple(f for f in FINGERS if f in measured)


def map_grasp(
    grasp_type: str,
    tips: np.ndarray,
    mean_forces: np.ndarray,
    palm: np.ndarray,
    object_pose: np.ndarray | None = None,
) -> MappedGrasp:
    """Map one static grasp: ``tips`` (5, 3) world fingertip positions (FINGERS order),
    ``mean_forces`` (5,) N, ``palm`` (7,) the demonstrated palm frame (human_hand.palm_pose),
    ``object_pose`` (7,) the grasped object's recognised pose (for the relative hand pose)."""
    tips = np.asarray(tips, dtype=float)
    mean_forces = np.asarray(mean_forces, dtype=float)
    palm = np.asarray(palm, dtype=float)
    fingers = enclosed_fingers(grasp_type, mean_forces)
    idx = [FINGERS.index(f) for f in fingers]
    power = grasp_type in POWER
    circular = grasp_type in CIRCULAR
    palm_R = quat_to_mat(palm[3:7])
    palm_normal = palm_R[:, 0]  # human palm frame: x palmar
    if len(fingers) >= 2:
        normal, centre = fit_plane(tips[idx], hint_normal=palm_normal)
        forces = finger_forces(tips[idx], mean_forces[idx], fingers, circular, normal, centre)
        dc = coupling(forces)
        index_groups = best_grouping(dc)
    else:
        normal, centre = palm_normal, tips[idx].mean(axis=0) if idx else palm[:3]
        forces = np.zeros((len(fingers), 3))
        dc = np.ones((len(fingers), len(fingers)))
        index_groups = (tuple(range(len(fingers))),)
    groups = tuple(tuple(fingers[i] for i in g) for g in index_groups)
    robot_fingers, spread = _assign(groups, index_groups, forces)

    if grasp_type == "platform" or len(fingers) < 2:
        posture = PLATFORM_POSTURE
    elif power:
        posture = POWER_POSTURE[circular] if grasp_type != "lateral_pinch" else "precision"
    else:
        posture = PRECISION_POSTURE[min(3, len(groups))] if len(groups) >= 2 else "precision"

    if power:
        R = palm_R @ POWER_PALM_AXES
        pose = Pose.from_matrix(R, palm[:3])
    else:
        z = normal
        opp = _group_centroid(tips, fingers, robot_fingers.get("F3", ()))
        rest = _group_centroid(
            tips, fingers, robot_fingers.get("F1", ()) + robot_fingers.get("F2", ())
        )
        y = _in_plane(opp - rest, z) if opp is not None and rest is not None else palm_R[:, 1]
        if np.linalg.norm(y) < 1e-6:
            y = _in_plane(palm_R[:, 1], z)
        y = _unit(y)
        x = np.cross(y, z)
        pose = Pose.from_matrix(np.stack([x, y, z], axis=1), centre)
    rel = None
    if object_pose is not None:
        rel = (Pose.from_array(object_pose).inverse() @ pose).to_array()
    return MappedGrasp(
        grasp_type, posture, float(spread), fingers, groups, robot_fingers, dc, centre,
        normal, pose.to_array(), rel, power,
    )  # fmt: skip


def _group_centroid(
    tips: np.ndarray, fingers: Sequence[str], group: Sequence[str]
) -> np.ndarray | None:
    if not group:
        return None
    return tips[[FINGERS.index(f) for f in group]].mean(axis=0)


def _assign(
    groups: tuple[tuple[str, ...], ...],
    index_groups: tuple[tuple[int, ...], ...],
    forces: np.ndarray,
) -> tuple[dict[str, tuple[str, ...]], float]:
    """Barrett fingers for the virtual fingers, and the spread they ask for (rad)."""
    if len(groups) < 2:
        return {"F1": groups[0] if groups else (), "F2": groups[0] if groups else (), "F3": ()}, 0.0
    thumb = next((k for k, g in enumerate(groups) if "thumb" in g), None)
    if thumb is None:  # no thumb: the group with the most fingers opposes the rest
        thumb = max(range(len(groups)), key=lambda k: len(groups[k]))
    others = [k for k in range(len(groups)) if k != thumb]
    others.sort(key=lambda k: min(FINGERS.index(f) for f in groups[k]))  # radial first
    f3 = groups[thumb]
    d3 = _unit(forces[list(index_groups[thumb])].sum(axis=0))
    if len(others) == 1:
        return {"F1": groups[others[0]], "F2": groups[others[0]], "F3": f3}, 0.0
    angles = []
    for k in others[:2]:
        d = _unit(forces[list(index_groups[k])].sum(axis=0))
        angles.append(float(np.arccos(np.clip(np.dot(d, -d3), -1.0, 1.0))))
    spread = float(np.clip(np.mean(angles), 0.0, np.pi))
    return {"F1": groups[others[0]], "F2": groups[others[1]], "F3": f3}, spread


def map_demonstrated_grasp(
    grasp_type: str,
    glove: np.ndarray,
    wrist: np.ndarray,
    forces: np.ndarray,
    object_pose: np.ndarray | None = None,
    fingertips: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
    palm_of: Callable[[np.ndarray], np.ndarray] | None = None,
) -> MappedGrasp:
    """:func:`map_grasp` on measured data: mean glove angles (22,), the fused wrist (7,) and
    mean fingertip forces (5,) over the static grasp, through the hand's forward kinematics
    (``human_hand.fingertip_positions`` and ``palm_pose`` unless others are given)."""
    if fingertips is None or palm_of is None:
        from lfd_bench.suites.household import human_hand

        fingertips = fingertips or human_hand.fingertip_positions
        palm_of = palm_of or human_hand.palm_pose
    tips = np.asarray(fingertips(np.asarray(glove, dtype=float), np.asarray(wrist, dtype=float)))
    return map_grasp(grasp_type, tips, forces, np.asarray(palm_of(wrist)), object_pose)
