"""Grasp physics under scripted plans (no learner): what is held stays held, water stays put.

Each test puts a task scene in a known start state, plans with the arm's IK and runs the plan
with the benchmark's :class:`~lfd_bench.sim.executor.Executor`. The shake test of docs/design.md §6:
after lifting 15 cm the TCP shakes ±5 cm along y at 2 Hz for 2 s (peak acceleration ~0.8 g);
the object must not move in the gripper by more than 5 mm. Two negative controls show the
measurement can fail: an open gripper lifts nothing, and a grip just strong enough to lift the
block (but not to hold it at 0.8 g sideways) loses it in the shake.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

from dataclasses import dataclass  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from lfd_bench.evaluation.success import inside_site  # noqa: E402
from lfd_bench.geometry import Pose, yaw_quat  # noqa: E402
from lfd_bench.planning.cartesian import interpolate  # noqa: E402
from lfd_bench.planning.ik import robot_ik  # noqa: E402
from lfd_bench.planning.plan import ArmSegment, GuardedSegment, HandSegment, Plan  # noqa: E402
from lfd_bench.sim.executor import Executor  # noqa: E402
from lfd_bench.sim.placement import sample_placement  # noqa: E402
from lfd_bench.sim.scene import Scene, scene_for  # noqa: E402

PICK = "kinesthetic/pick-place-block-v1"
POUR = "kinesthetic/pour-water-v1"

LIFT_M = 0.15
SHAKE_AMPLITUDE_M = 0.05
SHAKE_HZ = 2.0
SHAKE_S = 2.0
SHAKE_RATE_HZ = 100.0  # IK samples along the shake
MAX_SLIP_M = 0.005
REST_S = 2.0

BLOCK_POSE = Pose(np.array([0.50, 0.10, 0.02]), yaw_quat(0.4))  # inside the task's range
TOP_GRASP_OFFSET = (0.0, 0.0, 0.005)  # TCP 5 mm above the block's centre
TOP_PRE_GRASP = (0.0, 0.0, 0.125)
SIDE_GRASP_OFFSET = (0.0, 0.0, 0.10)  # pour-water-v1.toml: bottle frame, pos [0, 0, 0.10]
SIDE_PRE_GRASP = (-0.13, 0.0, 0.10)


def euler_quat(euler_deg: tuple[float, float, float]) -> np.ndarray:
    """(w, x, y, z) of intrinsic XYZ Euler angles in degrees, as the demonstrator scripts use."""
    x, y, z, w = Rotation.from_euler("XYZ", euler_deg, degrees=True).as_quat()
    return np.array([w, x, y, z])


TOP_GRASP = euler_quat((180.0, 0.0, 0.0))  # tool z down, fingers close along the block's x
SIDE_GRASP = euler_quat((0.0, 90.0, -90.0))  # tool z along +x, fingers close along y


def smooth_move(q0: np.ndarray, q1: np.ndarray, duration: float, name: str = "move") -> ArmSegment:
    """Joint-space move with a cosine speed profile (at rest at both ends)."""
    t = np.linspace(0.0, duration, 40)
    u = 0.5 - 0.5 * np.cos(np.pi * t / duration)
    return ArmSegment(name, t, q0 + u[:, None] * (q1 - q0))


def shake_segment(center: Pose, q_init: np.ndarray) -> ArmSegment:
    """±A along world y at f Hz: ease out to -A, y = -A cos(2 pi f t) for SHAKE_S, ease back.

    Starting and ending the oscillation at an extreme keeps the set-point at rest at both ends,
    so the shake is the only violent part.
    """
    ease = 0.5
    t_ease = np.linspace(0.0, ease, 26)
    t_osc = np.arange(1, int(SHAKE_S * SHAKE_RATE_HZ) + 1) / SHAKE_RATE_HZ
    y_out = -SHAKE_AMPLITUDE_M * (0.5 - 0.5 * np.cos(np.pi * t_ease / ease))
    y_osc = -SHAKE_AMPLITUDE_M * np.cos(2 * np.pi * SHAKE_HZ * t_osc)
    y_back = y_out[::-1][1:]
    t = np.concatenate([t_ease, ease + t_osc, ease + SHAKE_S + t_ease[1:]])
    y = np.concatenate([y_out, y_osc, y_back])
    targets = [Pose(center.pos + np.array([0.0, dy, 0.0]), center.quat) for dy in y]
    return ArmSegment("shake", t, robot_ik("ur5_2f85").solve_path(targets, q_init))


def hold(posture: str) -> HandSegment:
    """A zero-length gripper segment ending a plan: the arm then holds the last set-point.

    Without it the executor's settling period keeps the velocity feed-forward of the last arm
    sample in ``ctrl``, an offset of (kv/kp) * qd_end (see the report on executor.py).
    """
    return HandSegment("hold", posture, 0.0)


class RecordingExecutor(Executor):
    """The executor, also recording the object's position in the TCP frame at every step."""

    def __init__(self, scene: Scene, obj: str) -> None:
        super().__init__(scene)
        self.obj = obj
        self.rel: list[np.ndarray] = []

    def _step(self, trace, *command) -> None:
        super()._step(trace, *command)
        self.rel.append(object_in_tcp(self.scene, self.obj))


def object_in_tcp(scene: Scene, obj: str) -> np.ndarray:
    return scene.tcp_pose().inverse().transform_point(scene.object_pose(obj).pos)


@dataclass
class GraspRun:
    held_at: np.ndarray  # object in the TCP frame once the gripper has closed, on the table
    after_lift: np.ndarray
    shake_slip: float  # largest distance from ``held_at`` during the shake (no shake: after lift)
    opening: float  # pad gap once closed (m)
    lifted_pose: Pose
    final_pose: Pose


def grasp_lift_shake(
    scene: Scene, obj: str, frame: Pose, offset, pre_grasp, grasp_quat, close: str, shake: bool
) -> GraspRun:
    """Approach, grasp at ``frame`` * offset, close to ``close``, lift LIFT_M, optionally shake."""
    ik = robot_ik(scene.robot.name)
    q_home = scene.arm_q()
    grasp = Pose(frame.transform_point(offset), (frame @ Pose(np.zeros(3), grasp_quat)).quat)
    pre = Pose(frame.transform_point(pre_grasp), grasp.quat)
    lift = Pose(grasp.pos + np.array([0.0, 0.0, LIFT_M]), grasp.quat)
    q_pre = ik.solve(pre, q_home)
    q_grasp = ik.solve(grasp, q_pre)
    q_lift = ik.solve(lift, q_grasp)

    executor = RecordingExecutor(scene, obj)
    executor.run(
        Plan(
            (
                smooth_move(q_home, q_pre, 3.0, "approach"),
                smooth_move(q_pre, q_grasp, 1.5, "descend"),
                HandSegment("grip", close, 1.0),
            )
        )
    )
    held_at = object_in_tcp(scene, obj)
    opening = scene.gripper_opening()
    executor.run(Plan((smooth_move(q_grasp, q_lift, 1.5, "lift"), hold(close))))
    after_lift = object_in_tcp(scene, obj)
    lifted_pose = scene.object_pose(obj)
    slip = float(np.linalg.norm(after_lift - held_at))
    if shake:
        executor.rel.clear()
        executor.run(Plan((shake_segment(lift, q_lift), hold(close))))
        assert len(executor.rel) > 1000, "RecordingExecutor no longer sees the executor's steps"
        slip = float(np.max(np.linalg.norm(np.asarray(executor.rel) - held_at, axis=1)))
        # The shake must have happened: the TCP ends back at the lift pose, at rest.
        np.testing.assert_allclose(scene.tcp_pose().pos, lift.pos, atol=3e-3)
    return GraspRun(held_at, after_lift, slip, opening, lifted_pose, scene.object_pose(obj))


def reset_pick(seed: int = 0) -> Scene:
    scene = scene_for(PICK)
    rng = np.random.default_rng(seed)
    placement = sample_placement(scene.task, rng)
    placement["block"] = BLOCK_POSE
    scene.reset(placement, rng)
    return scene


def reset_pour(seed: int = 0) -> Scene:
    scene = scene_for(POUR)
    rng = np.random.default_rng(seed)
    scene.reset(sample_placement(scene.task, rng), rng)
    return scene


def water_inside(scene: Scene, container: str) -> int:
    site = f"{container}/inside"
    return sum(
        inside_site(scene, site, scene.object_pose(n).pos) for n in scene.particle_names("water")
    )


def _no_warnings(scene: Scene) -> None:
    d = scene.data
    assert all(d.warning[i].number == 0 for i in range(len(d.warning)))


def _top_grasp(close: str, shake: bool) -> tuple[Scene, GraspRun]:
    scene = reset_pick()
    block = scene.object_pose("block")
    run = grasp_lift_shake(
        scene, "block", block, TOP_GRASP_OFFSET, TOP_PRE_GRASP, TOP_GRASP, close, shake
    )
    return scene, run


def test_block_top_grasp_survives_shake() -> None:
    scene, run = _top_grasp(close="closed", shake=True)
    _no_warnings(scene)
    # Closed across two opposite faces of the 4 cm cube (not its 5.7 cm diagonal, not empty).
    assert run.opening == pytest.approx(0.04, abs=2e-3)
    # Grasped where planned: the block's centre between the pads, 5 mm below the TCP (less the
    # ~2.4 mm the arm sags at this reach under the gripper, which is not gravity-compensated).
    np.testing.assert_allclose(run.held_at, [0.0, 0.0, 0.005], atol=3e-3)
    assert run.lifted_pose.pos[2] > BLOCK_POSE.pos[2] + LIFT_M - 0.01, "block was not lifted"
    assert run.shake_slip < MAX_SLIP_M, f"block moved {run.shake_slip * 1000:.1f} mm in the gripper"


def test_open_gripper_lifts_nothing() -> None:
    """Negative control: the measurement of the shake test fails when nothing holds the block."""
    scene, run = _top_grasp(close="open", shake=False)
    assert run.opening > 0.08, "the gripper should have stayed open"
    # The block never left the table ...
    assert run.lifted_pose.pos[2] == pytest.approx(BLOCK_POSE.pos[2], abs=1e-3)
    np.testing.assert_allclose(run.lifted_pose.pos[:2], BLOCK_POSE.pos[:2], atol=5e-3)
    # ... so in the TCP frame it fell behind by the whole lift, far over the slip limit.
    assert run.shake_slip > LIFT_M - 0.01 > MAX_SLIP_M


def test_bottle_side_grasp_survives_shake_and_keeps_water() -> None:
    scene = reset_pour()
    n_water = scene.task.object("water").count
    assert water_inside(scene, "bottle") == n_water
    bottle = scene.object_pose("bottle")
    frame = Pose(bottle.pos, np.array([1.0, 0.0, 0.0, 0.0]))  # a cylinder: world-aligned frame
    run = grasp_lift_shake(
        scene,
        "bottle",
        frame,
        SIDE_GRASP_OFFSET,
        SIDE_PRE_GRASP,
        SIDE_GRASP,
        "closed",
        shake=True,
    )
    _no_warnings(scene)
    assert 0.060 < run.opening < 0.075, f"pads {run.opening * 1000:.1f} mm apart: not on the bottle"
    assert run.lifted_pose.pos[2] > LIFT_M - 0.01, "bottle was not lifted"
    assert run.shake_slip < MAX_SLIP_M, (
        f"bottle moved {run.shake_slip * 1000:.1f} mm in the gripper"
    )
    up = run.final_pose.rotation[:, 2]
    assert up[2] > np.cos(np.radians(5.0)), f"bottle tilted in the gripper: z axis {up}"
    assert water_inside(scene, "bottle") == n_water, "water left the upright bottle in the shake"


def test_water_stays_in_resting_bottle() -> None:
    scene = reset_pour(seed=3)
    m, d = scene.model, scene.data
    mujoco.mj_step(m, d, nstep=int(round(REST_S / m.opt.timestep)))
    _no_warnings(scene)
    assert np.isfinite(d.qpos).all()
    assert water_inside(scene, "bottle") == scene.task.object("water").count
    assert water_inside(scene, "glass") == 0
    # The containment check itself can say no: a point just above the mouth is outside.
    mouth = d.site_xpos[m.site("bottle/mouth").id]
    assert not inside_site(scene, "bottle/inside", mouth + np.array([0.0, 0.0, 0.01]))
    speeds = [
        np.linalg.norm(d.qvel[scene.objects[n].dof :][:3]) for n in scene.particle_names("water")
    ]
    assert max(speeds) < 0.05, "water still sloshing after 2 s at rest"


def test_weak_grip_holds_the_lift_but_not_the_shake() -> None:
    """Second negative control: the shake finds a grasp that a plain lift does not.

    Coulomb: two pads hold the block while 2 mu F_pad > m |a - g|. A grip of 1.2 m g / mu in
    total (both pads) carries the block statically, but the shake's peak lateral acceleration
    (A (2 pi f)^2 = 0.8 g) needs sqrt(1 + 0.8^2) = 1.28 m g / mu.
    """
    scene = scene_for(PICK)
    m = scene.model
    pads = [
        g for g in range(m.ngeom) if m.geom_bodyid[g] in scene.gripper_bodies and m.geom_priority[g]
    ]
    mu = float(m.geom_friction[pads, 0].min())
    mass = float(m.body_subtreemass[scene.objects["block"].body])
    # The actuator drives a tendon with coefficient 0.5 per finger: each pad gets half its force.
    pad_force = 0.6 * mass * -m.opt.gravity[2] / mu
    saved = m.actuator_forcerange[scene.hand_acts[0, 0]].copy()
    m.actuator_forcerange[scene.hand_acts[0, 0]] = [-2 * pad_force, 2 * pad_force]
    try:
        _, run = _top_grasp(close="closed", shake=True)
    finally:
        m.actuator_forcerange[scene.hand_acts[0, 0]] = saved
    assert np.linalg.norm(run.after_lift - run.held_at) < MAX_SLIP_M, "weak grip lost the lift"
    assert run.lifted_pose.pos[2] > BLOCK_POSE.pos[2] + LIFT_M - 0.01
    assert run.shake_slip > MAX_SLIP_M, "the shake did not shake loose a marginal grasp"


def _lower_held_block(guarded: bool) -> tuple[Scene, list, np.ndarray]:
    """Hold the block 15 cm up, then plan the TCP straight down to 3 cm *below* the table top:
    only the wrist force/torque sensor can end the move at contact."""
    scene, _ = _top_grasp(close="closed", shake=False)
    tcp, q = scene.tcp_pose(), scene.arm_q()
    free = scene.sensor("wrist_force")
    down = Pose(tcp.pos - np.array([0.0, 0.0, LIFT_M + 0.03]), tcp.quat)
    path = robot_ik(scene.robot.name).solve_path(interpolate(tcp, down, 0.005, 0.1), q)
    t = np.linspace(0.0, 3.0, len(path))
    if guarded:
        lower = GuardedSegment("lower", t, path, "wrist_force", (0.0, 0.0, 1.0), threshold=5.0)
    else:
        lower = ArmSegment("lower", t, path)
    trace = Executor(scene).run(Plan((lower, hold("closed"))))
    return scene, trace.guard_stops, scene.sensor("wrist_force") - free


def test_guarded_move_stops_at_contact_with_the_table():
    """A guarded move on the UR5's wrist F/T sensor: lowering a held block onto the table stops
    within a few millimetres of contact, pressing lightly; the same path unguarded drives the
    block into the table with a large force (so the guard, not the path, stopped it)."""
    scene, stops, pressing = _lower_held_block(guarded=True)
    _no_warnings(scene)
    assert [name for name, _ in stops] == ["lower"], "the guard never fired"
    gap = scene.object_pose("block").pos[2] - 0.02 - scene.table_z  # block half height 2 cm
    assert -0.001 < gap < 0.003, f"block bottom {gap * 1000:.1f} mm from the table at the stop"
    assert np.linalg.norm(pressing) < 10.0, f"still pressing with {pressing} N after the stop"
    _, stops, pressing = _lower_held_block(guarded=False)
    assert not stops
    assert np.linalg.norm(pressing) > 50.0, "the unguarded path should press hard"
