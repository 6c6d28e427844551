"""Export a run folder: its demonstrations as recorded, its trials by rerunning them.

Trial records (``trials.jsonl``) keep outcomes, not trajectories. Trials are deterministic, so
the export reruns exactly the recorded ones from the run's own configuration (``run.json``),
demonstrations (``demos/``) and skills (``skills/``), collects the robot and the objects at every
25 Hz trace sample, and checks that each rerun ends as recorded (success and failure): if one does
not, the code or the simulator versions changed since the run and the export stops.

Per trial sample: ``qpos`` (the arm joints, rad), ``gripper`` (each hand's opening, m),
``object/<name>`` (each rigid object's **true** pose ``[x, y, z, qw, qx, qy, qz]``; the env and
the learners see *perceived* poses, measured once at the start), and the action in the
gymnasium env's action space: the arm servos' set-points (clipped to their control range) and
one [0, 1] closure per hand, read from the hand actuators' commands between the hand's ``open``
and ``closed`` postures. ``actions[k]`` is the command in force over the step after sample ``k``
(the set-point at sample ``k + 1``; the last sample repeats its own).
"""

from __future__ import annotations

import dataclasses
import json
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from lfd_bench.demo.record import Demonstration, load_demonstration
from lfd_bench.exceptions import InvalidArgumentError, LfdBenchError
from lfd_bench.export.episodes import (
    EXPORT_FORMAT,
    Episode,
    demo_episode,
    demo_header_versions,
    task_version,
)
from lfd_bench.harness.results import TrialResult, json_safe
from lfd_bench.harness.store import RUN_FILE, SUMMARY_FILE, TRIALS_FILE
from lfd_bench.harness.trial import TrialSpec
from lfd_bench.versions import versions

__all__ = ["FORMATS", "WHAT", "RunFolder", "export_run", "read_run", "rerun_trials"]

FORMATS = ("robomimic", "lerobot")
WHAT = ("demos", "trials", "both")


@dataclasses.dataclass(frozen=True)
class RunFolder:
    """A run, reproduce or compare folder as the export reads it."""

    path: Path
    config: dict[str, Any]
    records: list[TrialResult]
    run_versions: dict[str, Any] | None

    @property
    def tasks(self) -> list[str]:
        if "task" in self.config:
            return [str(self.config["task"])]
        return [str(t) for t in self.config.get("tasks", [])]

    @property
    def seed(self) -> int:
        return int(self.config["seed"])


def read_run(path: str | Path) -> RunFolder:
    """Read ``run.json`` and ``trials.jsonl``; one-line errors for anything else."""
    path = Path(path)
    if not path.is_dir():
        raise InvalidArgumentError(f"{path} is not a run folder (no such directory)")
    try:
        config = json.loads((path / RUN_FILE).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InvalidArgumentError(f"{path} is not a run folder (no {RUN_FILE})") from None
    except (OSError, ValueError) as exc:
        raise InvalidArgumentError(f"{path}: unreadable {RUN_FILE} ({exc})") from None
    if (
        not isinstance(config, dict)
        or "seed" not in config
        or not ("task" in config or "tasks" in config)
    ):
        raise InvalidArgumentError(f"{path}: {RUN_FILE} is not a run configuration")
    records: list[TrialResult] = []
    trials = path / TRIALS_FILE
    if trials.is_file():
        seen = set()
        for lineno, line in enumerate(trials.read_text(encoding="utf-8").splitlines(), 1):
            if not line.strip():
                continue
            try:
                record = TrialResult.from_dict(json.loads(line))
            except (ValueError, InvalidArgumentError) as exc:
                raise InvalidArgumentError(
                    f"{trials} line {lineno} is not a trial record ({exc}); the file is damaged"
                ) from None
            if record.key in seen:
                raise InvalidArgumentError(f"{trials} holds {record.key} twice; it is damaged")
            seen.add(record.key)
            records.append(record)
    run_versions = None
    try:
        run_versions = json.loads((path / SUMMARY_FILE).read_text(encoding="utf-8"))["versions"]
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return RunFolder(path, config, records, run_versions)


# -- demonstrations ------------------------------------------------------------------------------


def _demo_files(run: RunFolder) -> list[tuple[str, Path]]:
    from lfd_bench.harness.pipeline import demo_paths
    from lfd_bench.suites import load
    from lfd_bench.tasks import get_task

    out = []
    for task_id in run.tasks:
        task = get_task(task_id)
        load(task.suite)
        for p in demo_paths(task, run.path):
            if not p.is_file():
                raise InvalidArgumentError(f"{run.path}: demonstration {p.name} is missing")
            out.append((task_id, p))
    return out


def run_demonstrations(run: RunFolder) -> list[tuple[Path, Demonstration]]:
    """The run's demonstration files, in task order, loaded and validated."""
    return [(p, load_demonstration(p)) for _, p in _demo_files(run)]


def demo_episodes(run: RunFolder) -> list[Episode]:
    out = []
    for p, demo in run_demonstrations(run):
        k = p.stem.rsplit(".", 1)[-1]  # <task>.<k>.npz
        out.append(demo_episode(demo, f"demonstration:{demo.task}#{k}", demo_header_versions(p)))
    return out


# -- trials --------------------------------------------------------------------------------------


def _specs(run: RunFolder) -> list[tuple[TrialSpec, TrialResult]]:
    """The recorded trials' specs, rebuilt as the run built them (demos and skills reused)."""
    from lfd_bench.harness.pipeline import (
        fit_libraries,
        prepare_task,
        safe_name,
        trial_specs,
    )
    from lfd_bench.harness.policy import POLICY_PREFIX, policy_trial_specs
    from lfd_bench.learners.base import fits_library, get_learner
    from lfd_bench.suites import load
    from lfd_bench.tasks import get_task

    learners = sorted({r.learner for r in run.records if not r.learner.startswith(POLICY_PREFIX)})
    demos: dict[str, list[Demonstration]] = {t: [] for t in run.tasks}
    if learners:  # a policy learns from nothing: its run folder has no demonstrations
        for task_id, p in _demo_files(run):
            demos[task_id].append(load_demonstration(p))
    perception = run.config.get("perception")
    noise = float(run.config.get("position_noise") or 0.0)
    out: list[tuple[TrialSpec, TrialResult]] = []
    by_task: dict[str, list[TrialResult]] = {}
    for r in run.records:
        if r.task not in demos:
            raise InvalidArgumentError(f"{run.path}: a trial of {r.task}, not a task of this run")
        by_task.setdefault(r.task, []).append(r)
    suites = {get_task(t).suite for t in run.tasks}
    for suite in suites:
        load(suite)  # its predicates, learners and demonstrators
    libraries: dict[str, dict[str, Any]] = {}
    for suite in sorted(suites):
        for name in learners:
            if fits_library(get_learner(name)):
                lib = run.path / "skills" / f"{suite}.{name}.library.json"
                if not lib.is_file():
                    raise InvalidArgumentError(f"{run.path}: library {lib.name} is missing")
        suite_demos = {t: d for t, d in demos.items() if get_task(t).suite == suite}
        libraries.update(fit_libraries(learners, suite, suite_demos, run.path, reuse=True))
    for task_id, records in by_task.items():
        task = get_task(task_id)
        count = max(r.trial for r in records) + 1
        mine = sorted({r.learner for r in records if not r.learner.startswith(POLICY_PREFIX)})
        for name in mine:
            skill = run.path / "skills" / f"{safe_name(task_id)}.{name}.json"
            if not skill.is_file():
                raise InvalidArgumentError(f"{run.path}: skill {skill.name} is missing")
        specs = []
        if mine:
            prepared = prepare_task(
                task, mine, run.seed, run.path, reuse=True, demos=demos[task_id],
                libraries=libraries,
            )  # fmt: skip
            specs = trial_specs(prepared, count, run.seed, perception, noise)
        for label in sorted({r.learner for r in records if r.learner.startswith(POLICY_PREFIX)}):
            target = label[len(POLICY_PREFIX) :]
            specs += policy_trial_specs(task, target, count, run.seed, perception, noise)
        index = {(s.learner, s.trial): s for s in specs}
        for r in sorted(records, key=lambda r: (r.learner, r.trial)):
            spec = index[(r.learner, r.trial)]
            if spec.seed != r.seed:
                raise InvalidArgumentError(
                    f"{run.path}: trial {r.trial} of {r.learner} on {r.task} has seed {r.seed}, "
                    f"the run's configuration gives {spec.seed}"
                )
            out.append((spec, r))
    return out


class _Collector:
    """Called at every trace sample: the robot, the objects, the commands, the MuJoCo state."""

    def __init__(self) -> None:
        self.rows: dict[str, list[np.ndarray]] = {}
        self._setup: Any = None

    def _prepare(self, scene: Any) -> Any:
        if self._setup is None or self._setup[0] is not scene:
            m = scene.model
            hand = scene.robot.hand
            opened, closed = hand.posture("open"), hand.posture("closed")
            span = closed - opened
            ctrl = m.actuator_ctrlrange[scene.arm_act]
            self._setup = (scene, opened, span, float(span @ span), ctrl[:, 0], ctrl[:, 1])
        return self._setup

    def __call__(self, scene: Any) -> None:
        _, opened, span, norm, low, high = self._prepare(scene)
        d = scene.data
        hands = len(scene.hand_acts)
        closure = [
            float(np.clip((d.ctrl[scene.hand_acts[i]] - opened) @ span / norm, 0.0, 1.0))
            if norm > 0
            else 0.0
            for i in range(hands)
        ]
        row = {
            "t": np.array([d.time]),
            "qpos": scene.arm_q(),
            "gripper": np.array([scene.gripper_opening(i) for i in range(hands)]),
            "action": np.concatenate([np.clip(d.ctrl[scene.arm_act], low, high), closure]),
            "state": np.concatenate([[d.time], d.qpos, d.qvel]),
        }
        for name in scene.rigid_names:
            pose = scene.object_pose(name)
            row[f"object/{name}"] = np.concatenate([pose.pos, pose.quat])
        for key, value in row.items():
            self.rows.setdefault(key, []).append(np.asarray(value, dtype=np.float64).copy())

    def arrays(self, scene: Any) -> dict[str, np.ndarray]:
        width = {
            "t": 1,
            "qpos": len(scene.arm_act),
            "gripper": len(scene.hand_acts),
            "action": len(scene.arm_act) + len(scene.hand_acts),
            "state": 1 + scene.model.nq + scene.model.nv,
            **{f"object/{n}": 7 for n in scene.rigid_names},
        }
        return {
            k: np.array(self.rows[k]) if self.rows.get(k) else np.zeros((0, w))
            for k, w in width.items()
        }


def _rerun(spec: TrialSpec) -> tuple[TrialResult, dict[str, np.ndarray], list[str]]:
    """Process-pool entry point: rerun one trial and collect it."""
    from lfd_bench.harness.trial import run_trial
    from lfd_bench.sim.scene import scene_for

    collect = _Collector()
    result, _ = run_trial(spec, on_sample=collect)
    scene = collect._setup[0] if collect._setup is not None else scene_for(spec.task)
    m = scene.model
    names = [m.actuator(int(a)).name for a in scene.arm_act]
    names += [f"hand{i}/closure" for i in range(len(scene.hand_acts))]
    return result, collect.arrays(scene), names


def _trial_episode(
    spec: TrialSpec, record: TrialResult, arrays: dict[str, np.ndarray], action_names: list[str]
) -> Episode:
    t = arrays["t"].reshape(-1)
    acts = arrays["action"]
    if len(acts):
        acts = np.concatenate([acts[1:], acts[-1:]], axis=0)
    obs = {k: v for k, v in arrays.items() if k in ("qpos", "gripper") or k.startswith("object/")}
    return Episode(
        name=f"trial:{spec.task}/{spec.learner}#{spec.trial}",
        task=spec.task,
        kind="trial",
        t=t,
        obs=obs,
        actions=acts,
        success=record.success,
        info=json_safe(
            {
                "seed": record.seed,
                "trial": record.trial,
                "learner": record.learner,
                "failure": record.failure,
                "perception": spec.perception,
                "position_noise": spec.position_noise,
                "metrics": record.metrics,
                "versions": versions(),
                "actions": "env action: arm servo set-points, then one closure per hand (0-1)",
                "action_names": action_names,
                "objects": "true poses; the env and the learners see perceived poses",
            }
        ),
        states=arrays["state"],
    )


def rerun_trials(run: RunFolder, workers: int = 1, quiet: bool = False) -> list[Episode]:
    """Rerun the recorded trials of ``run`` and return them as episodes; stops with one line
    naming the first trial whose rerun does not end as recorded."""
    from lfd_bench.harness.runner import worker_pool

    pairs = _specs(run)
    results: dict[int, tuple[TrialResult, dict[str, np.ndarray], list[str]]] = {}
    bar = tqdm(total=len(pairs), desc=f"rerunning {run.path.name}", unit="trial",
               disable=quiet, dynamic_ncols=True)  # fmt: skip
    try:
        if workers <= 1 or len(pairs) <= 1:
            for k, (spec, record) in enumerate(pairs):
                results[k] = _rerun(spec)
                _check(record, results[k][0])
                bar.update(1)
        else:
            from concurrent.futures import as_completed

            with worker_pool(workers) as pool:
                futures = {pool.submit(_rerun, s): k for k, (s, _) in enumerate(pairs)}
                for future in as_completed(futures):
                    k = futures[future]
                    results[k] = future.result()
                    _check(pairs[k][1], results[k][0])
                    bar.update(1)
    except BrokenProcessPool:
        raise LfdBenchError("a worker process died while rerunning trials") from None
    finally:
        bar.close()
    return [
        _trial_episode(spec, record, results[k][1], results[k][2])
        for k, (spec, record) in enumerate(pairs)
    ]


def _check(record: TrialResult, rerun: TrialResult) -> None:
    if (rerun.success, rerun.failure) != (record.success, record.failure):
        said = "success" if record.success else f"failed: {record.failure}"
        now = "success" if rerun.success else f"failed: {rerun.failure}"
        raise LfdBenchError(
            f"trial {record.trial} of {record.learner} on {record.task} does not reproduce "
            f"(recorded {said}; rerun {now}): the code or versions changed since the run"
        )


# -- the whole export ----------------------------------------------------------------------------


def stamp(run: RunFolder, what: str, episodes: list[Episode]) -> dict[str, Any]:
    """What travels with the data: versions now and of the run, tasks and their versions."""
    tasks = sorted({ep.task for ep in episodes} | set(run.tasks))
    return json_safe(
        {
            "export_format": EXPORT_FORMAT,
            "versions": versions(),
            "run_versions": run.run_versions,
            "tasks": {t: task_version(t) for t in tasks},
            "what": what,
            "run": {"folder": run.path.name, "config": run.config},
        }
    )


def export_run(
    run_dir: str | Path,
    out: str | Path,
    fmt: str = "robomimic",
    what: str = "both",
    workers: int = 1,
    quiet: bool = False,
) -> list[Path]:
    """Export a run folder's demonstrations and/or trials; returns what was written."""
    from lfd_bench.export._atomic import check_free
    from lfd_bench.export.lerobot import write_lerobot
    from lfd_bench.export.robomimic import write_robomimic

    if fmt not in FORMATS:
        raise InvalidArgumentError(f"unknown format {fmt!r}; valid: {', '.join(FORMATS)}")
    if what not in WHAT:
        raise InvalidArgumentError(f"unknown --what {what!r}; valid: {', '.join(WHAT)}")
    out = Path(out)
    check_free(out)
    if fmt == "robomimic" and out.is_dir():
        raise InvalidArgumentError(f"--out {out} is a folder; robomimic writes one .hdf5 file")
    run = read_run(run_dir)
    from lfd_bench.export._deps import require

    require("h5py" if fmt == "robomimic" else "pyarrow.parquet")  # before minutes of reruns
    episodes: list[Episode] = []
    if what == "demos" or (what == "both" and (run.path / "demos").is_dir()):
        episodes += demo_episodes(run)  # a policy's run folder has none: "both" is its trials
    if what in ("trials", "both"):
        if not run.records:
            raise InvalidArgumentError(f"{run.path} holds no trial records ({TRIALS_FILE})")
        episodes += rerun_trials(run, workers, quiet)
    info = stamp(run, what, episodes)
    if fmt == "robomimic":
        env_kwargs = {
            "perception": run.config.get("perception"),
            "position_noise": run.config.get("position_noise") or 0.0,
        }
        return [write_robomimic(episodes, out, info, env_kwargs)]
    return write_lerobot(episodes, out, info)
