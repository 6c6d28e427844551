"""Trial records, summaries, the run directory (killed runs, resume, no overwrite) and tables."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest

from lfd_bench.exceptions import InvalidArgumentError
from lfd_bench.harness.results import TrialResult, summarize
from lfd_bench.harness.store import TrialStore
from lfd_bench.harness.tables import MetricColumn, format_failures, format_table

TASK = "kinesthetic/pick-place-block-v1"
CONFIG = {"task": TASK, "learner": "dmp", "seed": 7, "split": "paper", "trials": 4, "workers": 1}


def trial(i: int, success: bool = True, learner: str = "dmp", **metrics: float) -> TrialResult:
    return TrialResult(
        task=TASK,
        learner=learner,
        trial=i,
        seed=1000 + i,
        success=success,
        failure=None if success else "grasp_slipped",
        metrics=metrics or {"time_s": 10.0 + i},
        sim_steps=5000,
        wall_s=1.25,
    )


# -- TrialResult ---------------------------------------------------------------------------------


def test_trial_result_json_round_trip() -> None:
    r = trial(3, success=False, time_s=math.nan, error_m=0.004)
    line = r.to_json_line()
    assert "\n" not in line and "NaN" not in line
    data = json.loads(line)
    assert data["metrics"]["time_s"] is None
    back = TrialResult.from_dict(data)
    assert back.metrics["error_m"] == 0.004 and math.isnan(back.metrics["time_s"])
    assert back.to_json_line() == line  # NaN != NaN, so compare the lines
    assert trial(1) == TrialResult.from_dict(json.loads(trial(1).to_json_line()))


@pytest.mark.parametrize(
    ("field", "value"),
    [("trial", -1), ("trial", 1.0), ("success", 1), ("task", ""), ("metrics", {"t": "3"})],
)
def test_trial_result_validates_types(field: str, value: object) -> None:
    data = json.loads(trial(0).to_json_line())
    data[field] = value
    with pytest.raises(InvalidArgumentError, match=field):
        TrialResult.from_dict(data)


def test_trial_result_missing_field_is_named() -> None:
    data = json.loads(trial(0).to_json_line())
    del data["sim_steps"]
    with pytest.raises(InvalidArgumentError, match="sim_steps"):
        TrialResult.from_dict(data)


# -- summarize -----------------------------------------------------------------------------------


def test_summarize_groups_in_first_seen_order() -> None:
    results = [
        trial(0, learner="oip"),
        trial(0, time_s=2.0),
        trial(1, success=False, time_s=math.nan),
        trial(2, time_s=4.0),
    ]
    paper = {TASK: {"success_rate": 0.9, "time_s": 50.3}}
    rows = summarize(results, paper, extra={TASK: {"mj_step_rate": 60000.0}})
    assert [r["learner"] for r in rows] == ["oip", "dmp"]
    dmp = rows[1]
    assert (dmp["trials"], dmp["successes"]) == (3, 2)
    assert dmp["success_rate"] == pytest.approx(2 / 3)
    assert dmp["metrics"] == {"time_s": pytest.approx(3.0)}  # NaN skipped
    assert dmp["failures"] == {"grasp_slipped": 1}
    assert dmp["paper"] == paper[TASK] and dmp["mj_step_rate"] == 60000.0
    assert dmp["ci95"][0] < 2 / 3 < dmp["ci95"][1]


def test_summarize_refuses_a_trial_counted_twice() -> None:
    with pytest.raises(ValueError, match="twice"):
        summarize([trial(0), trial(0)], {})


# -- TrialStore ----------------------------------------------------------------------------------


def test_store_round_trip(tmp_path: Path) -> None:
    out = tmp_path / "run"
    store = TrialStore(out, CONFIG, resume=False)
    assert json.loads((out / "run.json").read_text()) == CONFIG
    for i in range(3):
        store.append(trial(i, success=i != 1))
    again = TrialStore(out, CONFIG, resume=True)
    assert again.results() == store.results()
    assert again.done_keys == {(TASK, "dmp", i) for i in range(3)}


def test_killed_run_resumes_without_losing_complete_trials(tmp_path: Path) -> None:
    store = TrialStore(tmp_path, CONFIG, resume=False)
    store.append(trial(0))
    store.append(trial(1))
    half = trial(2).to_json_line()[:40]
    with (tmp_path / "trials.jsonl").open("a") as f:
        f.write(half)  # the process died mid-write
    resumed = TrialStore(tmp_path, CONFIG, resume=True)
    assert resumed.done_keys == {(TASK, "dmp", 0), (TASK, "dmp", 1)}
    resumed.append(trial(2))
    lines = (tmp_path / "trials.jsonl").read_text().splitlines()
    assert [json.loads(line)["trial"] for line in lines] == [0, 1, 2]


def test_complete_record_missing_only_its_newline_is_kept(tmp_path: Path) -> None:
    TrialStore(tmp_path, CONFIG, resume=False).append(trial(0))
    with (tmp_path / "trials.jsonl").open("a") as f:
        f.write(trial(1).to_json_line())
    resumed = TrialStore(tmp_path, CONFIG, resume=True)
    assert [r.trial for r in resumed.results()] == [0, 1]
    resumed.append(trial(2))
    assert len((tmp_path / "trials.jsonl").read_text().splitlines()) == 3


def test_damaged_middle_line_is_reported(tmp_path: Path) -> None:
    TrialStore(tmp_path, CONFIG, resume=False).append(trial(0))
    with (tmp_path / "trials.jsonl").open("a") as f:
        f.write("{not json\n")
    with pytest.raises(InvalidArgumentError, match="line 2"):
        TrialStore(tmp_path, CONFIG, resume=True)


def test_refuses_to_overwrite_without_resume(tmp_path: Path) -> None:
    TrialStore(tmp_path, CONFIG, resume=False).append(trial(0))
    before = (tmp_path / "trials.jsonl").read_bytes()
    with pytest.raises(InvalidArgumentError, match="--resume"):
        TrialStore(tmp_path, {**CONFIG, "seed": 8}, resume=False)
    assert (tmp_path / "trials.jsonl").read_bytes() == before
    assert json.loads((tmp_path / "run.json").read_text())["seed"] == 7


def test_refuses_to_resume_with_other_settings(tmp_path: Path) -> None:
    TrialStore(tmp_path, CONFIG, resume=False).append(trial(0))
    with pytest.raises(InvalidArgumentError, match="seed: 7 -> 8"):
        TrialStore(tmp_path, {**CONFIG, "seed": 8}, resume=True)
    with pytest.raises(InvalidArgumentError, match="perception"):
        TrialStore(tmp_path, {**CONFIG, "perception": "aruco"}, resume=True)
    # More trials or workers does not change the trials already made.
    more = TrialStore(tmp_path, {**CONFIG, "trials": 10, "workers": 4}, resume=True)
    assert more.done_keys == {(TASK, "dmp", 0)}


def test_append_refuses_duplicate(tmp_path: Path) -> None:
    store = TrialStore(tmp_path, CONFIG, resume=False)
    store.append(trial(0))
    with pytest.raises(ValueError):
        store.append(trial(0))


def test_summary_written_atomically_to_both_places(tmp_path: Path, monkeypatch) -> None:
    store = TrialStore(tmp_path / "run", CONFIG, resume=False)
    extra = tmp_path / "ci" / "out" / "summary.json"
    store.write_summary({"seed": 7, "results": [{"x": math.inf}]}, extra)
    for path in (tmp_path / "run" / "summary.json", extra):
        assert json.loads(path.read_text()) == {"seed": 7, "results": [{"x": None}]}

    # A crash during the write leaves the old summary whole and no temporary file behind.
    def boom(src: str, dst: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError):
        store.write_summary({"seed": 8}, None)
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["seed"] == 7
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["run.json", "summary.json"]


# -- tables --------------------------------------------------------------------------------------


def test_format_table_shows_ours_beside_paper() -> None:
    results = [trial(i, success=i != 9, time_s=12.3) for i in range(10)]
    rows = summarize(results, {TASK: {"success_rate": 0.8, "time_s": 50.3}})
    text = format_table(rows, [MetricColumn("time_s", "Time", "time_s", ".1f", "s")])
    header, rule, line = text.splitlines()
    assert "9/10  90% [60–98]" in line
    assert "80%" in line and "12.3 s (50.3)" in line
    assert len(rule) >= len(line) - 1 and header.startswith("Task")
    assert "1  grasp_slipped" in format_failures(rows)
    assert format_failures(summarize([trial(0)], {})) == ""
