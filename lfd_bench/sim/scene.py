"""Scene composition: a work cell, a robot and a task's objects, compiled once per task.

Composition uses ``dm_control.mjcf`` (robot and objects attached to the cell, names prefixed by
their model name). Per trial nothing is recompiled: :meth:`Scene.reset` sets the object poses
sampled by :mod:`lfd_bench.sim.placement` into ``qpos``. The human's hand used by kinesthetic
demonstrations is a mocap body welded to the gripper; the weld is inactive outside demonstrations.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, cached_property

import mujoco
import numpy as np
from dm_control import mjcf

from lfd_bench._resources import data_dir
from lfd_bench.geometry import Pose, yaw_quat
from lfd_bench.perception.aruco import add_marker
from lfd_bench.sim.human import ObservedHands, add_observed_hands
from lfd_bench.sim.placement import particle_lattice
from lfd_bench.sim.robots import RobotSpec, get_robot
from lfd_bench.tasks import ObjectSpec, TaskSpec

HAND_WELD = "human_hand_weld"
SETTLE_S = 0.3
"""Seconds a freshly placed scene runs before a trial starts, so nothing starts in penetration."""


def _load(kind: str, stem: str) -> mjcf.RootElement:
    return mjcf.from_path(str(data_dir("assets") / kind / f"{stem}.xml"))


def attach_robot(arena: mjcf.RootElement, robot: RobotSpec) -> None:
    """Attach the robot, a gripper at each arm's wrist, at the robot's mount pose."""
    body = _load("robots", robot.model_file)
    body.model = robot.prefix
    for arm in robot.arms:
        gripper = _load("robots", robot.gripper_file)
        gripper.model = arm.gripper
        body.find("site", arm.mount_site).attach(gripper)
    mount = arena.worldbody.add(
        "site", name="robot_mount", pos=robot.base_pos, quat=yaw_quat(robot.base_yaw), size=[0.01]
    )
    mount.attach(body)


def _attach_object(arena: mjcf.RootElement, obj: ObjectSpec, instance: str) -> None:
    model = _load("objects", obj.asset)
    model.model = instance
    if obj.marker is not None:
        site = model.find("site", "marker")
        add_marker(
            model.find("body", "body"),
            obj.marker.id,
            obj.marker.size,
            pos=site.pos,
            quat=site.quat if site.quat is not None else (1, 0, 0, 0),
        )
    frame = arena.worldbody.attach(model)
    if obj.drag:
        frame.add("joint", type="free", damping=obj.drag)
    else:
        frame.add("freejoint")


def _add_hand(arena: mjcf.RootElement, robot: RobotSpec) -> None:
    """The kinesthetic teacher's hand: a mocap body that pulls the gripper base through a soft
    weld (inactive outside demonstrations)."""
    arena.worldbody.add("body", name="human_hand", mocap=True, pos=[0, 0, 1.0])
    arena.equality.add(
        "weld",
        name=HAND_WELD,
        body1="human_hand",
        body2=robot.gripper_prefix(robot.arms[0].name) + "base",
        relpose=[0, 0, 0, 1, 0, 0, 0],
        active=False,
        solref=[0.02, 1.0],
    )


def compose(task: TaskSpec) -> mjcf.RootElement:
    """Build the MJCF of a task's scene (robot at home, objects at their nominal poses)."""
    arena = _load("scenes", task.scene)
    robot = get_robot(task.robot)
    attach_robot(arena, robot)
    for body in robot.table_excludes:
        arena.contact.add("exclude", body1="table", body2=f"{robot.prefix}/{body}")
    for obj in task.objects:
        for instance in obj.instances:
            _attach_object(arena, obj, instance)
    if task.demonstration == "kinesthetic":
        _add_hand(arena, robot)
    else:
        add_observed_hands(arena, [o.name for o in task.rigid_objects])
    return arena


@dataclass(frozen=True)
class BodyHandle:
    """Addresses of one free body in the compiled model."""

    body: int
    qpos: int
    dof: int


class Scene:
    """A compiled task scene plus the addresses every stage needs.

    One Scene per task per process; trials reuse it through :meth:`reset`.
    """

    def __init__(self, task: TaskSpec) -> None:
        self.task = task
        self.robot = get_robot(task.robot)
        root = compose(task)
        self.model = mujoco.MjModel.from_xml_string(root.to_xml_string(), assets=root.get_assets())
        self.data = mujoco.MjData(self.model)
        m = self.model
        robot = self.robot
        joints = [m.joint(name).id for name in robot.joint_names]
        self.arm_qpos = m.jnt_qposadr[joints]
        self.arm_dof = m.jnt_dofadr[joints]
        self.arm_act = np.array([m.actuator(name).id for name in robot.joint_names])
        self.fixed_qpos = np.array(
            [m.jnt_qposadr[m.joint(f"{robot.prefix}/{j}").id] for j, _ in robot.fixed], dtype=int
        )
        self.fixed_act = np.array(
            [m.actuator(f"{robot.prefix}/{j}").id for j, _ in robot.fixed], dtype=int
        )
        self.fixed_values = np.array([v for _, v in robot.fixed])
        prefixes = [robot.gripper_prefix(a.name) for a in robot.arms]
        self.gripper_acts = np.array([m.actuator(f"{p}fingers").id for p in prefixes])
        self.tcp_sites = np.array([m.site(f"{p}pinch").id for p in prefixes])
        self.gripper_roots = np.array([self._root_body(p) for p in prefixes])
        # The first arm's, for single-arm code (kinesthetic teaching, the gymnasium env).
        self.gripper_act = int(self.gripper_acts[0])
        self.tcp_site = int(self.tcp_sites[0])
        self.gripper_base = int(self.gripper_roots[0])
        self.finger_qpos_of = [
            np.array([m.jnt_qposadr[m.joint(f"{p}{s}_finger").id] for s in ("left", "right")])
            for p in prefixes
        ]
        self.finger_qpos = self.finger_qpos_of[0]
        # From the MJCF, so the numbers live in one place: the fingers' travel added up (85 mm
        # on the 2F-85) and the pinch point seen from the gripper base the person's hand holds.
        fingers = [m.joint(f"{prefixes[0]}{side}_finger").id for side in ("left", "right")]
        self.stroke = float(m.jnt_range[fingers, 1].sum())
        self.tcp_in_gripper_base = Pose(
            m.site_pos[self.tcp_site].copy(), m.site_quat[self.tcp_site].copy()
        )
        self.gripper_bodies_of = {
            a.name: self._subtree_bodies(int(root))
            for a, root in zip(robot.arms, self.gripper_roots, strict=True)
        }
        self.gripper_bodies = np.concatenate(list(self.gripper_bodies_of.values()))
        if task.demonstration == "kinesthetic":
            self.hand_mocap = m.body_mocapid[m.body("human_hand").id]
            self.hand_weld = m.equality(HAND_WELD).id
            self.hands: ObservedHands | None = None
        else:
            self.hands = ObservedHands(m, [o.name for o in task.rigid_objects])
        self.objects: dict[str, BodyHandle] = {}
        for obj in task.objects:
            for name in obj.instances:
                # The free joint sits on the attachment frame, the parent of the object's body.
                body = m.body_parentid[m.body(f"{name}/body").id]
                jnt = m.body_jntadr[body]
                self.objects[name] = BodyHandle(body, m.jnt_qposadr[jnt], m.jnt_dofadr[jnt])
        self.start_poses: dict[str, Pose] = {}
        self.peak_height: dict[str, float] = {}
        self.home()

    def _root_body(self, prefix: str) -> int:
        """The gripper's root body: the one of its bodies whose parent is not one of them."""
        m = self.model
        for b in range(m.nbody):
            if m.body(b).name.startswith(prefix):
                parent = m.body_parentid[b]
                if not m.body(parent).name.startswith(prefix):
                    return b
        raise ValueError(f"no body named {prefix}*")

    def _subtree_bodies(self, root: int) -> np.ndarray:
        m = self.model
        bodies = [b for b in range(m.nbody) if self._is_descendant(b, root)]
        return np.array(bodies)

    def _is_descendant(self, body: int, root: int) -> bool:
        while body != 0:
            if body == root:
                return True
            body = self.model.body_parentid[body]
        return root == 0

    def home(self) -> None:
        """Robot at home with the gripper open, objects at their nominal poses, at rest."""
        nominal = {
            o.name: Pose(np.array(o.pos), yaw_quat(0.0))
            for o in self.task.rigid_objects
            if o.rests_in is None
        }
        self._start(nominal, np.random.default_rng(0))

    def _start(self, placement: dict[str, Pose], rng: np.random.Generator) -> None:
        """Reset the data: robot at home, gripper open, objects placed, particles filled."""
        mujoco.mj_resetData(self.model, self.data)
        self.set_arm(self.robot.home_array)
        self.data.qpos[self.fixed_qpos] = self.fixed_values
        self.data.ctrl[self.fixed_act] = self.fixed_values
        self.data.ctrl[self.gripper_acts] = self.robot.gripper_open
        if self.hands is not None:
            self.hands.park(self.data)
        for name, pose in placement.items():
            self.set_object_pose(name, pose)
        for obj in self.task.rigid_objects:
            if obj.rests_in is not None:
                self.set_object_pose(obj.name, self.nest_pose(placement[obj.rests_in]))
        for obj in self.task.objects:
            if obj.is_particles:
                self._fill(obj, placement[obj.fill], rng)
        mujoco.mj_forward(self.model, self.data)

    def reset(self, placement: dict[str, Pose], rng: np.random.Generator) -> None:
        """Start a trial or demonstration: robot at home, objects where ``placement`` says.

        Particles are laid inside the container they fill and the scene is settled for 0.3 s so
        nothing starts in penetration.
        """
        self._start(placement, rng)
        mujoco.mj_step(self.model, self.data, nstep=self.settle_steps)
        self.data.time = 0.0
        self.start_poses = {o.name: self.object_pose(o.name) for o in self.task.rigid_objects}
        """Where each object stood when the trial started (after settling)."""
        self.peak_height = {n: float(p.pos[2]) for n, p in self.start_poses.items()}
        """Highest each object has been since the start (updated by the executor's trace)."""

    @property
    def settle_steps(self) -> int:
        return int(round(SETTLE_S / self.model.opt.timestep))

    @property
    def servo_lag(self) -> np.ndarray:
        """kv / kp of each arm servo (s): how far behind a PD servo trails a moving set-point,
        and so the velocity feed-forward that cancels it."""
        m = self.model
        return -m.actuator_biasprm[self.arm_act, 2] / m.actuator_gainprm[self.arm_act, 0]

    def _fill(self, obj: ObjectSpec, container_pose: Pose, rng: np.random.Generator) -> None:
        m = self.model
        inside = m.site(f"{obj.fill}/inside").id
        drops = obj.instances
        radius = float(m.geom_size[m.body_geomadr[m.body(f"{drops[0]}/body").id]][0])
        inner_r = float(m.site_size[inside][0])
        floor = float(m.site_pos[inside][2] - m.site_size[inside][1])
        local = particle_lattice(obj.count, radius, inner_r, floor, rng)
        for i, point in enumerate(local):
            self.set_object_pose(
                drops[i],
                Pose(container_pose.transform_point(point), np.array([1.0, 0, 0, 0])),
            )

    @cached_property
    def table_z(self) -> float:
        """Height of the table top: the highest face of the ``table`` body's geoms."""
        m = self.model
        table = m.body("table").id
        geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == table]
        return float(max(m.geom_pos[g][2] + m.geom_size[g][2] for g in geoms))

    def nest_pose(self, container: Pose, name: str | None = None) -> Pose:
        """Where an object nested in a container at ``container`` sits (its ``nest`` site)."""
        obj = name or next(o.rests_in for o in self.task.rigid_objects if o.rests_in)
        site = self.model.site(f"{obj}/nest").id
        return container @ Pose(self.model.site_pos[site].copy(), self.model.site_quat[site].copy())

    def set_arm(self, q: np.ndarray) -> None:
        self.data.qpos[self.arm_qpos] = q
        self.data.qvel[self.arm_dof] = 0.0
        self.data.ctrl[self.arm_act] = q

    def arm_q(self) -> np.ndarray:
        return self.data.qpos[self.arm_qpos].copy()

    def set_object_pose(self, name: str, pose: Pose) -> None:
        h = self.objects[name]
        self.data.qpos[h.qpos : h.qpos + 3] = pose.pos
        self.data.qpos[h.qpos + 3 : h.qpos + 7] = pose.quat
        self.data.qvel[h.dof : h.dof + 6] = 0.0

    def object_pose(self, name: str) -> Pose:
        h = self.objects[name]
        return Pose(
            self.data.qpos[h.qpos : h.qpos + 3].copy(),
            self.data.qpos[h.qpos + 3 : h.qpos + 7].copy(),
        )

    def tcp_pose(self, arm: int = 0) -> Pose:
        """Pinch-point pose of an arm's gripper (arm index in the robot's ``arms``)."""
        site = self.tcp_sites[arm]
        mat = self.data.site_xmat[site].reshape(3, 3)
        return Pose.from_matrix(mat, self.data.site_xpos[site])

    def gripper_opening(self, arm: int = 0) -> float:
        """Distance between an arm's pad faces (m): the full stroke when open, 0 when closed."""
        return float(self.stroke - self.data.qpos[self.finger_qpos_of[arm]].sum())

    def particle_names(self, obj: str) -> list[str]:
        return self.task.object(obj).instances


@cache
def scene_for(task_id: str) -> Scene:
    """The process-wide scene of a task (compiled once; reset per trial)."""
    from lfd_bench.tasks import get_task

    return Scene(get_task(task_id))
