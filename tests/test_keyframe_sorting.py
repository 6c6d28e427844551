"""The desktop-sorting predicate (Cui et al. 2024, §4.4), clause by clause (docs/design.md §9).

A state that fulfils every clause succeeds: the four blocks stand in their corner slots, the log
says a hand closed on each and lifted it, and the trace has C and D carried side by side. Each
test then breaks exactly one clause and the predicate must fail naming it.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from collections.abc import Callable  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from lfd_bench.evaluation.success import evaluate_success  # noqa: E402
from lfd_bench.geometry import Pose  # noqa: E402
from lfd_bench.sim.placement import demo_placement  # noqa: E402
from lfd_bench.sim.scene import GraspRecord, Scene, scene_for  # noqa: E402
from lfd_bench.suites import load  # noqa: E402
from lfd_bench.suites.keyframe.sorting import moved_together_s  # noqa: E402

SORTING = "keyframe/sort-desktop-v1"
SLOTS = {"cylinder_a": (0.30, -0.46), "cylinder_c": (0.22, -0.46),
         "cube_b": (-0.30, -0.46), "cube_d": (-0.22, -0.46)}  # fmt: skip
ARM = {"cylinder_a": 0, "cylinder_c": 0, "cube_b": 1, "cube_d": 1}
CARRIED = {"cylinder_a": (0.0, 1.0), "cube_b": (1.0, 2.0), "cylinder_c": (2.0, 3.0),
           "cube_d": (2.0, 3.0)}  # fmt: skip
"""When each block travels in the synthetic trace (s): A, then B, then C and D together."""
HZ = 25.0


def _trace(scene: Scene, carried: dict[str, tuple[float, float]]) -> None:
    """Trace samples at 25 Hz over 4 s: each block slides from its start to its slot (0.1 m up,
    level) during its carried span, then stands there."""
    t = np.arange(0.0, 4.0 + 1e-9, 1.0 / HZ)
    scene.sample_times[:] = t.tolist()
    for name, (t0, t1) in carried.items():
        start = scene.start_poses[name].pos
        end = scene.object_pose(name).pos
        u = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)[:, None]
        path = start + u * (end - start)
        scene.object_samples[name] = [p for p in path]
        scene.tilt_samples[name] = [1.0] * len(t)


def sorted_scene(carried: dict[str, tuple[float, float]] = CARRIED) -> Scene:
    load("keyframe")
    scene = scene_for(SORTING)
    scene.reset(demo_placement(scene.task), np.random.default_rng(0))
    for name, (x, y) in SLOTS.items():
        p = scene.start_poses[name]
        scene.set_object_pose(name, Pose(np.array([x, y, p.pos[2]]), p.quat))
        scene.peak_height[name] = float(p.pos[2]) + 0.1
        scene.grasps.append(GraspRecord(ARM[name], carried[name][0], scene.tcp_pose(0), (name,)))
    mujoco.mj_forward(scene.model, scene.data)
    _trace(scene, carried)
    return scene


def test_blocks_in_their_corners_succeed() -> None:
    ok, why, metrics = evaluate_success(sorted_scene())
    assert ok, why
    assert metrics["grasps"] == 4 and metrics["placements"] == 4
    assert metrics["together_s"] == pytest.approx(1.0, abs=0.05)


def _no_grasp(s: Scene) -> None:
    s.grasps[:] = [g for g in s.grasps if "cube_b" not in g.objects]


def _not_lifted(s: Scene) -> None:
    s.peak_height["cube_b"] = s.start_poses["cube_b"].pos[2] + 0.01


def _fell(s: Scene) -> None:
    k = 40  # a 5 cm drop between two samples (1.25 m/s)
    s.object_samples["cube_b"][k] = s.object_samples["cube_b"][k - 1] - np.array([0, 0, 0.05])


def _tilted(s: Scene) -> None:
    s.tilt_samples["cube_b"][30] = 45.0


def _wrong_corner(s: Scene) -> None:
    p = s.object_pose("cylinder_a")
    s.set_object_pose("cylinder_a", Pose(p.pos * np.array([-1.0, 1.0, 1.0]) + [0, 0.08, 0], p.quat))


def _held_up(s: Scene) -> None:
    p = s.object_pose("cube_d")
    s.set_object_pose("cube_d", Pose(p.pos + np.array([0.0, 0.0, 0.03]), p.quat))


def _moving(s: Scene) -> None:
    h = s.objects["cube_d"]
    s.data.qvel[h.dof : h.dof + 3] = [0.1, 0.0, 0.0]


def _one_after_the_other(s: Scene) -> None:
    _trace(s, {**CARRIED, "cylinder_c": (2.0, 3.0), "cube_d": (3.0, 4.0)})


@pytest.mark.parametrize(
    "breaks, reason",
    [
        (_no_grasp, "cube_b never grasped"),
        (_not_lifted, "cube_b never picked up"),
        (_fell, "cube_b fell"),
        (_tilted, "cube_b tilted over 30 deg"),
        (_wrong_corner, "cylinder_a not in the top-left corner"),
        (_held_up, "cube_d not standing on the desk"),
        (_moving, "cube_d not at rest"),
        (_one_after_the_other, "cylinder_c and cube_d not moved simultaneously"),
    ],
)
def test_each_sorting_clause_fails_alone(breaks: Callable[[Scene], None], reason: str) -> None:
    scene = sorted_scene()
    breaks(scene)
    ok, why, _ = evaluate_success(scene)
    assert not ok and why == reason, why


def test_simultaneity_counts_only_the_overlap() -> None:
    scene = sorted_scene({**CARRIED, "cylinder_c": (2.0, 3.0), "cube_d": (2.5, 3.5)})
    assert moved_together_s(scene, ["cylinder_c", "cube_d"], 0.02) == pytest.approx(0.5, abs=0.05)
