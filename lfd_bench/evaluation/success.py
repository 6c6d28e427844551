"""Task success predicates: the registry task files name them in, and the checks they share.

Suites register their predicates here (:func:`predicate`) when they load; a predicate several
suites use (an object dropped into a container and let go of) lives here too. Each predicate
reads the true physics state of the scene at the end of a trial (never a rendered image, never
the learner's estimates) and returns ``(success, failure_reason, metrics)``. The failure reason
names the first condition that did not hold, so tables can count why trials fail.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from lfd_bench.exceptions import UnknownNameError
from lfd_bench.sim.scene import GraspRecord, Scene, point_in_site

Outcome = tuple[bool, str | None, dict[str, float]]
Predicate = Callable[..., Outcome]
_PREDICATES: dict[str, Predicate] = {}


def predicate(fn: Predicate) -> Predicate:
    """Register a predicate under its function name; refuses a second one of the same name."""
    if fn.__name__ in _PREDICATES and _PREDICATES[fn.__name__] is not fn:
        raise ValueError(f"success predicate {fn.__name__!r} registered twice")
    _PREDICATES[fn.__name__] = fn
    return fn


def judges_contacts(fn: Predicate) -> Predicate:
    """Mark a predicate that judges what touched what (:attr:`Scene.object_touched`,
    ``robot_touched``, ``hand_touched``: an item on the floor, the robot against the furniture).
    The scene logs contacts at every 25 Hz trace sample only for such a predicate: the log is a
    Python loop over the contacts, which every other task would pay for nothing."""
    fn.judges_contacts = True  # type: ignore[attr-defined]
    return fn


def per_step_impacts(fn: Predicate) -> Predicate:
    """Mark a predicate that judges impacts (:attr:`Scene.object_peak_force`): the executor then
    logs the contact forces on the objects at every physics step, not only at the trace samples
    (tens of microseconds a step, so only the tasks that need it pay). Implies
    :func:`judges_contacts`."""
    fn.per_step_impacts = True  # type: ignore[attr-defined]
    return judges_contacts(fn)


def _registered(name: str) -> Predicate | None:
    """The predicate ``name``, the suites loaded first if it is not registered yet (None when no
    suite has it): a scene built before its suite's predicates were imported would otherwise
    log no contacts for a predicate that judges them."""
    if name not in _PREDICATES:
        from lfd_bench.suites import load_all

        load_all()
    return _PREDICATES.get(name)


def wants_impacts(name: str) -> bool:
    """Does the registered predicate ``name`` judge per-step impacts?"""
    return bool(getattr(_registered(name), "per_step_impacts", False))


def wants_contacts(name: str) -> bool:
    """Does the registered predicate ``name`` judge what touched what?"""
    return bool(getattr(_registered(name), "judges_contacts", False))


def inside_site(scene: Scene, site: str, point: np.ndarray) -> bool:
    """Is ``point`` inside a box or cylinder site (the container's inner volume)?"""
    return point_in_site(scene.model, scene.data, scene.model.site(site).id, point)


def particles_inside(scene: Scene, particles: str, container: str) -> int:
    """How many of a particle object's drops (water) are inside a container's ``inside`` site."""
    return sum(
        inside_site(scene, f"{container}/inside", scene.object_pose(n).pos)
        for n in scene.particle_names(particles)
    )


def gripper_clearance(scene: Scene, obj: str) -> float:
    """Smallest distance (m) between any gripper geom and any geom of ``obj`` (0 when touching)."""
    m, d = scene.model, scene.data
    obj_body = m.body(f"{obj}/body").id
    obj_geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == obj_body and m.geom_contype[g]]
    grip_geoms = [
        g for g in range(m.ngeom) if m.geom_bodyid[g] in scene.gripper_bodies and m.geom_contype[g]
    ]
    best = np.inf
    fromto = np.zeros(6)
    for a in grip_geoms:
        for b in obj_geoms:
            best = min(best, mujoco.mj_geomDistance(m, d, a, b, 0.1, fromto))
    return float(max(best, 0.0))


def speed(scene: Scene, obj: str) -> float:
    h = scene.objects[obj]
    return float(np.linalg.norm(scene.data.qvel[h.dof : h.dof + 3]))


def tilt_deg(scene: Scene, obj: str) -> float:
    z = scene.object_pose(obj).rotation[:, 2]
    return float(np.degrees(np.arccos(np.clip(z[2], -1.0, 1.0))))


@predicate
def object_in_container_released(
    scene: Scene,
    object: str,
    container: str,
    max_speed: float,
    clearance: float,
    min_lift: float = 0.0,
) -> Outcome:
    """Pick and place: a hand grasped the object (and lifted it ``min_lift``), which now rests
    inside the container, every hand open and clear of it. Every hand, not the first arm's:
    on a two-arm robot the hand that let go need not be arm 0's."""
    pos = scene.object_pose(object).pos
    metrics = {
        "object_speed": speed(scene, object),
        "gripper_clearance": gripper_clearance(scene, object),
        "gripper_opening": min(scene.gripper_opening(a) for a in range(len(scene.robot.arms))),
        "lifted_m": lifted(scene, object),
    }
    why = grasped_why(scene, object, min_lift)
    if why is not None:
        return False, why, metrics
    if not inside_site(scene, f"{container}/inside", pos):
        return False, f"{object} not in {container}", metrics
    if metrics["object_speed"] > max_speed:
        return False, f"{object} not at rest", metrics
    if not hands_released(scene):
        return False, "gripper not open", metrics
    if metrics["gripper_clearance"] < clearance:
        return False, f"gripper touching {object}", metrics
    return True, None, metrics


def get_predicate(name: str) -> Predicate:
    if name not in _PREDICATES:
        from lfd_bench.suites import load_all

        load_all()
    try:
        return _PREDICATES[name]
    except KeyError:
        raise UnknownNameError("success predicate", name, _PREDICATES) from None


def evaluate_success(scene: Scene) -> Outcome:
    """Judge the scene's current state with its task's predicate and parameters."""
    task = scene.task
    mujoco.mj_forward(scene.model, scene.data)  # positions of sites and geoms for this qpos
    params: dict[str, Any] = dict(task.success_params)
    return get_predicate(task.success)(scene, **params)


# Checks several suites judge objects by: standing on the table, let go of, lifted, moved.


def placed_why(scene: Scene, obj: str, max_tilt_deg: float, clearance: float) -> str | None:
    """Why ``obj`` is not standing on the table, let go of (None when it is)."""
    if scene.object_pose(obj).pos[2] < scene.table_z - 0.05:
        return f"{obj} fell off the table"
    if tilt_deg(scene, obj) > max_tilt_deg:
        return f"{obj} tipped over"
    if gripper_clearance(scene, obj) < clearance:
        return f"{obj} not released"
    return None


def lifted(scene: Scene, obj: str) -> float:
    """How high above its start the object has been during the trial (0 before any trial)."""
    start = scene.start_poses.get(obj)
    return float(scene.peak_height.get(obj, 0.0) - start.pos[2]) if start else 0.0


def displacement(scene: Scene, obj: str) -> float:
    start = scene.start_poses.get(obj)
    return float(np.linalg.norm(scene.object_pose(obj).pos - start.pos)) if start else 0.0


def hands_released(scene: Scene) -> bool:
    """Has every hand of the robot let go (by the hand's own rule)?"""
    return all(scene.hand_released(a) for a in range(len(scene.robot.arms)))


def grasps_of(scene: Scene, obj: str) -> list[GraspRecord]:
    """The trial's logged hand closes that touched ``obj`` (:attr:`Scene.grasps`)."""
    return [g for g in scene.grasps if obj in g.objects]


def grasped_why(scene: Scene, obj: str, min_lift: float = 0.0) -> str | None:
    """Why ``obj`` was not grasped during the trial (None when it was): no hand closed on it,
    or (``min_lift`` > 0) it was never lifted that far, i.e. not picked up but only touched or
    pushed. Both come from the trial's event log, not the end state: an object that happens to
    stand where it belongs was not put there."""
    if not grasps_of(scene, obj):
        return f"{obj} never grasped"
    if min_lift > 0.0 and lifted(scene, obj) < min_lift:
        return f"{obj} never picked up"
    return None
