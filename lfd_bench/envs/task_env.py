"""A gymnasium environment for any registered task, with the benchmark's start states and judge.

The environment exposes what an LfD skill gets in the benchmark and nothing more. The learner
sends joint position targets to the arm's servos and an open/close command to the gripper, and it
sees its own joint angles and gripper opening plus the object poses as *perceived* once at the start
(oracle or ArUco vision), never the true ones. Episodes start exactly where benchmark trials
start (``reset(seed=s)`` is trial seed ``s``: the same placement and the same perception noise),
and success comes from the same predicate that judges trials. So a policy trained here can be
compared with the benchmark's tables.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import mujoco
import numpy as np
from gymnasium import spaces

from lfd_bench.evaluation.success import evaluate_success
from lfd_bench.geometry import Pose
from lfd_bench.harness.trial import PERCEPTION, prepare, stream
from lfd_bench.perception.localize import Perception, get_perception
from lfd_bench.sim.render import scene_option
from lfd_bench.sim.scene import Scene
from lfd_bench.tasks import TaskSpec, get_task

CONTROL_DT = 0.04
"""Seconds of physics per env step (25 Hz): slow enough that a step moves the arm visibly, fast
enough for the servo set-points to look continuous to the 500 Hz physics."""

RENDER_CAMERA = "front"
RENDER_SIZE = (640, 480)
"""Width and height of :meth:`LfdTaskEnv.render` frames."""


POSITION_BOUND_M = 10.0
"""Bound on perceived object coordinates: far beyond any work cell, but finite, so that
normalising wrappers have a range to work with."""


class LfdTaskEnv(gymnasium.Env):
    """One task of the benchmark as a gymnasium environment.

    Parameters
    ----------
    task:
        A task id (``"kinesthetic/pick-place-block-v1"``) or a loaded :class:`TaskSpec`.
    perception:
        ``"oracle"`` (default, fast: true pose plus optional noise) or ``"vision"`` (ArUco markers
        in the task's calibrated camera, as in the paper).
    position_noise, yaw_noise:
        Oracle noise std (m, rad), as the benchmark's ``--position-noise``/``--yaw-noise``.
    render_mode:
        ``None`` or ``"rgb_array"`` (the ``front`` camera, 640 x 480).
    control_dt:
        Seconds of physics each action is held for; a multiple of the physics timestep.

    Action: ``Box(n + k)``, the robot's n arm joint position targets (rad, within the servos'
    control range; both arms' for the PR2) and one command in [0, 1] per gripper (0 open,
    1 closed). Position targets, not torques,
    because the benchmark's skills drive the same position servos, so both see the same
    dynamics.

    Observation: ``Dict`` with ``qpos`` (the arm joint angles), ``gripper`` (each pad gap in m,
    shape (k,)) and ``object/<name>`` for each rigid object: the perceived pose ``[x, y, z, qw, qx,
    qy, qz]``. The perceived pose is measured once, at reset, and then held for the whole
    episode, as in the benchmark, where localisation runs once before the skill plans. An object
    the perception did not find reads as all zeros (a zero quaternion cannot be a pose), and
    ``info["detected"]`` lists the objects that were found.

    Reward: 1.0 on the step where the task's success predicate first holds, else 0.
    ``terminated`` when it holds. ``truncated`` when the simulated time reaches the task's
    ``time_limit_s`` or the physics diverges (``info["failure"] == "physics unstable"``).
    ``info`` carries the predicate's true metrics, ``is_success`` and ``failure``. They are
    evaluation data for the experimenter and are not meant as policy input.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": int(round(1.0 / CONTROL_DT))}

    def __init__(
        self,
        task: str | TaskSpec,
        perception: str = "oracle",
        position_noise: float = 0.0,
        yaw_noise: float = 0.0,
        render_mode: str | None = None,
        control_dt: float = CONTROL_DT,
    ) -> None:
        super().__init__()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None")
        self.task = get_task(task) if isinstance(task, str) else task
        # A scene of its own, not the process-wide cache, so two envs never share physics state.
        self.scene = Scene(self.task)
        self.render_mode = render_mode
        self.perception_name = perception
        self._perception: Perception = get_perception(perception, position_noise, yaw_noise)
        self._perception.prepare(self.scene)
        m = self.scene.model
        self.n_substeps = int(round(control_dt / m.opt.timestep))
        if self.n_substeps < 1 or abs(self.n_substeps * m.opt.timestep - control_dt) > 1e-9:
            raise ValueError(
                f"control_dt {control_dt} must be a positive multiple of the timestep "
                f"{m.opt.timestep}"
            )
        self.control_dt = self.n_substeps * float(m.opt.timestep)
        self.object_names = [o.name for o in self.task.rigid_objects]

        ctrl = m.actuator_ctrlrange[self.scene.arm_act]
        self.n_joints = len(self.scene.arm_act)
        self.n_grippers = len(self.scene.hand_acts)
        hand = self.scene.robot.hand
        self._open, self._closed = hand.posture("open"), hand.posture("closed")
        self.action_space = spaces.Box(
            low=np.append(ctrl[:, 0], np.zeros(self.n_grippers)),
            high=np.append(ctrl[:, 1], np.ones(self.n_grippers)),
            dtype=np.float64,
        )
        joints = [m.joint(name).id for name in self.scene.robot.joint_names]
        limited = m.jnt_limited[joints].astype(bool)
        self._q_low = np.where(limited, m.jnt_range[joints, 0], -np.inf)
        self._q_high = np.where(limited, m.jnt_range[joints, 1], np.inf)
        pose_low = np.array([-POSITION_BOUND_M] * 3 + [-1.0] * 4)
        pose_high = np.array([POSITION_BOUND_M] * 3 + [1.0] * 4)
        self.observation_space = spaces.Dict(
            {
                "qpos": spaces.Box(self._q_low, self._q_high, dtype=np.float64),
                "gripper": spaces.Box(
                    0.0, self.scene.stroke, shape=(self.n_grippers,), dtype=np.float64
                ),
                **{
                    f"object/{name}": spaces.Box(pose_low, pose_high, dtype=np.float64)
                    for name in self.object_names
                },
            }
        )
        self._perceived: dict[str, np.ndarray] = {}
        self._succeeded = False
        self._unstable = False
        self._closing: dict[int, float | None] = dict.fromkeys(range(self.n_grippers))
        """Hands whose next close is not logged yet -> their opening (m) at the last step if
        commanded closed then, else None."""
        self._renderer: mujoco.Renderer | None = None
        self.trial_seed: int | None = None
        """The benchmark trial seed of the current episode."""

    # -- gymnasium API -------------------------------------------------------------------------

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Start an episode in the start state of benchmark trial ``seed``.

        Without a seed the trial seed is drawn from the env's own generator (seeded by the last
        explicit seed, as gymnasium requires), so a seeded sequence of resets is reproducible.
        """
        super().reset(seed=seed)
        trial = int(seed) if seed is not None else int(self.np_random.integers(2**32))
        self.trial_seed = trial
        prepare(self.scene, trial)
        estimates = self._perception.localize(self.scene, stream(trial, PERCEPTION))
        self._perceived = {n: self._pose_vector(estimates.get(n)) for n in self.object_names}
        self._succeeded = False
        self._unstable = False
        self._closing = dict.fromkeys(range(self.n_grippers))
        ok, failure, metrics = evaluate_success(self.scene)
        info = self._info(ok, failure, metrics)
        info["trial_seed"] = trial
        info["detected"] = [n for n in self.object_names if n in estimates]
        return self._observation(), info

    def _log_step(self, closed: np.ndarray) -> None:
        """Log the step in the scene's trial log as the executor logs its trace samples (one env
        step is one 25 Hz sample), and log a grasp once a hand commanded closed has stopped
        closing (its opening changed less than 0.5 mm in a step), so the success predicate sees
        what the policy grasped just as it sees what a plan grasped."""
        s = self.scene
        s.sample()
        for arm in range(self.n_grippers):
            opening = s.gripper_opening(arm)
            if not closed[arm]:
                self._closing[arm] = None  # open: the next close gets logged
            elif arm not in self._closing:
                continue  # closed and already logged
            elif (last := self._closing[arm]) is not None and abs(opening - last) < 5e-4:
                s.record_grasp(arm)
                del self._closing[arm]
            else:
                self._closing[arm] = opening

    def step(
        self, action: np.ndarray
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Hold the joint targets and gripper command for ``control_dt`` seconds of physics."""
        s = self.scene
        action = np.clip(
            np.asarray(action, dtype=np.float64).reshape(-1),
            self.action_space.low,
            self.action_space.high,
        )
        s.data.ctrl[s.arm_act] = action[: self.n_joints]
        # One command per hand: 0 is its open posture, 1 its closed one, in between blended.
        closure = action[self.n_joints :, None]
        s.data.ctrl[s.hand_acts] = self._open + closure * (self._closed - self._open)
        mujoco.mj_step(s.model, s.data, nstep=self.n_substeps)
        d = s.data
        self._log_step(closure[:, 0] >= 0.5)
        self._unstable = bool(
            d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
            or not np.isfinite(d.qpos).all()
            or not np.isfinite(d.qacc).all()
        )
        if self._unstable:
            ok, failure, metrics = False, "physics unstable", {}
        else:
            ok, failure, metrics = evaluate_success(s)
        reward = 1.0 if ok and not self._succeeded else 0.0
        self._succeeded = self._succeeded or ok
        terminated = bool(ok)
        # Half a physics step of slack: time is a float sum of timesteps.
        out_of_time = d.time >= self.task.time_limit_s - 0.5 * s.model.opt.timestep
        truncated = bool(out_of_time or self._unstable)
        return self._observation(), reward, terminated, truncated, self._info(ok, failure, metrics)

    def render(self) -> np.ndarray | None:
        """The current frame of the ``front`` camera (480 x 640 x 3, uint8)."""
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            width, height = RENDER_SIZE
            self._renderer = mujoco.Renderer(self.scene.model, height=height, width=width)
        self._renderer.update_scene(
            self.scene.data, camera=RENDER_CAMERA, scene_option=scene_option()
        )
        return self._renderer.render()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        # Vision perception holds a renderer (a GL context) per scene it has seen.
        for renderer in getattr(self._perception, "_renderers", {}).values():
            renderer.close()
        getattr(self._perception, "_renderers", {}).clear()
        super().close()

    # -- helpers -------------------------------------------------------------------------------

    @property
    def home_action(self) -> np.ndarray:
        """The action that holds the robot at home with the gripper open."""
        return np.append(self.scene.robot.home_array, np.zeros(self.n_grippers))

    @staticmethod
    def _pose_vector(pose: Pose | None) -> np.ndarray:
        if pose is None:
            return np.zeros(7)
        pos = np.clip(np.asarray(pose.pos, dtype=float), -POSITION_BOUND_M, POSITION_BOUND_M)
        return np.concatenate([pos, np.asarray(pose.quat, dtype=float)])

    def _observation(self) -> dict[str, np.ndarray]:
        s = self.scene
        # Joint limits and finger travel are soft constraints: clip the millimetre overshoots
        # so the observation always lies in its space.
        q = np.clip(np.nan_to_num(s.arm_q()), self._q_low, self._q_high)
        openings = [s.gripper_opening(i) for i in range(self.n_grippers)]
        opening = np.clip(np.nan_to_num(np.array(openings)), 0.0, s.stroke)
        obs = {"qpos": q, "gripper": opening}
        for name in self.object_names:
            obs[f"object/{name}"] = self._perceived[name].copy()
        return obs

    def _info(self, ok: bool, failure: str | None, metrics: dict[str, float]) -> dict[str, Any]:
        return {
            "is_success": bool(ok),
            "failure": failure,
            "metrics": dict(metrics),
            "time": float(self.scene.data.time),
        }
