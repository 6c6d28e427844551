"""The committed baselines still hold: ``lfd-bench check`` on the frozen paper split.

This is the CI regression gate: it reruns every suite's paper split (60 kinesthetic trials,
about a minute on two cores; 8 filmed demonstrations and 40 oip trials, about 4 minutes; 20
motion-capture demonstrations and 54 keyframe trials, about five minutes) and
compares it trial by trial with ``benchmarks/baselines/``: a significant change either way
(exact McNemar test, 5 %) fails, and so does a trial that no longer runs.
"""

from __future__ import annotations

from lfd_bench.harness.regression import run_check


def test_paper_split_holds_its_baselines(capsys):
    code = run_check(None, workers=2)
    report = capsys.readouterr().out
    assert code == 0, report
    for verdict in ("REGRESSION", "IMPROVED", "MISSING"):
        assert verdict not in report, report
