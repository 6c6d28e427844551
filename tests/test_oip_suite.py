"""The oip suite end to end: the observed person's demonstration, its program, transfer, errors.

Demonstrations are recorded once per module (each is a 10-20 s physics run filmed at 15 Hz);
programs must list the paper's action sequence for the task (seeds/001, VII-A), trials must
succeed through the real physics, and bad inputs must give a clear error or a recorded failure.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
from functools import cache  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lfd_bench.demo.record import Demonstration  # noqa: E402
from lfd_bench.exceptions import InvalidDemoFileError, PlanningError  # noqa: E402
from lfd_bench.geometry import Pose  # noqa: E402
from lfd_bench.harness.pipeline import cached_demo  # noqa: E402
from lfd_bench.harness.trial import TrialSpec, run_trial, trial_seed  # noqa: E402
from lfd_bench.learners.base import get_learner  # noqa: E402
from lfd_bench.sim.scene import scene_for  # noqa: E402
from lfd_bench.suites.oip.learner.program import Follow, Grasp, Move, Program, Ungrasp  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

SEED = 20170529


@cache
def demo(task_id: str) -> Demonstration:
    return cached_demo(get_task(task_id), SEED)


@cache
def skill(task_id: str):
    return get_learner("oip").fit([demo(task_id)], get_task(task_id))


def sequence(program: Program, arm: str) -> list[str]:
    """One arm's actions in order, consecutive move/follow to the same reference merged into
    'carry' (a carry may be split where the object starts interacting with its reference)."""
    names = {Grasp: "grasp", Move: "carry", Follow: "carry", Ungrasp: "ungrasp"}
    out: list[str] = []
    for step in program.steps:
        action = step.action(arm)
        if action is None:
            continue
        name = names[type(action)]
        if not (out and out[-1] == name == "carry"):
            out.append(name)
    return out


@pytest.mark.parametrize(
    ("task_id", "arm", "reference"),
    [
        ("oip/reposition-object-v1", "right", "chips"),  # the object is its own reference
        ("oip/drop-ball-v1", "right", "bowl"),
        ("oip/stack-bowl-v1", "right", "plate"),
    ],
)
def test_program_is_grasp_carry_ungrasp(task_id: str, arm: str, reference: str) -> None:
    program = skill(task_id).program
    assert sequence(program, arm) == ["grasp", "carry", "ungrasp"], program.listing()
    other = "left" if arm == "right" else "right"
    assert sequence(program, other) == []
    carries = [s.action(arm) for s in program.steps if isinstance(s.action(arm), Move | Follow)]
    assert carries[-1].reference == reference


@pytest.mark.parametrize(
    ("task_id", "arms"),
    [
        # Two-arm tasks: each arm grasps its object, carries it relative to the right
        # reference, lets go (seeds/001, VII-A 5-8).
        (
            "oip/arrange-boxes-v1",
            {"left": ("box_steady", None), "right": ("box_pushed", "box_steady")},
        ),
        ("oip/place-setting-v1", {"left": ("bowl", "plate"), "right": ("cup", "plate")}),
        ("oip/stir-and-pour-v1", {"left": ("tool", "tool"), "right": ("cup", "skillet")}),
        ("oip/unstack-cups-v1", {"left": ("cup_bottom", None), "right": ("cup_top", "cup_bottom")}),
    ],
)
def test_bimanual_programs(task_id: str, arms: dict) -> None:
    program = skill(task_id).program
    for arm, (obj, reference) in arms.items():
        seq = sequence(program, arm)
        assert seq[0] == "grasp" and seq[-1] == "ungrasp", program.listing()
        grasps = [s.action(arm) for s in program.steps if isinstance(s.action(arm), Grasp)]
        assert [g.object for g in grasps] == [obj], program.listing()
        carries = [s.action(arm) for s in program.steps if isinstance(s.action(arm), Move | Follow)]
        if reference is not None:
            assert reference in {c.reference for c in carries}, program.listing()


def test_pour_is_a_followed_tilt_relative_to_the_bowl() -> None:
    from lfd_bench.suites.oip.learner.program import object_in_reference

    program = skill("oip/pour-cup-v1").program
    assert sequence(program, "right") == ["grasp", "carry", "ungrasp"], program.listing()
    grasp = program.steps[0].action("right")
    tilts = [
        np.degrees(np.arccos(object_in_reference(ee, grasp.ee_in_object).rotation[2, 2]))
        for step in program.steps
        if isinstance(step.action("right"), Follow) and step.action("right").reference == "bowl"
        for ee in step.action("right").trajectory
    ]
    assert max(tilts) > 90.0  # the cup is tipped over the bowl, not just carried


def test_stir_and_pour_follows_with_both_arms_at_once() -> None:
    program = skill("oip/stir-and-pour-v1").program
    both = [
        s for s in program.steps
        if isinstance(s.action("left"), Follow) and isinstance(s.action("right"), Follow)
    ]  # fmt: skip
    assert both, program.listing()
    assert {both[0].action("left").reference, both[0].action("right").reference} == {"skillet"}


def test_demonstration_is_filmed_and_perceived_not_copied() -> None:
    d = demo("oip/drop-ball-v1")
    assert 100 <= d.meta["frames"] <= 400  # the paper: 116-325 frames per demonstration
    assert d.meta["task_success"], d.meta["task_failure"]
    seen, truth = d.stream("object/ball").x, d.stream("truth/object/ball").x
    err = np.linalg.norm(seen[:, :3] - truth[:, :3], axis=1)
    assert 0.0 < err.mean() < 0.02  # perceived with noise and drift, corrected within 2 cm
    hand = d.stream("hand_points/right/ball").x
    assert hand.max() >= 80  # the hand mask really touches the ball while holding it
    assert d.stream("hand_points/left/ball").x.max() < 80


def test_trials_succeed_in_the_physics_and_repeat() -> None:
    task_id = "oip/reposition-object-v1"
    data = skill(task_id).to_dict()
    specs = [TrialSpec(task_id, "oip", data, i, trial_seed(SEED, i), "depth") for i in range(2)]
    results = [run_trial(s)[0] for s in specs]
    assert all(r.success for r in results), [r.failure for r in results]
    again = run_trial(specs[0])[0]
    assert again.metrics == results[0].metrics


def test_unreachable_placement_is_a_plan_failure_not_a_crash() -> None:
    task_id = "oip/drop-ball-v1"
    sk = skill(task_id)
    scene = scene_for(task_id)
    from lfd_bench.harness.trial import prepare

    prepare(scene, 0)
    from lfd_bench.learners.base import PlanningContext

    ctx = PlanningContext(
        scene.task, scene.arm_q(), model=scene.model, qpos=scene.data.qpos.copy(),
        table_z=scene.table_z,
    )  # fmt: skip
    far = {n: scene.object_pose(n) for n in ("ball", "bowl")}
    far["bowl"] = Pose(far["bowl"].pos + np.array([0.9, 0.0, 0.0]), far["bowl"].quat)
    with pytest.raises(PlanningError):
        sk.plan(far, ctx, np.random.default_rng(0))


def test_bad_demonstration_file_is_one_line_error(tmp_path) -> None:
    good = demo("oip/reposition-object-v1")
    path = good.save(tmp_path / "demo.npz")
    with open(path, "r+b") as f:  # truncate: a half-written file
        f.truncate(path.stat().st_size // 2)
    proc = subprocess.run(
        [sys.executable, "-m", "lfd_bench.cli", "fit", str(path), "--learner", "oip",
         "--out", str(tmp_path / "s.json")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "demo.npz" in proc.stderr


def test_kinesthetic_demo_is_refused_by_oip(pick_prepared) -> None:
    kin = pick_prepared.demo
    with pytest.raises(InvalidDemoFileError, match="observed"):
        get_learner("oip").fit([kin], get_task("oip/reposition-object-v1"))


def test_program_round_trips_through_json() -> None:
    program = skill("oip/stack-bowl-v1").program
    again = Program.from_dict(json.loads(json.dumps(program.to_dict())))
    assert again == program


def test_depth_localisation_finds_a_nested_cup_and_round_objects_have_no_heading() -> None:
    from lfd_bench.geometry import quat_yaw
    from lfd_bench.harness.trial import prepare
    from lfd_bench.perception.localize import get_perception

    scene = scene_for("oip/unstack-cups-v1")
    prepare(scene, trial_seed(SEED, 3))
    found = get_perception("depth").localize(scene, np.random.default_rng(0))
    for name in ("cup_bottom", "cup_top"):  # the stack is one shape; the top cup is inferred
        assert np.linalg.norm(found[name].pos - scene.object_pose(name).pos) < 0.005, name
        assert abs(quat_yaw(found[name].quat)) < 1e-9  # round: the world's heading


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (('kind = "grip", object = "ball"', 'kind = "squeeze", object = "ball"'), "unknown hand"),
        (('kind = "grip", object = "ball"', 'kind = "grip", object = "bal"'), "object"),
        (('frame = "bowl"', 'frame = "bowel"'), "frame"),
    ],
)
def test_bad_observed_script_is_a_clear_error(tmp_path, monkeypatch, edit, message) -> None:
    import shutil

    from lfd_bench._resources import data_dir
    from lfd_bench.demo import script
    from lfd_bench.exceptions import LfdBenchError
    from lfd_bench.suites.oip import script as observed_script

    root = tmp_path / "scripted_demos"
    shutil.copytree(data_dir("scripted_demos"), root)
    path = root / "oip" / "drop-ball-v1.toml"
    path.write_text(path.read_text().replace(*edit, 1))
    monkeypatch.setattr(script, "data_dir", lambda kind: root)
    with pytest.raises(LfdBenchError, match=message):
        observed_script.observed_script_for("oip/drop-ball-v1")
