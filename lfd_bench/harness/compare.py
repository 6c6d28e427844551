"""``lfd-bench compare``: several learners on exactly the same trials, with paired statistics.

Every learner sees the same demonstrations (recorded once from the run's master seed) and the same
trial seeds, so trial ``i`` of a task has the same placements, perception noise and camera
calibration for all of them. Their outcomes are then *paired*, and the comparison uses that: per
task and in total, each learner's successes with a Wilson interval, and for every pair of learners
the discordant trials (listed), an exact McNemar test (:func:`~lfd_bench.evaluation.stats.
mcnemar_exact`) and the paired difference in success rate with Newcombe's interval
(:func:`~lfd_bench.evaluation.stats.paired_difference_interval`).

Trials already on disk are reused, never rerun: those of the run folder itself (``--resume``) and
those of other run folders given with ``--reuse`` (from ``run``, ``reproduce`` or ``compare``)
made by the same lfd-bench and simulator versions with the same seed and perception settings; a
reused record must carry the very trial seed this run would give that trial, so nothing from
another split or seed slips in.

A learner that cannot run a task (:func:`~lfd_bench.learners.capabilities.verdict`: the task's
demonstrator does not record what it needs, or it does not drive the task's robot) gets no trials
there: the cell is "n/a: needs ..." in the table and in ``summary.json`` (``not_applicable``), and
the rest of the comparison runs. ``--learners all`` takes every registered learner, so
``lfd-bench compare SUITE --learners all`` runs that suite's column of ``lfd-bench list --matrix``.
An undeclared (third-party) learner is tried; if its ``fit`` refuses the task's demonstrations,
that cell becomes n/a with the learner's reason.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from lfd_bench.evaluation.stats import mcnemar_exact, paired_difference_interval, wilson_interval
from lfd_bench.exceptions import InvalidArgumentError, LfdBenchError
from lfd_bench.harness.pipeline import (
    Prepared,
    fit_libraries,
    make_summary,
    prepare_task,
    record_demos,
    resolve_seed,
    store_unfit,
    summary_rows,
    trial_specs,
)
from lfd_bench.harness.results import TrialResult
from lfd_bench.harness.runner import run_trials
from lfd_bench.harness.store import RUN_FILE, SUMMARY_FILE, TRIALS_FILE, TrialStore
from lfd_bench.harness.trial import TrialSpec
from lfd_bench.learners.base import get_learner, learner_names
from lfd_bench.learners.capabilities import verdict
from lfd_bench.suites import load, suite_names
from lfd_bench.tasks import TaskSpec, get_task, registry
from lfd_bench.versions import versions

__all__ = ["compare_learners", "comparison", "format_comparison", "resolve_tasks"]

COMPARE_FILE = "compare.json"
FIGURE_FILE = "compare.png"
REUSE_KEYS = ("seed", "perception", "position_noise")
"""``run.json`` keys a reused run must share with this one (besides having no ``--skill``)."""


def resolve_tasks(target: str) -> tuple[str, list[TaskSpec]]:
    """A task id or a suite name: the suite and its tasks."""
    if target in suite_names():
        load(target)
        return target, [get_task(t) for t in registry().ids(target)]
    task = get_task(target)
    load(task.suite)
    return task.suite, [task]


def _reusable(run_dir: Path, config: dict[str, Any]) -> list[TrialResult]:
    """The trial records of another run folder that this comparison may take as its own."""
    try:
        stored = json.loads((run_dir / RUN_FILE).read_text(encoding="utf-8"))
        summary = json.loads((run_dir / SUMMARY_FILE).read_text(encoding="utf-8"))
    except FileNotFoundError as e:
        raise InvalidArgumentError(
            f"--reuse {run_dir}: not a finished run ({e.filename} missing)"
        ) from None
    except (OSError, ValueError) as e:
        raise InvalidArgumentError(f"--reuse {run_dir}: unreadable run files ({e})") from None
    if stored.get("skill_sha256"):
        raise InvalidArgumentError(f"--reuse {run_dir}: its skill came from --skill, not this fit")
    for key in REUSE_KEYS:
        if stored.get(key) != config.get(key):
            raise InvalidArgumentError(
                f"--reuse {run_dir}: {key} {stored.get(key)!r} differs from this run's "
                f"{config.get(key)!r}"
            )
    if summary.get("versions") != versions():
        raise InvalidArgumentError(
            f"--reuse {run_dir}: made with {summary.get('versions')}, this is {versions()}"
        )
    lines = (run_dir / TRIALS_FILE).read_text(encoding="utf-8").splitlines()
    try:
        return [TrialResult.from_dict(json.loads(line)) for line in lines if line.strip()]
    except (ValueError, InvalidArgumentError) as e:
        raise InvalidArgumentError(f"--reuse {run_dir}: damaged {TRIALS_FILE} ({e})") from None


def _adopt(store: TrialStore, specs: Sequence[TrialSpec], records: Sequence[TrialResult]) -> int:
    """Store the reusable records that are exactly this run's trials; returns how many."""
    wanted = {(s.task, s.learner, s.trial): s.seed for s in specs}
    adopted = 0
    for record in records:
        if wanted.get(record.key) == record.seed and record.key not in store.done_keys:
            store.append(record)
            adopted += 1
    return adopted


def _rate(outcomes: Sequence[bool]) -> dict[str, Any]:
    k, n = sum(outcomes), len(outcomes)
    low, high = wilson_interval(k, n)
    return {"successes": k, "trials": n, "rate": k / n if n else None, "wilson95": [low, high]}


def _pairs(
    learners: Sequence[str], outcomes: dict[str, dict[tuple[str, int], bool]]
) -> list[dict[str, Any]]:
    """Every pair (A before B in the learner order), on the trials both ran."""
    out = []
    for a, b in itertools.combinations(learners, 2):
        keys = sorted(set(outcomes[a]) & set(outcomes[b]))
        if not keys:  # one of them is n/a here: nothing is paired
            continue
        xa = [outcomes[a][k] for k in keys]
        xb = [outcomes[b][k] for k in keys]
        test = mcnemar_exact(xa, xb)
        diff, low, high = paired_difference_interval(xa, xb)
        out.append(
            {
                "a": a,
                "b": b,
                "trials": len(keys),
                "only_a": [
                    f"{t}#{i}" for (t, i), x, y in zip(keys, xa, xb, strict=True) if x and not y
                ],
                "only_b": [
                    f"{t}#{i}" for (t, i), x, y in zip(keys, xa, xb, strict=True) if y and not x
                ],
                "mcnemar_p": test.pvalue,
                "difference": diff,
                "difference95": [low, high],
            }
        )
    return out


def comparison(
    results: Sequence[TrialResult],
    learners: Sequence[str],
    not_applicable: dict[str, dict[str, str]] | None = None,
    tasks: Sequence[str] | None = None,
) -> dict[str, Any]:
    """Per task and (over several tasks) in total: each learner's rate with its interval, and
    every pair's test (on the trials both ran). ``not_applicable``: ``{task: {learner: cell}}``
    for the cells that were not run; such a learner's rate in that task says ``na``."""
    na = not_applicable or {}
    tasks = sorted(set(tasks or ()) | {r.task for r in results})
    blocks = []
    for scope in [*tasks, None] if len(tasks) > 1 else tasks:
        group = [r for r in results if scope is None or r.task == scope]
        outcomes = {
            name: {(r.task, r.trial): r.success for r in group if r.learner == name}
            for name in learners
        }
        rates = {n: _rate(list(outcomes[n].values())) for n in learners}
        for n in learners:
            cells = {na[t][n] for t in ([scope] if scope else tasks) if n in na.get(t, {})}
            if cells and not rates[n]["trials"]:
                rates[n]["na"] = sorted(cells)[0] if len(cells) == 1 else "n/a"
        blocks.append(
            {
                "task": scope or "total",
                "learners": rates,
                "pairs": _pairs(learners, outcomes),
            }
        )
    return {
        "learners": list(learners),
        "tasks": tasks,
        "blocks": blocks,
        "not_applicable": {t: dict(cells) for t, cells in na.items() if cells},
    }


def _fmt_rate(rate: dict[str, Any]) -> str:
    if rate.get("na"):  # the reason is listed under the table
        return "n/a"
    if not rate["trials"]:
        return "–"
    low, high = rate["wilson95"]
    return f"{rate['successes']}/{rate['trials']} [{100 * low:.0f}–{100 * high:.0f} %]"


def format_comparison(result: dict[str, Any]) -> str:
    """The comparison as text: a success table, then one line per pair and scope."""
    learners = result["learners"]
    names = [b["task"] for b in result["blocks"]]
    width = max(len(n) for n in names)
    cols = [
        max(len(n), 22, *(len(_fmt_rate(b["learners"][n])) for b in result["blocks"]))
        for n in learners
    ]
    lines = [
        "  ".join(["task".ljust(width)] + [n.ljust(w) for n, w in zip(learners, cols, strict=True)])
    ]
    for block in result["blocks"]:
        cells = [
            _fmt_rate(block["learners"][n]).ljust(w) for n, w in zip(learners, cols, strict=True)
        ]
        lines.append("  ".join([block["task"].ljust(width), *cells]))
    na = result.get("not_applicable") or {}
    if na:
        lines.append("")
        lines.append("not run (n/a):")
        for task, cells in sorted(na.items()):
            for learner, cell in cells.items():
                lines.append(f"  {task}  {learner}: {cell}")
    lines.append("")
    lines.append("paired (same trials): A − B success rate [95 % Newcombe], exact McNemar p")
    for block in result["blocks"]:
        for pair in block["pairs"]:
            low, high = pair["difference95"]
            flips = len(pair["only_a"]) + len(pair["only_b"])
            lines.append(
                f"{block['task'].ljust(width)}  {pair['a']} − {pair['b']}: "
                f"{100 * pair['difference']:+.0f} % [{100 * low:+.0f}, {100 * high:+.0f}], "
                f"p = {pair['mcnemar_p']:.3g}, discordant {flips} "
                f"(only {pair['a']} {len(pair['only_a'])}, only {pair['b']} {len(pair['only_b'])})"
            )
    return "\n".join(lines)


def write_figure(result: dict[str, Any], path: Path) -> Path:
    """Success rates with their intervals per task, and the pairwise p-values of the total."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    learners = result["learners"]
    blocks = result["blocks"]
    fig, (ax, axp) = plt.subplots(
        1, 2, figsize=(4 + 1.6 * len(blocks), 4.5), gridspec_kw={"width_ratios": [3, 1.4]}
    )
    width = 0.8 / len(learners)
    x = np.arange(len(blocks))
    for k, name in enumerate(learners):
        rates = [b["learners"][name] for b in blocks]
        mid = np.array([r["rate"] if r["rate"] is not None else np.nan for r in rates])
        low = np.array([r["wilson95"][0] for r in rates])
        high = np.array([r["wilson95"][1] for r in rates])
        err = np.vstack([np.nan_to_num(mid - low), np.nan_to_num(high - mid)])
        ax.bar(x + (k - (len(learners) - 1) / 2) * width, mid, width, yerr=err, capsize=3,
               label=name)  # fmt: skip
    ax.set_xticks(x, [b["task"].split("/")[-1] for b in blocks], rotation=30, ha="right")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (95 % Wilson)")
    ax.legend(fontsize=8)
    total = blocks[-1]  # the total, or the only task
    p = np.full((len(learners), len(learners)), np.nan)
    for pair in total["pairs"]:
        i, j = learners.index(pair["a"]), learners.index(pair["b"])
        p[i, j] = p[j, i] = pair["mcnemar_p"]
    axp.imshow(np.nan_to_num(p, nan=1.0), vmin=0, vmax=1, cmap="viridis_r")
    for i, j in itertools.product(range(len(learners)), repeat=2):
        if i != j:
            axp.text(j, i, f"{p[i, j]:.2g}", ha="center", va="center", fontsize=8, color="w")
    axp.set_xticks(range(len(learners)), learners, rotation=45, ha="right", fontsize=8)
    axp.set_yticks(range(len(learners)), learners, fontsize=8)
    axp.set_title(f"McNemar p ({total['task'].split('/')[-1]})", fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def compare_learners(
    target: str,
    learners: Sequence[str],
    out_dir: Path,
    *,
    trials: int | None,
    seed: int | None,
    split: str,
    workers: int,
    resume: bool = False,
    perception: str | None = None,
    reuse: Sequence[Path] = (),
    quiet: bool = False,
    executor: str = "process",
    address: str | None = None,
) -> dict[str, Any]:
    """Run (or reuse) every learner on the same trials of a task or suite and compare them."""
    every = list(learners) == ["all"]
    if every:
        learners = learner_names()
    learners = list(dict.fromkeys(learners))
    if len(learners) < 2:
        raise InvalidArgumentError("--learners needs at least two different learners")
    made, broken = {}, {}
    for name in learners:
        try:
            made[name] = get_learner(name)
        except LfdBenchError as exc:
            if not every:  # a learner asked for by name must load
                raise
            broken[name] = f"n/a: the learner does not load ({exc})"
    learners = [n for n in learners if n in made]
    suite, tasks = resolve_tasks(target)
    verdicts = {(t.id, n): verdict(made[n], t) for t in tasks for n in learners}
    na: dict[str, dict[str, str]] = {t.id: dict(broken) for t in tasks}
    for (task_id, name), v in verdicts.items():
        if not v.runs:
            na[task_id][name] = v.cell()
    if all(set(learners) <= na[t.id].keys() for t in tasks):
        raise InvalidArgumentError(
            f"none of {', '.join(learners)} can run {target}: "
            + "; ".join(f"{n} {verdicts[(tasks[0].id, n)].cell()}" for n in learners)
        )
    from lfd_bench.suites import get_suite

    master = resolve_seed(get_suite(suite), split, seed)
    config = {
        "compare": target,
        "suite": suite,
        "tasks": [t.id for t in tasks],
        "learners": learners,
        "seed": master,
        "split": split,
        "perception": perception,
        "position_noise": 0.0,
        "trials": trials,
    }
    # Every --reuse folder is checked before anything is written or recorded.
    reusable = [r for run_dir in reuse for r in _reusable(Path(run_dir), config)]
    store = TrialStore(out_dir, config, resume)
    for path in (out_dir / "demos", out_dir / "skills"):
        path.mkdir(parents=True, exist_ok=True)
    demos = record_demos(tasks, master, out_dir, workers, resume, quiet)
    somewhere = [n for n in learners if any(verdicts[(t.id, n)].runs for t in tasks)]
    libraries = fit_libraries(somewhere, suite, demos, out_dir, resume)
    prepared = []
    for t in tasks:
        skills: dict[str, dict[str, Any]] = {}
        unfit: dict[str, str] = {}
        reports: dict[str, Any] = {}
        for name in learners:
            v = verdicts[(t.id, name)]
            if not v.runs:
                continue
            try:
                # A declared learner that cannot learn these demonstrations fails its trials
                # with the reason; an undeclared one that cannot is n/a.
                p = prepare_task(
                    t, [name], master, out_dir, reuse=resume, demos=demos[t.id],
                    libraries=libraries, tolerate_unfit=v.status != "try",
                )  # fmt: skip
            except LfdBenchError as exc:
                if v.status != "try":
                    raise
                na[t.id][name] = f"n/a: undeclared, fit failed ({exc})"
                continue
            skills.update(p.skills)
            unfit.update(p.unfit)
            reports.update(p.fit_reports)
        used = {n: lib for n, lib in libraries.items() if n in skills}
        prepared.append(Prepared(t, demos[t.id], skills, used, unfit, reports))
    specs = [
        s
        for p in prepared
        for s in trial_specs(p, trials or p.task.trials_paper, master, perception)
    ]
    adopted = _adopt(store, specs, reusable)
    if adopted and not quiet:
        print(f"reused {adopted} trial{'s' * (adopted != 1)} from {', '.join(map(str, reuse))}")
    unfit_records = store_unfit(store, prepared, trials, master)
    results = run_trials(
        specs, store, workers, f"compare {target}", quiet, executor=executor, address=address
    )
    results = sorted(results + unfit_records, key=lambda r: (r.task, r.learner, r.trial))
    summary = make_summary(master, split, summary_rows(prepared, results), results, suite)
    summary["comparison"] = comparison(results, learners, na, [t.id for t in tasks])
    summary["not_applicable"] = summary["comparison"]["not_applicable"]
    summary["comparison"]["reused_trials"] = adopted
    store.write_summary(summary)
    return summary
