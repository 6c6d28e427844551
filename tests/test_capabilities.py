"""Capability declarations: who records what, who needs what, and the learner x task matrix."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from lfd_bench.cli import main
from lfd_bench.demo.script import script_for
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.harness.compare import compare_learners, format_comparison
from lfd_bench.learners.base import get_learner
from lfd_bench.learners.capabilities import CAPABILITIES, can_run, check_names, verdict
from lfd_bench.sim.scene import Scene
from lfd_bench.suites.kinesthetic.demonstrator import record_demonstration
from lfd_bench.tasks import get_task

PICK = "kinesthetic/pick-place-block-v1"


def test_every_declaration_uses_the_vocabulary():
    from lfd_bench.demo.demonstrators import demonstrator_names, get_demonstrator
    from lfd_bench.learners.base import learner_names

    for d in demonstrator_names():
        check_names(get_demonstrator(d).records, d)
    for n in ["dmp", "waypoint-replay", "oip", "gmm-primitives", "segment-replay"]:
        assert n in learner_names()
        assert get_learner(n).needs <= set(CAPABILITIES)
    with pytest.raises(ValueError, match="joint_trajectroy"):
        check_names({"joint_trajectroy"}, "a typo")


def test_cells_follow_the_declarations():
    dmp, oip, gmm = get_learner("dmp"), get_learner("oip"), get_learner("gmm-primitives")
    assert can_run(dmp, get_task(PICK)) is None
    assert can_run(get_learner("waypoint-replay"), get_task("kinesthetic/pour-water-v1")) is None
    assert can_run(oip, get_task("oip/pour-cup-v1")) is None
    assert can_run(gmm, get_task("keyframe/draw-circle-v1")) is None
    why = can_run(dmp, get_task("oip/pour-cup-v1"))
    assert why.startswith("needs ee_poses, gripper_events, joint_trajectory, taught_segments")
    assert "(the demonstrator records grasp_events, hand_contact, hand_poses" in why
    assert "drives only pr2" in can_run(oip, get_task(PICK))
    assert verdict(gmm, get_task("keyframe/sort-desktop-v1")).cell() == "ok"  # its sorting robot
    assert verdict(dmp, get_task("keyframe/draw-circle-v1")).cell() == (
        "n/a: needs gripper_events, joint_trajectory, object_poses, taught_segments"
    )


def test_an_undeclared_learner_is_tried_but_a_wrong_robot_is_not():
    class Plain:
        name = "plain"

    assert verdict(Plain(), get_task(PICK)).cell() == "try (undeclared)"
    assert can_run(Plain(), get_task(PICK)) is None

    class Pr2Only(Plain):
        robots = ("pr2",)

    assert can_run(Pr2Only(), get_task(PICK)) == "drives only pr2"


def test_list_matrix_json(capsys):
    assert main(["list", "--matrix", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    cells = data["cells"]
    assert cells["dmp"][PICK]["status"] == "ok"
    assert cells["oip"]["oip/stack-bowl-v1"]["status"] == "ok"
    assert cells["dmp"]["oip/stack-bowl-v1"]["cell"].startswith("n/a: needs ")
    assert data["records"]["kinesthetic-human"] == sorted(data["records"]["kinesthetic-human"])
    assert main(["list", "--matrix"]) == 0
    text = capsys.readouterr().out
    assert "n/a [" in text and "demonstrators record:" in text


@pytest.fixture(scope="module")
def pick_demo():
    return record_demonstration(Scene(get_task(PICK)), script_for(PICK), seed=3)


def test_waypoint_replay_needs_no_object_poses_but_dmp_does(pick_demo):
    task = get_task(PICK)
    bare = replace(
        pick_demo,
        streams={k: v for k, v in pick_demo.streams.items() if not k.startswith("object/")},
    )
    get_learner("waypoint-replay").fit([bare], task)
    with pytest.raises(InvalidDemoFileError, match="no pose of it"):
        get_learner("dmp").fit([bare], task)


def test_compare_marks_a_learner_that_cannot_run_na(tmp_path):
    summary = compare_learners(
        PICK, ["dmp", "oip"], tmp_path, trials=1, seed=11, split="fresh", workers=1, quiet=True
    )
    assert {(r["learner"], r["trials"]) for r in summary["results"]} == {("dmp", 1)}
    na = summary["not_applicable"][PICK]
    assert list(na) == ["oip"] and na["oip"].startswith("n/a: needs hand_contact")
    block = summary["comparison"]["blocks"][0]
    assert block["learners"]["oip"]["na"] == na["oip"] and block["pairs"] == []
    assert "oip: n/a: needs hand_contact" in format_comparison(summary["comparison"])
