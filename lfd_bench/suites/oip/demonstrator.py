"""The observed demonstrator: a person at the table, filmed by the robot's head camera.

:class:`ObservedHuman` plays an :class:`~.script.ObservedScript` with the
two mocap hands of :mod:`.hands`, so objects really move in the physics (carried,
tilted, stirred, held still, dropped). The head camera films it at the script's frame rate as
RGB-D frames; each frame's depth and segmentation images give the hand pixels, back-projected to
3-D points; the depth is the sensor's (:class:`~lfd_bench.sim.depth_noise.DepthNoise`) and the
hand mask the segmentation's (:class:`~lfd_bench.perception.tracking.HandMaskNoise`, with its
IOU against the true mask kept in the demonstration's meta as ``hand_mask_iou``).
:func:`perceive` then turns the recording into what the OIP system perceives (the
trackers of :mod:`lfd_bench.perception.tracking`, with drift under occlusion and a supervisor's
corrections, and contact counts from ragged hand masks against the *tracked* objects), and
:func:`record_observed_demonstration` stores that as a :class:`Demonstration`. The true poses are
kept in the file under ``truth/`` for diagnostics; no learner reads them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np
from dm_control import mjcf
from scipy.spatial.transform import Rotation

from lfd_bench.demo.demonstrators import Demonstrator, register_demonstrator
from lfd_bench.demo.record import Demonstration, Event, Stream
from lfd_bench.demo.script import ViaPoint
from lfd_bench.evaluation.success import evaluate_success
from lfd_bench.geometry import Pose
from lfd_bench.learners import capabilities as caps
from lfd_bench.perception.boxes import boxes_of
from lfd_bench.perception.depth import depth_to_points
from lfd_bench.perception.tracking import (
    HAND_MASK,
    HandMaskNoise,
    TrackerConfig,
    hand_contact_signals,
    mask_iou,
    occlusion_fraction,
    track_objects,
    track_wrists,
)
from lfd_bench.sim.camera import camera_extrinsics, camera_intrinsics
from lfd_bench.sim.depth_noise import KINECT_V1, DepthNoise
from lfd_bench.sim.motion import minimum_jerk, slerp
from lfd_bench.sim.placement import demo_placement
from lfd_bench.sim.robots import RobotSpec
from lfd_bench.sim.scene import GraspRecord, Scene
from lfd_bench.suites.oip.hands import SIDES, ObservedHands, add_observed_hands
from lfd_bench.suites.oip.script import HandAction, ObservedScript, observed_script_for
from lfd_bench.tasks import TaskSpec

DEMONSTRATOR = "observed-human"
FRAME_SIZE = (640, 480)
"""The paper's ASUS Xtion RGB-D camera."""
GRIP_S = 0.6
"""Seconds for a hand to close on an object or open again."""
NO_POINT_M = 10.0
"""Stand-in distance when no hand point is seen (files hold finite numbers only)."""
HAND_CENTRE = np.array([0.0, 0.0, 0.07])
"""Middle of the hand in the wrist frame: where it hides objects from the camera."""
HAND_RADIUS = 0.05
NESTED_M = 0.04
"""Two objects whose origins are this close (a cup in a cup) look like one to the tracker."""
SENSOR_STREAM = 0x5E5
"""Second entry of the seed of the camera's own noise: ``default_rng([seed, SENSOR_STREAM])``,
apart from the person's variability so that sensor noise does not change what the person does."""
NOISE_MARGIN_PX = 8
"""Pixels around the hand masks where sensor noise is simulated (only hand pixels are read)."""


def _euler_quat(euler_deg: tuple[float, float, float]) -> np.ndarray:
    x, y, z, w = Rotation.from_euler("XYZ", euler_deg, degrees=True).as_quat()
    return np.array([w, x, y, z])


@dataclass
class Recording:
    """What happened and what the camera saw, frame by frame (true poses: box frames)."""

    t: list[float] = field(default_factory=list)
    objects: dict[str, list[np.ndarray]] = field(default_factory=dict)
    wrists: dict[str, list[np.ndarray]] = field(default_factory=dict)
    hand_points: dict[str, list[np.ndarray]] = field(default_factory=dict)
    hand_iou: dict[str, list[float]] = field(default_factory=dict)
    """Per hand and frame: IOU of the segmented mask against the true one (NaN: hand unseen)."""
    events: list[Event] = field(default_factory=list)


@dataclass
class _Track:
    """One hand's motion within a step: key poses (of the wrist, or of the held object)."""

    times: list[float]
    poses: list[Pose]
    closure: tuple[float, float] = (0.0, 0.0)

    def at(self, t: float) -> Pose:
        if t <= self.times[0]:
            return self.poses[0]
        for i in range(1, len(self.times)):
            if t <= self.times[i]:
                span = self.times[i] - self.times[i - 1]
                u = float(minimum_jerk((t - self.times[i - 1]) / span)) if span > 0 else 1.0
                a, b = self.poses[i - 1], self.poses[i]
                return Pose(a.pos + u * (b.pos - a.pos), slerp(a.quat, b.quat, u))
        return self.poses[-1]

    @property
    def end(self) -> float:
        return self.times[-1]


class ObservedHuman:
    """Plays a script with the scene's two hands and films it with the task's camera.

    ``sensor_rng`` draws the camera's depth noise and the segmentation's mask errors; with
    ``depth_noise`` or ``mask_noise`` set to ``None`` that part is exact (for tests).
    """

    def __init__(
        self,
        scene: Scene,
        script: ObservedScript,
        rng: np.random.Generator,
        sensor_rng: np.random.Generator | None = None,
        depth_noise: DepthNoise | None = KINECT_V1,
        mask_noise: HandMaskNoise | None = HAND_MASK,
    ) -> None:
        if not isinstance(scene.human, ObservedHands):
            raise ValueError(f"{scene.task.id} is not demonstrated by an observed person")
        self.scene, self.script, self.rng = scene, script, rng
        self.sensor_rng = sensor_rng if sensor_rng is not None else np.random.default_rng(rng)
        self.depth_noise, self.mask_noise = depth_noise, mask_noise
        self.hands = scene.human
        self.speed = float(rng.uniform(*script.variability.speed))
        self.closure = {s: 0.0 for s in SIDES}
        self.grip_offset: dict[str, Pose] = {}
        """Per holding hand: the wrist seen from the held object (fixed while gripped)."""
        self.boxes = boxes_of(scene.model, [o.name for o in scene.task.rigid_objects])
        width, height = FRAME_SIZE
        self.renderer = mujoco.Renderer(scene.model, height, width)
        self.K = camera_intrinsics(scene.model, scene.task.camera, width, height)
        self._hand_geoms = {s: self.hands.geoms[i * 2 : i * 2 + 2] for i, s in enumerate(SIDES)}

    # -- where things are -------------------------------------------------------------------

    def _object_frame(self, name: str) -> Pose:
        pose = self.scene.object_pose(name)
        if self.scene.task.object(name).yaw_symmetry == 0:  # round: only its position means much
            return Pose(pose.pos, np.array([1.0, 0.0, 0.0, 0.0]))
        return pose

    def _moving(self, side: str) -> Pose:
        """The pose a move of this hand drives: the held object's, or the wrist's."""
        held = self.hands.held[side]
        if held is not None:
            return self.scene.object_pose(held)
        return self.hands.wrist(self.scene.data, side)

    def _via_pose(self, via: ViaPoint, start: Pose) -> Pose:
        quat = _euler_quat(via.euler_deg)
        if via.frame == "start":
            turn = Pose(np.zeros(3), quat)
            return Pose(start.pos + np.array(via.pos), (turn @ Pose(np.zeros(3), start.quat)).quat)
        frame = Pose.identity() if via.frame == "world" else self._object_frame(via.frame)
        pose = frame @ Pose(np.array(via.pos), quat)
        if not via.exact:
            jitter = self.rng.normal(0.0, self.script.variability.via_jitter_m / np.sqrt(3), 3)
            pose = Pose(pose.pos + jitter, pose.quat)
        return pose

    def _track(self, side: str, action: HandAction | None) -> _Track:
        start = self._moving(side)
        c = self.closure[side]
        if action is None:
            return _Track([0.0], [start], (c, c))
        if action.kind == "move":
            times, poses, t = [0.0], [start], 0.0
            for via in action.via:
                goal = self._via_pose(via, start)
                t += via.duration / self.speed
                times.append(t)
                poses.append(goal)
                if via.pause:
                    t += via.pause / self.speed
                    times.append(t)
                    poses.append(goal)
            return _Track(times, poses, (c, c))
        if action.kind == "hold":
            return _Track([0.0, action.duration / self.speed], [start, start], (c, c))
        if action.kind == "grip":
            return _Track([0.0, GRIP_S], [start, start], (c, 1.0))
        return _Track([0.0, GRIP_S], [start, start], (c, 0.0))  # release

    # -- playing ----------------------------------------------------------------------------

    def _set_hand(self, side: str, track: _Track, t: float) -> None:
        pose = track.at(t)
        held = self.hands.held[side]
        wrist = pose @ self.grip_offset[side] if held is not None else pose
        u = min(1.0, t / track.end) if track.end > 0 else 1.0
        c0, c1 = track.closure
        self.closure[side] = c0 + u * (c1 - c0)
        self.hands.set_wrist(self.scene.data, side, wrist, self.closure[side])

    def _frame(self, rec: Recording) -> None:
        s = self.scene
        s.sample()  # the trial log (lifts, visits) at the camera's frames, as a trial's trace
        rec.t.append(float(s.data.time))
        for name, box in self.boxes.items():
            rec.objects.setdefault(name, []).append(box.box_pose(s.object_pose(name)).to_array())
        for side in SIDES:
            rec.wrists.setdefault(side, []).append(self.hands.wrist(s.data, side).to_array())
        r = self.renderer
        r.enable_depth_rendering()
        r.update_scene(s.data, s.task.camera)
        depth = r.render().copy()
        r.disable_depth_rendering()
        r.enable_segmentation_rendering()
        r.update_scene(s.data, s.task.camera)
        seg = r.render()
        r.disable_segmentation_rendering()
        R, p = camera_extrinsics(s.model, s.data, s.task.camera)
        is_geom = seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)
        truth = {side: is_geom & np.isin(seg[..., 0], self._hand_geoms[side]) for side in SIDES}
        masks = {
            side: self.mask_noise.apply(m, self.sensor_rng) if self.mask_noise else m
            for side, m in truth.items()
        }
        depth = self._sensor_depth(depth, masks)
        for side in SIDES:
            pts = depth_to_points(depth, self.K, R, p, mask=masks[side])
            rec.hand_points.setdefault(side, []).append(pts)
            rec.hand_iou.setdefault(side, []).append(mask_iou(masks[side], truth[side]))

    def _sensor_depth(self, depth: np.ndarray, masks: dict[str, np.ndarray]) -> np.ndarray:
        """The sensor's depth where the hand masks read it (a box around them; only hand
        pixels are back-projected, so noise elsewhere would cost time and change nothing)."""
        if self.depth_noise is None:
            return depth
        union = np.logical_or.reduce(list(masks.values()))
        if not union.any():
            return depth
        rows, cols = np.nonzero(union)
        h, w = depth.shape
        r0, r1 = max(rows.min() - NOISE_MARGIN_PX, 0), min(rows.max() + NOISE_MARGIN_PX + 1, h)
        c0, c1 = max(cols.min() - NOISE_MARGIN_PX, 0), min(cols.max() + NOISE_MARGIN_PX + 1, w)
        K = self.K.copy()
        K[0, 2] -= c0
        K[1, 2] -= r0
        out = depth.copy()
        out[r0:r1, c0:c1] = self.depth_noise.apply(depth[r0:r1, c0:c1], K, self.sensor_rng)
        return out

    def _begin(self, side: str, action: HandAction | None, rec: Recording) -> None:
        """Events at a step's start: a release lets go at once (the hand then opens)."""
        if action is not None and action.kind == "release" and self.hands.held[side]:
            rec.events.append(Event(float(self.scene.data.time), "release", {"hand": side}))
            self.hands.release(self.scene.data, side)
            self.grip_offset.pop(side, None)

    def _finish(self, side: str, action: HandAction | None, rec: Recording) -> None:
        """Events at a step's end: a grip closes on its object once the fingers are closed."""
        if action is not None and action.kind == "grip":
            s = self.scene
            obj_pose = s.object_pose(action.object)
            self.hands.grip(s.data, side, action.object, obj_pose)
            self.grip_offset[side] = obj_pose.inverse() @ self.hands.wrist(s.data, side)
            # The person's grip in the trial log (the wrist's z runs along the fingers, as a
            # TCP's does), so the demonstration is judged by the predicate a trial is.
            wrist = self.hands.wrist(s.data, side)
            t = float(s.data.time)
            s.grasps.append(GraspRecord(SIDES.index(side), t, wrist, (action.object,)))
            rec.events.append(
                Event(float(s.data.time), "grip", {"hand": side, "object": action.object})
            )

    def perform(self) -> Recording:
        s = self.scene
        m, d = s.model, s.data
        rec = Recording()
        frame_dt = 1.0 / self.script.frame_hz
        for side in SIDES:
            rest = self.script.rest[side]
            self.hands.set_wrist(d, side, Pose(np.array(rest.pos), _euler_quat(rest.euler_deg)), 0)
        mujoco.mj_forward(m, d)
        next_frame = float(d.time)
        dt = m.opt.timestep
        for step in self.script.steps:
            for side in SIDES:
                self._begin(side, step.hands.get(side), rec)
            tracks = {side: self._track(side, step.hands.get(side)) for side in SIDES}
            duration = max(tr.end for tr in tracks.values())
            for k in range(int(np.ceil(duration / dt)) + 1):
                tau = k * dt
                for side in SIDES:
                    self._set_hand(side, tracks[side], tau)
                if d.time >= next_frame - 1e-9:
                    mujoco.mj_forward(m, d)
                    self._frame(rec)
                    next_frame += frame_dt
                mujoco.mj_step(m, d)
            for side in SIDES:
                self._finish(side, step.hands.get(side), rec)
        return rec


def _stack(values: list[np.ndarray]) -> np.ndarray:
    return np.asarray(values, dtype=float)


def _padded(frames: list[np.ndarray]) -> np.ndarray:
    """(T, N, 3) with NaN rows where a frame had fewer points."""
    n = max(1, max(len(f) for f in frames))
    out = np.full((len(frames), n, 3), np.nan)
    for i, f in enumerate(frames):
        out[i, : len(f)] = f
    return out


def perceive(
    scene: Scene, rec: Recording, rng: np.random.Generator, cfg: TrackerConfig | None = None
) -> tuple[dict[str, Stream], dict]:
    """What the OIP system perceives of a recording: streams for the demonstration file."""
    task = scene.task
    t = np.asarray(rec.t)
    cfg = cfg or TrackerConfig(frame_rate=1.0 / float(np.median(np.diff(t))))
    names = list(rec.objects)
    truth = {n: _stack(rec.objects[n]) for n in names}
    wrists = {s: _stack(rec.wrists[s]) for s in SIDES}
    boxes = boxes_of(scene.model, names)
    extents = {n: boxes[n].extent for n in names}
    _, cam_p = camera_extrinsics(scene.model, scene.data, task.camera)
    centres = np.stack(
        [
            np.array([Pose.from_array(w).transform_point(HAND_CENTRE) for w in wrists[s]])
            for s in SIDES
        ],
        axis=1,
    )
    occlusion = {
        n: occlusion_fraction(centres, truth[n], extents[n], cam_p, HAND_RADIUS) for n in names
    }
    nested: dict[str, np.ndarray] = {}
    for obj in task.rigid_objects:
        if obj.rests_in is not None:
            close = (
                np.linalg.norm(truth[obj.name][:, :3] - truth[obj.rests_in][:, :3], axis=1)
                < NESTED_M
            )
            nested[obj.name] = close
            nested[obj.rests_in] = close
    round_objects = [o.name for o in task.rigid_objects if o.yaw_symmetry == 0]
    spheres = [n for n in round_objects if np.ptp(extents[n]) < 1e-6]  # no orientation at all
    axial = [n for n in round_objects if n not in spheres]  # only the turn about the axis
    tracked = track_objects(
        truth, extents, occlusion, nested, cfg, rng, t=t, free_rotation=spheres, axial=axial
    )
    seen_wrists, wrist_fixed = track_wrists(wrists, cfg, rng)
    streams: dict[str, Stream] = {}
    for n in names:
        streams[f"object/{n}"] = Stream(t, tracked.perceived[n])
        streams[f"truth/object/{n}"] = Stream(t, truth[n])
        streams[f"corrected/{n}"] = Stream(t, tracked.corrected[n].astype(float))
    for s in SIDES:
        streams[f"wrist/{s}"] = Stream(t, seen_wrists[s])
        streams[f"truth/wrist/{s}"] = Stream(t, wrists[s])
        streams[f"corrected_wrist/{s}"] = Stream(t, wrist_fixed[s].astype(float))
        points = _padded(rec.hand_points[s])
        for n in names:
            counts, dist = hand_contact_signals(points, tracked.perceived[n], extents[n])
            streams[f"hand_points/{s}/{n}"] = Stream(t, counts.astype(float))
            streams[f"hand_min_dist/{s}/{n}"] = Stream(
                t, np.where(np.isfinite(dist), dist, NO_POINT_M)
            )
    any_object = np.zeros(len(t), dtype=bool)
    for n in names:
        any_object |= tracked.corrected[n]
    meta = {
        "frames": len(t),
        "frame_hz": cfg.frame_rate,
        "corrected_frames": int(any_object.sum()),
        "corrected_frames_by_object": {n: int(tracked.corrected[n].sum()) for n in names},
        "corrected_wrist_frames": {s: int(wrist_fixed[s].sum()) for s in SIDES},
        "object_extents": {n: extents[n].tolist() for n in names},
        "hand_mask_iou": _mean_iou(rec),
    }
    return streams, meta


def _mean_iou(rec: Recording) -> float | None:
    """Mean hand-mask IOU over the frames and hands where a hand was in view (None: never)."""
    values = np.array([v for side in rec.hand_iou.values() for v in side], dtype=float)
    values = values[np.isfinite(values)]
    return float(values.mean()) if len(values) else None


def record_observed_demonstration(
    scene: Scene, script: ObservedScript, seed: int, *, sensor_noise: bool = True
) -> Demonstration:
    """Set the demo scene up, perform the script, perceive it, judge the person's own result.

    ``sensor_noise=False`` films with exact depth and exact hand masks."""
    rng = np.random.default_rng(seed)
    placement = demo_placement(scene.task)
    scene.reset(placement, rng)
    human = ObservedHuman(
        scene,
        script,
        rng,
        np.random.default_rng([seed, SENSOR_STREAM]),
        KINECT_V1 if sensor_noise else None,
        HAND_MASK if sensor_noise else None,
    )
    rec = human.perform()
    for side in SIDES:
        scene.human.release(scene.data, side)
    mujoco.mj_step(scene.model, scene.data, nstep=int(0.5 / scene.model.opt.timestep))
    success, failure, _ = evaluate_success(scene)
    streams, meta = perceive(scene, rec, rng)
    scene.human.park(scene.data)
    meta.update(
        {
            "task_success": bool(success),
            "task_failure": failure,
            "start_poses": {
                name: pose.to_array().tolist() for name, pose in _start_poses(scene, rec).items()
            },
        }
    )
    return Demonstration(
        task=scene.task.id,
        demonstrator=script.demonstrator,
        demonstrator_version=script.version,
        seed=seed,
        streams=streams,
        events=tuple(rec.events),
        meta=meta,
    )


def _start_poses(scene: Scene, rec: Recording) -> dict[str, Pose]:
    """Body poses of the objects in the first frame (for telling identical objects apart)."""
    boxes = boxes_of(scene.model, list(rec.objects))
    return {n: boxes[n].body_pose(Pose.from_array(rec.objects[n][0])) for n in rec.objects}


class ObservedPerson(Demonstrator):
    """A person filmed doing the task with both hands (Huang, Fox and Cakmak 2017, §IV): the
    robot's head camera records depth at the script's frame rate; the learner gets the perceived
    hand and object streams, never the person's true motion."""

    name = DEMONSTRATOR
    records = frozenset(
        {
            caps.HAND_POSES,  # wrist/<side>
            caps.HAND_CONTACT,  # hand_points/<side>/<n>, hand_min_dist/<side>/<n>
            caps.GRASP_EVENTS,  # grip / release events (ground truth of the filmed person)
            caps.OBJECT_POSES,  # object/<n> from the first frame
            caps.OBJECT_TRACKS,  # object/<n> and corrected/<n> on every frame, object_extents
        }
    )
    version = 1

    def add_to_scene(self, arena: mjcf.RootElement, task: TaskSpec, robot: RobotSpec) -> None:
        add_observed_hands(arena, [o.name for o in task.rigid_objects])

    def bind(self, scene: Scene) -> ObservedHands:
        return ObservedHands(scene.model, [o.name for o in scene.task.rigid_objects])

    def reset(self, scene: Scene) -> None:
        scene.human.park(scene.data)

    def count(self, task: TaskSpec) -> int:
        return observed_script_for(task.id).demonstrations

    def check_script(self, task: TaskSpec) -> None:
        observed_script_for(task.id)

    def record(self, scene: Scene, seed: int) -> Demonstration:
        return record_observed_demonstration(scene, observed_script_for(scene.task.id), seed)

    def metrics(self, demo: Demonstration) -> dict[str, float]:
        """Frames filmed and frames the supervisor corrected, as the paper's Table I counts, and
        the hand segmentation's IOU (the paper's §IV-C measure)."""
        return {
            "demo_frames": float(demo.meta["frames"]),
            "corrected_frames": float(demo.meta["corrected_frames"]),
            "corrected_wrist_frames": float(sum(demo.meta["corrected_wrist_frames"].values())),
            "hand_mask_iou": float(demo.meta.get("hand_mask_iou") or float("nan")),
        }

    def summary(self, demo: Demonstration) -> str:
        m = self.metrics(demo)
        return (
            f"{demo.duration:.1f} s, {int(m['demo_frames'])} frames filmed, "
            f"{int(m['corrected_frames'])} corrected, "
            f"task done by the demonstrator: {demo.meta.get('task_success')}"
        )


register_demonstrator(ObservedPerson())
