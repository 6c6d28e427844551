"""Trials, seeding, workers, resume, faults and the regression check, end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lfd_bench.harness.check import baseline_from_trials, compare_with_baseline
from lfd_bench.harness.pipeline import trial_specs
from lfd_bench.harness.runner import run_trials
from lfd_bench.harness.store import TrialStore
from lfd_bench.harness.trial import prepare, run_trial, trial_seed
from lfd_bench.sim.placement import sample_placement
from lfd_bench.sim.scene import scene_for
from lfd_bench.tasks import get_task

PICK = "kinesthetic/pick-place-block-v1"


def _comparable(result) -> dict:
    d = result.to_dict()
    d.pop("wall_s")
    d.pop("raw_step_rate")  # cost measurements, not results
    return d


def test_trial_seed_does_not_depend_on_how_many_trials():
    assert [trial_seed(3, i) for i in range(5)] == [trial_seed(3, i) for i in range(8)][:5]
    assert len({trial_seed(3, i) for i in range(100)}) == 100


def test_placement_covers_the_paper_area_without_overlap():
    task = get_task(PICK)
    poses = [sample_placement(task, np.random.default_rng(i)) for i in range(300)]
    xy = np.array([p["block"].pos[:2] for p in poses])
    assert np.ptp(xy[:, 0]) > 0.28 and np.ptp(xy[:, 1]) > 0.28  # >= 30 x 30 cm, as the issue asks
    for p in poses:
        assert np.linalg.norm(p["block"].pos[:2] - p["box"].pos[:2]) >= 0.2


def test_an_object_with_no_room_left_starts_the_placement_again():
    """Trial 3 of stack-bowl at master seed 31415 drew the bowl where the wide plate's whole
    range overlapped it: the placement is drawn again, not refused as an unplaceable task."""
    from lfd_bench.harness.trial import PLACEMENT, stream

    task = get_task("oip/stack-bowl-v1")
    placed = sample_placement(task, stream(631434241, PLACEMENT))
    gap = np.linalg.norm(placed["bowl"].pos[:2] - placed["plate"].pos[:2])
    assert gap >= 0.08 + 0.12


def test_same_seed_same_trial(pick_prepared):
    spec = trial_specs(pick_prepared, 1, 11, "oracle")[0]
    a, _ = run_trial(spec)
    b, _ = run_trial(spec)
    assert _comparable(a) == _comparable(b)
    scene = scene_for(PICK)
    prepare(scene, spec.seed)
    block = scene.object_pose("block").pos.copy()
    prepare(scene, trial_seed(11, 1))
    assert np.linalg.norm(scene.object_pose("block").pos - block) > 1e-3


def test_dmp_trials_succeed_and_the_baseline_fails(pick_prepared):
    specs = [s for s in trial_specs(pick_prepared, 3, 5, "vision")]
    results = {s.learner: [] for s in specs}
    for s in specs:
        results[s.learner].append(run_trial(s)[0])
    assert sum(r.success for r in results["dmp"]) == 3
    # A real camera: a few mm (the run's calibration error, image noise), never exact or absurd.
    assert all(
        0.3 < r.metrics["pose_error_mean_mm"] <= r.metrics["pose_error_mm"] < 12.0
        for r in results["dmp"]
    )
    assert sum(r.success for r in results["waypoint-replay"]) <= 1


def test_unstable_physics_is_a_recorded_failure(pick_prepared):
    spec = trial_specs(pick_prepared, 1, 2, "oracle")[0]

    def blow_up(scene):
        if scene.data.time > 1.0:
            scene.data.qvel[scene.arm_dof[0]] = np.nan

    result, _ = run_trial(spec, on_sample=blow_up)
    assert not result.success and result.failure == "physics unstable"


def test_workers_do_not_change_results_and_resume_loses_nothing(pick_prepared, tmp_path):
    specs = [s for s in trial_specs(pick_prepared, 3, 9, "oracle") if s.learner == "dmp"]
    serial = run_trials(specs, TrialStore(tmp_path / "w1", {"seed": 9}, False), 1, quiet=True)
    pooled = run_trials(specs, TrialStore(tmp_path / "w2", {"seed": 9}, False), 2, quiet=True)
    assert [_comparable(r) for r in serial] == [_comparable(r) for r in pooled]

    # A killed run: two complete lines and half of the third.
    run_dir = tmp_path / "w1"
    lines = (run_dir / "trials.jsonl").read_text().splitlines(keepends=True)
    (run_dir / "trials.jsonl").write_text("".join(lines[:2]) + lines[2][: len(lines[2]) // 2])
    with pytest.raises(Exception, match="--resume"):
        TrialStore(run_dir, {"seed": 9}, False)
    resumed = run_trials(specs, TrialStore(run_dir, {"seed": 9}, True), 1, quiet=True)
    assert [_comparable(r) for r in resumed] == [_comparable(r) for r in serial]
    kept = (run_dir / "trials.jsonl").read_text().splitlines(keepends=True)
    assert kept[:2] == lines[:2] and len(kept) == 3


def test_check_passes_on_delivered_outcomes_and_fails_on_inflated_ones():
    """The rule on the outcomes a kinesthetic split delivers (the paper split's waypoint
    replay fails every moved trial, dmp passes; recorded in the committed baseline), against
    themselves and against a baseline claiming every trial passed. The rerun itself is the CLI
    test below and tests/test_regression.py."""
    from lfd_bench.harness.check import load_baseline
    from lfd_bench.harness.regression import baseline_files

    (path,) = [p for p in baseline_files(None) if p.stem == "kinesthetic"]
    delivered = load_baseline(path)
    trials = [
        {"task": e["task"], "learner": e["learner"], **o}
        for e in delivered["results"]
        for o in e["outcomes"]
    ]
    honest = baseline_from_trials("kinesthetic", "paper", delivered["seed"], trials)
    assert compare_with_baseline(trials, honest).ok
    inflated = json.loads(json.dumps(honest))  # every trial a success
    for entry in inflated["results"]:
        entry["successes"] = entry["trials"]
        for outcome in entry["outcomes"]:
            outcome.update(success=True, failure=None)
    drops = sum(not t["success"] for t in trials)
    assert drops >= 6, "waypoint replay fails its moved trials: a significant drop"
    report = compare_with_baseline(trials, inflated)
    assert not report.ok
    assert len(report.flips) == drops
    assert any(line.startswith("REGRESSION") and "TOTAL" in line for line in report.lines)


def test_check_command_exits_1_against_a_baseline_that_demands_more(tmp_path, capsys):
    from lfd_bench.cli import main

    seed = 20240501
    perfect = [
        {"task": t, "learner": "waypoint-replay", "trial": i, "seed": trial_seed(seed, i),
         "success": True, "failure": None}
        for t in ("kinesthetic/pick-place-block-v1",)
        for i in range(8)
    ]  # fmt: skip
    baseline = baseline_from_trials("kinesthetic", "paper", seed, perfect)
    (tmp_path / "kinesthetic.json").write_text(json.dumps(baseline))
    assert main(["check", "--baseline", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    # Waypoint replay grasps a moved block in 1 of these 8 trials: 7 flips, p = 0.016.
    assert "REGRESSION" in out and "waypoint-replay trial 3" in out
