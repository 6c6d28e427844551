"""Trials as Ray tasks on a local instance: the records of the process pool, and a worker killed
mid-trial loses and duplicates nothing (Ray reruns its trial once)."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("ray")

from lfd_bench.harness.pipeline import prepare_task, trial_specs  # noqa: E402
from lfd_bench.harness.ray_executor import RAY_TASK_NAME  # noqa: E402
from lfd_bench.harness.runner import run_trials  # noqa: E402
from lfd_bench.harness.store import TrialStore  # noqa: E402
from lfd_bench.suites import load  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

PICK = "kinesthetic/pick-place-block-v1"
TIMING = ("wall_s", "raw_step_rate")


def _running_trials() -> list[int]:
    """PIDs of Ray workers busy with a trial (Ray titles them ``ray::<task name>``)."""
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            title = (entry / "cmdline").read_bytes().split(b"\0")[0]
        except OSError:
            continue
        if title.startswith(f"ray::{RAY_TASK_NAME}".encode()):
            pids.append(int(entry.name))
    return pids


class _KillOnce(threading.Thread):
    """Kill the first Ray worker seen running a trial, once, a moment into its trial."""

    def __init__(self) -> None:
        super().__init__(daemon=True)
        self.killed: int | None = None
        self.stop = threading.Event()

    def run(self) -> None:
        while not self.stop.is_set() and self.killed is None:
            pids = _running_trials()
            if pids:
                time.sleep(0.5)
                try:
                    os.kill(pids[0], signal.SIGKILL)
                    self.killed = pids[0]
                except ProcessLookupError:
                    continue
            time.sleep(0.05)


def _records(results) -> dict:
    return {r.key: {k: v for k, v in r.to_dict().items() if k not in TIMING} for r in results}


def test_ray_records_equal_the_pools_and_a_killed_worker_loses_nothing(tmp_path):
    load("kinesthetic")
    prepared = prepare_task(get_task(PICK), ["dmp"], 21, tmp_path / "prep")
    specs = trial_specs(prepared, 4, 21, None)
    serial = run_trials(specs, TrialStore(tmp_path / "serial", {}, False), 1, quiet=True)

    killer = _KillOnce()
    killer.start()
    store = TrialStore(tmp_path / "ray", {}, False)
    try:
        on_ray = run_trials(specs, store, 2, quiet=True, executor="ray")
    finally:
        killer.stop.set()
    assert killer.killed is not None, "no Ray worker was seen running a trial"
    lines = (tmp_path / "ray" / "trials.jsonl").read_text().splitlines()
    assert len(lines) == len(specs), "a trial was lost or written twice"
    assert _records(on_ray) == _records(serial)
    assert all(r.failure is None or "worker lost" not in r.failure for r in on_ray)


def test_a_ray_address_nobody_answers_is_one_line_and_writes_nothing(tmp_path):
    from test_cli import assert_one_line_error, cli

    out = tmp_path / "r"
    proc = cli("run", PICK, "--learner", "waypoint-replay", "--executor", "ray",
               "--address", "127.0.0.1:1", "--out", str(out))  # fmt: skip
    assert_one_line_error(proc, "--address 127.0.0.1:1", "no Ray cluster answers")
    assert not out.exists()
