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


# --------------------------------------------------------------------------------------------
# Tabletop predicates of the OIP tasks (seeds/001, section VII-A): where objects end up, upright,
# on the table and let go of. Heights are measured from the scene's table top.
# --------------------------------------------------------------------------------------------


def _placed(scene: Scene, obj: str, max_tilt_deg: float, clearance: float) -> str | None:
    """Why ``obj`` is not standing on the table, let go of (None when it is)."""
    if scene.object_pose(obj).pos[2] < scene.table_z - 0.05:
        return f"{obj} fell off the table"
    if _tilt_deg(scene, obj) > max_tilt_deg:
        return f"{obj} tipped over"
    if gripper_clearance(scene, obj) < clearance:
        return f"{obj} not released"
    return None


def _lifted(scene: Scene, obj: str) -> float:
    """How high above its start the object has been during the trial (0 before any trial)."""
    start = scene.start_poses.get(obj)
    return float(scene.peak_height.get(obj, 0.0) - start.pos[2]) if start else 0.0


def _moved(scene: Scene, obj: str) -> float:
    start = scene.start_poses.get(obj)
    return float(np.linalg.norm(scene.object_pose(obj).pos - start.pos)) if start else 0.0


@predicate
def moved_across(
    scene: Scene,
    object: str,
    axis: int,
    midline: float,
    margin: float,
    max_tilt_deg: float,
    clearance: float,
) -> Outcome:
    """Reposition: the object went from one side of a line across the table to the other."""
    start = scene.start_poses[object].pos[axis] - midline
    end = scene.object_pose(object).pos[axis] - midline
    metrics = {"displacement_m": _moved(scene, object), "tilt_deg": _tilt_deg(scene, object)}
    if np.sign(end) == np.sign(start) or abs(end) < margin:
        return False, f"{object} not moved across the table", metrics
    why = _placed(scene, object, max_tilt_deg, clearance)
    return why is None, why, metrics


@predicate
def stacked_on(
    scene: Scene, top: str, base: str, max_offset: float, max_tilt_deg: float, clearance: float
) -> Outcome:
    """Stack: ``top`` rests on ``base`` (centres within ``max_offset`` across), upright, let go."""
    a, b = scene.object_pose(top), scene.object_pose(base)
    offset = float(np.linalg.norm(a.pos[:2] - b.pos[:2]))
    metrics = {"stack_offset_m": offset, "tilt_deg": _tilt_deg(scene, top)}
    if offset > max_offset or a.pos[2] < b.pos[2] + 0.002:
        return False, f"{top} not on {base}", metrics
    why = _placed(scene, top, max_tilt_deg, clearance)
    return why is None, why, metrics


@predicate
def pushed_against(
    scene: Scene, moved: str, steady: str, max_gap: float, max_steady_shift: float
) -> Outcome:
    """Arrange boxes: ``moved`` ends touching ``steady`` (gap below ``max_gap``), and ``steady``
    did not move more than ``max_steady_shift``."""
    m, d = scene.model, scene.data
    geoms = {
        name: [g for g in range(m.ngeom) if m.geom_bodyid[g] == m.body(f"{name}/body").id]
        for name in (moved, steady)
    }
    fromto = np.zeros(6)
    gap = min(
        mujoco.mj_geomDistance(m, d, a, b, 0.2, fromto) for a in geoms[moved] for b in geoms[steady]
    )
    shift = _moved(scene, steady)
    metrics = {
        "gap_m": float(max(gap, 0.0)),
        "steady_shift_m": shift,
        "pushed_m": _moved(scene, moved),
    }
    if shift > max_steady_shift:
        return False, f"{steady} moved {shift * 100:.1f} cm", metrics
    if gap > max_gap:
        return False, f"{moved} not against {steady}", metrics
    return True, None, metrics


@predicate
def placed_back(
    scene: Scene,
    objects: list[str],
    max_tilt_deg: float,
    clearance: float,
    min_lift: float = 0.0,
    particles: str | None = None,
    target: str | None = None,
    min_fraction: float = 0.0,
) -> Outcome:
    """Stir and pour: every object used was picked up (lifted at least ``min_lift`` during the
    trial), is back on the table, upright and let go of; optionally a share of the particles
    reached ``target``."""
    metrics: dict[str, float] = {}
    if particles is not None and target is not None:
        names = scene.particle_names(particles)
        inside = sum(
            inside_site(scene, f"{target}/inside", scene.object_pose(n).pos) for n in names
        )
        metrics["poured_fraction"] = inside / len(names)
    for obj in objects:
        metrics[f"moved_m/{obj}"] = _moved(scene, obj)
        metrics[f"lifted_m/{obj}"] = _lifted(scene, obj)
        if metrics[f"lifted_m/{obj}"] < min_lift:
            return False, f"{obj} never picked up", metrics
        why = _placed(scene, obj, max_tilt_deg, clearance)
        if why is not None:
            return False, why, metrics
    if metrics.get("poured_fraction", 1.0) < min_fraction:
        return False, f"only {metrics['poured_fraction']:.0%} of the {particles} poured", metrics
    return True, None, metrics


@predicate
def place_setting(
    scene: Scene,
    bowl: str,
    plate: str,
    cup: str,
    max_offset: float,
    cup_distance: list[float],
    max_tilt_deg: float,
    clearance: float,
) -> Outcome:
    """Place setting: the bowl on the plate and the cup beside it (centre distance in range)."""
    ok, why, metrics = stacked_on(scene, bowl, plate, max_offset, max_tilt_deg, clearance)
    dist = float(np.linalg.norm(scene.object_pose(cup).pos[:2] - scene.object_pose(plate).pos[:2]))
    metrics["cup_distance_m"] = dist
    if not ok:
        return False, why, metrics
    if not cup_distance[0] <= dist <= cup_distance[1]:
        return False, f"{cup} not beside the {plate}", metrics
    why = _placed(scene, cup, max_tilt_deg, clearance)
    return why is None, why, metrics


@predicate
def separated(
    scene: Scene, top: str, bottom: str, min_distance: float, max_tilt_deg: float, clearance: float
) -> Outcome:
    """Unstack: the top cup stands on the table apart from the bottom one."""
    a, b = scene.object_pose(top), scene.object_pose(bottom)
    dist = float(np.linalg.norm(a.pos[:2] - b.pos[:2]))
    metrics = {"separation_m": dist, "top_height_m": float(a.pos[2] - scene.table_z)}
    if dist < min_distance:
        return False, f"{top} not separated from {bottom}", metrics
    if abs(a.pos[2] - scene.table_z) > 0.01:
        return False, f"{top} not on the table", metrics
    why = _placed(scene, top, max_tilt_deg, clearance)
    return why is None, why, metrics
