"""Scene composition: a work cell, a robot and a task's objects, compiled once per task.

Composition uses ``dm_control.mjcf`` (robot and objects attached to the cell, names prefixed by
their model name). Per trial nothing is recompiled: :meth:`Scene.reset` sets the object poses
sampled by :mod:`lfd_bench.sim.placement` into ``qpos``. The human's hand used by kinesthetic
demonstrations is a mocap body welded to the gripper; the weld is inactive outside demonstrations.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import mujoco
import numpy as np
from dm_control import mjcf

from lfd_bench._resources import data_dir
from lfd_bench.geometry import Pose, yaw_quat
from lfd_bench.perception.aruco import add_marker
from lfd_bench.sim.placement import particle_lattice
from lfd_bench.sim.robots import RobotSpec, get_robot
from lfd_bench.tasks import ObjectSpec, TaskSpec

HAND_WELD = "human_hand_weld"
SETTLE_S = 0.3
"""Seconds a freshly placed scene runs before a trial starts, so nothing starts in penetration."""


def _load(kind: str, stem: str) -> mjcf.RootElement:
    return mjcf.from_path(str(data_dir("assets") / kind / f"{stem}.xml"))


def attach_robot(arena: mjcf.RootElement, robot: RobotSpec) -> None:
    """Attach the arm with its gripper at the robot's mount pose."""
    arm = _load("robots", robot.arm_file)
    gripper = _load("robots", robot.gripper_file)
    gripper.model = "gripper"
    arm.model = "arm"
    arm.find("site", "attachment_site").attach(gripper)
    mount = arena.worldbody.add(
        "site", name="robot_mount", pos=robot.base_pos, quat=yaw_quat(robot.base_yaw), size=[0.01]
    )
    mount.attach(arm)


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


def _add_hand(arena: mjcf.RootElement) -> None:
    """The synthetic human's hand: a mocap body that pulls the gripper base through a soft weld."""
    arena.worldbody.add("body", name="human_hand", mocap=True, pos=[0, 0, 1.0])
    arena.equality.add(
        "weld",
        name=HAND_WELD,
        body1="human_hand",
        body2="arm/gripper/base",
        relpose=[0, 0, 0, 1, 0, 0, 0],
        active=False,
        solref=[0.02, 1.0],
    )


def compose(task: TaskSpec) -> mjcf.RootElement:
    """Build the MJCF of a task's scene (robot at home, objects at their nominal poses)."""
    arena = _load("scenes", task.scene)
    robot = get_robot(task.robot)
    attach_robot(arena, robot)
    # The base sits on the table top: its and the shoulder's capsules overlap the table by design.
    for body in ("arm/base", "arm/shoulder_link"):
        arena.contact.add("exclude", body1="table", body2=body)
    for obj in task.objects:
        for instance in obj.instances:
            _attach_object(arena, obj, instance)
    _add_hand(arena)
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
        self.arm_qpos = np.array(
            [m.jnt_qposadr[m.joint(f"arm/{j}").id] for j in self.robot.arm_joints]
        )
        self.arm_dof = np.array(
            [m.jnt_dofadr[m.joint(f"arm/{j}").id] for j in self.robot.arm_joints]
        )
        self.arm_act = np.array([m.actuator(f"arm/{j}").id for j in self.robot.arm_joints])
        self.gripper_act = m.actuator("arm/gripper/fingers").id
        self.finger_qpos = np.array(
            [m.jnt_qposadr[m.joint(f"arm/gripper/{s}_finger").id] for s in ("left", "right")]
        )
        self.tcp_site = m.site("arm/gripper/pinch").id
        # From the MJCF, so the numbers live in one place: the fingers' travel added up (85 mm
        # on the 2F-85) and the pinch point seen from the gripper base the person's hand holds.
        fingers = [m.joint(f"arm/gripper/{side}_finger").id for side in ("left", "right")]
        self.stroke = float(m.jnt_range[fingers, 1].sum())
        self.tcp_in_gripper_base = Pose(
            m.site_pos[self.tcp_site].copy(), m.site_quat[self.tcp_site].copy()
        )
        self.gripper_base = m.body("arm/gripper/base").id
        self.hand_mocap = m.body_mocapid[m.body("human_hand").id]
        self.hand_weld = m.equality(HAND_WELD).id
        self.gripper_bodies = self._subtree_bodies(self.gripper_base)
        self.objects: dict[str, BodyHandle] = {}
        for obj in task.objects:
            for name in obj.instances:
                # The free joint sits on the attachment frame, the parent of the object's body.
                body = m.body_parentid[m.body(f"{name}/body").id]
                jnt = m.body_jntadr[body]
                self.objects[name] = BodyHandle(body, m.jnt_qposadr[jnt], m.jnt_dofadr[jnt])
        self.home()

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
        nominal = {o.name: Pose(np.array(o.pos), yaw_quat(0.0)) for o in self.task.rigid_objects}
        self._start(nominal, np.random.default_rng(0))

    def _start(self, placement: dict[str, Pose], rng: np.random.Generator) -> None:
        """Reset the data: robot at home, gripper open, objects placed, particles filled."""
        mujoco.mj_resetData(self.model, self.data)
        self.set_arm(self.robot.home_array)
        self.data.ctrl[self.gripper_act] = self.robot.gripper_open
        for name, pose in placement.items():
            self.set_object_pose(name, pose)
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

    def tcp_pose(self) -> Pose:
        mat = self.data.site_xmat[self.tcp_site].reshape(3, 3)
        return Pose.from_matrix(mat, self.data.site_xpos[self.tcp_site])

    def gripper_opening(self) -> float:
        """Distance between the pad faces (m): the full stroke when open, 0 when closed."""
        return float(self.stroke - self.data.qpos[self.finger_qpos].sum())

    def particle_names(self, obj: str) -> list[str]:
        return self.task.object(obj).instances


@cache
def scene_for(task_id: str) -> Scene:
    """The process-wide scene of a task (compiled once; reset per trial)."""
    from lfd_bench.tasks import get_task

    return Scene(get_task(task_id))
