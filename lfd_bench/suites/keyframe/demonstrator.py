"""The motion-capture demonstrator: a person in the robot's place, recorded by optical mocap.

Cui et al. (2024), §4.1-§4.2 and §5: the demonstrator wears 18 markers and is recorded by
eight cameras; the keyframe gesture (Fig. 2) cuts the task into action primitives (Table 1).
:class:`MotionCapturePerson` (``"mocap-human"``) plays a :mod:`.script` in two steps:

1. :func:`perform`: what the person really does. Each arm moves along minimum-jerk paths
   through its via points (Flash & Hogan 1985: a quintic through via points at given times,
   at rest at the ends of each stroke), with the demonstration's own speed (x0.9-1.1), via
   points reached a few mm off, and physiological tremor (about 0.5 mm RMS at 8-12 Hz; Elble
   and Koller, Tremor, 1990, for the 8-12 Hz component of postural hand tremor). The middle
   finger–thumb angle is held at 80 +/- 10 deg (§4.4: slow wander of up to 6 deg and 0.5 deg
   of tremor); a keyframe closes it to about 20 deg and opens it again over 0.3-0.6 s
   (Fig. 2b), centred where the script says; a grasp closes the index on the thumb.
2. :func:`capture`: what the system measures (:mod:`.mocap`): markers with gaps and noise,
   through the recording's calibration, and from them the end-effector poses (fitted to the
   three hand markers), the finger angle and the thumb–index distance.

Streams (the repository's format holds finite numbers only, so a gap is a missing sample:
each measured stream carries only the frames where it was measured, on the clock
``k / frame_hz``; :func:`on_clock` puts the NaN back): ``marker/<name>`` (n, 3) in the base
frame, ``ee/<arm>`` (n, 7: position, w-x-y-z quaternion), ``finger_angle/<arm>`` (n,) deg,
``jaw/<arm>`` (n,) m. As in the observed demonstrator, the truth is kept apart under
``truth/`` (``truth/ee/<arm>``, ``truth/marker/<name>``, ``truth/finger_angle/<arm>``,
``truth/jaw/<arm>`` on every frame) and, being too short for streams (a stream needs two
samples), the scripted keyframe times and jaw events are in the meta under
``truth/keyframes/<arm>`` and ``truth/jaw_events/<arm>``. No learner reads ``truth``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.interpolate import make_interp_spline
from scipy.spatial.transform import Rotation

from lfd_bench._resources import data_dir
from lfd_bench.demo.demonstrators import Demonstrator, register_demonstrator
from lfd_bench.demo.record import Demonstration, Stream
from lfd_bench.learners import capabilities as caps
from lfd_bench.sim.motion import minimum_jerk
from lfd_bench.suites.keyframe import mocap
from lfd_bench.suites.keyframe.person import (
    ARMS,
    FINGER_RADIUS,
    HAND_MIRROR,
    JAW_OPEN,
    MARKER_BODY,
    MARKERS,
    PALM_RADIUS,
    Capsule,
    pose_arm,
    torso_capsules,
)
from lfd_bench.suites.keyframe.robot import paper_pose
from lfd_bench.suites.keyframe.script import DEMONSTRATOR, MocapScript, Via, load_mocap_script

if TYPE_CHECKING:
    from lfd_bench.sim.scene import Scene
    from lfd_bench.tasks import TaskSpec

SENSOR_STREAM = 0x3C4
"""Second entry of the capture system's noise seed, ``default_rng([seed, SENSOR_STREAM])``:
apart from the person's, so that sensor noise does not change what the person does."""
CALIBRATION_STREAM = 0xCA1
HOLD_ANGLE_DEG = 80.0
WANDER_DEG = 3.0
"""Amplitude of each of two slow sinusoids of the held angle (up to 6 deg together)."""
FINGER_TREMOR_DEG = 0.5
GESTURE_S = (0.3, 0.6)
GESTURE_MIN_DEG = (15.0, 25.0)
GRIP_S = 0.4
"""Seconds for thumb and index to close on an object or open from it."""
OBJECT_OCCLUSION = 0.4
"""An object occludes as a sphere of this fraction of its size: a held block sits partly
between the fingers, whose own capsules already occlude."""
TAIL_S = 0.5
"""The recording runs on this long after the last motion."""


@dataclass(frozen=True)
class Performance:
    """What the person did, every frame: the truth the capture system measures."""

    t: np.ndarray
    pos: dict[str, np.ndarray]
    rot: dict[str, np.ndarray]
    angle_deg: dict[str, np.ndarray]
    jaw_m: dict[str, np.ndarray]
    objects: dict[str, np.ndarray]
    object_size: dict[str, float]
    keyframes: dict[str, list[float]]
    jaw_events: dict[str, list[tuple[float, str, str]]]
    speed: float


def _tremor(t: np.ndarray, rms: float, dims: int, rng: np.random.Generator) -> np.ndarray:
    """Sum of three sinusoids per dimension at 8-12 Hz, scaled to ``rms`` over ``dims``."""
    out = np.zeros((len(t), dims))
    for d in range(dims):
        f = rng.uniform(8.0, 12.0, 3)
        ph = rng.uniform(0.0, 2 * np.pi, 3)
        out[:, d] = np.sin(2 * np.pi * f[None, :] * t[:, None] + ph[None, :]).sum(1)
    return out * rms / np.sqrt(1.5 * dims)  # each sinusoid has variance 1/2


@dataclass(frozen=True)
class _Timing:
    arrive: np.ndarray
    depart: np.ndarray


def _timing(vias: tuple[Via, ...], speed: float) -> _Timing:
    arrive, depart, t = [], [], 0.0
    for via in vias:
        t += via.duration / speed
        arrive.append(t)
        t += via.pause / speed
        depart.append(t)
    return _Timing(np.array(arrive), np.array(depart))


def _strokes(vias: tuple[Via, ...]) -> list[tuple[int, int]]:
    """Index ranges [i, j] of motion between two rests (pass-through points in between)."""
    rests = [0] + [i for i in range(1, len(vias) - 1) if vias[i].stops] + [len(vias) - 1]
    return [(a, b) for a, b in zip(rests[:-1], rests[1:], strict=True) if b > a]


def _arm_motion(
    arm: str, vias: tuple[Via, ...], timing: _Timing, t: np.ndarray, jitter_m: float,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    poses = [paper_pose(arm, v.pos_mm, v.euler_deg) for v in vias]
    pts = np.array([p.pos for p in poses]) + rng.normal(0.0, jitter_m, (len(vias), 3))
    rots = Rotation.from_matrix(np.array([p.rotation for p in poses]))
    pos = np.broadcast_to(pts[0], (len(t), 3)).copy()
    rot = np.broadcast_to(rots[0].as_matrix(), (len(t), 3, 3)).copy()
    zero = [(1, np.zeros(3)), (2, np.zeros(3))]
    for a, b in _strokes(vias):
        knots = np.concatenate([[timing.depart[a]], timing.arrive[a + 1 : b + 1]])
        spline = make_interp_spline(knots, pts[a : b + 1], k=5, bc_type=(zero, zero))
        after = t >= knots[0]
        pos[after] = spline(np.minimum(t[after], knots[-1]))
        for i in range(a, b):
            t0 = timing.depart[a] if i == a else timing.arrive[i]
            t1 = timing.arrive[i + 1]
            step = (rots[i].inv() * rots[i + 1]).as_rotvec()
            after = t >= t0
            u = minimum_jerk(np.clip((t[after] - t0) / (t1 - t0), 0.0, 1.0))
            rot[after] = (rots[i] * Rotation.from_rotvec(np.outer(u, step))).as_matrix()
    return pos, rot


def _ramp(t: np.ndarray, t0: float, duration: float) -> np.ndarray:
    return np.asarray(minimum_jerk(np.clip((t - t0) / duration, 0.0, 1.0)))


def perform(script: MocapScript, rng: np.random.Generator) -> Performance:
    """The person's true motion and finger signals for one demonstration drawn from ``rng``."""
    var = script.variability
    speed = float(rng.uniform(*var.speed))
    timings = {arm: _timing(script.arms[arm], speed) for arm in ARMS}
    end = max(float(tm.depart[-1]) for tm in timings.values()) + TAIL_S + max(GESTURE_S)
    t = np.arange(0.0, end, 1.0 / mocap.FRAME_HZ)
    sizes = {o.name: o.size_mm / 1000.0 for o in script.objects}
    pos, rot, angle, jaw, keyframes, jaw_events = {}, {}, {}, {}, {}, {}
    for arm in ARMS:
        vias, tm = script.arms[arm], timings[arm]
        p, r = _arm_motion(arm, vias, tm, t, var.via_jitter_mm / 1000.0, rng)
        pos[arm] = p + _tremor(t, var.tremor_mm / 1000.0, 3, rng)
        rot[arm] = r
        f, ph = rng.uniform(0.05, 0.25, 2), rng.uniform(0, 2 * np.pi, 2)
        hold = HOLD_ANGLE_DEG + WANDER_DEG * np.sin(2 * np.pi * f * t[:, None] + ph).sum(1)
        a = hold + _tremor(t, FINGER_TREMOR_DEG, 1, rng)[:, 0]
        keyframes[arm] = []
        for via, t_arrive in zip(vias, tm.arrive, strict=True):
            if not via.keyframe:
                continue
            centre = float(t_arrive + via.pause / speed / 2.0)
            span, low = rng.uniform(*GESTURE_S), rng.uniform(*GESTURE_MIN_DEG)
            u = np.clip((t - centre) / span + 0.5, 0.0, 1.0)
            a = a - (a - low) * 0.5 * (1.0 - np.cos(2 * np.pi * u))
            keyframes[arm].append(centre)
        angle[arm] = a
        j = JAW_OPEN + 0.001 * np.sin(2 * np.pi * rng.uniform(0.05, 0.2) * t)
        jaw_events[arm] = []
        for via, t_arrive in zip(vias, tm.arrive, strict=True):
            if via.grasp:
                closed = sizes[via.grasp] + 2 * FINGER_RADIUS
                j = j + (closed - j) * _ramp(t, t_arrive, GRIP_S)
                jaw_events[arm].append((float(t_arrive), "close", via.grasp))
            if via.release:
                j = j + (JAW_OPEN - j) * _ramp(t, t_arrive, GRIP_S)
                jaw_events[arm].append((float(t_arrive), "open", via.release))
        jaw[arm] = j
    objects = _carry(script, t, pos, rot, jaw_events)
    return Performance(t, pos, rot, angle, jaw, objects, sizes, keyframes, jaw_events, speed)


def _carry(
    script: MocapScript,
    t: np.ndarray,
    pos: dict[str, np.ndarray],
    rot: dict[str, np.ndarray],
    jaw_events: dict[str, list[tuple[float, str, str]]],
) -> dict[str, np.ndarray]:
    """Where each object is: on the table, in the grasping hand from the grasp on (held
    where it was when the fingers closed), and on the other hand once released above
    it (the picking task's left hand, Table 7: on its back, :data:`.person.HAND_MIRROR`); an
    object released elsewhere stays put."""
    out = {}
    events = sorted(
        (time + (GRIP_S if kind == "close" else 0.0), kind, arm, obj)
        for arm, evs in jaw_events.items()
        for time, kind, obj in evs
    )
    for o in script.objects:
        size = o.size_mm / 1000.0
        p = np.broadcast_to(np.array(o.pos_mm) / 1000.0, (len(t), 3)).copy()
        for time, kind, arm, obj in events:
            if obj != o.name:
                continue
            k = min(int(np.searchsorted(t, time)), len(t) - 1)
            if kind == "close":
                local = rot[arm][k].T @ (p[k] - pos[arm][k])
                hand = arm
            else:
                other = ARMS[1 - ARMS.index(arm)]
                if np.linalg.norm(pos[other][k] - p[k]) > 0.3:
                    p[k:] = p[k]
                    continue
                local = np.array([0.0, PALM_RADIUS + size / 2, 0.0]) * HAND_MIRROR[other]
                hand = other
            p[k:] = pos[hand][k:] + np.einsum("tij,j->ti", rot[hand][k:], local)
        out[o.name] = p
    return out


def _quat_wxyz(rot: np.ndarray) -> np.ndarray:
    """(T, 4) w-x-y-z quaternions, signs kept continuous; NaN rows stay NaN."""
    q = np.full((len(rot), 4), np.nan)
    ok = ~np.isnan(rot).any(axis=(1, 2))
    if ok.any():
        xyzw = Rotation.from_matrix(rot[ok]).as_quat()
        wxyz = xyzw[:, [3, 0, 1, 2]]
        flip = np.cumprod(np.where(np.sum(wxyz[1:] * wxyz[:-1], 1) < 0, -1.0, 1.0))
        wxyz[1:] *= flip[:, None]
        wxyz *= np.sign(wxyz[0, 0]) or 1.0
        q[ok] = wxyz
    return q


@dataclass(frozen=True)
class Capture:
    """What the system measured (NaN: a gap) and saw (cameras per marker and frame)."""

    markers: dict[str, np.ndarray]
    truth_markers: dict[str, np.ndarray]
    cameras: dict[str, np.ndarray]
    ee: dict[str, np.ndarray]
    angle_deg: dict[str, np.ndarray]
    jaw_m: dict[str, np.ndarray]


def capture(
    perf: Performance,
    calibration: mocap.Calibration,
    rng: np.random.Generator,
    noise_m: float = mocap.MARKER_NOISE_M,
    extra_gaps: float = 0.0,
) -> Capture:
    """Record a performance: pose the body, cast the rays, measure, derive the hand signals.
    ``noise_m`` and ``extra_gaps`` (:func:`.mocap.drop_bursts`) degrade the capture for
    robustness studies; the defaults are the system's own."""
    n = len(perf.t)
    truth: dict[str, np.ndarray] = {}
    normals: dict[str, np.ndarray] = {}
    occluders: list[Capsule] = torso_capsules(n)
    for arm in ARMS:
        posed = pose_arm(arm, perf.pos[arm], perf.rot[arm], perf.angle_deg[arm], perf.jaw_m[arm])
        truth.update(posed.markers)
        normals.update(posed.normals)
        occluders += posed.capsules
    for name, p in perf.objects.items():
        occluders.append(Capsule(name, p, p, OBJECT_OCCLUSION * perf.object_size[name]))
    truth = {m: truth[m] for m in MARKERS}
    seen = mocap.cameras_seeing(truth, occluders, normals=normals)
    seen = mocap.drop_bursts(seen, extra_gaps, rng)
    measured = mocap.measure(truth, seen, calibration, rng, noise_m)
    ee, angle, jaw = {}, {}, {}
    for arm in ARMS:
        p, r = mocap.fit_hand(arm, {k: measured[f"{arm}_{k}"] for k in mocap.HAND_RIG})
        ee[arm] = np.concatenate([p, _quat_wxyz(r)], axis=1)
        angle[arm] = mocap.finger_angle_deg(
            arm, p, r, measured[f"{arm}_thumb_tip"], measured[f"{arm}_middle_tip"]
        )
        jaw[arm] = mocap.jaw_m(measured[f"{arm}_thumb_tip"], measured[f"{arm}_index_tip"])
    return Capture(measured, truth, seen, ee, angle, jaw)


def _gapped(t: np.ndarray, x: np.ndarray) -> Stream | None:
    ok = ~np.isnan(x.reshape(len(x), -1)).any(axis=1)
    return Stream(t[ok], x[ok]) if ok.sum() >= 2 else None


def on_clock(demo: Demonstration, name: str) -> np.ndarray:
    """A measured stream on every frame of the recording, NaN where it was a gap."""
    s = demo.stream(name)
    hz, frames = float(demo.meta["frame_hz"]), int(demo.meta["frames"])
    out = np.full((frames, *s.x.shape[1:]), np.nan)
    out[np.rint(s.t * hz).astype(int)] = s.x
    return out


def _streams(perf: Performance, cap: Capture) -> tuple[dict[str, Stream], list[str]]:
    t = perf.t
    streams: dict[str, Stream] = {}
    never: list[str] = []
    measured: dict[str, np.ndarray] = {f"marker/{m}": cap.markers[m] for m in MARKERS}
    for arm in ARMS:
        measured[f"ee/{arm}"] = cap.ee[arm]
        measured[f"finger_angle/{arm}"] = cap.angle_deg[arm]
        measured[f"jaw/{arm}"] = cap.jaw_m[arm]
    for name, x in measured.items():
        s = _gapped(t, x)
        if s is None:
            never.append(name)
        else:
            streams[name] = s
    for m in MARKERS:
        streams[f"truth/marker/{m}"] = Stream(t, cap.truth_markers[m])
    for arm in ARMS:
        pose = np.concatenate([perf.pos[arm], _quat_wxyz(perf.rot[arm])], axis=1)
        streams[f"truth/ee/{arm}"] = Stream(t, pose)
        streams[f"truth/finger_angle/{arm}"] = Stream(t, perf.angle_deg[arm])
        streams[f"truth/jaw/{arm}"] = Stream(t, perf.jaw_m[arm])
    return streams, never


def record(
    script: MocapScript,
    seed: int,
    noise_m: float = mocap.MARKER_NOISE_M,
    extra_gaps: float = 0.0,
) -> Demonstration:
    """Perform a script with the person drawn from ``seed`` and record it (``noise_m`` and
    ``extra_gaps``: see :func:`capture`; the same seed, the same person at any noise)."""
    rng = np.random.default_rng(seed)
    perf = perform(script, rng)
    calibration = mocap.draw_calibration(np.random.default_rng([seed, CALIBRATION_STREAM]))
    sensor = np.random.default_rng([seed, SENSOR_STREAM])
    cap = capture(perf, calibration, sensor, noise_m, extra_gaps)
    streams, never = _streams(perf, cap)
    meta: dict[str, Any] = {
        "frames": len(perf.t),
        "frame_hz": mocap.FRAME_HZ,
        "script": script.source.name,
        "speed": perf.speed,
        "marker_bodies": MARKER_BODY,
        "cameras": mocap.CAMERAS.tolist(),
        "calibration": calibration.to_dict(),
        "gap_fraction": {m: float(np.mean(cap.cameras[m] < mocap.MIN_CAMERAS)) for m in MARKERS},
        "never_measured": never,
        "task_success": None,
    }
    for arm in ARMS:
        meta[f"truth/keyframes/{arm}"] = perf.keyframes[arm]
        meta[f"truth/jaw_events/{arm}"] = [list(e) for e in perf.jaw_events[arm]]
    return Demonstration(
        task=script.task,
        demonstrator=DEMONSTRATOR,
        demonstrator_version=script.version,
        seed=seed,
        streams=streams,
        events=(),
        meta=meta,
    )


def record_script(script_path: str | Path, seed: int) -> Demonstration:
    """Record one demonstration of the script at ``script_path`` (no task registry needed)."""
    return record(load_mocap_script(script_path), seed)


def script_path(task_id: str) -> Path:
    """The shipped script of a keyframe task: ``scripted_demos/keyframe/<name>.toml``."""
    suite, name = task_id.split("/", 1)
    return data_dir("scripted_demos") / suite / f"{name}.toml"


class MotionCapturePerson(Demonstrator):
    """A person recorded by optical motion capture (Cui et al. 2024, §4.2): the learner gets
    marker positions with gaps, the end-effector poses and the finger signals, never the
    person's true motion."""

    name = DEMONSTRATOR
    version = 1
    records = frozenset(
        {
            caps.MOCAP_MARKERS,  # marker/<name>
            caps.EE_POSES,  # ee/<arm>: the person's hands fitted to their markers
            caps.FINGER_SIGNALS,  # finger_angle/<arm>, jaw/<arm>
        }
    )

    def count(self, task: TaskSpec) -> int:
        return load_mocap_script(script_path(task.script_id)).demonstrations

    def check_script(self, task: TaskSpec) -> None:
        load_mocap_script(script_path(task.script_id))

    def record(self, scene: Scene, seed: int) -> Demonstration:
        return record_script(script_path(scene.task.script_id), seed)

    def metrics(self, demo: Demonstration) -> dict[str, float]:
        gaps = demo.meta["gap_fraction"]
        return {
            "demo_frames": float(demo.meta["frames"]),
            "marker_gap_fraction": float(np.mean(list(gaps.values()))),
        }

    def summary(self, demo: Demonstration) -> str:
        m = self.metrics(demo)
        return (
            f"{demo.duration:.1f} s, {int(m['demo_frames'])} frames, "
            f"{100 * m['marker_gap_fraction']:.1f} % of marker samples are gaps"
        )


register_demonstrator(MotionCapturePerson())
