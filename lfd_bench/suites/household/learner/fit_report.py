"""What the macro-ops analysis made of a task's demonstration, for the reproduction table.

Issue 10's table reports, besides the trials, properties of the FIT: segmentation accuracy
against the true contact events, grasp-type classification accuracy with its confusion matrix,
and the supervisor's corrections (Ehrenmann et al. 2002, §3-§5). They are the same for every
trial of a run (one demonstration, one analysis), so they are computed once per fit
(:attr:`lfd_bench.suites.Suite.fit_report`) from the analysis the learner runs
(:func:`.learner.analyse`'s first stage, :func:`.analysis.analyse`), BEFORE the supervisor's
corrections, against the record's ``truth/actions``:

* ``fit/segmentation``: :func:`.segmentation.segmentation_accuracy` (true grasps whose grasp and
  release instants were both found within ``TOL_S``, over true plus spurious segments);
* ``fit/grasp_accuracy``: of the true grasps a found segment matches (one to one,
  :func:`.segmentation.match`), the fraction whose recognised type is the true one;
* ``fit/corrections`` (and ``fit/corrected_<kind>``): :func:`.supervisor.review`'s counts.

The confusion matrix (16 x 16, Cutkosky's order) goes into the run folder as
``fit/<task>.<learner>.grasp_types.json`` and ``.txt``. ``hand-replay`` analyses nothing: no
report, its cells stay blank.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from lfd_bench.demo.record import Demonstration
from lfd_bench.suites.household.learner.grasp_types import (
    CalibratedClassifier,
    confusion,
    confusion_listing,
)
from lfd_bench.suites.household.streams import CUTKOSKY

ANALYSED = frozenset({"macro-ops"})
"""The learners whose fit is the §3-§5 analysis (the others report nothing here)."""


def demo_scores(demo: Demonstration, analysis: Any) -> dict[str, Any]:
    """One demonstration's scores against its truth: metrics and the (true, recognised) pairs."""
    from lfd_bench.suites.household.learner.segmentation import match, segmentation_accuracy
    from lfd_bench.suites.household.learner.supervisor import hypotheses_of, review

    truth = demo.meta.get("truth/actions") or []
    found = [a.interval for a in analysis.actions]
    seg = segmentation_accuracy(found, truth)
    pairs = match(found, truth)
    graded = [
        {"object": str(truth[j]["object"]), "true": str(truth[j]["grasp_type"]),
         "recognised": analysis.actions[i].grasp_type,
         "t_grasp": round(float(truth[j]["t_grasp"]), 3)}
        for i, j in pairs
    ]  # fmt: skip
    rev = review(hypotheses_of(analysis), truth)
    metrics = {
        "fit/segmentation": float(seg.accuracy),
        "fit/grasp_accuracy": (
            float(np.mean([g["true"] == g["recognised"] for g in graded])) if graded else np.nan
        ),
    }
    metrics.update({f"fit/{k}": v for k, v in rev.metrics().items()})
    return {"metrics": metrics, "graded": graded, "truth": len(truth)}


def classifier_summary(classifier: Any) -> dict[str, Any]:
    """What classified the grasps: a calibration session (seed, types and samples) or the
    prototypes."""
    if isinstance(classifier, CalibratedClassifier):
        return {"source": "calibration", "seed": classifier.seed, "samples": classifier.counts()}
    return {"source": "prototypes"}


def report(task: Any, learner: str, demos: Sequence[Demonstration], out_dir: Path) -> Any:
    """The suite's :attr:`~lfd_bench.suites.Suite.fit_report` (see the module docstring)."""
    from lfd_bench.harness.pipeline import FitReport, safe_name
    from lfd_bench.suites.household.learner.analysis import analyse
    from lfd_bench.suites.household.learner.learner import demo_supports, demo_table

    if learner not in ANALYSED:
        return None
    scored, classifiers = [], []
    for demo in demos:
        if not demo.meta.get("truth/actions"):
            continue
        try:
            analysis = analyse(demo, demo_supports(demo_table(task)))
        except Exception:  # noqa: BLE001 - an unusable demonstration: its fit said why
            continue
        scored.append(demo_scores(demo, analysis))
        classifiers.append(classifier_summary(analysis.classifier))
    if not scored:
        return None
    keys = sorted({k for s in scored for k in s["metrics"]})
    metrics = {k: float(np.nanmean([s["metrics"].get(k, np.nan) for s in scored])) for k in keys}
    graded = [g for s in scored for g in s["graded"]]
    m = confusion([g["recognised"] for g in graded], [g["true"] for g in graded])
    stem = f"{safe_name(task.id)}.{learner}.grasp_types"
    folder = Path(out_dir) / "fit"
    folder.mkdir(parents=True, exist_ok=True)
    body = {
        "task": task.id,
        "learner": learner,
        "labels": list(CUTKOSKY),
        "rows": "true type",
        "columns": "recognised type",
        "confusion": m.tolist(),
        "grasps": graded,
        "classifiers": classifiers,
    }
    (folder / f"{stem}.json").write_text(json.dumps(body, indent=1) + "\n", encoding="utf-8")
    right = int(np.trace(m))
    head = f"{task.id} / {learner}: grasp types {right}/{int(m.sum())} recognised"
    src = classifiers[0]
    how = (
        f"calibration session seed {src['seed']} ({', '.join(src['samples'])})"
        if src["source"] == "calibration"
        else "hand-written prototypes (no calibration session for this record)"
    )
    text = f"{head}, by {how}\n{confusion_listing(m)}\n"
    (folder / f"{stem}.txt").write_text(text, encoding="utf-8")
    files = (f"fit/{stem}.json", f"fit/{stem}.txt")
    note = f"{head} ({how}); confusion matrix: {Path(out_dir) / files[1]}"
    return FitReport(metrics, (note,), files)
