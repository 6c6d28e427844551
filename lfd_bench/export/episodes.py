"""Episodes: what every exporter writes, one per demonstration or executed trial.

A demonstration's streams are asynchronous (each has its own timestamps; object poses may be
sampled only twice, at the start and the end). For training they are put on one 25 Hz clock by
zero-order hold: at each tick the last sample at or before it, never an interpolation (a pose
measured twice must not glide from one to the other). ``truth/*`` streams are the simulator's
ground truth for evaluation, not something a learner observes: they never become observations.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.harness.results import json_safe

__all__ = [
    "CONTROL_HZ",
    "EXPORT_FORMAT",
    "Episode",
    "demo_episode",
    "gripper_commands",
    "resample_zoh",
    "task_version",
]

EXPORT_FORMAT = 1
"""Version of the exported layouts (both formats); bump when what they hold changes."""

CONTROL_HZ = 25.0
"""The training clock: the gymnasium env's control rate and the executor's trace rate."""

TRUTH_PREFIX = "truth/"

GRIPPER_EVENTS = {"close_gripper": 1.0, "open_gripper": 0.0}
"""Demonstration events that command the gripper, and the env's command they stand for."""


@dataclass
class Episode:
    """One exported episode: ``t`` (T,), ``obs`` name -> (T, ...) arrays, ``actions`` (T, A).

    ``A`` is 0 for a demonstration by an observed human (no robot was commanded). ``success``
    is the task's verdict (the demonstration's own, or the trial's). ``info`` carries seed,
    learner, failure, demonstrator, versions and anything else worth keeping (JSON-ready).
    """

    name: str
    task: str
    kind: str  # "demonstration" | "trial"
    t: np.ndarray
    obs: dict[str, np.ndarray]
    actions: np.ndarray
    success: bool | None
    info: dict[str, Any] = field(default_factory=dict)
    states: np.ndarray | None = None
    """Flattened MuJoCo states ``[time, qpos, qvel]`` per step (trials only)."""
    demo: Demonstration | None = None
    """The raw record a demonstration episode came from (kept losslessly by robomimic)."""

    @property
    def length(self) -> int:
        return int(self.t.shape[0])

    def rewards(self) -> np.ndarray:
        """1 at the last step of a successful episode, else 0."""
        r = np.zeros(self.length)
        if self.length and self.success:
            r[-1] = 1.0
        return r

    def dones(self) -> np.ndarray:
        d = np.zeros(self.length, dtype=np.int64)
        if self.length:
            d[-1] = 1
        return d


def task_version(task_id: str) -> int:
    """The ``N`` of a task id ``suite/name-vN``."""
    return int(task_id.rsplit("-v", 1)[1])


def resample_zoh(t: np.ndarray, x: np.ndarray, ticks: np.ndarray) -> np.ndarray:
    """Zero-order hold: for each tick the last sample at or before it (ticks before the first
    sample get the first)."""
    idx = np.searchsorted(t, ticks, side="right") - 1
    return x[np.clip(idx, 0, len(t) - 1)]


def gripper_commands(demo: Demonstration, ticks: np.ndarray) -> np.ndarray:
    """The gripper command (0 open, 1 closed, as the env's action) in force at each tick, from
    the demonstration's open/close events; open before the first."""
    events = sorted((e.t, GRIPPER_EVENTS[e.kind]) for e in demo.events if e.kind in GRIPPER_EVENTS)
    if not events:
        return np.zeros(len(ticks))
    times = np.array([t for t, _ in events])
    values = np.array([0.0] + [v for _, v in events])
    return values[np.searchsorted(times, ticks, side="right")]


def demo_header_versions(path: Path) -> dict[str, Any]:
    """The ``versions`` stamp in a demonstration file's header (the loaded record drops it)."""
    with np.load(path, allow_pickle=False) as files:
        return dict(json.loads(str(files["header"])).get("versions", {}))


def demo_episode(demo: Demonstration, name: str, versions: dict[str, Any] | None = None) -> Episode:
    """A demonstration on the 25 Hz clock.

    The clock starts at the latest first sample of the training streams (so every stream has a
    sample at or before every tick) and runs to the end of the longest. Observations: every
    stream but ``truth/*``. Actions where a robot was moved (kinesthetic teaching, with
    ``robot/qpos``): the next tick's joint angles followed by the gripper command then in force
    (from the open/close events), i.e. the env's action; the last tick repeats its own. An
    observed human (no ``robot/qpos``) gives ``A = 0`` and ``info["actions"] = "none"``.
    """
    names = sorted(n for n in demo.streams if not n.startswith(TRUTH_PREFIX))
    if not names:
        raise ValueError(f"demonstration of {demo.task} has no stream outside truth/")
    t0 = max(float(demo.streams[n].t[0]) for n in names)
    t_end = max(float(demo.streams[n].t[-1]) for n in names)
    count = int(np.floor((t_end - t0) * CONTROL_HZ + 1e-9)) + 1
    ticks = t0 + np.arange(count) / CONTROL_HZ
    obs = {n: resample_zoh(demo.streams[n].t, demo.streams[n].x, ticks) for n in names}
    info: dict[str, Any] = {
        "seed": demo.seed,
        "demonstrator": demo.demonstrator,
        "demonstrator_version": demo.demonstrator_version,
        "failure": demo.meta.get("task_failure"),
        "meta": json_safe(demo.meta),
        "versions": versions or {},
        "clock_hz": CONTROL_HZ,
        "resampling": "zero-order hold (last sample at or before each tick)",
    }
    if "robot/qpos" in obs:
        q = obs["robot/qpos"]
        nxt = np.append(np.arange(1, count), count - 1)
        grip = gripper_commands(demo, ticks[nxt])[:, None]
        actions = np.concatenate([q[nxt], grip], axis=1)
        info["actions"] = "next tick's robot/qpos, then the gripper command (0 open, 1 closed)"
        info["action_names"] = [f"robot/qpos[{i}]" for i in range(q.shape[1])] + ["gripper"]
    else:
        actions = np.zeros((count, 0))
        info["actions"] = "none"  # an observed human: no robot was commanded
    success = demo.meta.get("task_success")
    return Episode(
        name=name,
        task=demo.task,
        kind="demonstration",
        t=ticks,
        obs=obs,
        actions=actions,
        success=None if success is None else bool(success),
        info=info,
        demo=demo,
    )
