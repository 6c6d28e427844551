"""Grasp-type accuracy of the macro-ops analysis on glove-human demonstrations, with confusion.

Usage (demonstrations recorded with ``lfd-bench demo household/<task> --seed S --out F``)::

    python scripted_demos/household/grasp_accuracy.py DEMO.npz [DEMO.npz ...]

Each demonstration is classified twice: by the classifier trained on the person's own
calibration session (lfd_bench/suites/household/learner/grasp_calibration.py: a separate
recording, seed derived from the demonstration's, other objects) and by the hand-written
prototypes; the true types are the record's ``truth/actions`` (scoring only). Prints one line
per grasp, the accuracies and both confusion matrices (non-zero rows).
"""

from __future__ import annotations

import sys

from lfd_bench.demo.record import load_demonstration
from lfd_bench.suites.household.learner.analysis import analyse
from lfd_bench.suites.household.learner.fit_report import demo_scores
from lfd_bench.suites.household.learner.grasp_types import confusion, confusion_listing


def main(paths: list[str]) -> int:
    results: dict[str, list[dict]] = {"calibration": [], "prototypes": []}
    for path in paths:
        demo = load_demonstration(path)
        for how, kwargs in (("calibration", {}), ("prototypes", {"calibrate": False})):
            scores = demo_scores(demo, analyse(demo, **kwargs))
            for g in scores["graded"]:
                print(f"{path} [{how}] {g['object']}: {g['true']} -> {g['recognised']}")
            results[how] += scores["graded"]
    for how, graded in results.items():
        m = confusion([g["recognised"] for g in graded], [g["true"] for g in graded])
        print(f"\n{how}: {int(m.trace())}/{int(m.sum())} grasp types recognised")
        print(confusion_listing(m))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
