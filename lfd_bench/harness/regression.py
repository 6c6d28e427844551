"""``lfd-bench check``: rerun each suite's frozen ``paper`` split and compare with its baseline.

A baseline (``benchmarks/baselines/<suite>.json``) records, per task and learner, every trial's
outcome (index, seed, success, failure reason) of the committed code on the paper split. The
split is deterministic, so the rerun is compared pair by pair (see :mod:`.check` for the rule: a
significant change either way fails, every flipped trial is listed).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from lfd_bench._resources import data_dir
from lfd_bench.exceptions import InvalidArgumentError, LfdBenchError
from lfd_bench.harness.check import baseline_from_trials, compare_with_baseline, load_baseline
from lfd_bench.harness.pipeline import reproduce_suite
from lfd_bench.harness.store import atomic_write_json
from lfd_bench.suites import get_suite
from lfd_bench.tasks import get_task


def baseline_files(directory: Path | None) -> list[Path]:
    """The ``<suite>.json`` files of ``directory`` (default: the packaged baselines)."""
    root = Path(directory) if directory is not None else data_dir("baselines")
    if not root.is_dir():
        raise InvalidArgumentError(f"--baseline {root}: no such directory")
    files = sorted(root.glob("*.json"))
    if not files:
        raise InvalidArgumentError(f"--baseline {root}: no <suite>.json baseline files in it")
    return files


def run_check(
    directory: Path | None,
    workers: int,
    out: Path | None = None,
    resume: bool = False,
    executor: str = "process",
    address: str | None = None,
) -> int:
    """Returns the exit code: 0 when no suite changed significantly, 1 otherwise.

    Every baseline is loaded and its split checked before any trial runs, so a corrupt or stale
    file is reported at once, not after minutes of trials.
    """
    ok = True
    baselines = [(path, load_baseline(path)) for path in baseline_files(directory)]
    for path, baseline in baselines:
        if baseline["split"] != "paper":
            raise InvalidArgumentError(
                f"baseline {path}: split {baseline['split']!r}, check runs 'paper'"
            )
        frozen = get_suite(baseline["suite"]).paper_seed
        if baseline["seed"] != frozen:
            raise InvalidArgumentError(
                f"baseline {path}: seed {baseline['seed']}, but the paper split of "
                f"{baseline['suite']} is now seed {frozen}: the split changed; rewrite the "
                f"baseline with lfd-bench check --update {baseline['suite']}"
            )
    for path, baseline in baselines:
        trials = _trials(baseline)
        with tempfile.TemporaryDirectory(prefix="lfd-bench-check-") as tmp:
            run_dir = (out / baseline["suite"]) if out else Path(tmp)
            summary = reproduce_suite(
                baseline["suite"],
                run_dir,
                trials=trials,
                seed=baseline["seed"],
                split="paper",
                workers=workers,
                resume=resume,
                executor=executor,
                address=address,
                # Only what the baseline records (a suite's baseline records all of it).
                only=(
                    {r["task"] for r in baseline["results"]},
                    {r["learner"] for r in baseline["results"]},
                ),
            )
        report = compare_with_baseline(summary["trials"], baseline)
        print(f"{baseline['suite']} against {path}:")
        print(report)
        ok = ok and report.ok
    return 0 if ok else 1


def _trials(baseline: dict) -> int | None:
    """Trials per task to rerun: None (each task's own ``[paper] trials``) when the baseline has
    exactly those, so a suite whose tasks differ (20 picking trials, 1 circle) reruns no more
    than it recorded; otherwise the most any task recorded."""
    try:
        if all(e["trials"] == get_task(e["task"]).trials_paper for e in baseline["results"]):
            return None
    except LfdBenchError:  # a task that is gone: compare_with_baseline reports it
        pass
    return max(e["trials"] for e in baseline["results"])


def update_baseline(
    suite: str,
    directory: Path,
    workers: int,
    executor: str = "process",
    address: str | None = None,
) -> Path:
    """Rerun a suite's paper split and write its baseline (a maintainer's deliberate act)."""
    spec = get_suite(suite)
    with tempfile.TemporaryDirectory(prefix="lfd-bench-baseline-") as tmp:
        summary = reproduce_suite(
            suite,
            Path(tmp),
            trials=None,
            seed=spec.paper_seed,
            split="paper",
            workers=workers,
            resume=False,
            executor=executor,
            address=address,
        )
    path = Path(directory) / f"{suite}.json"
    baseline = baseline_from_trials(suite, "paper", spec.paper_seed, summary["trials"])
    atomic_write_json(path, baseline)
    return path
