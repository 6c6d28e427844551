"""The shared mechanisms a suite builds on: typed plan segments, hands as data, a mobile base,
several demonstrations per task, shared libraries, and the registries that refuse bad names."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from dataclasses import dataclass, replace  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lfd_bench.exceptions import (  # noqa: E402
    InvalidLibraryFileError,
    InvalidPlanError,
    UnknownNameError,
)
from lfd_bench.geometry import Pose  # noqa: E402
from lfd_bench.harness.pipeline import demo_seed, prepare_task  # noqa: E402
from lfd_bench.learners.base import load_library, save_library  # noqa: E402
from lfd_bench.planning.ik import robot_ik  # noqa: E402
from lfd_bench.planning.plan import ArmSegment, HandSegment, Plan  # noqa: E402
from lfd_bench.sim.executor import Executor  # noqa: E402
from lfd_bench.sim.robots import UR5_2F85, MobileBaseSpec, register_robot  # noqa: E402
from lfd_bench.sim.scene import Scene, scene_for  # noqa: E402
from lfd_bench.tasks import get_task  # noqa: E402

PICK = "kinesthetic/pick-place-block-v1"


@dataclass(frozen=True)
class Wave:
    """A segment type the executor does not know."""

    name: str
    duration: float = 1.0


def test_executor_refuses_an_unknown_segment_type():
    scene = scene_for(PICK)
    with pytest.raises(InvalidPlanError, match="'wave' is a Wave; the executor follows"):
        Executor(scene).run(Plan((Wave("wave"),)))


def test_executor_refuses_a_plan_beyond_a_servo_range_before_anything_moves():
    """MuJoCo would clamp the set-point and the arm would stop short of the plan unnoticed."""
    scene = scene_for(PICK)
    q0, t0 = scene.arm_q(), scene.data.time
    high = scene.model.actuator_ctrlrange[scene.arm_act[2], 1]
    far = q0.copy()
    far[2] = high + 0.1
    plan = Plan((HandSegment("close", "closed", 0.5),
                 ArmSegment("reach", np.array([0.0, 1.0]), np.vstack([q0, far]))))  # fmt: skip
    with pytest.raises(InvalidPlanError, match=r"'reach' takes .*elbow.* outside its servo range"):
        Executor(scene).run(plan)
    assert scene.data.time == t0  # not even the hand segment before it ran


def test_hand_segment_commands_a_named_posture():
    scene = scene_for(PICK)
    scene.reset({"block": Pose(np.array([0.5, 0.1, 0.02]), np.array([1.0, 0, 0, 0]))},
                np.random.default_rng(0))  # fmt: skip
    assert scene.hand_released()
    Executor(scene).run(Plan((HandSegment("close", "closed", 1.0),)))
    assert scene.gripper_opening() < 0.005, "an empty gripper closes fully"
    assert not scene.hand_released()
    with pytest.raises(UnknownNameError, match="unknown hand posture 'fist'; valid: closed, open"):
        Executor(scene).run(Plan((HandSegment("fist", "fist", 1.0),)))


def _mobile_ur5_scene() -> Scene:
    robot = register_robot(
        replace(
            UR5_2F85,
            name="ur5_mobile_test",
            base=MobileBaseSpec(),
            home=(0.0, 0.0, 0.0, *UR5_2F85.home),
        )  # fmt: skip
    )
    task = replace(get_task(PICK), robot=robot.name, id="kinesthetic/mobile-pick-test-v1")
    return Scene(task)


def test_a_mobile_base_is_part_of_the_robots_joints():
    """The planar base's joints lead the plan vector; moving them carries the whole arm, and the
    robot's IK uses them to reach beyond the fixed arm's workspace."""
    scene = _mobile_ur5_scene()
    assert scene.robot.joint_names[:3] == (
        "arm/base_x/", "arm/base_y/", "arm/base_yaw/",
    )  # fmt: skip
    placement = {"block": Pose(np.array([0.5, 0.1, 0.02]), np.array([1.0, 0, 0, 0]))}
    placement["box"] = Pose(np.array([0.5, -0.2, 0.0]), np.array([1.0, 0, 0, 0]))
    scene.reset(placement, np.random.default_rng(0))
    q0 = scene.arm_q()
    tcp0 = scene.tcp_pose().pos
    q1 = q0.copy()
    q1[0] += 0.2  # base 20 cm along x
    t = np.linspace(0.0, 2.0, 50)
    u = 0.5 - 0.5 * np.cos(np.pi * t / 2.0)
    Executor(scene).run(Plan((ArmSegment("drive", t, q0 + u[:, None] * (q1 - q0)),)))
    np.testing.assert_allclose(scene.tcp_pose().pos - tcp0, [0.2, 0.0, 0.0], atol=3e-3)
    ik = robot_ik("ur5_mobile_test")
    target = Pose(tcp0 + np.array([1.2, 0.0, 0.0]), scene.tcp_pose().quat)  # beyond the arm
    q = ik.solve(target, q0)
    assert q[0] > 0.3, "only the base can reach 1.2 m further"
    np.testing.assert_allclose(ik.forward(q).pos, target.pos, atol=1e-3)


def test_a_script_records_as_many_demonstrations_as_it_says(tmp_path, monkeypatch):
    """``demonstrations = 2`` in a script: two demonstrations with their own seeds, and the
    learner fits on both (the DMP library averages the taught spans)."""
    import shutil

    import lfd_bench.demo.script as script_module
    from lfd_bench._resources import data_dir

    root = tmp_path / "scripted_demos"
    shutil.copytree(data_dir("scripted_demos"), root)
    path = root / f"{PICK}.toml"
    path.write_text("demonstrations = 2\n" + path.read_text())
    monkeypatch.setattr(script_module, "data_dir", lambda kind: root)
    prepared = prepare_task(get_task(PICK), ["dmp"], 7, tmp_path / "run")
    assert [d.seed for d in prepared.demos] == [7, demo_seed(7, 1)]
    assert demo_seed(7, 1) != 7
    first, second = (d.stream("robot/qpos").x for d in prepared.demos)
    assert first.shape != second.shape or not np.allclose(first, second), "the same person twice"
    assert sorted(p.name for p in (tmp_path / "run" / "demos").iterdir()) == [
        "kinesthetic__pick-place-block-v1.0.npz",
        "kinesthetic__pick-place-block-v1.1.npz",
    ]


def test_a_shared_library_is_refused_on_any_mismatch(tmp_path):
    fingerprint = {"toy/a-v1": ["person@1:5"], "toy/b-v1": ["person@1:5"]}
    path = save_library({"primitives": [1, 2]}, "gmm", "toy", fingerprint, tmp_path / "l.json")
    assert load_library(path, "gmm", "toy", fingerprint) == {"primitives": [1, 2]}
    with pytest.raises(InvalidLibraryFileError, match="library learner is 'gmm'"):
        load_library(path, "dmp", "toy", fingerprint)
    with pytest.raises(InvalidLibraryFileError, match="library suite is 'toy'"):
        load_library(path, "gmm", "oip", fingerprint)
    with pytest.raises(InvalidLibraryFileError, match="demonstration set"):
        load_library(path, "gmm", "toy", {"toy/a-v1": ["person@1:6"]})
    path.write_text("{not json")
    with pytest.raises(InvalidLibraryFileError, match="not a valid library file"):
        load_library(path, "gmm", "toy", fingerprint)


def test_trials_record_how_far_objects_start_from_the_demonstration():
    """Each trial records every object's displacement from its demonstrated place (the spread a
    split is reported by); the unmoved variant's objects start where they were taught."""
    from lfd_bench.harness.trial import displacements, prepare, trial_seed

    moved = scene_for(PICK)
    prepare(moved, trial_seed(1, 0))
    d = displacements(moved)
    assert set(d) == {"displacement_m/block", "displacement_m/box"}
    assert d["displacement_m/block"] > 0.005 and d["displacement_m/box"] < 0.002
    still = scene_for("kinesthetic/pick-place-block-unmoved-v1")
    prepare(still, trial_seed(1, 0))
    assert max(displacements(still).values()) < 0.002
