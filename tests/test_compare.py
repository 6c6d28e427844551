"""``lfd-bench compare``: learners on the same trials, paired statistics, reuse of earlier runs."""

from __future__ import annotations

import json
import math

import pytest
from test_cli import PICK, assert_one_line_error, cli

from lfd_bench.evaluation.stats import mcnemar_exact, paired_difference_interval
from lfd_bench.harness.compare import comparison
from lfd_bench.harness.results import TrialResult


def _result(task: str, learner: str, trial: int, success: bool) -> TrialResult:
    return TrialResult(task, learner, trial, 100 + trial, success,
                       None if success else "dropped", {}, 10, 0.1)  # fmt: skip


def test_paired_difference_interval_brackets_the_difference_and_mirrors():
    a = [True] * 8 + [False] * 2
    b = [True] * 5 + [False] * 5
    d, low, high = paired_difference_interval(a, b)
    assert d == pytest.approx(0.3)
    assert -1.0 <= low < d < high <= 1.0
    d2, low2, high2 = paired_difference_interval(b, a)
    assert (d2, low2, high2) == pytest.approx((-d, -high, -low))
    # Identical outcomes: no difference, an interval that still admits some either way.
    d, low, high = paired_difference_interval([True] * 10, [True] * 10)
    assert d == 0.0 and low < 0.0 < high
    # More trials with the same proportions: a narrower interval.
    _, low10, high10 = paired_difference_interval(a, b)
    _, low20, high20 = paired_difference_interval(a * 2, b * 2)
    assert high20 - low20 < high10 - low10


def test_comparison_lists_the_discordant_trials_per_task_and_in_total():
    results = [
        _result("s/a-v1", "x", 0, True), _result("s/a-v1", "y", 0, False),
        _result("s/a-v1", "x", 1, True), _result("s/a-v1", "y", 1, True),
        _result("s/b-v1", "x", 0, False), _result("s/b-v1", "y", 0, True),
    ]  # fmt: skip
    out = comparison(results, ["x", "y"])
    blocks = {b["task"]: b for b in out["blocks"]}
    assert set(blocks) == {"s/a-v1", "s/b-v1", "total"}
    (pair,) = blocks["total"]["pairs"]
    assert pair["only_a"] == ["s/a-v1#0"] and pair["only_b"] == ["s/b-v1#0"]
    assert pair["mcnemar_p"] == mcnemar_exact([True, True, False], [False, True, True]).pvalue
    assert blocks["s/a-v1"]["learners"]["x"]["successes"] == 2
    assert blocks["total"]["learners"]["y"]["trials"] == 3
    # One task: no total block repeating it.
    single = comparison(results[:4], ["x", "y"])
    assert [b["task"] for b in single["blocks"]] == ["s/a-v1"]


def test_compare_reuses_an_earlier_run_and_pairs_the_trials(tmp_path):
    run_dir, cmp_dir = tmp_path / "run", tmp_path / "cmp"
    proc = cli("run", PICK, "--learner", "dmp", "--trials", "1", "--seed", "11",
               "--out", str(run_dir))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    proc = cli("compare", PICK, "--learners", "dmp,waypoint-replay", "--trials", "1",
               "--split", "fresh", "--seed", "11", "--workers", "1", "--out", str(cmp_dir),
               "--reuse", str(run_dir), "--json", str(tmp_path / "c.json"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "reused 1 trial from" in proc.stdout
    assert "dmp − waypoint-replay" in proc.stdout and "McNemar" in proc.stdout
    assert (cmp_dir / "compare.png").stat().st_size > 1000

    def records(path):
        return [json.loads(line) for line in path.read_text().splitlines()]

    ran = {r["trial"]: r for r in records(run_dir / "trials.jsonl")}
    compared = records(cmp_dir / "trials.jsonl")
    for r in compared:
        if r["learner"] == "dmp":
            assert r == ran[r["trial"]]
    seeds = {(r["learner"], r["trial"]): r["seed"] for r in compared}
    assert seeds[("dmp", 0)] == seeds[("waypoint-replay", 0)]
    summary = json.loads((tmp_path / "c.json").read_text())
    (block,) = summary["comparison"]["blocks"]
    (pair,) = block["pairs"]
    assert pair["trials"] == 1 and 0.0 <= pair["mcnemar_p"] <= 1.0
    assert not math.isnan(pair["difference"])

    # A run of another seed cannot be reused: one line, exit 2, nothing written.
    other = tmp_path / "cmp-other"
    proc = cli("compare", PICK, "--learners", "dmp,waypoint-replay", "--trials", "1", "--split",
               "fresh", "--seed", "12", "--out", str(other), "--reuse", str(run_dir))  # fmt: skip
    assert_one_line_error(proc, "--reuse", "seed")
    assert not other.exists()


@pytest.mark.parametrize(
    ("learners", "needle"),
    [("dmp", "at least two"), ("dmp,no-such-learner", "no-such-learner")],
)
def test_compare_refuses_bad_learner_lists(tmp_path, learners, needle):
    proc = cli("compare", PICK, "--learners", learners, "--out", str(tmp_path / "c"))
    assert_one_line_error(proc, needle)


class _Unlearnable:
    """A learner that declares it can run anywhere but refuses every demonstration."""

    name = "test-unlearnable"
    needs: frozenset[str] = frozenset()
    robots = None

    def fit(self, demos, task):
        from lfd_bench.exceptions import InvalidDemoFileError

        raise InvalidDemoFileError("nothing to learn here")

    def skill_from_dict(self, data, task):  # pragma: no cover - never fitted
        raise AssertionError


def test_a_learner_that_cannot_learn_fails_its_trials_and_the_others_still_run(tmp_path):
    from lfd_bench.harness.compare import compare_learners
    from lfd_bench.learners.base import register

    register("test-unlearnable")(_Unlearnable)
    summary = compare_learners(PICK, ["waypoint-replay", "test-unlearnable"], tmp_path / "c",
                               trials=1, seed=3, split="fresh", workers=1, quiet=True)  # fmt: skip
    by_learner = {t["learner"]: t for t in summary["trials"]}
    assert by_learner["test-unlearnable"]["failure"] == "no skill: nothing to learn here"
    assert by_learner["waypoint-replay"]["sim_steps"] > 0
    stored = (tmp_path / "c" / "trials.jsonl").read_text().splitlines()
    assert len(stored) == 2
