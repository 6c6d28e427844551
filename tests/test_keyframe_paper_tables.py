"""The paper's own points (Cui et al. 2024, Tables 2, 5, 6, 7) through our matcher and robot.

The tables are data (:mod:`lfd_bench.suites.keyframe.paper_tables`); they must hold together as
printed (each arm's next S is its last E measured again; the blocks of Table 6 lie at B3 and F3;
Table 7 runs every Table 5 segment once). Our §4.5 rule is reported beside the paper's labels,
not fitted to them: by the paper's own R > 5000 mm threshold every Table 5 segment is an arc,
the three container moves the paper calls straight lines (D, E, H) included. The paper's
circle and picking path, planned by the learner's planner and executed in the physics, must
reach every planned point and stay under the paper's errors (Tables 4 and 8); an unreachable
point is refused and a point the arm does not pass is reported as missed.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from dataclasses import replace  # noqa: E402
from functools import cache  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lfd_bench.exceptions import PlanningError  # noqa: E402
from lfd_bench.suites.keyframe.paper_tables import (  # noqa: E402
    GRASPED_AT,
    PAPER_ERRORS,
    TABLE_2,
    TABLE_5,
    TABLE_6,
    TABLE_7,
    PathRun,
    format_match_table,
    match_paper_segments,
    point_reach,
    run_paper_path,
    table5,
)

REMEASURED_MM = 5.0
"""The paper's next S and last E of an arm (and the blocks against B3, F3) are one place
measured twice: they agree within 4.2 mm (the cube against B3)."""


@cache
def run(name: str) -> PathRun:
    return run_paper_path(name)  # type: ignore[arg-type]


def test_the_tables_hold_together_as_printed() -> None:
    assert len(TABLE_5) == 10 and [s.name for s in TABLE_5] == list("ABCDEFGHIJ")
    for arm in ("left", "right"):
        order = [st.points[0][0] for st in TABLE_7 if st.jaw is None and st.arm == arm]
        assert order == [s.name for s in table5(arm)]  # Table 7 runs them in Table 5's order
        for a, b in zip(table5(arm)[:-1], table5(arm)[1:], strict=True):
            gap = np.subtract(b.points[0].position_mm, a.points[2].position_mm)
            assert np.linalg.norm(gap) < REMEASURED_MM, (a.name, b.name)
    by_name = {s.name: s for s in TABLE_5}
    for seg, block in GRASPED_AT.items():
        gap = np.subtract(TABLE_6[block], by_name[seg].points[2].position_mm)
        assert np.linalg.norm(gap) < REMEASURED_MM
    jaws = [(st.jaw, st.points[0]) for st in TABLE_7 if st.jaw]
    assert jaws == [("close", "B3"), ("open", "C3"), ("close", "F3"), ("open", "G3")]


def test_our_rule_beside_the_paper_labels() -> None:
    """Reported, not bent: Table 2's |AC| is ours, its R is not the printed points'
    circumradius; every Table 5 segment is an arc by R <= 5000 mm, and D, E, H, which the
    paper labels straight lines, bend with R of about 141 mm."""
    rows = {r.segment.name: r for r in match_paper_segments()}
    circle = rows["ABC"]
    assert circle.features.se_distance == pytest.approx(TABLE_2.se_mm, abs=5e-4)
    assert circle.features.radius == pytest.approx(236.476, abs=1e-3) != TABLE_2.radius_mm
    assert circle.rule.label == "large operation/arc" and circle.planning == "Cartesian arc"
    assert all(rows[s.name].planning == "Cartesian arc" for s in TABLE_5)
    for name in "DEH":
        assert "straight" in rows[name].segment.label
        assert rows[name].features.radius == pytest.approx(141.0, abs=2.0)
    table = format_match_table(list(rows.values()))
    assert table.count("\n") == 12 and "Big operation\u2014straight line" in table


def test_the_paper_paths_run_on_our_robot_within_the_paper_errors() -> None:
    """Tables 4 and 8 were measured by motion capture on the paper's robot, ours between the
    planned and the simulated TCP (ideal encoders, servos with velocity feed-forward): ours
    must not be worse. Every planned point (S, M, E of each arc, Table 7's block positions for
    B3 and F3) is passed within 2 mm and 1 deg, and the arms never touch."""
    for name in ("circle", "picking"):
        r = run(name)
        for arm, (dp, do, n) in r.errors.items():
            paper = PAPER_ERRORS.get(f"{name}/{arm}")
            if paper is None:  # the right arm waits while the left draws the circle
                continue
            assert n > 500, (name, arm, n)
            assert dp < paper[0] and do < paper[1], (name, arm, dp, do, paper)
        assert len(r.points) == (3 if name == "circle" else 30)
        missed = [(p.arm, p.name, p.miss_mm, p.miss_deg) for p in r.points if not p.reached]
        assert not missed, missed
        assert r.arm_contacts == 0
    cube = next(p for p in run("picking").points if p.name == "B3")
    assert cube.offset_mm == pytest.approx(4.2, abs=0.05)  # Table 7: B3 moved onto the cube


def test_a_point_off_the_executed_path_is_reported_missed() -> None:
    """Negative control of the reach check: the same execution judged against a plan whose
    mid point H2 were 5 mm higher."""
    r = run("picking")

    k = [s.name for s in r.segments["left"]].index("H")
    h = [p for p in r.chains["left"] if p.path != "hold"][k]
    lifted = h.with_points((h.points[0], h.points[1] + np.array([0.0, 0.0, 0.005]), h.points[2]))
    moved = {a: [lifted if p is h else p for p in ps] for a, ps in r.chains.items()}
    reach = {p.name: p for p in point_reach(r.executed, moved, r.segments)}
    assert not reach["H2"].reached and reach["H2"].miss_mm == pytest.approx(5.0, abs=0.2)
    assert sum(not p.reached for p in reach.values()) == 1
    assert replace(r, chains=moved).all_reached is False


def test_an_unreachable_point_is_refused() -> None:
    """Negative control of planning: the circle's mid point B moved 0.5 m further out to the
    left (x 0.81 m from the body's mid-plane, past the arm's reach) is refused by IK."""

    def push_b_out(skill):
        (left,) = skill.primitives["left"]
        b = left.points[1] + np.array([0.5, 0.0, 0.0])
        skill.primitives["left"] = [left.with_points((left.points[0], b, left.points[2]))]
        return skill

    with pytest.raises(PlanningError, match="did not reach"):
        run_paper_path("circle", edit=push_b_out)
