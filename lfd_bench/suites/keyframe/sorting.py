"""Success of the desktop-sorting task (Cui et al. 2024, §4.4), judged clause by clause.

§4.4's example: "put the cylinders on the top left corner of the desktop and the cubes on the top
right corner ... using both hands to move the remaining C and D simultaneously". The paper shows
only the demonstration's segmentation; its success words for a pick are §5.2's ("accurately pick
up the target object", "places the grasped target objects in the designated location", "not fall
off or tilt"). :func:`sorted_to_corners` checks them per object from the trial's event log
(grasps, peak heights, tilt and position samples) and the end state, and the simultaneity of the
last step from the objects' own motion in the trace: C and D must both be moving at once, which
an end state cannot show (two objects moved one after the other end in the same places).
"""

from __future__ import annotations

import numpy as np

from lfd_bench.evaluation.success import (
    Outcome,
    grasped_why,
    lifted,
    placed_why,
    predicate,
    speed,
    tilt_deg,
)
from lfd_bench.sim.scene import Scene

DESK_MARGIN = 0.01
"""An object whose centre is within 1 cm of its start height stands on the desk."""


def _velocities(scene: Scene, obj: str) -> tuple[np.ndarray, np.ndarray]:
    """(midpoint times (n-1,), velocities (n-1, 3)) of an object between trace samples."""
    t = np.asarray(scene.sample_times, dtype=float)
    p = np.asarray(scene.object_samples.get(obj, []), dtype=float).reshape(-1, 3)
    if len(t) < 2 or len(p) != len(t):
        return np.zeros(0), np.zeros((0, 3))
    dt = np.maximum(np.diff(t), 1e-9)
    return (t[1:] + t[:-1]) / 2.0, np.diff(p, axis=0) / dt[:, None]


def fastest_fall(scene: Scene, obj: str) -> float:
    """Fastest sinking (m/s, positive down) of an object between two trace samples."""
    _, v = _velocities(scene, obj)
    return float(max(0.0, -v[:, 2].min())) if len(v) else 0.0


def moved_together_s(scene: Scene, objects: list[str], min_speed: float) -> float:
    """Seconds of the trace during which every one of ``objects`` moved faster than
    ``min_speed`` (m/s) at once: how long they were carried simultaneously."""
    spans = [_velocities(scene, o) for o in objects]
    if any(len(t) == 0 for t, _ in spans):
        return 0.0
    t = np.asarray(scene.sample_times, dtype=float)
    moving = np.logical_and.reduce([np.linalg.norm(v, axis=1) > min_speed for _, v in spans])
    return float(np.sum(np.diff(t)[moving]))


def in_region(pos: np.ndarray, box: list[float]) -> bool:
    """Is a position's (x, y) inside ``[x_min, x_max, y_min, y_max]``?"""
    x_min, x_max, y_min, y_max = box
    return x_min <= pos[0] <= x_max and y_min <= pos[1] <= y_max


def _object_why(
    scene: Scene,
    obj: str,
    box: list[float],
    corner: str,
    min_lift: float,
    max_tilt_deg: float,
    max_fall_speed: float,
    max_speed: float,
    clearance: float,
) -> str | None:
    """The first clause one object fails, in the order the task happens (None: all hold)."""
    why = grasped_why(scene, obj, min_lift)
    if why is not None:
        return why
    if fastest_fall(scene, obj) > max_fall_speed:
        return f"{obj} fell"
    if max(scene.tilt_samples[obj] + [tilt_deg(scene, obj)]) > max_tilt_deg:
        return f"{obj} tilted over {max_tilt_deg:.0f} deg"
    pos = scene.object_pose(obj).pos
    if not in_region(pos, box):
        return f"{obj} not in the {corner.replace('_', '-')} corner"
    if abs(pos[2] - scene.start_poses[obj].pos[2]) > DESK_MARGIN:
        return f"{obj} not standing on the desk"
    if speed(scene, obj) > max_speed:
        return f"{obj} not at rest"
    return placed_why(scene, obj, max_tilt_deg, clearance)


@predicate
def sorted_to_corners(
    scene: Scene,
    corners: dict[str, list[float]],
    assign: dict[str, str],
    together: list[str],
    min_lift: float,
    max_tilt_deg: float,
    max_fall_speed: float,
    max_speed: float,
    clearance: float,
    carry_speed: float,
    min_together_s: float,
) -> Outcome:
    """Every object of ``assign`` grasped and lifted ``min_lift``, never fallen (sinking faster
    than ``max_fall_speed`` between trace samples), never tilted over ``max_tilt_deg``, and at
    the end in its corner's (x, y) box, standing on the desk, at rest, let go of (``clearance``
    from every gripper); the ``together`` objects moved faster than ``carry_speed`` all at once
    for at least ``min_together_s``. Metrics: objects placed, grasped, the together time."""
    metrics: dict[str, float] = {}
    why = None
    grasped = placed = 0
    for obj, corner in assign.items():
        reason = _object_why(scene, obj, corners[corner], corner, min_lift, max_tilt_deg,
                             max_fall_speed, max_speed, clearance)  # fmt: skip
        grasped += grasped_why(scene, obj, min_lift) is None
        placed += reason is None
        metrics[f"lift_m/{obj}"] = lifted(scene, obj)
        metrics[f"fall_m_s/{obj}"] = fastest_fall(scene, obj)
        why = why or reason
    together_s = moved_together_s(scene, together, carry_speed)
    metrics.update(grasps=float(grasped), placements=float(placed), together_s=together_s)
    if why is None and together_s < min_together_s:
        why = f"{' and '.join(together)} not moved simultaneously"
    return why is None, why, metrics
