"""Task success predicates, looked up by the name a task file gives.

Each predicate reads the true physics state of the scene at the end of a trial (never a rendered
image, never the learner's estimates) and returns ``(success, failure_reason, metrics)``. The
failure reason names the first condition that did not hold, so tables can count why trials fail.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from lfd_bench.exceptions import UnknownNameError
from lfd_bench.sim.scene import Scene

Outcome = tuple[bool, str | None, dict[str, float]]
Predicate = Callable[..., Outcome]
_PREDICATES: dict[str, Predicate] = {}

OPEN_GRIPPER_M = 0.07
"""Pad gap above which the gripper counts as open (fully open is 0.085 m)."""


def predicate(fn: Predicate) -> Predicate:
    _PREDICATES[fn.__name__] = fn
    return fn


def inside_site(scene: Scene, site: str, point: np.ndarray) -> bool:
    """Is ``point`` inside a box or cylinder site (the container's inner volume)?"""
    m, d = scene.model, scene.data
    sid = m.site(site).id
    local = d.site_xmat[sid].reshape(3, 3).T @ (point - d.site_xpos[sid])
    size = m.site_size[sid]
    if m.site_type[sid] == mujoco.mjtGeom.mjGEOM_CYLINDER:
        return bool(np.hypot(local[0], local[1]) <= size[0] and abs(local[2]) <= size[1])
    return bool(np.all(np.abs(local) <= size))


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


def _speed(scene: Scene, obj: str) -> float:
    h = scene.objects[obj]
    return float(np.linalg.norm(scene.data.qvel[h.dof : h.dof + 3]))


def _tilt_deg(scene: Scene, obj: str) -> float:
    z = scene.object_pose(obj).rotation[:, 2]
    return float(np.degrees(np.arccos(np.clip(z[2], -1.0, 1.0))))


@predicate
def object_in_container_released(
    scene: Scene, object: str, container: str, max_speed: float, clearance: float
) -> Outcome:
    """Pick and place: the object rests inside the container, the gripper open and clear of it."""
    pos = scene.object_pose(object).pos
    metrics = {
        "object_speed": _speed(scene, object),
        "gripper_clearance": gripper_clearance(scene, object),
        "gripper_opening": scene.gripper_opening(),
    }
    if not inside_site(scene, f"{container}/inside", pos):
        return False, f"{object} not in {container}", metrics
    if metrics["object_speed"] > max_speed:
        return False, f"{object} not at rest", metrics
    if metrics["gripper_opening"] < OPEN_GRIPPER_M:
        return False, "gripper not open", metrics
    if metrics["gripper_clearance"] < clearance:
        return False, f"gripper touching {object}", metrics
    return True, None, metrics


@predicate
def poured_and_returned(
    scene: Scene,
    particles: str,
    target: str,
    source: str,
    min_fraction: float,
    max_tilt_deg: float,
    clearance: float,
) -> Outcome:
    """Pouring: enough particles in the target; the source upright on the table and released."""
    names = scene.particle_names(particles)
    inside = sum(inside_site(scene, f"{target}/inside", scene.object_pose(n).pos) for n in names)
    fraction = inside / len(names)
    src = scene.object_pose(source)
    metrics = {
        "poured_fraction": fraction,
        "source_tilt_deg": _tilt_deg(scene, source),
        "source_height": float(src.pos[2]),
        "gripper_clearance": gripper_clearance(scene, source),
    }
    if fraction < min_fraction:
        return False, f"only {fraction:.0%} of the {particles} in the {target}", metrics
    if metrics["source_tilt_deg"] > max_tilt_deg or abs(metrics["source_height"]) > 0.01:
        return False, f"{source} not standing on the table", metrics
    if scene.gripper_opening() < OPEN_GRIPPER_M or metrics["gripper_clearance"] < clearance:
        return False, f"{source} not released", metrics
    return True, None, metrics


def get_predicate(name: str) -> Predicate:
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
