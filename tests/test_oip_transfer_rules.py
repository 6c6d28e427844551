"""Rules of the oip transfer beyond the paper's text: contact as a relation of the program (box
separation, closing a pushed box's gap), and both arms' slices on one clock."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from lfd_bench.geometry import Pose
from lfd_bench.perception.boxes import ObjectBox, box_separation, box_shell
from lfd_bench.suites.oip.learner import transfer
from lfd_bench.suites.oip.learner.program import Follow, Grasp, Program, ProgramStep
from lfd_bench.suites.oip.learner.transfer import (
    APPROACH_CHECK_RAD,
    CONTACT_APPROACH_M,
    CONTACT_CLOSER_M,
    CONTACT_HAND_M,
    CONTACT_LIFT_M,
    CONTACT_PRESS_M,
    PUT_DOWN_CLEARANCE_M,
    Transfer,
    _ArmState,
    close_contact,
    contact_normal,
    final_approach,
    lower_onto_table,
)

STEADY = np.array([0.06, 0.06, 0.10])
PUSHED = np.array([0.07, 0.05, 0.07])


def _yawed(pos: list[float], yaw: float) -> Pose:
    return Pose(np.array(pos, dtype=float), np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]))


def test_touching_turned_boxes_are_zero_apart_where_world_boxes_overlap() -> None:
    yaw = np.radians(20.0)
    steady = _yawed([0.6, 0.1, 0.8], yaw)
    # the pushed box's face against the steady box's -y face, both turned 20 degrees
    normal = steady.rotation[:, 1]
    pushed = Pose(steady.pos - normal * (0.03 + 0.025), steady.quat)
    gap, axis = box_separation(pushed, PUSHED, steady, STEADY)
    assert gap == pytest.approx(0.0, abs=1e-9)
    assert axis @ normal == pytest.approx(1.0)
    moved = Pose(pushed.pos - 0.004 * normal, pushed.quat)
    assert box_separation(moved, PUSHED, steady, STEADY)[0] == pytest.approx(0.004)
    world_gap = np.max(
        np.abs(pushed.pos - steady.pos)
        - 0.5 * (np.abs(pushed.rotation) @ PUSHED + np.abs(steady.rotation) @ STEADY)
    )
    assert world_gap < -0.01  # axis-aligned boxes of the same two would overlap by a centimetre


def _push(gap: float, direction: np.ndarray, steps: int = 40) -> tuple[list[Pose], Pose]:
    """A push of the pushed box along ``direction`` ending ``gap`` short of the steady box."""
    steady = Pose(np.array([0.6, 0.1, 0.8]), np.array([1.0, 0.0, 0.0, 0.0]))
    d = direction / np.linalg.norm(direction)
    end = steady.pos - np.array([0.0, 0.03 + 0.025 + gap, 0.0])
    if abs(d[2]) > 0.9:  # a put-down from above
        end = steady.pos + np.array([0.0, 0.0, 0.05 + 0.035 + gap])
    path = [end - d * s for s in np.linspace(0.15, 0.0, steps)]
    return [Pose(p, np.array([1.0, 0.0, 0.0, 0.0])) for p in path], steady


def test_a_push_that_ends_short_is_bent_to_press_into_the_box() -> None:
    goals, steady = _push(0.006, np.array([0.0, 1.0, 0.0]))
    closed = close_contact(goals, PUSHED, steady, STEADY)
    gap, _ = box_separation(closed[-1], PUSHED, steady, STEADY)
    assert gap == pytest.approx(-CONTACT_PRESS_M, abs=1e-9)
    end = goals[-1].pos
    for before, after in zip(goals, closed, strict=True):
        if np.linalg.norm(before.pos - end) > CONTACT_APPROACH_M + 1e-9:
            assert np.allclose(before.pos, after.pos)  # the demonstrated shape is kept
        assert np.allclose(before.quat, after.quat)
    shifts = [np.linalg.norm(a.pos - b.pos) for a, b in zip(goals, closed, strict=True)]
    assert np.all(np.diff(shifts) >= -1e-12)  # ramps in, no jump


def test_a_push_already_in_the_box_is_backed_out_to_the_press() -> None:
    goals, steady = _push(-0.015, np.array([0.0, 1.0, 0.0]))  # tracker saw them overlap
    closed = close_contact(goals, PUSHED, steady, STEADY)
    assert box_separation(closed[-1], PUSHED, steady, STEADY)[0] == pytest.approx(-CONTACT_PRESS_M)


def test_a_slanted_push_is_closed_across_the_face_not_along_the_slant() -> None:
    """A copied approach 35 degrees off the face (the tracked hand's turn times its lever arm)
    is closed along the face's normal: the box meets the face where it was headed, not 4 mm
    further along it."""
    goals, steady = _push(0.006, np.array([0.7, 1.0, 0.0]))
    closed = close_contact(goals, PUSHED, steady, STEADY)
    assert box_separation(closed[-1], PUSHED, steady, STEADY)[0] == pytest.approx(-CONTACT_PRESS_M)
    assert closed[-1].pos[0] == pytest.approx(goals[-1].pos[0], abs=1e-12)
    first, normal, gap = contact_normal(goals, PUSHED, steady, STEADY)
    assert np.allclose(normal, [0.0, 1.0, 0.0]) and gap == pytest.approx(0.006)
    goals, steady = _push(0.006, np.array([1.0, 0.4, 0.0]))  # 68 degrees off: not at this face
    assert contact_normal(goals, PUSHED, steady, STEADY) is None


@pytest.mark.parametrize(
    ("gap", "direction"),
    [(0.006, np.array([0.0, 0.0, -1.0])), (0.05, np.array([0.0, 1.0, 0.0]))],
    ids=["put-down from above", "gap too wide to be a perception error"],
)
def test_vertical_or_wide_approaches_are_left_as_demonstrated(
    gap: float, direction: np.ndarray
) -> None:
    goals, steady = _push(gap, direction)
    closed = close_contact(goals, PUSHED, steady, STEADY)
    assert all(np.allclose(a.pos, b.pos) for a, b in zip(goals, closed, strict=True))


def test_a_push_the_person_lifted_is_lowered_onto_the_table() -> None:
    """The pushed box slid with its bottom 15 mm above the table (the person's lift): its final
    approach is lowered, ramping in, to the put-down clearance; the rest is kept."""
    goals, _ = _push(0.006, np.array([0.0, 1.0, 0.0]))
    table = 0.75  # the steady box stands on it; the pushed box's bottom is at 0.765

    def bottom(pose: Pose) -> float:
        return float(pose.pos[2]) - PUSHED[2] / 2

    lowered = lower_onto_table(goals, PUSHED, table)
    floor = table + PUT_DOWN_CLEARANCE_M
    assert bottom(lowered[-1]) == pytest.approx(floor)
    first, _ = final_approach(goals)
    assert first > 0
    assert all(
        np.allclose(a.pos, b.pos) for a, b in zip(goals[:first], lowered[:first], strict=True)
    )
    assert all(np.allclose(a.pos[:2], b.pos[:2]) for a, b in zip(goals, lowered, strict=True))
    drops = np.array([a.pos[2] - b.pos[2] for a, b in zip(goals, lowered, strict=True)])
    assert np.all(np.diff(drops) >= -1e-12)  # ramps in, no jump
    assert min(bottom(p) for p in lowered) >= floor - 1e-12
    # Carried higher than a slide, or put down from above: left as demonstrated.
    high = lower_onto_table(goals, PUSHED, table - CONTACT_LIFT_M)
    assert all(np.allclose(a.pos, b.pos) for a, b in zip(goals, high, strict=True))
    down, _ = _push(0.006, np.array([0.0, 0.0, -1.0]))
    kept = lower_onto_table(down, PUSHED, table)
    assert all(np.allclose(a.pos, b.pos) for a, b in zip(down, kept, strict=True))


def test_ends_in_contact_round_trips_and_shows_in_the_listing() -> None:
    pose = Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))
    follow = Follow("right", "box_steady", (pose, pose), (0.0, 0.1), ends_in_contact=True)
    grasp = Grasp("right", "box_pushed", pose)
    program = Program(
        "oip/arrange-boxes-v1",
        (ProgramStep(0.0, 1.0, right=grasp), ProgramStep(1.0, 2.0, right=follow)),
    )
    again = Program.from_dict(program.to_dict())
    assert again.steps[1].right.ends_in_contact is True
    assert "ends touching" in program.listing()
    data = program.to_dict()
    del data["steps"][1]["right"]["ends_in_contact"]  # programs written before the flag
    assert Program.from_dict(data).steps[1].right.ends_in_contact is False


def test_an_arm_that_moves_after_the_other_arms_lead_in_waits_at_its_start() -> None:
    """The left arm's follow has a lead-in slice, the right arm moves only in the main slice
    (its grasp): through the lead-in the right arm holds where the step found it, not where its
    grasp will leave it (that swung an open gripper through the cup it was about to grasp)."""
    start_l, mid_l, end_l = np.zeros(2), np.full(2, 0.5), np.ones(2)
    start_r, end_r = np.full(2, 5.0), np.full(2, 6.0)
    planned = SimpleNamespace(arms={"left": _ArmState(end_l), "right": _ArmState(end_r)})
    timed = {
        "left": [(np.array([0.0, 0.5]), np.vstack([start_l, mid_l])),
                 (np.array([0.0, 1.0]), np.vstack([mid_l, end_l]))],
        "right": [None, (np.array([0.0, 2.0]), np.vstack([start_r, end_r]))],
    }  # fmt: skip
    lead, main = Transfer._synchronised(planned, ["left", "right"], timed, step_index=0)
    assert np.allclose(lead.q[:, 2:], start_r)
    assert np.allclose(main.q[0, 2:], start_r) and np.allclose(main.q[-1, 2:], end_r)
    assert np.allclose(lead.q[-1, :2], mid_l) and np.allclose(main.q[-1, :2], end_l)


def test_a_box_shell_covers_the_faces_of_its_box() -> None:
    points = box_shell(np.array([0.1, 0.06, 0.04]), 0.01)
    half = np.array([0.05, 0.03, 0.02])
    assert np.allclose(points.min(axis=0), -half) and np.allclose(points.max(axis=0), half)
    on_a_face = np.isclose(np.abs(points), half).any(axis=1)
    assert on_a_face.all()
    gaps = np.diff(np.unique(points[:, 0]))
    assert gaps.max() <= 0.01 + 1e-12


def _push_program(
    ends_in_contact: bool, slide: float = 0.0, lift: float = 0.0
) -> tuple[Program, SimpleNamespace]:
    """The left hand grasps the steady box, the right the pushed one, and the right's follow
    ends with the pushed box against the steady box's -y face, after sliding ``slide`` (m)
    toward it (0: the follow only holds it there), its bottom ``lift`` above the put-down
    clearance over the table."""
    eye = Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))
    z = -0.015 + PUT_DOWN_CLEARANCE_M + lift  # in the steady box
    touching = Pose(np.array([0.0, -(0.03 + 0.025), z]), eye.quat)
    back = Pose(touching.pos - np.array([0.0, slide, 0.0]), eye.quat)
    steps = (
        ProgramStep(0.0, 1.0, left=Grasp("left", "box_steady", eye)),
        ProgramStep(1.0, 2.0, right=Grasp("right", "box_pushed", eye)),
        ProgramStep(2.0, 3.0, right=Follow("right", "box_steady", (back, touching),
                                           (2.0, 3.0), ends_in_contact)),
    )  # fmt: skip
    planned = SimpleNamespace(
        boxes={"box_steady": ObjectBox(np.zeros(3), STEADY),
               "box_pushed": ObjectBox(np.zeros(3), PUSHED)},
        now={"box_steady": _yawed([0.6, 0.1, 0.8], 0.3),
             "box_pushed": _yawed([0.6, -0.2, 0.785], -0.2)},
        table_z=0.75,  # both boxes stand on it
    )  # fmt: skip
    return Program("oip/arrange-boxes-v1", steps), planned


def test_grasps_keep_off_where_the_other_box_and_its_hand_come_at_the_contact() -> None:
    program, planned = _push_program(ends_in_contact=True)
    steady = Transfer._contact_partner_points(planned, program, 0, "box_steady")
    # The pushed box's place at the contact, in the steady box's frame: beyond its -y face, and
    # grown sideways (x) by the room of the other hand's fingers and toward the steady box by
    # how much closer the contact is pushed than demonstrated.
    assert steady[:, 1].max() == pytest.approx(-0.03 + CONTACT_CLOSER_M, abs=1e-9)
    assert steady[:, 1].min() == pytest.approx(-0.03 - 0.05 - CONTACT_CLOSER_M, abs=1e-9)
    assert steady[:, 0].max() == pytest.approx(0.035 + CONTACT_HAND_M, abs=1e-9)
    pushed = Transfer._contact_partner_points(planned, program, 1, "box_pushed")
    assert pushed[:, 1].min() == pytest.approx(0.025 - CONTACT_CLOSER_M, abs=1e-9)  # ahead
    assert pushed[:, 0].max() == pytest.approx(0.03 + CONTACT_HAND_M, abs=1e-9)
    # Nothing to keep off once the follow is past, or when the boxes never touch.
    assert len(Transfer._contact_partner_points(planned, program, 2, "box_pushed")) == 0
    program, planned = _push_program(ends_in_contact=False)
    assert len(Transfer._contact_partner_points(planned, program, 0, "box_steady")) == 0


def test_a_steadied_boxs_fingertips_keep_off_the_face_above_the_box_pushed_at_it() -> None:
    """A box pushed across the table at the steadied one: the steadying hand's grasp also keeps
    off the room of the other hand above the pushed box (a fingertip overhanging the face there
    caught the pushed box's top edge, carried 4-7 mm up, and the guard stopped on it 6-15 mm
    short of the steadied box). The pushed box's own grasp is not kept further off."""
    program, planned = _push_program(ends_in_contact=True, slide=0.04)
    steady = Transfer._contact_partner_points(planned, program, 0, "box_steady")
    centre = -0.015 + PUT_DOWN_CLEARANCE_M  # the pushed box's centre in the steady box's frame
    top = centre + PUSHED[2] / 2
    assert steady[:, 2].max() == pytest.approx(top + CONTACT_HAND_M, abs=1e-9)
    assert steady[:, 2].min() == pytest.approx(centre - PUSHED[2] / 2, abs=1e-9)
    assert steady[:, 1].max() == pytest.approx(-0.03 + CONTACT_CLOSER_M, abs=1e-9)
    pushed = Transfer._contact_partner_points(planned, program, 1, "box_pushed")
    assert pushed[:, 2].max() == pytest.approx(-centre + STEADY[2] / 2, abs=1e-9)
    # Where the push will carry it: a box the person slid lifted is lowered onto the table.
    program, planned = _push_program(ends_in_contact=True, slide=0.04, lift=0.012)
    lowered = Transfer._contact_partner_points(planned, program, 0, "box_steady")
    assert lowered[:, 2].max() == pytest.approx(top + CONTACT_HAND_M, abs=1e-9)
    # ... and one the tracker saw 4 mm into the table is lifted onto it, as the follow's goals.
    program, planned = _push_program(ends_in_contact=True, slide=0.04, lift=-0.004)
    sunk = Transfer._contact_partner_points(planned, program, 0, "box_steady")
    assert sunk[:, 2].max() == pytest.approx(top + CONTACT_HAND_M, abs=1e-9)
    # No push across the table (the follow only holds the box there): not grown upward.
    program, planned = _push_program(ends_in_contact=True)
    held = Transfer._contact_partner_points(planned, program, 0, "box_steady")
    assert held[:, 2].max() == pytest.approx(top, abs=1e-9)


class _CornerChecker:
    """Joint space with a blocked spot at (0.5, 0.5) that the planner's coarse edge checks
    (0.02 rad) step over and a check at ``APPROACH_CHECK_RAD`` finds."""

    def joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        return np.full(2, -1.0), np.full(2, 1.0)

    def segment_free(
        self, q0: np.ndarray, q1: np.ndarray, resolution_rad: float = 0.02, check_start: bool = True
    ) -> bool:
        n = max(1, int(np.ceil(np.max(np.abs(q1 - q0)) / resolution_rad)))
        points = [q0 + (q1 - q0) * i / n for i in range(n + 1)]
        return all(np.linalg.norm(p - 0.5) > 0.004 for p in points)


def test_a_way_kept_clear_is_planned_again_where_it_cuts_a_corner_between_coarse_checks(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """An open gripper's way to a pre-grasp (kept ``APPROACH_CLEARANCE_M`` clear) that the RRT
    checked at 0.02 rad but that passes through the obstacle between those checks is planned
    again at ``APPROACH_CHECK_RAD``; ways that may touch (no clearance asked) are kept."""
    start, goal = np.zeros(2), np.ones(2)
    cutting = np.vstack([start, [0.5005, 0.5005], goal])  # coarse samples miss the spot
    around = np.vstack([start, [0.9, 0.1], goal])
    calls: list[float] = []

    def rrt(checker, q0, q1, low, high, rng, max_iters=2000, resolution=0.02):  # noqa: ANN001, ANN202
        calls.append(resolution)
        return around if resolution == APPROACH_CHECK_RAD else cutting

    monkeypatch.setattr(transfer, "rrt_connect", rrt)
    checker = _CornerChecker()
    planned = SimpleNamespace(
        arms={"left": _ArmState(start)},
        _planner=lambda arm: None,
        _checker=lambda arm, ignore, margin=0.0: checker,
        report=transfer.TransferReport(),
        rng=np.random.default_rng(0),
    )
    pose = Pose(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))
    path = Transfer._move_to(planned, "left", pose, [], q_goal=goal, margin=0.01)
    assert np.array_equal(path, around) and calls == [0.02, APPROACH_CHECK_RAD]
    calls.clear()
    path = Transfer._move_to(planned, "left", pose, [], q_goal=goal)
    assert np.array_equal(path, cutting) and calls == [0.02]
