"""The demonstrating person's right hand: a palm and five fingers, as MJCF and as pure kinematics.

Ehrenmann et al. (2002), §3: the person wears a 22-sensor data glove, a magnetic tracker on the
back of the hand and force sensors on the five fingertips. This module is that hand for the
physics and for the learners, built from ONE table of segments (:data:`CHAINS`), so the MJCF the
simulation grasps with and the forward kinematics a learner runs on measured glove angles are the
same model:

* :func:`add_hand` puts the hand into a scene's MJCF: a free palm body carried by a mocap body
  (the person's arm) through a soft weld, 21 position-actuated finger joints, capsule phalanges
  that really touch (friction of skin), a ``touch`` sensor on each fingertip pad and a site for
  the tracker receiver. Nothing welds the hand to an object: grasps hold by contact and friction.
* :func:`fingertip_positions` and :func:`palm_pose`: the same hand's forward kinematics, numpy
  only (no physics), on glove angles in :data:`~.streams.GLOVE_JOINTS` order and the tracker
  receiver's pose.
* :func:`glove_to_joints` maps the glove's 22 sensors onto the hand's 21 joints (see there);
  :data:`POSTURES` holds the hand's posture (open pre-shape and closing target) for the grasp
  types the demonstrations use.

Frames. The *wrist frame* is the tracker receiver's, strapped to the back of the hand over the
third metacarpal (the FASTRAK receiver of §3): z along the fingers (distal), x out of the palm
(palmar), y towards the thumb (radial). The *palm frame* has the same axes, at the centre of the
palm's palmar surface (what a grasp-mapping step places a robot palm against, §4).

Proportions: hand length 0.19 m, hand breadth 0.087 m (a 50th-percentile adult man: Gordon et
al. 1989, ANSUR 1988 anthropometric survey, Natick TR-89/044, hand length 193.8 mm and hand
breadth 89.7 mm for men; rounded down towards the mixed-sex median). Segment lengths are
Buchholz, Armstrong and Goldstein (1992), "Anthropometric data for describing the kinematics of
the human hand", Ergonomics 35(3), Table 1: segment length as a fraction of hand length.
Joint ranges are the American Academy of Orthopaedic Surgeons' normal active ranges (Greene and
Heckman 1994, The Clinical Measurement of Joint Motion): finger MCP flexion 0-90 deg, PIP
0-100 deg, DIP 0-90 deg (80 used: 10 deg less for the glove's own stiffness), thumb MCP 0-50
deg, IP 0-80 deg, CMC palmar abduction 0-70 deg.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from dm_control import mjcf

from lfd_bench.geometry import Pose, quat_to_mat
from lfd_bench.suites.household.streams import FINGERS, GLOVE_JOINTS

HAND_LENGTH = 0.19
"""Wrist crease to the middle fingertip (m): Gordon et al. (1989), see the module docstring."""
HAND_BREADTH = 0.087
"""Across the metacarpal heads (m)."""
PALM_THICKNESS = 0.028
"""Dorsal to palmar surface at the metacarpals (m); Garrett (1971), 'The adult human hand: some
anthropometric and biomechanical considerations', Human Factors 13(2): 2.5-3.3 cm for men."""
PALM_MASS = 0.45
"""Hand mass (kg): 0.61 % of a 73 kg body (de Leva 1996, J. Biomech. 29(9), Table 4, hand)."""
SKIN_FRICTION = 1.0
"""Fingertip skin on glazed ceramic or glass, dry to slightly moist: 0.5-1.5 (Derler and
Gerhardt 2012, 'Tribology of skin: review and analysis of experimental results for the friction
coefficient of human skin', Tribol. Lett. 45); 1.0 in the middle."""
PAD_TORSION = 0.004
"""Torsional friction (m): a fingertip pad's contact patch is about 8-10 mm across under a few
newtons (Serina, Mote and Rempel 1997, J. Biomech. 30(10)); MuJoCo's torsional coefficient is
the patch's effective radius times the friction."""
WELD_SOLREF = (0.02, 1.0)
"""The arm carrying the hand: a critically damped weld with a 20 ms time constant: stiff
enough to follow a reach, soft enough that contact and table forces stay a few tens of N."""
FINGER_KP = 2.0
"""Position servo gain of a finger joint (N m / rad): 20 deg short of the target gives 0.7 N m
at the MCP, about 10 N at a fingertip 7 cm out, the order of a firm human pinch (Swanson,
Matev and de Groot 1970, J. Hand Surg.: tip pinch 5-8 kgf maximum; a holding grip is a fraction)."""
FINGER_KV = 0.05
"""Joint damping (N m s / rad) of the finger servos."""

CONTYPE = 1
"""Collision bits of the hand's geoms: bit 1, as robots and furniture (objects carry 1 and 2)."""
PREFIX = "glove"
"""Name prefix of every element :func:`add_hand` adds."""


@dataclass(frozen=True)
class Joint:
    """A hinge of the hand: its name, the body offset in the parent (m), the body's rest
    rotation (w, x, y, z) in the parent, the axis in the body frame, and its range (deg)."""

    name: str
    pos: tuple[float, float, float]
    axis: tuple[float, float, float]
    range_deg: tuple[float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    length: float = 0.0
    """Length of the segment this joint moves (m): the next joint is this far along z."""
    radius: float = 0.0
    """Capsule radius of the segment (m); 0: no segment (an intermediate axis of a joint)."""


def _frac(f: float) -> float:
    return f * HAND_LENGTH


def _rot_x(deg: float) -> tuple[float, float, float, float]:
    a = np.radians(deg) / 2
    return (float(np.cos(a)), float(np.sin(a)), 0.0, 0.0)


def _quat_mul(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float, float]:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    )


def _rot_y(deg: float) -> tuple[float, float, float, float]:
    a = np.radians(deg) / 2
    return (float(np.cos(a)), 0.0, float(np.sin(a)), 0.0)


# Buchholz et al. (1992), Table 1: metacarpal, proximal, middle, distal as fractions of hand
# length (thumb: metacarpal, proximal, distal).
_SEGMENTS = {
    "thumb": (0.251, 0.196, 0.158),
    "index": (0.374, 0.265, 0.143, 0.097),
    "middle": (0.373, 0.277, 0.170, 0.108),
    "ring": (0.336, 0.259, 0.165, 0.107),
    "little": (0.295, 0.206, 0.117, 0.093),
}
_RADIUS = {"thumb": 0.0095, "index": 0.0085, "middle": 0.0088, "ring": 0.0082, "little": 0.0075}
"""Capsule radii (m): finger breadth at the PIP joint 17-20 mm for men (Garrett 1971)."""
_MCP_Y = {"index": 0.029, "middle": 0.009, "ring": -0.011, "little": -0.029}
"""Across the palm (m): four fingers over the 8.7 cm breadth, minus soft tissue at the sides."""
_MCP_Z = {"index": 0.0, "middle": 0.003, "ring": -0.003, "little": -0.012}
"""Knuckle line (m, relative to the metacarpal lengths): the arc of the MCP heads."""
WRIST_CREASE = np.array([PALM_THICKNESS / 2 + 0.004, 0.0, -0.035])
"""The wrist crease's centre (mid-thickness of the wrist) in the receiver's frame: the receiver
sits 3.5 cm distal of it on the back of the hand, 4 mm above the skin on its mount."""
PALM_CENTRE = np.array([PALM_THICKNESS + 0.004, 0.0, 0.015])
"""Centre of the palmar surface in the receiver's frame (over the mid-metacarpals)."""


def _finger(name: str) -> tuple[Joint, ...]:
    meta, prox, mid, dist = (_frac(f) for f in _SEGMENTS[name])
    r = _RADIUS[name]
    base = tuple(WRIST_CREASE + np.array([0.0, _MCP_Y[name], meta + _MCP_Z[name]]))
    abd_axis = (-1.0, 0.0, 0.0) if name == "index" else (1.0, 0.0, 0.0)
    joints = []
    if name == "little":
        # The palm arch: the fifth carpometacarpal joint cups the ulnar palm (Buchholz et al.
        # 1992 model it as the fifth CMC; 0-25 deg of flexion, El-Shennawy et al. 2001).
        cmc = tuple(WRIST_CREASE + np.array([0.0, -0.022, 0.0]))
        joints.append(Joint("little_cmc", cmc, (0.0, -0.26, 0.97), (0.0, 25.0)))
        base = (0.0, _MCP_Y[name] + 0.022, meta + _MCP_Z[name])
    if name != "middle":
        joints.append(Joint(f"{name}_abd", base, abd_axis, (-15.0, 25.0)))
        base = (0.0, 0.0, 0.0)
    joints += [
        Joint(f"{name}_mcp", base, (0.0, 1.0, 0.0), (-20.0, 90.0), length=prox, radius=r),
        Joint(
            f"{name}_pip",
            (0.0, 0.0, prox),
            (0.0, 1.0, 0.0),
            (0.0, 100.0),
            length=mid,
            radius=r * 0.95,
        ),
        Joint(
            f"{name}_dip",
            (0.0, 0.0, mid),
            (0.0, 1.0, 0.0),
            (0.0, 80.0),
            length=dist,
            radius=r * 0.9,
        ),
    ]
    return tuple(joints)


def _thumb() -> tuple[Joint, ...]:
    meta, prox, dist = (_frac(f) for f in _SEGMENTS["thumb"])
    r = _RADIUS["thumb"]
    # The thumb's CMC (trapezium) at the radial base of the palm. At rest its metacarpal points
    # radially and distally, a little palmar (direction 0.35, 0.55, 0.75 in the wrist frame), its
    # flexion curling the pulp palmar and across towards the fingers (the relaxed thumb,
    # pronated partly into opposition; Brand and Hollister 1999, Clinical Mechanics of the
    # Hand, ch. 8: the CMC's axes are oblique to the palm's planes).
    cmc = tuple(WRIST_CREASE + np.array([0.006, 0.020, 0.012]))
    rest = (0.8676, -0.2028, 0.2855, 0.3529)
    return (
        Joint("thumb_cmc_abd", cmc, (0.0, 1.0, 0.0), (-25.0, 50.0), quat=rest),
        Joint("thumb_cmc_flex", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (-35.0, 50.0)),
        Joint("thumb_cmc_rot", (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (-30.0, 30.0), length=meta,
              radius=r * 1.25),
        Joint("thumb_mcp", (0.0, 0.0, meta), (1.0, 0.0, 0.0), (-10.0, 60.0), length=prox, radius=r),
        Joint("thumb_ip", (0.0, 0.0, prox), (1.0, 0.0, 0.0), (-10.0, 80.0), length=dist,
              radius=r * 0.95),
    )  # fmt: skip


CHAINS: dict[str, tuple[Joint, ...]] = {"thumb": _thumb(), **{f: _finger(f) for f in FINGERS[1:]}}
"""Each finger's joints from the palm outwards; the last one carries the fingertip."""

JOINTS: tuple[str, ...] = tuple(j.name for f in FINGERS for j in CHAINS[f])
"""The hand's 21 joints (the wrist's flexion is proximal of the receiver: not in the hand)."""


def _pad(finger: str) -> tuple[np.ndarray, float]:
    """The fingertip pad's centre in the distal segment's frame and its radius: on the palmar
    side, a pad radius short of the tip (where the force-sensing resistor is glued). The
    fingers flex towards their +x, the thumb towards its -y (see :func:`_thumb`)."""
    last = CHAINS[finger][-1]
    r = last.radius
    side = np.array([0.0, -0.55 * r, 0.0]) if finger == "thumb" else np.array([0.55 * r, 0, 0])
    return side + np.array([0.0, 0.0, last.length - 0.5 * r]), r


def _glove_matrix() -> np.ndarray:
    """(21, 22): hand joint angles = this @ glove angles.

    Flexion sensors map one to one (DIP has its own sensor on a 22-sensor glove, so it is not
    coupled to PIP). Abduction sensors measure the angle between neighbouring fingers; the
    middle finger is the hand's reference (no abduction joint), so the index's abduction is the
    index-middle sensor, the ring's the middle-ring sensor, the little's the middle-ring plus
    ring-little sensors. The thumb-index sensor drives the thumb's CMC abduction, the palm-arch
    sensor the fifth CMC. The wrist-flexion sensor moves nothing distal of the receiver.
    """
    g = {n: i for i, n in enumerate(GLOVE_JOINTS)}
    out = np.zeros((len(JOINTS), len(GLOVE_JOINTS)))
    same = {n: n for n in JOINTS if n in g}
    same.update(
        {"thumb_cmc_abd": "thumb_index_abd", "index_abd": "index_middle_abd",
         "ring_abd": "middle_ring_abd", "little_cmc": "palm_arch"}
    )  # fmt: skip
    for i, name in enumerate(JOINTS):
        if name == "little_abd":
            out[i, g["middle_ring_abd"]] = out[i, g["ring_little_abd"]] = 1.0
        elif name == "thumb_cmc_flex":
            out[i, g["thumb_cmc_flex"]] = 1.0
        else:
            out[i, g[same[name]]] = 1.0
    return out


GLOVE_TO_JOINTS = _glove_matrix()


def glove_to_joints(glove: np.ndarray) -> np.ndarray:
    """Hand joint angles (..., 21) from glove angles (..., 22), see :func:`_glove_matrix`."""
    return np.asarray(glove, dtype=float) @ GLOVE_TO_JOINTS.T


def joints_to_glove(q: np.ndarray, wrist_flex: float | np.ndarray = 0.0) -> np.ndarray:
    """Glove angles (..., 22) that :func:`glove_to_joints` maps to ``q`` (..., 21)."""
    q = np.asarray(q, dtype=float)
    g = q @ np.linalg.pinv(GLOVE_TO_JOINTS).T
    g[..., GLOVE_JOINTS.index("wrist_flex")] = wrist_flex
    return g


# -- kinematics --------------------------------------------------------------------------------


def _axis_angle(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotations about a fixed unit axis by angles (...)."""
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    s, c = np.sin(angle)[..., None, None], np.cos(angle)[..., None, None]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def _chain_frames(q: np.ndarray, finger: str) -> tuple[np.ndarray, np.ndarray]:
    """Rotation (..., 3, 3) and origin (..., 3) of a finger's distal segment, wrist frame."""
    R = np.broadcast_to(np.eye(3), (*q.shape[:-1], 3, 3)).copy()
    p = np.zeros((*q.shape[:-1], 3))
    for joint in CHAINS[finger]:
        p = p + np.einsum("...ij,j->...i", R, np.asarray(joint.pos))
        R = R @ quat_to_mat(np.asarray(joint.quat))
        R = R @ _axis_angle(np.asarray(joint.axis), q[..., JOINTS.index(joint.name)])
    return R, p


def fingertips_local(q: np.ndarray) -> np.ndarray:
    """Fingertip pad centres (..., 5, 3) in the wrist frame for hand joint angles (..., 21)."""
    q = np.asarray(q, dtype=float)
    out = []
    for finger in FINGERS:
        R, p = _chain_frames(q, finger)
        pad, _ = _pad(finger)
        out.append(p + np.einsum("...ij,j->...i", R, pad))
    return np.stack(out, axis=-2)


def fingertip_positions(glove_angles: np.ndarray, wrist_pose: np.ndarray) -> np.ndarray:
    """World positions (5, 3) of the five fingertip pads (:data:`~.streams.FINGERS` order).

    Pure kinematics of the simulated hand: ``glove_angles`` (22,) in
    :data:`~.streams.GLOVE_JOINTS` order (rad), ``wrist_pose`` (7,) the tracker receiver's pose
    (position, w-x-y-z quaternion). Also takes stacks: (T, 22) and (T, 7) give (T, 5, 3).
    """
    g = np.asarray(glove_angles, dtype=float)
    w = np.asarray(wrist_pose, dtype=float)
    if g.shape[-1] != len(GLOVE_JOINTS) or w.shape[-1] != 7:
        from lfd_bench.exceptions import InvalidArgumentError

        raise InvalidArgumentError(
            f"fingertip_positions needs (..., 22) glove angles and (..., 7) wrist poses, "
            f"got {g.shape} and {w.shape}"
        )
    local = fingertips_local(glove_to_joints(g))
    R = _quats_to_mats(w[..., 3:])
    return w[..., None, :3] + np.einsum("...ij,...fj->...fi", R, local)


def _quats_to_mats(q: np.ndarray) -> np.ndarray:
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def palm_pose(wrist_pose: np.ndarray) -> np.ndarray:
    """The palm frame (7,) for the receiver's pose (7,): same axes, at :data:`PALM_CENTRE`."""
    w = Pose.from_array(np.asarray(wrist_pose, dtype=float))
    return Pose(w.transform_point(PALM_CENTRE), w.quat.copy()).to_array()


# -- MJCF ----------------------------------------------------------------------------------------

SKIN = (0.87, 0.68, 0.55, 1.0)


def body_name(name: str) -> str:
    return f"{PREFIX}_{name}"


def add_hand(arena: mjcf.RootElement, park: tuple[float, float, float] = (0.0, 0.0, -1.0)) -> None:
    """Add the hand to a scene: mocap arm, soft weld, palm, fingers, servos, touch sensors.

    The palm is a free body whose origin is the receiver's frame; ``park`` is where it waits
    (under the floor, out of everyone's way) until a demonstration moves the arm.
    """
    # Joint ranges are read in the scene's compiler unit (MJCF's default is degrees).
    in_degrees = arena.compiler.angle != "radian"
    arm = arena.worldbody.add("body", name=body_name("arm"), mocap=True, pos=park)
    arm.add("site", name=body_name("arm_site"), size=[0.005], group=5)
    palm = arena.worldbody.add("body", name=body_name("palm"), pos=park)
    palm.add("freejoint", name=body_name("free"))
    palm.add("site", name=body_name("tracker"), size=[0.008, 0.012, 0.003], type="box",
             rgba=(0.2, 0.2, 0.2, 1), group=1)  # fmt: skip
    half_len = 0.5 * (_frac(0.36) + 0.01)
    palm.add(
        "geom", name=body_name("palm_geom"), type="box",
        size=(PALM_THICKNESS / 2, HAND_BREADTH / 2 - 0.004, half_len),
        pos=WRIST_CREASE + np.array([0.0, 0.0, half_len]), mass=PALM_MASS * 0.6,
        rgba=SKIN, friction=(SKIN_FRICTION, PAD_TORSION, 0.0001), condim=4,
        contype=CONTYPE, conaffinity=CONTYPE,
    )  # fmt: skip
    palm.add("site", name=body_name("palm_centre"), pos=PALM_CENTRE, size=[0.004], group=5)
    finger_mass = PALM_MASS * 0.4 / 15
    for finger in FINGERS:
        parent = palm
        for joint in CHAINS[finger]:
            parent = parent.add("body", name=body_name(joint.name), pos=joint.pos, quat=joint.quat)
            parent.add(
                "joint", name=body_name(joint.name), axis=joint.axis,
                range=joint.range_deg if in_degrees else np.radians(joint.range_deg),
                limited=True, damping=FINGER_KV, armature=0.0005,
            )  # fmt: skip
            if joint.radius > 0:
                parent.add(
                    "geom", name=body_name(f"{joint.name}_geom"), type="capsule",
                    fromto=(0, 0, 0.0, 0, 0, joint.length - joint.radius * 0.6),
                    size=[joint.radius], mass=finger_mass, rgba=SKIN,
                    friction=(SKIN_FRICTION, PAD_TORSION, 0.0001), condim=4,
                    contype=CONTYPE, conaffinity=CONTYPE,
                )  # fmt: skip
            else:
                parent.add("inertial", pos=(0, 0, 0), mass=0.002, diaginertia=[1e-7] * 3)
        pad, r = _pad(finger)
        parent.add("site", name=body_name(f"{finger}_tip"), pos=pad, size=[r * 1.25],
                   rgba=(0.9, 0.2, 0.2, 0.3), group=4)  # fmt: skip
        arena.sensor.add("touch", name=body_name(f"{finger}_touch"),
                         site=parent.find("site", body_name(f"{finger}_tip")))  # fmt: skip
    for name in JOINTS:
        arena.actuator.add(
            "position", name=body_name(name), joint=arena.find("joint", body_name(name)),
            kp=FINGER_KP, ctrlrange=np.radians(_joint(name).range_deg), ctrllimited=True,
        )  # fmt: skip
    arena.equality.add("weld", name=body_name("weld"), body1=body_name("arm"),
                       body2=body_name("palm"), solref=WELD_SOLREF)  # fmt: skip
    # The finger segments of one chain touch each other at the joints: no self-contact.
    bodies = [body_name(j.name) for f in FINGERS for j in CHAINS[f]]
    for b in bodies:
        arena.contact.add("exclude", body1=body_name("palm"), body2=b)


@cache
def _joint(name: str) -> Joint:
    for f in FINGERS:
        for j in CHAINS[f]:
            if j.name == name:
                return j
    raise KeyError(name)


def joint_ranges() -> np.ndarray:
    """(21, 2) joint ranges (rad) in :data:`JOINTS` order."""
    return np.radians(np.array([_joint(n).range_deg for n in JOINTS]))


# -- grasp postures ------------------------------------------------------------------------------


def solve_posture(
    targets: dict[str, np.ndarray], q_init: np.ndarray, free: tuple[str, ...] | None = None
) -> np.ndarray:
    return solve_centred(targets, q_init, None, free)[0]


def solve_centred(
    targets: dict[str, np.ndarray],
    q_init: np.ndarray,
    centre: np.ndarray | None,
    free: tuple[str, ...] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """As :func:`solve_posture`, with ``targets`` as offsets from a grasp centre that is solved
    too (from ``centre``, pulled towards it) when ``centre`` is given; returns the posture and
    the centre (zeros when none)."""
    """Hand joint angles (21,) that put the named fingertips (wrist frame) on ``targets``.

    Least squares over the joints of the fingers named in ``targets`` (or ``free``), within the
    joint ranges, from ``q_init`` (which also gives the other fingers' angles), with a small
    pull towards ``q_init`` so an unreachable target gives the nearest natural posture."""
    from scipy.optimize import least_squares

    names = free or tuple(targets)
    idx = np.array([i for i, n in enumerate(JOINTS) if n.split("_")[0] in names])
    lo, hi = joint_ranges()[idx].T
    rows = [FINGERS.index(f) for f in targets]
    goal = np.array([targets[f] for f in targets])

    n = len(idx)
    c0 = np.zeros(3) if centre is None else np.asarray(centre, dtype=float)

    def residual_c(x: np.ndarray) -> np.ndarray:
        q = q_init.copy()
        q[idx] = x[:n]
        c = x[n:] if centre is not None else c0
        tips = fingertips_local(q)[rows]
        pull = 0.004 * (x[:n] - q_init[idx])
        return np.concatenate([(tips - goal - c).ravel(), pull, 0.2 * (c - c0) * [4.0, 1.0, 1.0]])

    x0 = np.clip(q_init[idx], lo + 1e-6, hi - 1e-6)
    if centre is not None:
        x0 = np.concatenate([x0, c0])
        lo, hi = np.concatenate([lo, c0 - 0.1]), np.concatenate([hi, c0 + 0.1])
    x = least_squares(residual_c, x0, bounds=(lo, hi)).x
    q = q_init.copy()
    q[idx] = x[:n]
    return q, (x[n:] if centre is not None else c0)


def posture(**deg: float) -> np.ndarray:
    """Hand joint angles (21,) from named joint angles in degrees (the rest 0)."""
    q = np.zeros(len(JOINTS))
    for name, value in deg.items():
        q[JOINTS.index(name)] = np.radians(value)
    return q


OPEN_HAND = posture(
    thumb_cmc_flex=-15.0, **{f"{f}_mcp": 10.0 for f in ("index", "middle", "ring", "little")}
)
"""The open hand: fingers nearly straight, the thumb abducted radially in the palm's plane."""
CURLED = {f"{f}_{j}": v for f in FINGERS[1:] for j, v in (("mcp", 90), ("pip", 100), ("dip", 70))}
"""A finger that takes no part in a grasp, curled into the palm (degrees)."""


@dataclass(frozen=True)
class HandGrasp:
    """How the hand takes an object of a grasp type: where the wrist goes and the postures.

    ``wrist`` is the receiver's pose in the *grasp frame* (the object's position at its base,
    x horizontal along the approach, z up); ``approach`` the unit direction (grasp frame) the
    hand moves along for the last few centimetres; ``preshape`` the open hand on the way in,
    ``contact`` the posture with the fingertips on the object's surface, ``closed`` the
    servo target a little inside it (what squeezes: the fingers stop on the surface, and the
    servos' error is the grip force) and ``release`` the open hand that lets go."""

    grasp_type: str
    wrist: Pose
    approach: np.ndarray
    preshape: np.ndarray
    contact: np.ndarray
    closed: np.ndarray
    fingers: tuple[str, ...]
    opened: np.ndarray | None = None
    """The posture that lets go, where a grasp has its own (None: :attr:`release`'s rule)."""
    hangs: bool = False
    """Whether the object hangs tilted in this grasp (a plate pinched at its rim sags 35-45 deg
    about the pinch): the person then aims its set-down with it as it will lie, levelled."""
    rise: float = 0.0
    """How much higher (m) than the grasp the pre-grasp is (the approach comes in from above)."""
    strength: float = 1.0
    """How much stiffer than :data:`FINGER_KP` the grasping fingers' servos are while they hold
    (a person squeezes harder where the load needs it: grip force scales with the load and its
    torque: Johansson and Westling 1984; Goodwin, Jenmalm and Johansson 1998, J. Neurosci. 18)."""

    @property
    def release(self) -> np.ndarray:
        """The hand that lets go: the grasping fingers straight (from the grasp they extend
        away from the object); from above, the thumb stays at its contact posture (its joints'
        axes are oblique, :func:`_thumb`: swung open it would drag the object; the hand's
        retreat upwards takes it off), from the side it opens too (wrapped round the object it
        would pull it over on the retreat); the fingers out of the grasp stay as they were."""
        if self.opened is not None:
            return self.opened
        side = abs(self.approach[2]) < 0.5  # a wrap from the side: the thumb lets go too
        out = self.contact.copy()
        for i, name in enumerate(JOINTS):
            finger = name.split("_")[0]
            if finger in self.fingers and (finger != "thumb" or side):
                out[i] = OPEN_HAND[i]
        return out


SQUEEZE_DEG = 18.0
"""How far past the contact posture the closing target flexes each joint of the grasping
fingers (deg): with :data:`FINGER_KP` a few newtons per fingertip, a holding grip (Westling and
Johansson 1984, Exp. Brain Res. 53: grip forces of 2-8 N for objects of 200-400 g)."""
PINCH_PRESS_M = {"tripod": 0.015, "thumb_index": 0.015}
"""Precision pinches close on a solved target (:func:`_press`), each pad this far (m) past its
contact point straight towards the pinch's centre, level: flexing every joint by a fixed angle
(:func:`_squeeze`) curls a fingertip down and in, 5 cm past a saucer's rim, so a pad that met
the rim's edge rode over it into the well and its force faded, and it swung the thumb sideways
(2.6 cm) or, at a plate's rim, away from the plate, instead of against the object."""
_FLEXORS = ("_mcp", "_pip", "_dip", "_ip", "thumb_cmc_abd", "thumb_cmc_flex")


def _squeeze(contact: np.ndarray, fingers: tuple[str, ...], deg: float | None = None) -> np.ndarray:
    """The closing target: every flexing joint of the grasping fingers ``deg`` past the
    contact posture (within range); a negative ``deg`` opens the hand from it."""
    deg = SQUEEZE_DEG if deg is None else deg
    lo, hi = joint_ranges().T
    out = contact.copy()
    for i, name in enumerate(JOINTS):
        if name.split("_")[0] in fingers and any(name.endswith(k) or name == k for k in _FLEXORS):
            out[i] += np.radians(deg)
    return np.clip(out, lo, hi)


def _press(
    contact: np.ndarray, fingers: tuple[str, ...], centre: np.ndarray, depth: float
) -> np.ndarray:
    """The closing target of a pinch from above: each grasping fingertip ``depth`` (m) past its
    contact point towards ``centre`` (wrist frame), in the plane of the pinch (the wrist's y-z,
    level in a grasp from above): blocked by the object, the servos' error is the grip force."""
    tips = fingertips_local(contact)
    goal = {}
    for f in fingers:
        tip = tips[FINGERS.index(f)]
        inward = np.array([0.0, centre[1] - tip[1], centre[2] - tip[2]])
        goal[f] = tip + depth * inward / max(float(np.linalg.norm(inward)), 1e-9)
    return solve_posture(goal, contact)


_SIDE_AXES = np.column_stack([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
"""Side grasps: palm facing along the approach (x), thumb up (y), fingers round the object."""
_TOP_AXES = np.column_stack([[0, 0, -1.0], [0, 1.0, 0], [1.0, 0, 0]])
"""Top grasps: palm down, fingers pointing along the approach, thumb on the near side."""


WRAP_AXIS = (-0.007, -0.02, 0.045)
"""Where a wrapped object's axis lies in the wrist frame (m): its surface 7 mm into the palm (the
palm presses against it and the arm's weld yields, as a hand closing on a glass pushes its palm
against it), a little ulnar of the palm's middle, under the proximal phalanges. Tuned in the
simulation over +-1 cm errors of where the hand ends up (6 of 7 offsets hold the glass)."""


def _wrap(
    grasp_type: str, radius: float, height: float, spread: float, grip: float | None = None
) -> HandGrasp:
    """A power grasp from the side (Cutkosky 1989: medium wrap; power sphere with the fingers
    spread): the object against the palm, the fingers round its far side, the thumb over them.
    ``spread`` (deg) abducts the fingers (0 for the prismatic wrap)."""
    axis = np.array([PALM_CENTRE[0] + radius + WRAP_AXIS[0], WRAP_AXIS[1], WRAP_AXIS[2]])
    grip_h = min(0.045, 0.45 * height) if grip is None else grip
    wrist = Pose(np.array([0.0, 0.0, grip_h]) - _SIDE_AXES @ axis, _mat_quat(_SIDE_AXES))
    spread_y = {"index": 0.6, "middle": 0.0, "ring": -0.6, "little": -1.2}
    base = posture(
        thumb_cmc_flex=-15.0,
        **{f"{f}_{j}": v for f in FINGERS[1:] for j, v in (("mcp", 45), ("pip", 50), ("dip", 25))},
    )

    def targets(inset: float) -> dict[str, np.ndarray]:
        rr = radius - inset
        out = {}
        for f in FINGERS[1:]:
            phi = np.radians(175.0)
            y = _MCP_Y[f] + np.radians(spread) * 0.09 * spread_y[f]
            out[f] = axis + np.array([-rr * np.cos(phi), y + 0.012, rr * np.sin(phi)])
        out["thumb"] = axis + np.array([rr * 0.87, 0.03, rr * 0.5])
        return out

    contact = solve_posture(targets(0.0), base)
    closed = _squeeze(contact, FINGERS[1:])
    # The thumb's joints do not flex round the object's axis: its closing target is solved,
    # the pad pressed 15 mm towards the axis from where it touches.
    tip = fingertips_local(contact)[0]
    inward = np.array([axis[0] - tip[0], 0.0, axis[2] - tip[2]])
    closed = solve_posture({"thumb": tip + 0.015 * inward / np.linalg.norm(inward)}, closed)
    preshape = OPEN_HAND.copy()
    return HandGrasp(grasp_type, wrist, np.array([1.0, 0, 0]), preshape, contact, closed, FINGERS)


def _top(
    grasp_type: str, width: float, grip_height: float, reach: float = 0.0, depth: float = 0.075
) -> HandGrasp:
    """A grasp from above (Cutkosky 1989: thumb-index pinch; tripod with the thumb against
    index and middle; circular power with all five): the fingertips on the object's sides at
    ``grip_height``, across ``width``, the thumb on the near side; ``reach`` moves the grasp
    that far towards the person from the object's centre (a rim pinch); ``depth`` is how far
    below the palm's back the fingertips meet (m, the solver keeps near it): deeper for a flat
    object, so that the fingers curled out of the grasp stay above it."""
    centre = np.array([depth, 0.012, 0.07])
    fingers = {"thumb_index": ("thumb", "index"), "tripod": ("thumb", "index", "middle")}.get(
        grasp_type, FINGERS
    )
    # Fingers out of a grasp from above stay loosely extended, level with the palm: curled,
    # they would reach down into a flat object (a saucer's well) and hook its rim on letting go.
    base = OPEN_HAND.copy()
    a = np.radians(28.0)

    def targets(half: float, c: np.ndarray) -> dict[str, np.ndarray]:
        out = {"thumb": c + np.array([0.0, 0.0, -half])}
        if grasp_type == "thumb_index":
            out["index"] = c + np.array([0.0, 0.0, half])
        elif grasp_type == "power_sphere":
            # All four fingers spread round the far half of the rim (Cutkosky's circular
            # power grasp from above), the thumb opposite.
            for f, deg in zip(FINGERS[1:], (50.0, 17.0, -17.0, -50.0), strict=True):
                b = np.radians(deg)
                out[f] = c + half * np.array([0.0, np.sin(b), np.cos(b)])
        else:
            out["index"] = c + half * np.array([0.0, np.sin(a), np.cos(a)])
            out["middle"] = c + half * np.array([0.0, -np.sin(a), np.cos(a)])
        return out

    # The grasp centre in the hand is solved with the posture: where this hand's fingers span
    # the object most naturally (a person adjusts how deep the hand goes to the object's size).
    zero = np.zeros(3)
    # The pad centres sit 4 mm inside the skin (:func:`_pad`): at contact they are that far out.
    contact, centre = solve_centred(targets(width / 2 + 0.004, zero), base, centre)
    if grasp_type in PINCH_PRESS_M:
        closed = _press(contact, fingers, centre, PINCH_PRESS_M[grasp_type])
    else:
        closed = _squeeze(contact, fingers)
    preshape = solve_posture(targets(width / 2 + 0.03, centre), contact)
    point = np.array([-reach, 0.0, grip_height])
    wrist = Pose(point - _TOP_AXES @ centre, _mat_quat(_TOP_AXES))
    # A circular power grasp lets go by opening back to its pre-shape, every fingertip 3 cm
    # out from the wall all round: straightening the four fingers while the thumb stayed at its
    # contact posture swept the cup 3 cm across its saucer (the thumb's proximal phalanx and the
    # fingers' pushed it).
    opened = preshape if grasp_type == "power_sphere" else None
    return HandGrasp(
        grasp_type, wrist, np.array([0, 0, -1.0]), preshape, contact, closed, fingers, opened
    )


def _push(q: np.ndarray, finger: str, move: np.ndarray) -> np.ndarray:
    """``q`` with ``finger``'s joints turned so that its pad moves by ``move`` (wrist frame, m)
    to first order (damped pseudo-inverse of the pad's Jacobian, within the joint ranges).

    A servo target past a contact this way drives the pad straight along ``move``: the
    nearest reachable point of a far target (:func:`solve_posture`) can lie off to the side,
    and a thumb driven there slid sideways off a plate's rim."""
    idx = [i for i, n in enumerate(JOINTS) if n.split("_")[0] == finger]
    row = FINGERS.index(finger)
    tip = fingertips_local(q)[row]
    jac = np.zeros((3, len(idx)))
    for k, i in enumerate(idx):
        dq = q.copy()
        dq[i] += 1e-5
        jac[:, k] = (fingertips_local(dq)[row] - tip) / 1e-5
    step = jac.T @ np.linalg.solve(jac @ jac.T + 1e-6 * np.eye(3), move)
    out = q.copy()
    out[idx] += step
    lo, hi = joint_ranges().T
    return np.clip(out, lo, hi)


def _rim_hook(radius: float, height: float, under_z: float) -> HandGrasp:
    """A plate taken by its near rim (Cutkosky 1989: a two-finger precision pinch): the thumb's
    pad on top of the rim near its edge, the index hooked under it further in, the hand over
    the edge with the fingers pointing down (the others curled out of the way).

    Why this way round: a plate held at one edge hangs its weight ``radius`` from the grasp, so
    only a couple of a downward force at the edge and an upward one further in holds it level;
    a pinch across the rim (thumb outside the edge, index in the well) pushes it down further
    in and lets it tip about its far side. The lever between the pads is how far a fingertip
    fits under the rim (1.5-2 cm), so the pinch is about weight x radius / lever, 20-30 N for a
    0.4 kg plate: a firm human pinch (tip pinch 5-8 kgf maximum, Swanson, Matev and de Groot
    1970), hence :attr:`HandGrasp.strength`.

    The index's posture is set, not solved (:data:`RIM_INDEX_DEG`): its middle and distal
    phalanges level under the rim, pad up, the knuckles clear of the support; the thumb and
    where the hand is are solved together so that the index's pad is at ``under_z`` (m above the
    support) :data:`RIM_INDEX_IN` in from the edge and the thumb's on the rim's top
    :data:`RIM_THUMB_IN` in. The hand slides in along the approach (grasp frame +x) with the
    thumb raised, then closes: the thumb presses down, the index up."""
    tilt, mcp, pip = RIM_INDEX_DEG
    a = np.radians(tilt)
    distal = np.array([np.sin(a), 0.0, -np.cos(a)])
    palmar = np.array([np.cos(a), 0.0, np.sin(a)])
    axes = np.column_stack([palmar, np.cross(distal, palmar), distal])
    # The thumb starts from its posture in a small thumb-index pinch (:func:`_top`).
    base = posture(
        thumb_cmc_abd=-16.0, thumb_cmc_flex=8.0, thumb_cmc_rot=-7.0, thumb_mcp=32.0,
        thumb_ip=19.0, index_mcp=mcp, index_pip=pip,
        **{k: v for k, v in CURLED.items() if not k.startswith("index")},
    )  # fmt: skip
    index = np.array([-radius + RIM_INDEX_IN, 0.0, under_z])
    thumb = np.array([-radius + RIM_THUMB_IN, 0.0, height + 0.002])
    mid = 0.5 * (thumb + index)
    goal = {"thumb": axes.T @ (thumb - mid), "index": axes.T @ (index - mid)}
    start = fingertips_local(base)[1] - goal["index"]
    contact, centre = solve_centred(goal, base, start, free=("thumb",))
    origin = mid - axes @ centre
    up = axes.T @ np.array([0.0, 0.0, 1.0])
    inward = axes.T @ np.array([1.0, 0.0, 0.0])
    press = -RIM_PRESS_M * (up + RIM_THUMB_OUTWARD * inward)
    closed = _push(_push(contact, "thumb", press), "index", RIM_PRESS_M * up)
    preshape = _push(contact, "thumb", 0.02 * up)
    opened = _push(preshape, "index", -RIM_LET_GO_M * up)
    wrist = Pose(origin, _mat_quat(axes))
    return HandGrasp(
        "thumb_index", wrist, np.array([1.0, 0.0, 0.0]), preshape, contact, closed,
        ("thumb", "index"), opened=opened, strength=RIM_STRENGTH, rise=RIM_RISE_M, hangs=True,
    )  # fmt: skip


def _mat_quat(mat: np.ndarray) -> np.ndarray:
    from lfd_bench.geometry import mat_to_quat

    return mat_to_quat(mat)


FLAT_DEPTH = 0.095
"""Fingertips' meeting point below the receiver for a flat object (m): the palm 6 cm above it,
so fingers curled into the palm (ring, little) clear its rim (they reach about 5 cm below it)."""
RIM_RADIUS = 0.09
"""Round flat objects wider than this (m, radius) are pinched at their rim, not across: an
adult's thumb-to-middle span is about 15-18 cm (Garrett 1971), the hand's solved span less."""
RIM_PINCH = 0.03
"""Width pinched at a rim (m): the rim's slope from the well to the edge."""
RIM_UNDER_Z = 0.018
"""Height of the index pad's centre under a plate's rim (m, above the support), as aimed: the
hand sags about 4 mm on the arm's soft weld (:data:`WELD_SOLREF`), which leaves the finger's
skin a few millimetres over the support and its top against the rim's underside."""
RIM_INDEX_DEG = (0.0, 0.0, 90.0)
"""A rim hook's hand (deg): the fingers point this far inwards from straight down (the hand
reaches forwards and down over the plate's near edge, wrist flexed), the index's MCP and PIP
flexion (its DIP straight): tilt + MCP + PIP = 90 puts its middle and distal phalanges level,
pad up, under the rim."""
RIM_THUMB_IN = 0.012
"""The thumb pad's distance in from the rim's edge (m)."""
RIM_INDEX_IN = 0.024
"""The index pad's distance in from the rim's edge (m): as far under it as the fingertip fits."""
RIM_THUMB_OUTWARD = 1.0
"""The thumb of a rim hook is driven outwards as well as down (this much per metre down): the
rim's top slopes down inwards, and a thumb pressed straight down slid inwards along it, towards
the index, till the pinch's lever (and its couple) was gone."""
RIM_LET_GO_M = 0.008
"""Letting go of a rim hook, the index's pad drops this far (m) off the rim's underside before
the hand slides back out from under it."""
RIM_RISE_M = 0.02
"""A rim hook's pre-grasp is this much (m) higher than the grasp: the last centimetres come in
slightly from above, so a hooked index a few millimetres over the support does not catch on
it."""
RIM_PRESS_M = 0.01
"""How far past its contact point each pad of a rim hook is driven (m), the thumb down and the
index up: blocked by the rim, the servos' error is the pinch."""
RIM_STRENGTH = 12.0
"""Servo stiffness factor of a rim hook's thumb and index (:attr:`HandGrasp.strength`): 24 N m
/ rad. The pinch it gives carrying a 0.4 kg plate is about 22 N a finger (lay-table seed 0),
within an adult's 50-80 N tip pinch (Swanson, Matev and de Groot 1970)."""
GRASP_TYPES = ("thumb_index", "tripod", "power_sphere", "medium_wrap")
"""The grasp types this hand performs (the four of the paper's Fig. 7)."""


@cache
def hand_grasp(
    grasp_type: str, radius: float, height: float, grip: float | None = None
) -> HandGrasp:
    """The hand's grasp of a round object (``radius``, ``height``, m) of a grasp type, taken
    ``grip`` above its base (None: the grasp type's own height)."""
    if grasp_type == "medium_wrap":
        return _wrap(grasp_type, radius, height, spread=0.0, grip=grip)
    if grasp_type in ("thumb_index", "tripod", "power_sphere"):
        # Fingertips 1.5 cm below a tall object's rim; on a flat one (a saucer) near its top
        # edge, the pads clear of the table.
        if radius > RIM_RADIUS and grasp_type == "thumb_index":
            return _rim_hook(radius, height, RIM_UNDER_Z if grip is None else grip)
        if radius > RIM_RADIUS:
            # Wider than the hand spans: pinched at the near rim, the thumb outside its edge,
            # the fingers in the well against the rim.
            grip = height - 0.004 if grip is None else grip
            return _top(grasp_type, RIM_PINCH, grip, radius - RIM_PINCH / 2 + 0.004, FLAT_DEPTH)
        if grip is None:
            grip = height - 0.015 if height > 0.05 else max(height - 0.001, 0.012)
        return _top(grasp_type, 2 * radius, grip, depth=FLAT_DEPTH if height < 0.05 else 0.075)
    from lfd_bench.exceptions import UnknownNameError

    raise UnknownNameError("hand grasp type", grasp_type, GRASP_TYPES)
