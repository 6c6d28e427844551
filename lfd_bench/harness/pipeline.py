"""The whole flow for a task or suite: demonstrate, learn, run trials, summarise.

Every task is demonstrated as many times as its script says (demonstration *k* of a run with
master seed *s* has seed *s* for k = 0 and a seed drawn from ``SeedSequence([s, k])`` after that),
and each learner fits on all of them. A learner that fits a shared library fits it once from the
demonstrations of every task in the run and reuses it for each task's skill. Demonstrations,
skills and libraries are written into the run directory (``demos/``, ``skills/``) so a run can be
inspected and resumed; a resumed run reuses them instead of demonstrating again.
"""

from __future__ import annotations

import os
import secrets
from concurrent.futures import as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from lfd_bench.demo.demonstrators import get_demonstrator
from lfd_bench.demo.record import Demonstration, load_demonstration
from lfd_bench.exceptions import InvalidArgumentError, LfdBenchError
from lfd_bench.harness.results import TrialResult, json_safe, summarize
from lfd_bench.harness.runner import run_trials, worker_pool
from lfd_bench.harness.store import TrialStore
from lfd_bench.harness.trial import TrialSpec, trial_seed
from lfd_bench.learners.base import (
    demo_fingerprint,
    fit,
    fits_library,
    get_learner,
    load_library,
    load_skill,
    save_library,
    save_skill,
)
from lfd_bench.sim.scene import scene_for
from lfd_bench.suites import Suite, get_suite, load
from lfd_bench.tasks import TaskSpec, get_task, registry
from lfd_bench.versions import versions

SPLITS = ("paper", "fresh")


@dataclass(frozen=True)
class FitReport:
    """What a suite says about one learner's fit on a task's demonstrations
    (:attr:`~lfd_bench.suites.Suite.fit_report`): float ``metrics`` for the table row (keys
    named ``fit/...`` by convention), ``notes`` (lines printed under the table) and the
    ``files`` it wrote into the run folder (relative to it)."""

    metrics: dict[str, float] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    files: tuple[str, ...] = ()


@dataclass(frozen=True)
class Prepared:
    """A task ready for trials: its demonstrations, one skill per learner, and the shared
    library each library-fitting learner's skill was made with."""

    task: TaskSpec
    demos: list[Demonstration]
    skills: dict[str, dict[str, Any]]
    libraries: dict[str, dict[str, Any]] = field(default_factory=dict)
    unfit: dict[str, str] = field(default_factory=dict)
    """Learners that could not learn from these demonstrations, with the reason (their trials
    are recorded as failed, not run: a reproduction goes on with the other learners)."""
    fit_reports: dict[str, FitReport] = field(default_factory=dict)
    """The suite's report on each learner's fit (:attr:`~lfd_bench.suites.Suite.fit_report`),
    for the learners it reports on."""

    @property
    def demo(self) -> Demonstration:
        """The first demonstration (the only one where the script records one)."""
        return self.demos[0]


def safe_name(task_id: str) -> str:
    """A task id as a file name (``kinesthetic/pour-water-v1`` -> ``kinesthetic__pour-water-v1``):
    how a run folder names its demonstrations and skills."""
    return task_id.replace("/", "__")


def demo_seed(master: int, k: int) -> int:
    """Seed of a task's demonstration ``k``: the master seed itself for the first one (so a
    one-demonstration task is recorded exactly as before), then independent children."""
    if k == 0:
        return master
    return int(np.random.SeedSequence([master, k]).generate_state(1, dtype=np.uint32)[0])


def demo_count(task: TaskSpec) -> int:
    return get_demonstrator(task.demonstrator).count(task)


def record_demo(task: TaskSpec, seed: int) -> Demonstration:
    """Record one demonstration of a task with its registered demonstrator."""
    return get_demonstrator(task.demonstrator).record(scene_for(task.id), seed)


def demo_paths(task: TaskSpec, out_dir: Path) -> list[Path]:
    """Where a run folder keeps a task's demonstrations (as many as its script records)."""
    return [out_dir / "demos" / f"{safe_name(task.id)}.{k}.npz" for k in range(demo_count(task))]


DEMO_CACHE_ENV = "LFD_BENCH_DEMO_CACHE"
"""Environment variable naming a folder of demonstrations recorded earlier in the same session
(the test suite sets it so the regression gate and the suite tests record each paper-split
demonstration once). A demonstration is a pure function of task, seed and code, so the folder
must not outlive the code that filled it: it is meant for one session's processes, never as a
store between versions."""


def cached_demo(task: TaskSpec, seed: int) -> Demonstration:
    """:func:`record_demo`, through the :data:`DEMO_CACHE_ENV` folder where one is set (read back
    if it holds this task and seed, else recorded and added, by an atomic rename so processes
    sharing the folder never read half a file)."""
    folder = os.environ.get(DEMO_CACHE_ENV)
    if not folder:
        return record_demo(task, seed)
    path = Path(folder) / f"{safe_name(task.id)}.{seed}.npz"
    if path.is_file():
        return load_demonstration(path)
    demo = record_demo(task, seed)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.npz")
    demo.save(tmp)
    os.replace(tmp, path)
    return demo


def _record_and_save(task_id: str, seed: int, path: str) -> str:
    """Process-pool entry point: record one demonstration into ``path``."""
    cached_demo(get_task(task_id), seed).save(path)
    return path


def record_demos(
    tasks: list[TaskSpec], seed: int, out_dir: Path, workers: int, reuse: bool, quiet: bool
) -> dict[str, list[Demonstration]]:
    """Every task's demonstrations, recorded on ``workers`` processes (a filmed demonstration
    takes 10-40 s); with ``reuse`` the run's own files are read back instead."""
    jobs = [
        (t.id, demo_seed(seed, k), path)
        for t in tasks
        for k, path in enumerate(demo_paths(t, out_dir))
    ]
    todo = [j for j in jobs if not (reuse and j[2].is_file())]
    bar = tqdm(total=len(jobs), initial=len(jobs) - len(todo), desc="demonstrations",
               unit="demo", disable=quiet, dynamic_ncols=True)  # fmt: skip
    try:
        if workers <= 1 or len(todo) <= 1:
            for task_id, demo_s, path in todo:
                _record_and_save(task_id, demo_s, str(path))
                bar.update(1)
        else:
            with worker_pool(workers) as pool:  # stops its workers if the run is stopped
                futures = [pool.submit(_record_and_save, t, d, str(p)) for t, d, p in todo]
                for future in as_completed(futures):
                    future.result()
                    bar.update(1)
    except BrokenProcessPool:
        raise LfdBenchError("a worker process died while recording demonstrations") from None
    finally:
        bar.close()
    return {t.id: [load_demonstration(p) for p in demo_paths(t, out_dir)] for t in tasks}


def fit_libraries(
    learners: list[str],
    suite: str,
    demos: dict[str, list[Demonstration]],
    out_dir: Path,
    reuse: bool,
) -> dict[str, dict[str, Any]]:
    """One shared library per library-fitting learner, from every task's demonstrations in the
    run, saved once as ``skills/<suite>.<learner>.library.json`` (reused on resume)."""
    out: dict[str, dict[str, Any]] = {}
    fingerprint = demo_fingerprint(demos)
    for name in learners:
        learner = get_learner(name)
        if not fits_library(learner):
            continue
        path = out_dir / "skills" / f"{suite}.{name}.library.json"
        if reuse and path.is_file():
            out[name] = load_library(path, name, suite, fingerprint)
            continue
        tasks = [get_task(t) for t in sorted(demos)]
        out[name] = learner.fit_library(demos, tasks)  # type: ignore[attr-defined]
        save_library(out[name], name, suite, fingerprint, path)
    return out


def prepare_task(
    task: TaskSpec,
    learners: list[str],
    demo_seed_: int,
    out_dir: Path,
    skill_file: Path | None = None,
    reuse: bool = False,
    demos: list[Demonstration] | None = None,
    libraries: dict[str, dict[str, Any]] | None = None,
    tolerate_unfit: bool = False,
) -> Prepared:
    """Demonstrate (as often as the script says) and fit each learner on all demonstrations.

    With ``tolerate_unfit`` a learner whose ``fit`` refuses the demonstrations (a one-line
    :class:`~lfd_bench.exceptions.LfdBenchError`: nothing it can learn) goes into
    :attr:`Prepared.unfit` instead of stopping the run; without it the error propagates.

    With ``reuse`` (a resumed run) the run's own demonstrations and skills are read back instead,
    so the remaining trials use exactly what the first ones did; a fresh run records anew and
    overwrites any leftovers of a run that died before its first trial.
    """
    if demos is None:
        demos = record_demos([task], demo_seed_, out_dir, 1, reuse, quiet=True)[task.id]
    if libraries is None:
        libraries = fit_libraries(learners, task.suite, {task.id: demos}, out_dir, reuse)
    skills = {}
    unfit: dict[str, str] = {}
    for name in learners:
        path = out_dir / "skills" / f"{safe_name(task.id)}.{name}.json"
        library = libraries.get(name)
        if reuse and path.is_file():
            skill = load_skill(path, name, task, library)
        elif skill_file is not None:
            skill = load_skill(skill_file, name, task, library)
            save_skill(skill, name, task, path)
        else:
            try:
                skill = fit(get_learner(name), demos, task, library)
            except LfdBenchError as exc:
                if not tolerate_unfit:
                    raise
                unfit[name] = str(exc)
                continue
            save_skill(skill, name, task, path)
        skills[name] = skill.to_dict()
    used = {n: lib for n, lib in libraries.items() if n in learners}
    return Prepared(
        task, demos, skills, used, unfit, fit_reports(task, list(skills), demos, out_dir)
    )


def fit_reports(
    task: TaskSpec, learners: list[str], demos: list[Demonstration], out_dir: Path
) -> dict[str, FitReport]:
    """The task's suite's report on each fitted learner (none where the suite has no
    :attr:`~lfd_bench.suites.Suite.fit_report` or says nothing for a learner)."""
    reporter = get_suite(task.suite).fit_reporter()
    if reporter is None or not demos:
        return {}
    out = {}
    for name in learners:
        report = reporter(task, name, demos, out_dir)
        if report is not None:
            out[name] = report
    return out


def unfit_results(prepared: Prepared, trials: int, master_seed: int) -> list[TrialResult]:
    """The trials of learners that learnt nothing, as failed records naming why (no plan)."""
    return [
        TrialResult(
            prepared.task.id,
            name,
            i,
            trial_seed(master_seed, i),
            False,
            f"no skill: {reason}",
            {"plan_found": 0.0},
            0,
            0.0,
        )  # fmt: skip
        for name, reason in prepared.unfit.items()
        for i in range(trials)
    ]


def store_unfit(store: TrialStore, prepared: list[Prepared], trials: int | None, master: int
                ) -> list[TrialResult]:  # fmt: skip
    """Record the unfit learners' trials (once: a resumed run has them already)."""
    out = []
    for p in prepared:
        for r in unfit_results(p, trials or p.task.trials_paper, master):
            if r.key not in store.done_keys:
                store.append(r)
            out.append(r)
    return out


def trial_specs(
    prepared: Prepared,
    trials: int,
    master_seed: int,
    perception: str | None,
    position_noise: float = 0.0,
    yaw_noise: float = 0.0,
) -> list[TrialSpec]:
    task = prepared.task
    return [
        TrialSpec(
            task.id,
            learner,
            skill,
            i,
            trial_seed(master_seed, i),
            perception or task.perception,
            position_noise or task.position_noise,
            yaw_noise,
            prepared.libraries.get(learner),
            calibration_seed=master_seed,  # one camera calibration for the whole run
        )
        for learner, skill in prepared.skills.items()
        for i in range(trials)
    ]


def _overhead(group: list[TrialResult]) -> float | None:
    """Mean trial wall time over the time raw ``mj_step`` needs for the same number of steps,
    at the raw rate the same worker process measured on the same scene."""
    ratios = [
        r.wall_s * r.raw_step_rate / r.sim_steps
        for r in group
        if r.sim_steps and np.isfinite(r.raw_step_rate)
    ]
    return float(np.mean(ratios)) if ratios else None


def paper_numbers(task: TaskSpec, learner: str) -> dict[str, Any]:
    """What the paper reported for this learner: its own system's numbers (``[paper]``), a
    baseline's (``[paper.baselines.<learner>]``), or nothing for a learner it never ran."""
    own = {k: v for k, v in task.paper.items() if k not in ("baselines", "learner")}
    if learner == task.paper.get("learner"):
        return own
    return dict(task.paper.get("baselines", {}).get(learner, {}))


def demo_metrics(demos: list[Demonstration]) -> dict[str, float]:
    """What a suite's table reports of a task's demonstrations (its demonstrator says which:
    teaching time and button presses, frames filmed and corrected ...), averaged over them."""
    per_demo = [get_demonstrator(d.demonstrator).metrics(d) for d in demos]
    keys = sorted({k for m in per_demo for k in m})
    return {k: float(np.mean([m[k] for m in per_demo if k in m])) for k in keys}


def summary_rows(prepared: list[Prepared], results: list[TrialResult]) -> list[dict[str, Any]]:
    """One row per (task, learner), with the task's teaching metrics and the harness overhead."""
    by_task = {p.task.id: p for p in prepared}
    paper = {t: p.task.paper for t, p in by_task.items()}
    rows = summarize(sorted(results, key=lambda r: (r.task, r.learner, r.trial)), paper)
    for row in rows:
        task = by_task[row["task"]].task
        row["paper"] = paper_numbers(task, row["learner"])
        demos = by_task[row["task"]].demos
        row["metrics"].update(demo_metrics(demos))
        report = by_task[row["task"]].fit_reports.get(row["learner"])
        if report is not None:
            row["metrics"].update(report.metrics)
            row["fit_notes"] = list(report.notes)
            row["fit_files"] = list(report.files)
        group = [r for r in results if r.task == row["task"] and r.learner == row["learner"]]
        # Counts are added up over trials, not averaged: plans found (every trial records
        # whether its skill made a plan) and whatever else the suite counts.
        for key in ("plan_found", *get_suite(task.suite).summed_metrics):
            if any(key in r.metrics for r in group):
                row["metrics"][key] = float(sum(r.metrics.get(key, 0) for r in group))
        rates = [r.raw_step_rate for r in group if np.isfinite(r.raw_step_rate)]
        row["mj_step_rate"] = float(np.mean(rates)) if rates else None
        row["harness_overhead"] = _overhead(group)
        moved = [v for r in group for k, v in r.metrics.items() if k.startswith("displacement_m/")]
        row["displacement_m"] = [min(moved), max(moved)] if moved else None
        row["demo_task_success"] = demos[0].meta.get("task_success") if demos else None
        row["demonstrations"] = len(demos)
    return rows


def make_summary(
    seed: int, split: str, rows: list[dict], results: list[TrialResult], suite: str | None = None
) -> dict[str, Any]:
    return json_safe(
        {
            "versions": versions(),
            "suite": suite,
            "seed": seed,
            "split": split,
            "results": rows,
            "trials": [
                r.to_dict() for r in sorted(results, key=lambda r: (r.task, r.learner, r.trial))
            ],
        }
    )


def resolve_seed(suite: Suite, split: str, seed: int | None) -> int:
    if split not in SPLITS:
        raise InvalidArgumentError(f"unknown split {split!r}; valid: {', '.join(SPLITS)}")
    if split == "paper":
        if seed is not None and seed != suite.paper_seed:
            raise InvalidArgumentError(
                f"--split paper uses the frozen seed {suite.paper_seed}; "
                "use --split fresh with --seed"
            )
        return suite.paper_seed
    return seed if seed is not None else secrets.randbits(32)


def reproduce_suite(
    suite_name: str,
    out_dir: Path,
    *,
    trials: int | None,
    seed: int | None,
    split: str,
    workers: int,
    resume: bool,
    json_path: Path | None = None,
    perception: str | None = None,
    quiet: bool = False,
    executor: str = "process",
    address: str | None = None,
    only: tuple[set[str], set[str]] | None = None,
) -> dict[str, Any]:
    """Rerun a paper's experiments: every task, every learner of its comparison (trials on
    ``executor``, see :func:`~lfd_bench.harness.runner.run_trials`); ``only`` = (task ids,
    learners) narrows it to those (a baseline that records a part of a suite is checked on that
    part)."""
    suite = load(suite_name)
    master = resolve_seed(suite, split, seed)
    tasks = [get_task(t) for t in registry().ids(suite_name) if only is None or t in only[0]]
    learners = [n for n in suite.learners if only is None or n in only[1]]
    config = {
        "suite": suite_name,
        "tasks": [t.id for t in tasks],
        "learners": learners,
        "seed": master,
        "split": split,
        "perception": perception,
        "trials": trials,
    }
    store = TrialStore(out_dir, config, resume)
    for path in (out_dir / "demos", out_dir / "skills"):
        path.mkdir(parents=True, exist_ok=True)
    demos = record_demos(tasks, master, out_dir, workers, resume, quiet)
    libraries = fit_libraries(learners, suite_name, demos, out_dir, resume)
    prepared = [
        prepare_task(
            t,
            learners,
            master,
            out_dir,
            reuse=resume,
            demos=demos[t.id],
            libraries=libraries,
            tolerate_unfit=True,
        )  # fmt: skip
        for t in tasks
    ]
    unfit = store_unfit(store, prepared, trials, master)
    specs = [
        s
        for p in prepared
        for s in trial_specs(p, trials or p.task.trials_paper, master, perception)
    ]
    results = run_trials(
        specs,
        store,
        workers,
        desc=f"{suite_name} ({split}, seed {master})",
        quiet=quiet,
        executor=executor,
        address=address,
    )
    results = sorted(results + unfit, key=lambda r: (r.task, r.learner, r.trial))
    rows = summary_rows(prepared, results)
    summary = make_summary(master, split, rows, results, suite_name)
    store.write_summary(summary, json_path)
    return summary
