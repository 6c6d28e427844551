"""The command line as a user meets it: exit codes, one-line errors, files that stay intact."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from lfd_bench.learners.base import get_learner, save_skill, skill_from_dict

PICK = "kinesthetic/pick-place-block-v1"
POUR = "kinesthetic/pour-water-v1"


def cli(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "lfd_bench.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=600,
    )


def assert_one_line_error(proc: subprocess.CompletedProcess, *needles: str) -> None:
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = [
        line
        for line in proc.stderr.replace("\r", "\n").splitlines()
        if line.strip()
        and "GLFW" not in line
        and "warn" not in line
        and "trial/s" not in line
        and "s/trial" not in line
        and "%|" not in line
    ]
    assert len(lines) == 1, proc.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]


def test_list_json():
    proc = cli("list", "--json")
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert PICK in data["suites"]["kinesthetic"]
    assert {"dmp", "waypoint-replay"} <= set(data["learners"])


def test_help_explains_the_commands():
    proc = cli("--help")
    assert proc.returncode == 0
    for cmd in ("reproduce", "run", "demo", "fit", "check", "list"):
        assert cmd in proc.stdout


@pytest.mark.parametrize(
    "args, needles",
    [
        (
            ("run", "kinesthetic/no-such-task-v1", "--learner", "dmp", "--out", "x"),
            ("unknown task", PICK),
        ),
        (("run", PICK, "--learner", "nope", "--out", "x"), ("unknown learner", "dmp")),
        (
            ("run", PICK, "--learner", "dmp", "--trials", "0", "--out", "x"),
            ("--trials must be at least 1",),
        ),
        (("reproduce", "nosuite"), ("unknown suite", "kinesthetic")),
        (("reproduce", "kinesthetic", "--seed", "5"), ("--split fresh",)),
        (
            ("fit", "missing.npz", "--learner", "dmp", "--out", "s.json"),
            ("no such demonstration file",),
        ),
    ],
)
def test_bad_input_gives_one_line_and_exit_2(tmp_path, args, needles):
    assert_one_line_error(cli(*args, cwd=tmp_path), *needles)


def test_corrupt_demo_and_foreign_skill(tmp_path, pick_prepared):
    (tmp_path / "bad.npz").write_bytes(b"PK\x03\x04 not really a zip")
    assert_one_line_error(
        cli("fit", "bad.npz", "--learner", "dmp", "--out", "s.json", cwd=tmp_path),
        "bad.npz",
        "not a valid demonstration file",
    )
    # A skill learnt for the pick-place task, offered to the pour task.
    task = pick_prepared.task
    skill = skill_from_dict(get_learner("dmp"), pick_prepared.skills["dmp"], task)
    save_skill(skill, "dmp", task, tmp_path / "pick.json")
    assert_one_line_error(
        cli("run", POUR, "--learner", "dmp", "--skill", "pick.json", "--out", "r", cwd=tmp_path),
        f"learnt for {PICK!r}",
    )
    assert not (tmp_path / "r" / "trials.jsonl").exists()


def test_run_writes_results_and_refuses_to_overwrite(tmp_path):
    proc = cli(
        "run",
        PICK,
        "--learner",
        "dmp",
        "--trials",
        "2",
        "--perception",
        "oracle",
        "--out",
        "r",
        "--json",
        "s.json",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert "2/2" in proc.stdout
    trials = (tmp_path / "r" / "trials.jsonl").read_text()
    summary = json.loads((tmp_path / "s.json").read_text())
    row = summary["results"][0]
    assert row["trials"] == 2 and "ci95" in row and row["paper"]["success_rate"] == 1.0
    assert row["mj_step_rate"] > 0 and row["metrics"]["teaching_time_s"] > 0
    for line in trials.splitlines():
        record = json.loads(line)
        for key in (
            "task",
            "learner",
            "trial",
            "seed",
            "success",
            "failure",
            "sim_steps",
            "wall_s",
            "metrics",
        ):
            assert key in record
    again = cli("run", PICK, "--learner", "dmp", "--trials", "2", "--out", "r", cwd=tmp_path)
    assert_one_line_error(again, "--resume")
    assert (tmp_path / "r" / "trials.jsonl").read_text() == trials


def test_noise_needs_oracle_and_a_directory_is_no_json_file(tmp_path):
    assert_one_line_error(
        cli(
            "run", PICK, "--learner", "dmp", "--position-noise", "0.01", "--out", "r", cwd=tmp_path
        ),
        "--perception oracle",
    )
    (tmp_path / "adir").mkdir()
    proc = cli(
        "run",
        PICK,
        "--learner",
        "waypoint-replay",
        "--trials",
        "1",
        "--perception",
        "oracle",
        "--out",
        "r2",
        "--json",
        "adir",
        cwd=tmp_path,
    )
    assert_one_line_error(proc, "--json adir is a directory")  # refused before any trial runs
    assert not (tmp_path / "r2").exists()
