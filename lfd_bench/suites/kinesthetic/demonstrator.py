"""The synthetic human of the kinesthetic suite: pulls the arm and clicks the buttons.

It plays the paper's user: for each sub-skill it clicks Start Demo, pulls the TCP through the
script's via points along minimum-jerk paths (with its own speed, small via-point scatter, a
physiological tremor and pauses), clicks End Demo and Learn DMP, and opens or closes the gripper
with the buttons. It sees the true scene (it is the person at the table); the learner later sees
only the recording, in which the objects are where the cell's camera saw them before teaching
began (``object/<name>/pose``, one view held from t = 0 to the end, from the task's perception
with the run's camera calibration error) and their true poses are kept apart as
``truth/object/<name>/pose`` for diagnostics.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import mujoco
import numpy as np
from dm_control import mjcf
from scipy.spatial.transform import Rotation

from lfd_bench.demo.demonstrators import Demonstrator, register_demonstrator
from lfd_bench.demo.record import Demonstration, Stream
from lfd_bench.demo.script import DemoScript, ScriptStep, ViaPoint, script_for
from lfd_bench.evaluation.success import evaluate_success
from lfd_bench.geometry import Pose, object_frames, rotation_angle
from lfd_bench.learners import capabilities as caps
from lfd_bench.perception.localize import get_perception
from lfd_bench.sim.executor import SETTLE_S
from lfd_bench.sim.motion import minimum_jerk, slerp
from lfd_bench.sim.placement import demo_placement
from lfd_bench.sim.robots import RobotSpec
from lfd_bench.sim.scene import Scene
from lfd_bench.suites.kinesthetic.teaching import TeachingSession
from lfd_bench.tasks import TaskSpec

DEMONSTRATOR = "kinesthetic-human"
HAND_WELD = "human_hand_weld"
CAMERA_STREAM = 0xCA4
"""Second entry of the seed of the teaching session's camera noise: ``[seed, CAMERA_STREAM]``."""


def _euler_quat(euler_deg: tuple[float, float, float]) -> np.ndarray:
    x, y, z, w = Rotation.from_euler("XYZ", euler_deg, degrees=True).as_quat()
    return np.array([w, x, y, z])


class _Tremor:
    """Physiological tremor: a few 6-11 Hz sinusoids per axis with random phases."""

    def __init__(self, amplitude: float, rng: np.random.Generator) -> None:
        self.freq = rng.uniform(6.0, 11.0, size=(3, 3))
        self.phase = rng.uniform(0, 2 * np.pi, size=(3, 3))
        self.amp = amplitude / np.sqrt(3.0)

    def __call__(self, t: float) -> np.ndarray:
        return self.amp * np.sin(2 * np.pi * self.freq * t + self.phase).sum(axis=1)


class KinestheticHuman:
    """Drives a :class:`TeachingSession` through a :class:`DemoScript`."""

    def __init__(self, scene: Scene, script: DemoScript, rng: np.random.Generator) -> None:
        self.scene, self.script, self.rng = scene, script, rng
        var = script.variability
        self.speed = rng.uniform(*var.speed)
        self.tremor = _Tremor(var.tremor_m, rng)

    def _in_object_frame(self, name: str, local: Pose) -> Pose:
        """A pose given in an object's frame, where the person saw the object before teaching
        ("put the bottle back" means where it stood). For symmetric objects the person picks the
        frame that needs the least wrist turn from where the gripper is now."""
        if name == "world":
            return local
        spec = self.scene.task.object(name)
        current = self.scene.tcp_pose().quat
        options = [f @ local for f in object_frames(self.seen[name], spec.yaw_symmetry)]
        return min(options, key=lambda p: rotation_angle(p.quat, current))

    def _target(self, via: ViaPoint, step_start: Pose) -> Pose:
        local = Pose(np.asarray(via.pos, dtype=float), _euler_quat(via.euler_deg))
        if via.frame == "start":
            target = Pose(
                step_start.pos + local.pos, (Pose(np.zeros(3), step_start.quat) @ local).quat
            )
        else:
            target = self._in_object_frame(via.frame, local)
        if not via.exact:
            jitter = self.rng.normal(0.0, self.script.variability.via_jitter_m, size=3)
            target = Pose(target.pos + jitter, target.quat)
        return target

    def _move(self, session: TeachingSession, goal: Pose, duration: float) -> None:
        start = self.scene.tcp_pose()
        dt = self.scene.model.opt.timestep
        n = max(1, int(round(duration / self.speed / dt)))
        for i in range(1, n + 1):
            u = float(minimum_jerk(i / n))
            pos = start.pos + u * (goal.pos - start.pos) + self.tremor(self.scene.data.time)
            session.pull(Pose(pos, slerp(start.quat, goal.quat, u)))

    def _hold(self, session: TeachingSession, pose: Pose, seconds: float) -> None:
        dt = self.scene.model.opt.timestep
        for _ in range(int(round(seconds / dt))):
            session.pull(Pose(pose.pos + self.tremor(self.scene.data.time), pose.quat))

    def _think(self, session: TeachingSession, pose: Pose) -> None:
        """The person reaches for the mouse between pulling the arm and clicking."""
        self._hold(session, pose, self.rng.uniform(*self.script.variability.button_delay_s))

    def _motion(self, session: TeachingSession, step: ScriptStep, rest: Pose) -> Pose:
        self._think(session, rest)
        session.start_demo(step.subskill, step.target)
        start = self.scene.tcp_pose()
        for via in step.via:
            goal = self._target(via, start)
            self._move(session, goal, via.duration)
            pause = via.pause * self.rng.uniform(*self.script.variability.pause_scale)
            self._hold(session, goal, pause)
            rest = goal
        session.end_demo()
        self._think(session, rest)
        session.learn_dmp()
        return rest

    def demonstrate(self, seed: int) -> Demonstration:
        self.seen = {o.name: self.scene.object_pose(o.name) for o in self.scene.task.rigid_objects}
        camera = self.camera_view(seed)
        session = TeachingSession(self.scene, self.script.rate_hz)
        rest = self.scene.tcp_pose()
        for step in self.script.steps:
            if step.kind == "motion":
                rest = self._motion(session, step, rest)
            else:
                self._think(session, rest)
                getattr(session, step.kind)(step.subskill)
        demo = session.finish(self.scene.task.id, DEMONSTRATOR, self.script.version, seed)
        ok, failure, metrics = self._judge()
        meta = {
            "speed": self.speed,
            "task_success": ok,
            "task_failure": failure,
            "success_metrics": metrics,
        }
        # Streams hold at least two samples: the one view, held from the start to the end.
        t = np.array([0.0, float(demo.stream("robot/qpos").t[-1])])
        seen = {f"object/{n}/pose": Stream(t, np.repeat(p[None], 2, 0)) for n, p in camera.items()}
        return replace(demo, streams={**demo.streams, **seen}, meta=meta)

    def camera_view(self, seed: int) -> dict[str, np.ndarray]:
        """What the cell's camera saw of the objects before teaching: the task's perception
        (for ``vision``, the noisy image and the calibration error of the camera whose seed is
        ``seed``: the demonstration's seed, which for a run's first demonstration is the run's
        master seed, so the trials of that run look through the same calibration)."""
        task = self.scene.task
        perception = get_perception(task.perception, calibration_seed=seed)
        perception.prepare(self.scene)
        seen = perception.localize(self.scene, np.random.default_rng([seed, CAMERA_STREAM]))
        return {name: pose.to_array() for name, pose in seen.items()}

    def _judge(self) -> tuple[bool, str | None, dict[str, float]]:
        """Did the person's demonstration do the task? Judged as a trial is: hand off the arm,
        the arm holding its pose, after the scene settled."""
        s = self.scene
        s.data.ctrl[s.arm_act] = s.arm_q()
        mujoco.mj_step(s.model, s.data, nstep=int(round(SETTLE_S / s.model.opt.timestep)))
        return evaluate_success(s)


def record_demonstration(scene: Scene, script: DemoScript, seed: int) -> Demonstration:
    """Set up the demonstration scene and let the synthetic human teach the task once."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0xDE40]))
    scene.reset(demo_placement(scene.task), rng)
    return KinestheticHuman(scene, script, rng).demonstrate(seed)


def teaching_metrics(demo: Demonstration) -> dict[str, float]:
    """Teaching time and interface actions, as the paper's Tables 1-2 report them.

    The session starts at t = 0; teaching time is until the last button press. A sub-skill's
    teaching time runs from the previous sub-skill's last press to its own last press, so the
    parts add up to the total. ``interactions`` counts button presses.
    """
    events = sorted(demo.events, key=lambda e: e.t)
    if not events:
        return {"teaching_time_s": float("nan"), "interactions": 0.0}
    out = {"teaching_time_s": events[-1].t, "interactions": float(len(events))}
    last_press: dict[str, float] = {}
    for e in events:
        last_press[str(e.info.get("subskill"))] = e.t
    previous = 0.0
    for subskill, t in last_press.items():
        out[f"teaching_time_s/{subskill}"] = t - previous
        previous = t
    return out


@dataclass(frozen=True)
class TeacherHand:
    """The teacher's hand in a compiled scene: a mocap body and the weld that pulls the arm."""

    mocap: int
    weld: int


class KinestheticTeacher(Demonstrator):
    """The person who teaches by pulling the arm and clicking the paper's buttons."""

    name = DEMONSTRATOR
    version = 1
    records = frozenset(
        {
            caps.JOINT_TRAJECTORY,  # robot/qpos: the arm the person pulls
            caps.EE_POSES,  # robot/tcp_pose
            caps.TAUGHT_SEGMENTS,  # Start Demo ... End Demo with the sub-skill and its target
            caps.GRIPPER_EVENTS,  # Open / Close Gripper buttons
            caps.OBJECT_POSES,  # object/<n>/pose: the camera's one view before teaching
        }
    )

    def add_to_scene(self, arena: mjcf.RootElement, task: TaskSpec, robot: RobotSpec) -> None:
        """A mocap body that pulls the gripper base through a soft weld (inactive outside
        demonstrations)."""
        arena.worldbody.add("body", name="human_hand", mocap=True, pos=[0, 0, 1.0])
        arena.equality.add(
            "weld",
            name=HAND_WELD,
            body1="human_hand",
            body2=robot.gripper_prefix(robot.arms[0].name) + "base",
            relpose=[0, 0, 0, 1, 0, 0, 0],
            active=False,
            solref=[0.02, 1.0],
        )

    def bind(self, scene: Scene) -> TeacherHand:
        m = scene.model
        return TeacherHand(int(m.body_mocapid[m.body("human_hand").id]), m.equality(HAND_WELD).id)

    def count(self, task: TaskSpec) -> int:
        return script_for(task.id).demonstrations

    def check_script(self, task: TaskSpec) -> None:
        script_for(task.id)

    def record(self, scene: Scene, seed: int) -> Demonstration:
        return record_demonstration(scene, script_for(scene.task.id), seed)

    def metrics(self, demo: Demonstration) -> dict[str, float]:
        return teaching_metrics(demo)

    def summary(self, demo: Demonstration) -> str:
        presses = int(teaching_metrics(demo)["interactions"])
        return f"{demo.duration:.1f} s, {presses} button presses, " + (
            f"task done by the demonstrator: {demo.meta.get('task_success')}"
        )


register_demonstrator(KinestheticTeacher())
