"""Success predicates of the household tasks: the table laid for one person, the groceries put away.

Ehrenmann, Zöllner, Rogalla and Dillmann (2002) judge their experiment only as "proving the
feasibility" (§6): they publish no success rate and no criterion. The definitions here are ours,
stricter than the proximity checks of table-setting benchmarks (RLBench ``set_the_table``,
BEHAVIOR's ``ontop``/``nextto``), and every clause has its own failure reason:

``table_laid``: every item within ``max_offset`` (m) of its place-setting position
(:func:`lfd_bench.suites.household.room.place_setting` for this trial's table pose), the cup
within ``cup_on_saucer`` (m) of the saucer's centre and touching it, every item upright
(``max_tilt_deg``) and let go of, nothing dropped (no item ever touched the floor), nothing
"broken" (no item's contact normal force from any one body but the robot's hand above
``max_impact_g`` times its weight, at any physics step), nothing let fall (sinking faster than
``max_fall_speed`` between trace samples: released above its support, or knocked off it), and
the robot never touched the furniture or walls, except its hand on the surfaces items are taken
from and set down on (:data:`SUPPORTS`).

``groceries_unpacked``: every grocery on the shelf (inside its area, resting at its height),
upright, let go of, never on the floor or let fall, the robot clear of the furniture.

The trial's logs come from :meth:`lfd_bench.sim.scene.Scene.sample` (25 Hz): ``object_touched``,
``robot_touched``, ``object_samples``; ``object_peak_force`` from every physics step
(:meth:`~lfd_bench.sim.scene.Scene.track_impacts`, which ``table_laid`` asks the executor for).
"""

from __future__ import annotations

import numpy as np

from lfd_bench.evaluation.success import (
    Outcome,
    hands_released,
    judges_contacts,
    per_step_impacts,
    predicate,
    tilt_deg,
)
from lfd_bench.sim.scene import Scene
from lfd_bench.suites.household import room

FLOOR = "world"
"""The floor's body in the logs (the scene file's static geoms sit on the world body)."""
SUPPORTS = frozenset({"table", "counter", "tray", "cupboard"})
"""What the hand may touch besides the items: the surfaces items are taken from and set down on
(a fingertip under a plate's rim reaches the table as the plate lands). Nothing else of the robot
may touch anything: the base rides its planar joints and its wheels are visual, so not even the
floor; a hand on a wall, a chair or the floor, or an arm link or the platform on anything, is a
collision."""


def _table_pose(scene: Scene):  # noqa: ANN202 - a Pose
    if "table" in getattr(scene, "fixture_bodies", {}):
        return scene.fixture_pose("table")
    from lfd_bench.geometry import Pose

    bid = scene.model.body("table").id
    return Pose(scene.data.xpos[bid].copy(), scene.data.xquat[bid].copy())


def fastest_fall(scene: Scene, item: str) -> float:
    """Fastest sinking (m/s, positive down) of an item between two trace samples."""
    t = np.asarray(scene.sample_times, dtype=float)
    z = np.array([p[2] for p in scene.object_samples.get(item, [])], dtype=float)
    if len(z) < 2:
        return 0.0
    v = np.diff(z) / np.maximum(np.diff(t), 1e-9)
    return float(max(0.0, -v.min()))


def impact_g(scene: Scene, item: str) -> float:
    """An item's peak contact force from any one body but the hands
    (:attr:`~lfd_bench.sim.scene.Scene.object_peak_force`), in units of its weight (1 at rest
    on its own, more for an impact)."""
    m = scene.model
    weight = float(m.body_subtreemass[scene.objects[item].body]) * float(-m.opt.gravity[2])
    return scene.object_peak_force.get(item, 0.0) / weight


def _common_why(scene: Scene, items: list[str], max_tilt_deg: float, max_fall_speed: float,
                max_impact_g: float | None) -> str | None:  # fmt: skip
    """The clauses both predicates share, in order: dropped (on the floor, or let fall), broken,
    upright, let go of, the robot clear of the furniture."""
    for item in items:
        if FLOOR in scene.object_touched.get(item, set()):
            return f"{item} dropped on the floor"
        if (fall := fastest_fall(scene, item)) > max_fall_speed:
            return f"{item} dropped (fell at {fall:.2f} m/s)"
    if max_impact_g is not None:
        for item in items:
            if (g := impact_g(scene, item)) > max_impact_g:
                force = scene.object_peak_force[item]
                return f"{item} hit with {force:.0f} N, {g:.1f} times its weight (broken)"
    for item in items:
        if tilt_deg(scene, item) > max_tilt_deg:
            return f"{item} not upright ({tilt_deg(scene, item):.0f} deg)"
    if not hands_released(scene):
        return "hand never let go"
    objects = set(scene.rigid_names)
    hit = sorted((scene.robot_touched | (scene.hand_touched - SUPPORTS)) - objects)
    if hit:
        return f"robot collided with {', '.join(hit)}"
    return None


@predicate
@per_step_impacts
def table_laid(
    scene: Scene,
    plate: str,
    saucer: str,
    cup: str,
    glass: str,
    max_offset: float,
    cup_on_saucer: float,
    max_tilt_deg: float,
    max_fall_speed: float,
    max_impact_g: float,
) -> Outcome:
    """The place setting laid (see the module docstring for the clauses and their order)."""
    items = [plate, saucer, cup, glass]
    targets = room.place_setting(_table_pose(scene))
    roles = {"plate": plate, "saucer": saucer, "cup": cup, "glass": glass}
    metrics: dict[str, float] = {}
    for role, name in roles.items():
        pos = scene.object_pose(name).pos
        metrics[f"{role}_error_m"] = float(np.linalg.norm(pos[:2] - targets[role]))
    cup_xy = scene.object_pose(cup).pos[:2]
    saucer_xy = scene.object_pose(saucer).pos[:2]
    metrics["cup_saucer_offset_m"] = float(np.linalg.norm(cup_xy - saucer_xy))
    metrics["placement_error_mm"] = 1000.0 * float(
        np.mean([metrics[f"{r}_error_m"] for r in roles if r != "cup"])
    )
    metrics["peak_impact_n"] = max(scene.object_peak_force.get(i, 0.0) for i in items)
    metrics["peak_impact_g"] = max(impact_g(scene, i) for i in items)
    why = _common_why(scene, items, max_tilt_deg, max_fall_speed, max_impact_g)
    if why is not None:
        return False, why, metrics
    for role in ("plate", "saucer", "glass"):
        if metrics[f"{role}_error_m"] > max_offset:
            off = metrics[f"{role}_error_m"] * 100
            return False, f"{roles[role]} {off:.1f} cm from its place", metrics
    touching = saucer in scene.object_touched.get(cup, set())
    if metrics["cup_saucer_offset_m"] > cup_on_saucer or not touching:
        return False, f"{cup} not on the {saucer}", metrics
    return True, None, metrics


@predicate
@judges_contacts
def groceries_unpacked(
    scene: Scene,
    items: list[str],
    max_tilt_deg: float,
    max_fall_speed: float,
    height_tolerance: float,
) -> Outcome:
    """Every grocery on the cupboard shelf, upright, let go of, nothing dropped, the robot clear
    of the furniture."""
    metrics: dict[str, float] = {}
    on_shelf = 0
    for item in items:
        pos = scene.object_pose(item).pos
        if room.SHELF.contains(pos[:2]) and abs(pos[2] - room.SHELF_TOP) <= height_tolerance:
            on_shelf += 1
    metrics["on_shelf"] = float(on_shelf)
    why = _common_why(scene, list(items), max_tilt_deg, max_fall_speed, None)
    if why is not None:
        return False, why, metrics
    for item in items:
        pos = scene.object_pose(item).pos
        if not room.SHELF.contains(pos[:2]) or abs(pos[2] - room.SHELF_TOP) > height_tolerance:
            return False, f"{item} not on the shelf", metrics
    return True, None, metrics
