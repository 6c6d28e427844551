"""``lfd-bench check``: baseline comparison and baseline files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lfd_bench.exceptions import InvalidArgumentError
from lfd_bench.harness.check import baseline_from_rows, compare_with_baseline, load_baseline

TASK = "kinesthetic/pick-place-block-v1"


def row(successes: int, trials: int = 10, task: str = TASK, learner: str = "dmp") -> dict:
    return {"task": task, "learner": learner, "trials": trials, "successes": successes}


def baseline(*rows: dict) -> dict:
    return baseline_from_rows("kinesthetic", "paper", 0, list(rows))


def test_equal_numbers_pass() -> None:
    report = compare_with_baseline([row(9)], baseline(row(9)))
    assert report.ok
    assert "OK" in str(report) and "9/10" in str(report)


def test_one_miss_against_perfect_baseline_passes() -> None:
    assert compare_with_baseline([row(9)], baseline(row(10))).ok


def test_regression_fails_with_readable_line() -> None:
    report = compare_with_baseline(
        [row(5), row(4, learner="oip")], baseline(row(10), row(4, learner="oip"))
    )
    assert not report.ok
    bad = [line for line in report.lines if line.startswith("REGRESSION")]
    assert len(bad) == 1
    assert TASK in bad[0] and "dmp" in bad[0] and "10/10" in bad[0] and "5/10" in bad[0]
    assert "p=" in bad[0]
    assert "FAILED: 1 of 2" in report.lines[-1]


def test_improvement_never_fails() -> None:
    assert compare_with_baseline([row(10)], baseline(row(3))).ok


def test_missing_result_fails_and_new_result_does_not() -> None:
    report = compare_with_baseline([row(9, task="other/task-v1")], baseline(row(9)))
    assert not report.ok
    assert any(line.startswith("MISSING") and TASK in line for line in report.lines)
    assert any(line.startswith("NEW") and "other/task-v1" in line for line in report.lines)


def test_load_baseline_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "kinesthetic.json"
    data = baseline(row(9), row(7, learner="oip"))
    path.write_text(json.dumps(data))
    assert load_baseline(path) == data


def test_load_baseline_corrupt_json_names_file(tmp_path: Path) -> None:
    path = tmp_path / "broken.json"
    path.write_text('{"suite": "kinesthetic", ')
    with pytest.raises(InvalidArgumentError, match="broken.json") as err:
        load_baseline(path)
    assert "\n" not in str(err.value) and "invalid JSON" in str(err.value)


@pytest.mark.parametrize(
    ("mutate", "problem"),
    [
        (lambda d: d.pop("seed"), "missing key 'seed'"),
        (lambda d: d["results"][0].pop("successes"), "missing 'successes'"),
        (lambda d: d["results"][0].update(successes=11), "successes <= trials"),
        (lambda d: d["results"].append(dict(d["results"][0])), "repeats"),
    ],
)
def test_load_baseline_bad_shape(tmp_path: Path, mutate, problem: str) -> None:
    data = baseline(row(9))
    mutate(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InvalidArgumentError, match="bad.json") as err:
        load_baseline(path)
    assert problem in str(err.value)


def test_load_baseline_missing_file(tmp_path: Path) -> None:
    with pytest.raises(InvalidArgumentError, match="nope.json"):
        load_baseline(tmp_path / "nope.json")
