"""``lfd-bench run --policy module:callable``: any policy on the benchmark's own trials."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from test_cli import assert_one_line_error, cli

from lfd_bench.harness.trial import trial_seed
from lfd_bench.tasks import registry

HOLD = "lfd_bench.envs.policies:hold_still"
HERE = Path(__file__).parent


def wrong_shape(observation):
    """A broken policy: one value short."""
    return np.zeros(len(observation["qpos"]))


@pytest.mark.parametrize("task", registry().ids("kinesthetic"))
def test_a_policy_runs_on_every_task_of_a_suite_and_doing_nothing_never_succeeds(tmp_path, task):
    proc = cli("run", task, "--policy", HOLD, "--trials", "1", "--seed", "3",
               "--out", str(tmp_path / "r"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    (record,) = [json.loads(x) for x in (tmp_path / "r" / "trials.jsonl").read_text().splitlines()]
    assert record["learner"] == f"policy:{HOLD}"
    # Trial 0 of master seed 3 is the trial every learner gets (same placement, same noise).
    assert record["seed"] == trial_seed(3, 0)
    assert record["success"] is False and record["failure"]
    assert record["metrics"]["execution_time_s"] > 0
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["results"][0]["successes"] == 0


def test_a_broken_policy_fails_its_trials_with_the_reason(tmp_path):
    # The policy lives in this test file: the run's workers import it like any user module.
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE), str(HERE.parent)])}
    proc = subprocess.run(
        [sys.executable, "-m", "lfd_bench.cli", "run", "kinesthetic/pick-place-block-v1",
         "--policy", "test_policy:wrong_shape", "--trials", "1", "--out", str(tmp_path / "r")],
        capture_output=True, text=True, env=env, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    record = json.loads((tmp_path / "r" / "trials.jsonl").read_text().splitlines()[0])
    assert record["failure"].startswith("policy error: ValueError: action of shape")


@pytest.mark.parametrize(
    ("policy", "needle"),
    [
        ("no_colon", "module:callable"),
        ("no_such_module_xyz:f", "cannot import"),
        ("lfd_bench.envs.policies:missing", "has no missing"),
        ("lfd_bench.envs.policies:np", "not callable"),
    ],
)
def test_a_bad_policy_name_is_one_line_and_writes_nothing(tmp_path, policy, needle):
    out = tmp_path / "r"
    proc = cli("run", "kinesthetic/pick-place-block-v1", "--policy", policy, "--out", str(out))
    assert_one_line_error(proc, "--policy", needle)
    assert not out.exists()
