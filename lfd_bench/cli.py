"""The ``lfd-bench`` command line. Thin: parses arguments and calls the package.

Every user error ends as one line on stderr and exit code 2 (no traceback); an interrupted run
keeps what it wrote and says how to resume it.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
from pathlib import Path
from typing import Any

from lfd_bench.exceptions import InvalidArgumentError, LfdBenchError
from lfd_bench.tasks import PERCEPTION_MODES

EPILOG = """examples:
  lfd-bench reproduce kinesthetic              the paper's table, frozen 'paper' split
  lfd-bench reproduce kinesthetic --split fresh --trials 30
  lfd-bench reproduce oip                      the OIP paper's 8 tasks x 5 trials (~3 min)
  lfd-bench run oip/pour-cup-v1 --learner oip --trials 10 --out runs/pour
  lfd-bench run kinesthetic/pick-place-block-v1 --learner dmp --trials 20 --out runs/pp
  lfd-bench demo kinesthetic/pour-water-v1 --seed 3 --out pour.npz
  lfd-bench fit pour.npz --learner dmp --out pour.dmp.json
  lfd-bench compare kinesthetic/pick-place-block-v1 --learners dmp,waypoint-replay
                                               paired test of two learners on the same trials
  lfd-bench check                              regression check against benchmarks/baselines
                                               (rule: lfd-bench check --help)
  lfd-bench export runs/pp --format robomimic --what both --out pp.hdf5
                                               training data (lfd-bench export --help)
"""


MATRIX_DESCRIPTION = """\
lfd-bench list --matrix: every learner against every task. A learner declares
what its fit reads of a demonstration ('needs': joint_trajectory, ee_poses,
hand_poses ...) and which robots it drives; a task's demonstrator declares what
it records. A cell is 'ok' where the demonstrator records every need and the
learner drives the task's robot, 'n/a: needs ...' / 'n/a: drives only ...'
otherwise, and 'try (undeclared)' for a plug-in learner that declares nothing
(it is tried). Run the ok cells of a suite on the same trials with
  lfd-bench compare SUITE --learners all [--trials N --split fresh --seed S]
(n/a cells are skipped and listed).
"""


CHECK_DESCRIPTION = """\
Rerun each suite's frozen paper split and compare it, trial by trial, with
benchmarks/baselines/<suite>.json, which keeps every trial's index, seed,
outcome and failure reason. The split is deterministic, so trial i now is
paired with trial i then (same seed; a different seed means the split changed:
an error, exit 2).

rule: an exact two-sided McNemar test at 5 % on the flipped trials, for each
(task, learner) and for the suite total (all pairs pooled).
  - significantly more pass->fail than fail->pass flips: REGRESSION, exit 1
  - significantly more fail->pass flips: IMPROVED, also exit 1 (a success
    check that became always-true looks the same); if the improvement is
    intended, record it with: lfd-bench check --update SUITE
  - a baseline trial with no result now: MISSING, exit 1
  - otherwise exit 0. One or two flips are not significant (at 5 % it takes
    at least 6 flips one way and none back), but every flipped trial is listed
    either way, with its failure reason.
A bad or old-format baseline file exits 2 with one line.
"""


COMPARE_DESCRIPTION = """\
Run every learner named in --learners on exactly the same trials of a task or
of every task of a suite: the same demonstrations (recorded once from the
master seed), the same trial seeds, hence the same placements, perception
noise and camera calibration. Printed per task and in total:
  - each learner's successes with a 95 % Wilson interval;
  - for every pair A, B (in the order given): the discordant trials (listed in
    compare.json as task#trial), the paired difference in success rate A - B
    with its 95 % Newcombe (1998, method 10) interval, and the exact two-sided
    McNemar p-value. Only discordant trials carry information; with ten
    trials a difference needs at least 6 flips one way and none back to reach
    p < 0.05.
The run folder gets trials.jsonl, summary.json (with a "comparison" block)
and compare.png (rates with intervals, pairwise p-values). Trials already on
disk are not rerun: --resume continues this folder, --reuse RUN_DIR takes the
matching trials of an earlier run/reproduce/compare folder made by the same
lfd-bench version with the same seed and perception (each reused record must
carry the trial seed this run gives that trial). A learner that cannot run a
task (lfd-bench list --matrix: its needs are not recorded there, or it does not
drive the task's robot) gets no trials there; its cells say n/a, with the
reason listed, and the rest runs. --learners all: every registered learner.
"""


EXPORT_DESCRIPTION = """\
Export a run folder (from run, reproduce or compare) to the formats people
train on:
  --format robomimic  one HDF5 file (robomimic's layout: data/demo_<k> with
                      obs/<key>, actions, rewards, dones; data attrs total and
                      env_args). Demonstrations also keep their raw record, so
                      lfd_bench.export.read_demonstrations(file) gives back
                      Demonstration objects that lfd-bench fit can learn from.
  --format lerobot    a folder of LeRobot v2.0 datasets, one per kind and task
                      (OUT/demonstrations/<task>/, OUT/trials/<task>/): meta/
                      info.json, episodes.jsonl, tasks.jsonl, stats.json and
                      data/chunk-000/episode_<i>.parquet. No camera frames.
What goes in (--what):
  demos   the run's demonstrations on a 25 Hz clock (zero-order hold of each
          stream; truth/* streams are not observations). Actions where a robot
          was moved (kinesthetic): the next tick's joints and the gripper
          command; an observed human has none (0 columns).
  trials  the recorded trials, rerun (they are deterministic) from the run's
          demonstrations and skills: joints, hand openings, the objects' true
          poses and the env's actions (servo set-points, hand closure 0-1),
          reward 1 at the last step of a success. A rerun that does not end
          as recorded stops the export (code or versions changed).
  both    both (default).
Version stamps (lfd-bench, simulator, task versions, export format) travel
with the data. --out must not exist or be an empty folder: nothing is
overwritten; the export is written beside it and renamed into place.
"""


def _int_at_least(name: str, minimum: int):
    """argparse type: an integer >= ``minimum``, with a message naming the option."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{name} must be a whole number, got {text!r}"
            ) from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{name} must be at least {minimum}, got {value}")
        return value

    return parse


_seed = _int_at_least("--seed", 0)


def _names(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"expected comma-separated names, got {text!r}")
    return names


def _noise(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value >= 0.0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"--position-noise must be a number >= 0, got {text!r}")
    return value


class _Parser(argparse.ArgumentParser):
    """argparse that exits 2 with one line (what is wrong, and where to get help)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _split_args(s: argparse.ArgumentParser) -> None:
    """What a suite-wide run takes (``reproduce``, ``compare``): trials, seed and split, and
    where the trials run."""
    s.add_argument(
        "--trials", type=_int_at_least("--trials", 1), help="trials per task (default: the paper's)"
    )
    s.add_argument("--seed", type=_seed, help="master seed (only with --split fresh)")
    s.add_argument(
        "--split",
        choices=("paper", "fresh"),
        default="paper",
        help="paper: the frozen seed behind the baselines; fresh: a new seed",
    )
    s.add_argument("--workers", type=_int_at_least("--workers", 1), default=2)
    _executor_args(s)


def _executor_args(s: argparse.ArgumentParser) -> None:
    s.add_argument(
        "--executor",
        choices=("process", "ray"),
        default="process",
        help="where trials run: process (a local pool of --workers processes) or ray (Ray "
        "tasks; pip install 'lfd-bench[ray]'); records are the same either way",
    )
    s.add_argument(
        "--address",
        help="with --executor ray: the cluster to join (auto, HOST:PORT); default: start a "
        "local Ray instance of --workers CPUs",
    )


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="lfd-bench",
        description="Rebuilt Learning-from-Demonstration experiments in "
        "MuJoCo: scripted demonstrators, learners, randomised trials, paper-vs-simulation tables.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    s = sub.add_parser(
        "list",
        help="suites, tasks (versioned ids) and learners; --matrix: which learner runs where",
        description=MATRIX_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    s.add_argument("--json", action="store_true", help="machine-readable output")
    s.add_argument(
        "--matrix",
        action="store_true",
        help="the learner x task table: 'ok' or 'n/a: needs ...' per cell",
    )

    s = sub.add_parser("demo", help="record one scripted demonstration to a .npz file")
    s.add_argument("task", help="task id, e.g. kinesthetic/pick-place-block-v1")
    s.add_argument(
        "--seed", type=_seed, default=0, help="demonstrator seed (speed, tremor, pauses)"
    )
    s.add_argument("--out", type=Path, required=True, help="output .npz file")

    s = sub.add_parser("fit", help="learn a skill from demonstration files")
    s.add_argument("demos", type=Path, nargs="+", help="demonstration .npz files of one task")
    s.add_argument("--learner", required=True, help="learner name (see lfd-bench list)")
    s.add_argument("--out", type=Path, required=True, help="output skill .json file")

    s = sub.add_parser("run", help="run randomised trials of one task with one learner")
    s.add_argument("task", help="task id")
    who = s.add_mutually_exclusive_group(required=True)
    who.add_argument("--learner", help="learner name (see lfd-bench list)")
    who.add_argument(
        "--policy",
        metavar="MODULE:CALLABLE",
        help="instead of a learner: any policy observation -> action, imported from "
        "MODULE (e.g. my_pkg.bc:policy), run through the task's gymnasium env on the same "
        "trial seeds and judged by the same predicate (README: observation and action spaces)",
    )
    s.add_argument("--skill", type=Path, help="skill .json (default: demonstrate and fit now)")
    s.add_argument("--trials", type=_int_at_least("--trials", 1), default=10)
    s.add_argument(
        "--seed", type=_seed, default=0, help="master seed; trial i is the same for any learner"
    )
    s.add_argument("--workers", type=_int_at_least("--workers", 1), default=1, help="processes")
    _executor_args(s)
    s.add_argument(
        "--out", type=Path, required=True, help="run directory (trials.jsonl, summary.json)"
    )
    s.add_argument("--json", type=Path, help="also write the summary here")
    s.add_argument("--resume", action="store_true", help="continue a run in --out")
    s.add_argument(
        "--perception",
        choices=PERCEPTION_MODES,
        help="default: the task file's (lfd-bench list shows it)",
    )
    s.add_argument("--position-noise", type=_noise, default=0.0, help="oracle noise std (m)")
    s.add_argument("--video", type=Path, help="write an .mp4 of trial 0")
    s.add_argument(
        "--plots",
        type=Path,
        help="write figures of trial 0 here: joints over time, hand and object paths (any "
        "learner or policy), and the suite's own figures where it has them",
    )

    s = sub.add_parser("reproduce", help="a paper's table: all its tasks and learners")
    s.add_argument("suite", help="suite name or 'all'")
    _split_args(s)
    s.add_argument("--out", type=Path, help="run directory (default runs/<suite>-<split>-<seed>)")
    s.add_argument("--json", type=Path, help="also write the summary here")
    s.add_argument("--resume", action="store_true", help="continue a run in --out")
    s.add_argument("--perception", choices=PERCEPTION_MODES, help="override the tasks' default")

    s = sub.add_parser(
        "compare",
        help="several learners on exactly the same trials, with paired tests",
        description=COMPARE_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    s.add_argument("target", help="a task id (kinesthetic/pick-place-block-v1) or a suite name")
    s.add_argument(
        "--learners",
        type=_names,
        required=True,
        help="comma-separated learners, e.g. dmp,waypoint-replay, or 'all' (every registered "
        "learner); cells a learner cannot run are marked n/a (lfd-bench list --matrix)",
    )
    _split_args(s)
    s.add_argument(
        "--out", type=Path, help="run directory (default runs/compare-<target>-<split>-<seed>)"
    )
    s.add_argument("--json", type=Path, help="also write the summary (with the comparison) here")
    s.add_argument("--resume", action="store_true", help="continue a comparison in --out")
    s.add_argument(
        "--reuse",
        type=Path,
        action="append",
        default=[],
        metavar="RUN_DIR",
        help="take matching trials from an earlier run folder instead of rerunning them "
        "(repeatable; same lfd-bench version, seed and perception)",
    )
    s.add_argument("--perception", choices=PERCEPTION_MODES, help="override the tasks' default")

    s = sub.add_parser(
        "check",
        help="rerun the frozen paper split and compare with the baselines",
        description=CHECK_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    s.add_argument("--baseline", type=Path, help="directory of <suite>.json baselines")
    s.add_argument("--workers", type=_int_at_least("--workers", 1), default=2)
    _executor_args(s)
    s.add_argument("--out", type=Path, help="run directory (default: a temporary one)")
    s.add_argument("--resume", action="store_true", help="continue a check run kept in --out")
    s.add_argument(
        "--update",
        metavar="SUITE",
        help="instead: rerun SUITE's paper split and write "
        "its baseline into --baseline (default benchmarks/baselines)",
    )

    s = sub.add_parser(
        "export",
        help="demonstrations and trials as robomimic HDF5 or a LeRobot dataset",
        description=EXPORT_DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    s.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run/reproduce/compare folder")
    s.add_argument("--format", choices=("robomimic", "lerobot"), required=True)
    s.add_argument("--what", choices=("demos", "trials", "both"), default="both")
    s.add_argument(
        "--out", type=Path, required=True, help="the .hdf5 file (robomimic) or folder (lerobot)"
    )
    s.add_argument(
        "--workers", type=_int_at_least("--workers", 1), default=1, help="processes for reruns"
    )
    return p


def matrix_data() -> dict[str, Any]:
    """Every learner against every task: the cells of ``lfd-bench list --matrix``."""
    from lfd_bench.demo.demonstrators import demonstrator_names, get_demonstrator
    from lfd_bench.learners.base import get_learner, learner_names
    from lfd_bench.learners.capabilities import (
        CAPABILITIES,
        learner_needs,
        learner_robots,
        verdict,
    )
    from lfd_bench.tasks import registry

    reg = registry()
    learners: dict[str, Any] = {}
    broken: dict[str, str] = {}
    for n in learner_names():
        try:
            learners[n] = get_learner(n)
        except LfdBenchError as exc:  # a plug-in whose package or dependency is missing
            broken[n] = f"n/a: the learner does not load ({exc})"
    needs = {n: learner_needs(lrn) for n, lrn in learners.items()}
    cells = {
        n: {t: verdict(lrn, reg.get(t)).to_dict() for t in reg.ids()} for n, lrn in learners.items()
    }
    for n, cell in broken.items():
        cells[n] = {t: {"status": "n/a", "cell": cell, "reason": cell[5:]} for t in reg.ids()}
        needs[n] = None
    return {
        "capabilities": CAPABILITIES,
        "records": {
            d: sorted(getattr(get_demonstrator(d), "records", ())) for d in demonstrator_names()
        },
        "needs": {n: None if v is None else sorted(v) for n, v in needs.items()},
        "robots": {
            n: None if (r := learner_robots(lrn)) is None else list(r)
            for n, lrn in learners.items()
        },
        "tasks": {
            t: {"demonstrator": reg.get(t).demonstrator, "robot": reg.get(t).robot}
            for t in reg.ids()
        },  # fmt: skip
        "cells": dict(sorted(cells.items())),
    }


def format_matrix(data: dict[str, Any]) -> str:
    """The matrix as text: one row per task, one column per learner; each distinct n/a reason is
    numbered once and listed below."""
    learners = list(data["cells"])
    reasons: list[str] = []
    rows = []
    for task in data["tasks"]:
        row = [task]
        for n in learners:
            cell = data["cells"][n][task]["cell"]
            if cell.startswith("n/a"):
                if cell not in reasons:
                    reasons.append(cell)
                cell = f"n/a [{reasons.index(cell) + 1}]"
            elif cell.startswith("try"):
                cell = "try"
            row.append(cell)
        rows.append(row)
    header = ["task", *learners]
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in [header, *rows]]
    lines.append("")
    lines += [f"[{i + 1}] {r}" for i, r in enumerate(reasons)]
    undeclared = [
        n for n, cells in data["cells"].items() if any(c["status"] == "try" for c in cells.values())
    ]
    if undeclared:
        lines.append(
            f"try: {', '.join(undeclared)} declare no needs (third-party, undeclared): "
            "unknown, tried on every task"
        )
    lines.append("")
    lines.append("demonstrators record:")
    for d, rec in data["records"].items():
        lines.append(f"  {d}: {', '.join(rec) or '(nothing declared)'}")
    return "\n".join(lines)


def _cmd_list(args: argparse.Namespace) -> int:
    from lfd_bench.learners.base import learner_names
    from lfd_bench.suites import load_all
    from lfd_bench.tasks import registry

    suites = load_all()
    if args.matrix:
        matrix = matrix_data()
        print(json.dumps(matrix, indent=2) if args.json else format_matrix(matrix))
        return 0
    reg = registry()
    data = {
        "suites": {s: reg.ids(s) for s in suites},
        "learners": learner_names(),
        "suite_learners": {n: list(s.learners) for n, s in suites.items()},
        "tasks": {
            t: {"demonstrator": reg.get(t).demonstrator, "perception": reg.get(t).perception}
            for t in reg.ids()
        },
    }
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    for suite, ids in data["suites"].items():
        print(f"suite {suite}: {suites[suite].title}")
        print(f"  learners: {', '.join(data['suite_learners'].get(suite, []))}")
        for t in ids:
            task = reg.get(t)
            print(f"  {t:40s} {task.title}  [{task.demonstrator}, {task.perception}]")
    print("learners: " + ", ".join(data["learners"]))
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from lfd_bench.demo.demonstrators import get_demonstrator
    from lfd_bench.harness.pipeline import record_demo
    from lfd_bench.tasks import get_task

    task = get_task(args.task)
    demo = record_demo(task, args.seed)
    demo.save(args.out)
    summary = get_demonstrator(task.demonstrator).summary(demo)
    print(f"{args.out}: {demo.task} seed {demo.seed}, {summary}")
    return 0


def _cmd_fit(args: argparse.Namespace) -> int:
    from lfd_bench.demo.record import load_demonstration
    from lfd_bench.learners.base import (
        demo_fingerprint,
        fit,
        fits_library,
        get_learner,
        save_library,
        save_skill,
    )
    from lfd_bench.tasks import get_task

    learner = get_learner(args.learner)
    demos = [load_demonstration(p) for p in args.demos]
    tasks = {d.task for d in demos}
    if len(tasks) != 1:
        raise InvalidArgumentError(f"demonstrations of several tasks given: {sorted(tasks)}")
    task = get_task(tasks.pop())
    library = None
    if fits_library(learner):  # a library from these demonstrations alone, saved beside
        library = learner.fit_library({task.id: demos}, [task])  # type: ignore[attr-defined]
        fingerprint = demo_fingerprint({task.id: demos})
        lib_path = args.out.with_suffix(".library.json")
        save_library(library, args.learner, task.suite, fingerprint, lib_path)
        print(f"{lib_path}: {args.learner} library for {task.suite}")
    skill = fit(learner, demos, task, library)
    save_skill(skill, args.learner, task, args.out)
    print(f"{args.out}: {args.learner} skill for {task.id} from {len(demos)} demonstration(s)")
    describe = getattr(skill, "describe", None)
    if callable(describe):
        print(describe())
    return 0


def _print_table(summary: dict[str, Any], suite: str) -> None:
    from lfd_bench.harness.tables import format_failures, format_table, format_totals
    from lfd_bench.suites import get_suite

    print(format_table(summary["results"], list(get_suite(suite).columns)))
    totals = format_totals(summary["results"])
    if totals:
        print(totals)
    spans = [r["displacement_m"] for r in summary["results"] if r.get("displacement_m")]
    if spans:
        low, high = min(s[0] for s in spans), max(s[1] for s in spans)
        paper = get_suite(suite).extra.get("paper_displacement_cm")
        said = f" (paper: {paper[0]}–{paper[1]} cm)" if paper else ""
        print(f"objects started {100 * low:.1f}–{100 * high:.1f} cm from where they were "
              f"demonstrated{said}")  # fmt: skip
    notes = [n for r in summary["results"] for n in r.get("fit_notes") or ()]
    if notes:
        print("\n" + "\n".join(notes))
    failures = format_failures(summary["results"])
    if failures:
        print("\n" + failures)
    for row in summary["results"]:
        if row.get("harness_overhead"):
            print(
                f"{row['task']} / {row['learner']}: raw mj_step {row['mj_step_rate']:.0f} steps/s, "
                f"trial wall time = {row['harness_overhead']:.2f} x raw stepping"
            )


def _check_json_target(path: Path | None) -> None:
    """Refuse a --json path that cannot take a file before any trial runs (not after)."""
    if path is not None and path.is_dir():
        raise InvalidArgumentError(f"--json {path} is a directory; give a file path")


def _sha256(path: Path) -> str:
    """Identity of a skill file's contents, so a resumed run refuses a different skill."""
    import hashlib

    if not path.is_file():
        raise InvalidArgumentError(f"--skill {path}: no such skill file")
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _cmd_run(args: argparse.Namespace) -> int:

    from lfd_bench.harness.media import write_trial_plots, write_video
    from lfd_bench.harness.pipeline import (
        make_summary,
        prepare_task,
        summary_rows,
        trial_specs,
    )
    from lfd_bench.harness.policy import (
        load_policy,
        policy_label,
        policy_trial_specs,
        prepared_for_policy,
    )
    from lfd_bench.harness.report import write_report
    from lfd_bench.harness.runner import run_trials
    from lfd_bench.harness.store import TrialStore
    from lfd_bench.learners.base import get_learner, read_skill_file
    from lfd_bench.suites import load
    from lfd_bench.tasks import get_task

    task = get_task(args.task)
    suite = load(task.suite)
    if args.policy:
        load_policy(args.policy)  # a bad name fails here, before anything is written
        if args.skill:
            raise InvalidArgumentError("--skill belongs to learners, not --policy")
    else:
        get_learner(args.learner)
        if args.skill:  # a wrong file fails here, before demonstrations are recorded
            read_skill_file(args.skill, args.learner, task)
    name = policy_label(args.policy) if args.policy else args.learner
    figures = suite.figure_writer() if args.plots else None
    _check_json_target(args.json)
    if args.position_noise and (args.perception or task.perception) != "oracle":
        raise InvalidArgumentError("--position-noise applies to --perception oracle only")
    config = {
        "task": task.id,
        "learner": name,
        "seed": args.seed,
        "perception": args.perception,
        "position_noise": args.position_noise,
        "skill_sha256": _sha256(args.skill) if args.skill else None,
    }
    store = TrialStore(args.out, config, args.resume)
    if args.policy:  # no demonstration, no skill: the policy drives the env
        prepared = prepared_for_policy(task, args.policy)
        specs = policy_trial_specs(
            task, args.policy, args.trials, args.seed, args.perception, args.position_noise
        )
    else:
        prepared = prepare_task(task, [name], args.seed, args.out, args.skill, args.resume)
        specs = trial_specs(prepared, args.trials, args.seed, args.perception, args.position_noise)
    results = run_trials(
        specs,
        store,
        args.workers,
        desc=f"{task.id} / {name}",
        executor=args.executor,
        address=args.address,
    )
    summary = make_summary(
        args.seed, "custom", summary_rows([prepared], results), results, task.suite
    )
    store.write_summary(summary, args.json)
    _print_table(summary, task.suite)
    if args.video:
        video, shown = write_video(specs[0], args.video)
        verdict = "success" if shown.success else f"failed: {shown.failure}"
        print(f"video of trial 0 ({verdict}): {video}")
    media: list[Path] = []
    if args.video:
        media.append(video)
    if args.plots:
        # What trial 0 did, for any learner; then the suite's own figures where it has them
        # (they may need the learner's own primitives and skip learners without them).
        media += write_trial_plots(specs[0], args.plots)
        if figures is not None and not args.policy:
            media += figures(prepared, specs[0], args.plots)
        for path in media[bool(args.video) :]:
            print(f"plot: {path}")
    print(f"report: {write_report(store.out_dir, suite.columns, media)}")
    print(f"results: {store.out_dir}")
    return 0


def _fresh_dir(base: Path, resume: bool) -> Path:
    """The default run directory: ``base``, or ``base-2``, ``base-3`` ... if it holds results."""
    if resume or not (base / "trials.jsonl").exists():
        return base
    k = 2
    while (base.with_name(f"{base.name}-{k}") / "trials.jsonl").exists():
        k += 1
    return base.with_name(f"{base.name}-{k}")


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from lfd_bench.harness.pipeline import reproduce_suite, resolve_seed
    from lfd_bench.harness.report import write_report
    from lfd_bench.suites import get_suite, suite_names

    _check_json_target(args.json)
    if args.resume and args.split == "fresh" and args.seed is None:
        raise InvalidArgumentError("--resume --split fresh needs the --seed of the run to continue")
    suites = suite_names() if args.suite == "all" else [args.suite]
    for name in suites:
        suite = get_suite(name)
        seed = resolve_seed(suite, args.split, args.seed)
        out = args.out / name if (args.out and len(suites) > 1) else args.out
        if out is None:
            out = _fresh_dir(Path("runs") / f"{name}-{args.split}-{seed}", args.resume)
        args.run_dir = out  # for the interrupt message
        json_path = (
            args.json
            if len(suites) == 1 or args.json is None
            else args.json.with_name(f"{args.json.stem}.{name}{args.json.suffix}")
        )
        summary = reproduce_suite(
            name,
            out,
            trials=args.trials,
            seed=seed,
            split=args.split,
            workers=args.workers,
            resume=args.resume,
            json_path=json_path,
            perception=args.perception,
            executor=args.executor,
            address=args.address,
        )
        print(f"\n{name}: paper vs simulation ({args.split} split, seed {seed})")
        _print_table(summary, name)
        print(f"report: {write_report(out, suite.columns)}")
        print(f"results: {out}" + (f", summary also in {json_path}" if json_path else ""))
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from lfd_bench.harness.compare import (
        FIGURE_FILE,
        compare_learners,
        format_comparison,
        resolve_tasks,
        write_figure,
    )
    from lfd_bench.harness.pipeline import resolve_seed
    from lfd_bench.harness.report import write_report
    from lfd_bench.harness.store import atomic_write_json
    from lfd_bench.suites import get_suite

    _check_json_target(args.json)
    if args.resume and args.split == "fresh" and args.seed is None:
        raise InvalidArgumentError("--resume --split fresh needs the --seed of the run to continue")
    suite, _ = resolve_tasks(args.target)
    seed = resolve_seed(get_suite(suite), args.split, args.seed)
    out = args.out or _fresh_dir(
        Path("runs") / f"compare-{args.target.replace('/', '.')}-{args.split}-{seed}", args.resume
    )
    args.run_dir = out  # for the interrupt message
    summary = compare_learners(
        args.target,
        args.learners,
        out,
        trials=args.trials,
        seed=seed,
        split=args.split,
        workers=args.workers,
        resume=args.resume,
        perception=args.perception,
        reuse=args.reuse,
        executor=args.executor,
        address=args.address,
    )
    if args.json:
        atomic_write_json(args.json, summary)
    ran = summary["comparison"]["learners"]
    print(f"\n{args.target}: {', '.join(ran)} on the same trials "
          f"({args.split} split, seed {seed})")  # fmt: skip
    print(format_comparison(summary["comparison"]))
    figure = write_figure(summary["comparison"], out / FIGURE_FILE)
    print(f"figure: {figure}")
    print(f"report: {write_report(out, get_suite(suite).columns)}\nresults: {out}")
    return 0


def _cmd_check(args: argparse.Namespace) -> int:
    from lfd_bench.harness.regression import run_check, update_baseline

    if args.update:
        path = update_baseline(
            args.update,
            args.baseline or Path("benchmarks/baselines"),
            args.workers,
            args.executor,
            args.address,
        )
        print(f"wrote {path}")
        return 0
    return run_check(
        args.baseline, args.workers, args.out, args.resume, args.executor, args.address
    )


def _cmd_export(args: argparse.Namespace) -> int:
    from lfd_bench.export import export_run

    paths = export_run(args.run_dir, args.out, args.format, args.what, args.workers)
    for path in paths:
        print(f"wrote {path}")
    return 0


COMMANDS = {
    "list": _cmd_list,
    "demo": _cmd_demo,
    "fit": _cmd_fit,
    "run": _cmd_run,
    "reproduce": _cmd_reproduce,
    "compare": _cmd_compare,
    "check": _cmd_check,
    "export": _cmd_export,
}


class _Stopped(KeyboardInterrupt):
    """SIGTERM, delivered as a KeyboardInterrupt so that it unwinds like Ctrl-C: the worker
    pools stop their processes, the trials written so far stay, and the run can be resumed."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum


def _raise_stopped(signum: int, frame: Any) -> None:
    """Stop once: a second SIGTERM while the pools shut down must not cut that short."""
    signal.signal(signum, signal.SIG_IGN)
    raise _Stopped(signum)


def _install_sigterm() -> Any:
    """Turn SIGTERM into :class:`_Stopped` in this (main) thread; return the old handler.

    Without it SIGTERM kills the parent outright and its pool workers go on computing trials
    that nobody collects. Returns ``None`` where no handler can be set (not the main thread).
    """
    try:
        return signal.signal(signal.SIGTERM, _raise_stopped)
    except ValueError:  # signal only works in the main thread of the main interpreter
        return None


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    previous = _install_sigterm()
    try:
        if getattr(args, "executor", None) == "ray":  # before any demonstration is recorded
            from lfd_bench.harness.ray_executor import check_address

            check_address(args.address)
        return COMMANDS[args.command](args)
    except LfdBenchError as exc:
        print(f"lfd-bench: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an --out or --json path that cannot be written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"lfd-bench: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        out = getattr(args, "run_dir", None) or getattr(args, "out", None)
        where = f"; finished trials are in {out}, continue with --resume" if out else ""
        print(f"lfd-bench: interrupted{where}", file=sys.stderr)
        return 128 + getattr(exc, "signum", signal.SIGINT)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
