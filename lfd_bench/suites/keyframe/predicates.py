"""Success predicates of the keyframe suite, as Cui et al. (2024) judge their two experiments.

Item picking (§5.2): "successful grasping means that the robot can accurately pick up the target
object. Successful placement means that the robot places the grasped target objects in the
designated location. The entire process requires that the target object not fall off or tilt."
:func:`picked_onto_tray` checks each clause per block, from the trial's event log (grasps, peak
heights, tilt samples) and the end state (the block at rest on the left palm tray).

Circle drawing (§5.1, eq. 11-12): the paper judges the circle by the comprehensive position and
pose errors between the planned and the executed end-effector trajectories;
:func:`tracked_trajectory` computes both from the scene's TCP samples and the plan's reference
(``Scene.tcp_reference``) and succeeds when the position error stays under a threshold.

Joint-space motion (§5, first paragraph: 0.364 mm, 0.218 deg): :func:`tracked_joint_space`
computes the same errors on the plan's get-ready and back-to-origin moves.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from lfd_bench.evaluation.success import Outcome, predicate, speed, tilt_deg
from lfd_bench.sim.scene import Scene
from lfd_bench.suites.keyframe.learner.errors import euler_zyx_deg, pose_error, position_error
from lfd_bench.suites.keyframe.learner.jointspace import JOINT_SPACE_KEY

TRAY_HALF = (0.056, 0.061)
"""Inner half-extents (m) of the left palm tray inside its rims, in the ``tray_centre`` site's
x and y (``assets/robots/dual_arm_humanoid.xml``: plate 0.12 x 0.13 m, 8 mm rims)."""
TRAY_MAX_HEIGHT = 0.05
"""A block's centre on the tray is 2 cm above the plate; above 5 cm it is not resting on it."""
DESK_MARGIN = 0.01
"""A lifted block that comes back within 1 cm of its resting height has fallen back onto the
desk."""


def tray_local(scene: Scene, arm: str, point: np.ndarray) -> np.ndarray:
    """A point in the frame of an arm's palm tray (z: the tray's normal, 0 on the plate)."""
    site = scene.model.site(f"{scene.robot.prefix}/tray_centre").id
    del arm  # one tray, on the left arm's hand; the argument names it in the task file
    rot = scene.data.site_xmat[site].reshape(3, 3)
    return rot.T @ (np.asarray(point) - scene.data.site_xpos[site])


def on_tray(scene: Scene, arm: str, obj: str) -> bool:
    x, y, z = tray_local(scene, arm, scene.object_pose(obj).pos)
    return abs(x) <= TRAY_HALF[0] and abs(y) <= TRAY_HALF[1] and 0.0 < z <= TRAY_MAX_HEIGHT


def _arm_index(scene: Scene, arm: str) -> int:
    return [a.name for a in scene.robot.arms].index(arm)


def _fell_back(scene: Scene, obj: str, min_lift: float) -> bool:
    """Did the block, once lifted, come back down to the desk (a drop)? From its height at the
    trace samples: the tilt log has one entry per sample, the heights are not kept, so the end
    state and the peak decide: it ends near its resting height after having been lifted."""
    start = scene.start_poses[obj].pos[2]
    lifted = scene.peak_height[obj] - start >= min_lift
    return lifted and scene.object_pose(obj).pos[2] < start + DESK_MARGIN


@predicate
def picked_onto_tray(
    scene: Scene,
    objects: list[str],
    gripper_arm: str,
    tray_arm: str,
    min_lift: float,
    max_tilt_deg: float,
    max_speed: float,
) -> Outcome:
    """Every block grasped by ``gripper_arm`` (a close of that hand touched it and it rose at
    least ``min_lift``), never dropped (it did not come back to the desk, nor below it), never
    tilted over ``max_tilt_deg``, and at rest on ``tray_arm``'s tray at the end. Metrics count
    grasps and placements (the paper's Table 9 columns) over the blocks."""
    g_arm = _arm_index(scene, gripper_arm)
    grasped, placed, why = 0, 0, None
    metrics: dict[str, float] = {}
    for obj in objects:
        start_z = scene.start_poses[obj].pos[2]
        lift = float(scene.peak_height[obj] - start_z)
        tilt = max(scene.tilt_samples[obj] + [tilt_deg(scene, obj)])
        closes = [g for g in scene.grasps if g.arm == g_arm and obj in g.objects]
        ok_grasp = bool(closes) and lift >= min_lift
        end_z = float(scene.object_pose(obj).pos[2])
        ok_place = (
            ok_grasp
            and on_tray(scene, tray_arm, obj)
            and speed(scene, obj) <= max_speed
            and tilt <= max_tilt_deg
        )
        grasped += ok_grasp
        placed += ok_place
        metrics[f"lift_m/{obj}"] = lift
        metrics[f"max_tilt_deg/{obj}"] = float(tilt)
        if why is not None:
            continue
        if not closes:
            why = f"{obj} never grasped by the {gripper_arm} hand"
        elif lift < min_lift:
            why = f"{obj} never picked up"
        elif end_z < scene.table_z - 0.05:
            why = f"{obj} fell off the desk"
        elif _fell_back(scene, obj, min_lift):
            why = f"{obj} dropped onto the desk"
        elif tilt > max_tilt_deg:
            why = f"{obj} tilted {tilt:.0f} deg"
        elif not on_tray(scene, tray_arm, obj):
            why = f"{obj} not on the {tray_arm} tray"
        elif speed(scene, obj) > max_speed:
            why = f"{obj} not at rest on the tray"
    metrics["grasps"] = float(grasped)
    metrics["placements"] = float(placed)
    errors = [tracking_errors(scene, i) for i in range(len(scene.robot.arms))]
    errors = [e for e in errors if e[2] > 0]
    if errors:  # eq. 11-12 over both arms, reported (the paper gives them for the circle only)
        metrics["position_error_mm"] = float(np.mean([e[0] for e in errors]))
        metrics["pose_error_deg"] = float(np.mean([e[1] for e in errors]))
    return why is None, why, metrics


def tracking_errors(scene: Scene, arm: int, key: int | None = None) -> tuple[float, float, int]:
    """Eq. 11-12 (mm, deg) between the plan's TCP reference and the TCP at each trace sample
    inside the reference's time span; and how many samples were compared. ``key``: which
    reference of ``scene.tcp_reference`` (default the arm's Cartesian one, key ``arm``)."""
    key = arm if key is None else key
    if key not in scene.tcp_reference or not scene.tcp_samples:
        return float("nan"), float("nan"), 0
    t_ref, ref = scene.tcp_reference[key]
    t = np.asarray(scene.sample_times)
    actual = np.asarray(scene.tcp_samples)[:, arm]
    keep = (t >= t_ref[0]) & (t <= t_ref[-1])
    if keep.sum() < 2:
        return float("nan"), float("nan"), 0
    t, actual = t[keep], actual[keep]
    planned_pos = np.stack([np.interp(t, t_ref, ref[:, j]) for j in range(3)], axis=1)
    slerp = Slerp(t_ref, Rotation.from_quat(ref[:, [4, 5, 6, 3]]))
    planned_eu = slerp(t).as_euler("ZYX", degrees=True)
    actual_eu = euler_zyx_deg(actual[:, [4, 5, 6, 3]])
    dp = position_error(planned_pos * 1000.0, actual[:, :3] * 1000.0)
    return dp, pose_error(planned_eu, actual_eu), int(keep.sum())


@predicate
def tracked_trajectory(scene: Scene, arm: str, max_position_error_mm: float) -> Outcome:
    """The plan ran to its end with the arm's comprehensive position error (eq. 11) under
    ``max_position_error_mm``; the pose error (eq. 12) is reported beside it."""
    dp, do, n = tracking_errors(scene, _arm_index(scene, arm))
    metrics = {"position_error_mm": dp, "pose_error_deg": do, "tracked_samples": float(n)}
    if n == 0:
        return False, "no planned trajectory to compare with", metrics
    if not dp <= max_position_error_mm:
        return False, f"position error {dp:.1f} mm over {max_position_error_mm} mm", metrics
    return True, None, metrics


@predicate
def tracked_joint_space(scene: Scene, max_position_error_mm: float) -> Outcome:
    """The plan's joint-space moves (get ready, back to origin: :mod:`.learner.jointspace`)
    were followed with the comprehensive position error (eq. 11), averaged over both arms and
    every move's samples as §5 averages "at all planned points", under
    ``max_position_error_mm``; the pose error (eq. 12) is reported beside it."""
    n_arms = len(scene.robot.arms)
    runs = [tracking_errors(scene, (k - JOINT_SPACE_KEY) % n_arms, k)
            for k in sorted(scene.tcp_reference) if k >= JOINT_SPACE_KEY]  # fmt: skip
    runs = [r for r in runs if r[2] > 0]
    n = sum(r[2] for r in runs)
    if n == 0:
        return False, "no joint-space move to compare with", {"tracked_samples": 0.0}
    dp = float(sum(r[0] * r[2] for r in runs) / n)
    do = float(sum(r[1] * r[2] for r in runs) / n)
    metrics = {"position_error_mm": dp, "pose_error_deg": do, "tracked_samples": float(n),
               "joint_space_moves": float(len(runs) // n_arms)}  # fmt: skip
    if not dp <= max_position_error_mm:
        return False, f"position error {dp:.2f} mm over {max_position_error_mm} mm", metrics
    return True, None, metrics
