"""Scene composition: a work cell, a robot and a task's objects, compiled once per task.

Composition uses ``dm_control.mjcf`` (robot and objects attached to the cell, names prefixed by
their model name). Per trial nothing is recompiled: :meth:`Scene.reset` sets the object poses
sampled by :mod:`lfd_bench.sim.placement` into ``qpos``. What the task's demonstrator needs in the
scene (a teacher's hand welded to the gripper, a filmed person's hands) is added by that
demonstrator (:mod:`lfd_bench.demo.demonstrators`); the scene only asks the registry.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np
from dm_control import mjcf

from lfd_bench._resources import data_dir
from lfd_bench.exceptions import UnknownNameError
from lfd_bench.geometry import Pose, yaw_quat
from lfd_bench.sim.bodies import prefixed_root, subtree_mask
from lfd_bench.sim.markers import add_marker
from lfd_bench.sim.placement import BASE_KEY, fixture_key, particle_lattice
from lfd_bench.sim.robots import RobotSpec, get_robot
from lfd_bench.sim.servo import IntegralAction
from lfd_bench.tasks import ObjectSpec, TaskSpec

if TYPE_CHECKING:
    from lfd_bench.demo.demonstrators import Demonstrator


def get_demonstrator(name: str) -> Demonstrator:
    from lfd_bench.demo.demonstrators import get_demonstrator as lookup

    return lookup(name)


SETTLE_S = 0.3
"""Seconds a freshly placed scene runs before a trial starts, so nothing starts in penetration."""


def asset_path(kind: str, stem: str) -> Path:
    """``assets/<kind>/<stem>.xml``: the shipped assets first, then each suite's own
    ``assets_dir`` (a suite from another package ships its robots, objects and scenes there)."""
    from lfd_bench.suites import suite_asset_dirs

    roots = [data_dir("assets"), *suite_asset_dirs()]
    for root in roots:
        path = root / kind / f"{stem}.xml"
        if path.is_file():
            return path
    known = sorted({p.stem for root in roots for p in (root / kind).glob("*.xml")})
    raise UnknownNameError(f"{kind.rstrip('s')} asset", stem, known)


def _load(kind: str, stem: str) -> mjcf.RootElement:
    return mjcf.from_path(str(asset_path(kind, stem)))


def attach_robot(arena: mjcf.RootElement, robot: RobotSpec) -> None:
    """Attach the robot, its hand at each arm's wrist, its sensors, at the robot's mount pose.

    A mobile base's planar joints (and their position servos) go on the attachment frame, so the
    whole robot moves on them (named ``<prefix>/base_x/`` ... in the composed model, their servos
    ``<prefix>_base_x`` ...).
    """
    body = _load("robots", robot.model_file)
    body.model = robot.prefix
    hands = {}
    for arm in robot.arms:
        hand = _load("robots", robot.hand.model_file)
        hand.model = arm.gripper
        body.find("site", arm.mount_site).attach(hand)
        hands[arm.name] = hand
    for sensor in robot.sensors:
        if sensor.hand_site is not None:
            owner, site = hands[robot.sensor_arm(sensor)], sensor.hand_site
        else:
            owner, site = body, sensor.site
        owner.sensor.add(sensor.kind, name=sensor.name, site=owner.find("site", site))
    mount = arena.worldbody.add(
        "site", name="robot_mount", pos=robot.base_pos, quat=yaw_quat(robot.base_yaw), size=[0.01]
    )
    frame = mount.attach(body)
    if robot.base is not None:
        axes = {"base_x": ("slide", (1, 0, 0)), "base_y": ("slide", (0, 1, 0)),
                "base_yaw": ("hinge", (0, 0, 1))}  # fmt: skip
        for joint in robot.base.joints:
            kind, axis = axes[joint]
            element = frame.add("joint", name=joint, type=kind, axis=axis)
            kp, kv = robot.base.gains(joint)
            arena.actuator.add(
                "position", name=f"{robot.prefix}_{joint}", joint=element, kp=kp, kv=kv,
                ctrlrange=robot.base.ctrlrange(joint),
            )  # fmt: skip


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
    get_demonstrator(task.demonstrator).add_to_scene(arena, task, robot)
    return arena


@dataclass(frozen=True)
class GraspRecord:
    """One closing of a hand during a trial, recorded when the close finished.

    Success predicates read these to tell an object the robot *grasped* from one it only pushed
    or never touched (a cup that happens to stand where it belongs was not placed there).
    """

    arm: int
    """Index of the hand's arm in the robot's ``arms`` (a demonstrator's hand: same sides)."""
    t: float
    """Simulation time of the record (s)."""
    tcp: Pose
    """The hand's TCP pose; its z axis points from the palm along the fingers (Menagerie's
    ``pinch`` convention), the direction the hand approached from."""
    objects: tuple[str, ...]
    """Objects whose geoms the hand's geoms touched then."""

    @property
    def approach_elevation_deg(self) -> float:
        """Angle (deg) of the approach axis below the horizontal: 90 for a hand pointing straight
        down (a grasp from above), 0 for a level one (a grasp from the side)."""
        z = self.tcp.rotation[:, 2]
        return float(np.degrees(np.arcsin(np.clip(-z[2], -1.0, 1.0))))


def point_in_site(model: mujoco.MjModel, data: mujoco.MjData, site: int, point: np.ndarray) -> bool:
    """Is ``point`` inside a box or cylinder site (a container's inner volume)?"""
    local = data.site_xmat[site].reshape(3, 3).T @ (point - data.site_xpos[site])
    size = model.site_size[site]
    if model.site_type[site] == mujoco.mjtGeom.mjGEOM_CYLINDER:
        return bool(np.hypot(local[0], local[1]) <= size[0] and abs(local[2]) <= size[1])
    return bool(np.all(np.abs(local) <= size))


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
        self.arm_act = np.array([m.actuator(name).id for name in robot.actuator_names])
        self.fixed_qpos = np.array(
            [m.jnt_qposadr[m.joint(f"{robot.prefix}/{j}").id] for j, _ in robot.fixed], dtype=int
        )
        self.fixed_act = np.array(
            [m.actuator(f"{robot.prefix}/{j}").id for j, _ in robot.fixed], dtype=int
        )
        self.fixed_values = np.array([v for _, v in robot.fixed])
        prefixes = [robot.gripper_prefix(a.name) for a in robot.arms]
        hand = robot.hand
        # One row per arm: the hand's actuators, the joints its opening is measured on.
        self.hand_acts = np.array(
            [[m.actuator(f"{p}{a}").id for a in hand.actuators] for p in prefixes], dtype=int
        )
        self._hand_forcerange = m.actuator_forcerange[self.hand_acts].copy()
        """The hands' MJCF force ranges (per arm, per actuator): a posture with its own limits
        (:attr:`HandSpec.posture_force_limits`) sets them while commanded."""
        self.tcp_sites = np.array([m.site(f"{p}{hand.tcp_site}").id for p in prefixes])
        self.gripper_roots = np.array([prefixed_root(m, p) for p in prefixes])
        # The first arm's, for single-arm code (kinesthetic teaching, the gymnasium env).
        self.tcp_site = int(self.tcp_sites[0])
        self.gripper_base = int(self.gripper_roots[0])
        self.opening_qpos_of = [
            np.array([m.jnt_qposadr[m.joint(f"{p}{j}").id] for j in hand.opening_joints])
            for p in prefixes
        ]
        # From the MJCF, so the numbers live in one place: the jaws' travel added up (85 mm
        # on the 2F-85) and the pinch point seen from the hand's base.
        jaws = [m.joint(f"{prefixes[0]}{j}").id for j in hand.opening_joints]
        self.stroke = float(m.jnt_range[jaws, 1].sum())
        self.tcp_in_gripper_base = Pose(
            m.site_pos[self.tcp_site].copy(), m.site_quat[self.tcp_site].copy()
        )
        self.gripper_bodies_of = {
            a.name: np.flatnonzero(subtree_mask(m, int(root)))
            for a, root in zip(robot.arms, self.gripper_roots, strict=True)
        }
        self.gripper_bodies = np.concatenate(list(self.gripper_bodies_of.values()))
        self.sensors = self._sensor_addresses()
        """Sensor name (as the robot spec names it) -> (sensor id, slice of ``data.sensordata``)."""
        self.demonstrator = get_demonstrator(task.demonstrator)
        self.human: Any = self.demonstrator.bind(self)
        """What the demonstrator added to the scene, as it addresses it (mocap hands, welds)."""
        self.objects: dict[str, BodyHandle] = {}
        for obj in task.objects:
            for name in obj.instances:
                # The free joint sits on the attachment frame, the parent of the object's body.
                body = m.body_parentid[m.body(f"{name}/body").id]
                jnt = m.body_jntadr[body]
                self.objects[name] = BodyHandle(body, m.jnt_qposadr[jnt], m.jnt_dofadr[jnt])
        # Which arm (index) each body belongs to: an arm's links from its first joint's body down,
        # its hand included; -1 for every other body. Arm-arm contact is read through this.
        self.body_arm = np.full(m.nbody, -1, dtype=int)
        for i, arm in enumerate(robot.arms):
            first = m.jnt_bodyid[m.joint(f"{robot.prefix}/{arm.joints[0]}").id]
            self.body_arm[np.flatnonzero(subtree_mask(m, int(first)))] = i
        self.geom_arm = self.body_arm[m.geom_bodyid]
        # The robot's bodies (platform, arm, head, hands) and its hands' alone, for the
        # contact log (robot-furniture collisions; impacts on objects from anything else).
        self.robot_body = np.zeros(m.nbody, dtype=bool)
        robot_root = prefixed_root(m, robot.prefix + "/")
        self.robot_body[np.flatnonzero(subtree_mask(m, robot_root))] = True
        self.hand_body = np.zeros(m.nbody, dtype=bool)
        self.hand_body[self.gripper_bodies] = True
        self.geom_object = np.full(m.ngeom, -1, dtype=int)
        """Index into :attr:`rigid_names` of the object each geom belongs to, -1 for others."""
        self.rigid_names = [o.name for o in task.rigid_objects]
        from lfd_bench.evaluation import success  # it imports this module

        self.logs_contacts = success.wants_contacts(task.success)
        """Log what touched what at every trace sample only where the task's predicate judges it
        (:func:`~lfd_bench.evaluation.success.judges_contacts`): the log is a Python loop over
        the contacts, which every other task would pay for nothing."""
        self.logs_impacts = success.wants_impacts(task.success)
        """Log the contact forces on the objects at every physics step (the predicate judges
        impacts, :func:`~lfd_bench.evaluation.success.per_step_impacts`)."""
        for i, name in enumerate(self.rigid_names):
            self.geom_object[m.geom_bodyid == m.body(f"{name}/body").id] = i
        # Objects with an ``inside`` site are containers; visits are sampled for each of them.
        self.container_sites = {
            name: m.site(f"{name}/inside").id
            for name in self.rigid_names
            if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{name}/inside") >= 0
        }
        # Fixtures (scene bodies the task moves per trial): their pose in the scene file.
        self.fixture_bodies = {f.body: m.body(f.body).id for f in task.fixtures}
        for body, bid in self.fixture_bodies.items():
            if m.body_jntnum[bid] or m.body_parentid[bid] != 0:
                raise ValueError(f"fixture {body!r} must be a body of the world without joints")
        self._fixture_nominal = {
            b: Pose(m.body_pos[i].copy(), m.body_quat[i].copy())
            for b, i in self.fixture_bodies.items()
        }
        self.start_poses: dict[str, Pose] = {}
        self.peak_height: dict[str, float] = {}
        self._clear_log()
        self.home()

    def _sensor_addresses(self) -> dict[str, tuple[int, slice]]:
        m, robot, out = self.model, self.robot, {}
        for sensor in robot.sensors:
            sid = m.sensor(robot.sensor_name(sensor)).id
            adr = int(m.sensor_adr[sid])
            out[sensor.name] = (int(sid), slice(adr, adr + int(m.sensor_dim[sid])))
        return out

    def sensor(self, name: str) -> np.ndarray:
        """A sensor's current reading (a copy); a force sensor reads in its site's frame."""
        if name not in self.sensors:
            raise UnknownNameError("sensor", name, self.sensors)
        return self.data.sensordata[self.sensors[name][1]].copy()

    def sensor_frame(self, name: str) -> np.ndarray:
        """Rotation (3, 3) of a sensor's site in the world, to read a force along a direction."""
        site = int(self.model.sensor_objid[self.sensors[name][0]])
        return self.data.site_xmat[site].reshape(3, 3).copy()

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
        for arm in range(len(self.hand_acts)):
            self.set_hand(arm, "open")
        self.demonstrator.reset(self)
        for body in self.fixture_bodies:
            self.set_fixture_offset(body, placement.get(fixture_key(body), Pose.identity()))
        if BASE_KEY in placement:
            self.set_base_pose(placement[BASE_KEY])
        for name, pose in placement.items():
            if not name.startswith("@"):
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
        self._clear_log()

    def _clear_log(self) -> None:
        """Empty the trial's event log (what :meth:`sample` and :meth:`record_grasp` fill)."""
        self.grasps: list[GraspRecord] = []
        """Every closing of a hand this trial, in order."""
        self.arm_contacts = 0
        """Trace samples at which a geom of one arm (links or hand) touched one of another arm."""
        self.sample_times: list[float] = []
        self.tilt_samples: dict[str, list[float]] = {n: [] for n in self.rigid_names}
        """Each object's tilt from upright (deg) at every trace sample."""
        self.object_samples: dict[str, list[np.ndarray]] = {n: [] for n in self.rigid_names}
        """Each object's position at every trace sample: for predicates that judge how objects
        moved (dropped, carried at the same time as another), not only where they ended."""
        self.visited: dict[tuple[str, str], list[float]] = {}
        """(object, container) -> times at which the object's origin was inside the container's
        ``inside`` site (a tool in a pan, a ball in a bowl)."""
        self.tcp_samples: list[np.ndarray] = []
        """Every arm's TCP pose at each trace sample: (n_arms, 7) rows of position and w-x-y-z
        quaternion, for predicates that measure how well a Cartesian plan was followed."""
        self._peak_force = np.zeros(len(self.rigid_names))
        """Per-step peaks (:meth:`track_impacts`), by :attr:`rigid_names` index."""
        self.object_touched: dict[str, set[str]] = {n: set() for n in self.rigid_names}
        """Names of the bodies each object touched at any trace sample (the floor's is
        ``world``; another object's its name), hands left out."""
        self.robot_touched: set[str] = set()
        """Bodies outside the robot that a geom of the robot other than its hands (links,
        platform, head) touched at any trace sample, objects left out (a collision)."""
        self.hand_touched: set[str] = set()
        """Bodies outside the robot that a hand touched at any trace sample, objects left out
        (a fingertip on the table an item is set down on; a hand that hit a wall)."""
        self.tcp_reference: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        """arm index -> (times (N,), poses (N, 7)): the TCP trajectory the running plan meant
        to follow, on the scene's clock (set by the executor from ``Plan.tcp_reference``)."""

    def sample(self) -> None:
        """Log the state at one trace sample (25 Hz in the executor): peak heights, tilts, visits
        of objects to containers, arm-arm contact. Cheap enough not to run every physics step."""
        m, d = self.model, self.data
        t = float(d.time)
        self.sample_times.append(t)
        for name in self.rigid_names:
            pose = self.object_pose(name)
            self.peak_height[name] = max(self.peak_height.get(name, -np.inf), float(pose.pos[2]))
            z = pose.rotation[2, 2]
            self.tilt_samples[name].append(float(np.degrees(np.arccos(np.clip(z, -1.0, 1.0)))))
            self.object_samples[name].append(pose.pos.copy())
            for container, site in self.container_sites.items():
                if container != name and point_in_site(m, d, site, pose.pos):
                    self.visited.setdefault((name, container), []).append(t)
        poses = [self.tcp_pose(arm) for arm in range(len(self.tcp_sites))]
        self.tcp_samples.append(np.array([np.concatenate([p.pos, p.quat]) for p in poses]))
        a, b = self.geom_arm[d.contact.geom[: d.ncon]].T
        if np.any((a >= 0) & (b >= 0) & (a != b)):
            self.arm_contacts += 1
        if self.logs_contacts:
            self._log_contacts()

    def track_impacts(self) -> None:
        """Raise each object's :attr:`object_peak_force` to this physics step's largest contact
        normal force on it from any one body but the hands. The executor calls it every step:
        an impact lasts a few milliseconds, far less than a trace sample's 40 ms. Vectorised
        (tens of microseconds a step); with pyramidal cones (whose rows are not the normal
        force) only the trace samples count."""
        d = self.data
        n = d.ncon
        if not n or not self.rigid_names or self.model.opt.cone != mujoco.mjtCone.mjCONE_ELLIPTIC:
            return
        geom = d.contact.geom[:n]
        obj = self.geom_object[geom]
        body = self.model.geom_bodyid[geom]
        hand = self.hand_body[body]
        addr = d.contact.efc_address[:n]
        total = np.zeros((len(self.rigid_names), self.model.nbody))
        for mine, other in ((0, 1), (1, 0)):
            rows = (obj[:, mine] >= 0) & ~hand[:, other] & (addr >= 0)
            if rows.any():  # an elliptic contact's first constraint row is its normal force
                np.add.at(total, (obj[rows, mine], body[rows, other]), d.efc_force[addr[rows]])
        np.maximum(self._peak_force, total.max(axis=1), out=self._peak_force)

    def _log_contacts(self) -> None:
        """Peak contact forces on the objects and what touched what, at one trace sample."""
        m, d = self.model, self.data
        if not d.ncon:
            return
        force = np.zeros(6)
        total = np.zeros((len(self.rigid_names), m.nbody))
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom[i][0]), int(d.contact.geom[i][1])
            b1, b2 = int(m.geom_bodyid[g1]), int(m.geom_bodyid[g2])
            o1, o2 = int(self.geom_object[g1]), int(self.geom_object[g2])
            r1, r2 = bool(self.robot_body[b1]), bool(self.robot_body[b2])
            if (r1 and o2 < 0 and not r2) or (r2 and o1 < 0 and not r1):
                mine, other = (b1, b2) if r1 else (b2, b1)
                log = self.hand_touched if self.hand_body[mine] else self.robot_touched
                log.add(self._root_name(other))
            for obj, other_geom, other_body in ((o1, g2, b2), (o2, g1, b1)):
                if obj < 0 or self.hand_body[other_body]:
                    continue
                mujoco.mj_contactForce(m, d, i, force)
                total[obj, other_body] += float(force[0])
                name = self.rigid_names[obj]
                oo = int(self.geom_object[other_geom])
                self.object_touched[name].add(
                    self.rigid_names[oo] if oo >= 0 else self._root_name(other_body)
                )
        np.maximum(self._peak_force, total.max(axis=1), out=self._peak_force)

    def _root_name(self, body: int) -> str:
        """A body's name for the logs: an object's name, else the body's own (``world`` for
        the floor and static geoms of the scene file's worldbody)."""
        return self.model.body(body).name or "world"

    @property
    def object_peak_force(self) -> dict[str, float]:
        """Each object's largest contact normal force (N) this trial from any one body but the
        robot's hands (the forces of one body's contacts summed, the bodies apart), at any
        physics step the executor ran (:meth:`track_impacts`); at rest it is the object's weight
        (plus what stands on it), an impact raises it (set down too hard, knocked, dropped).
        One body at a time: summed over bodies, a cup set down on its saucer counted twice on
        the saucer, once pressing on it and once again through the table pushing back, and a
        careful set-down (the cup's own peak 2.8 weights) read as 9.4 saucer weights, broken."""
        return {n: float(f) for n, f in zip(self.rigid_names, self._peak_force, strict=True)}

    def note_peak_force(self, name: str, force: float) -> None:
        """Raise an object's logged peak contact force (for scripted traces and samples)."""
        i = self.rigid_names.index(name)
        self._peak_force[i] = max(self._peak_force[i], float(force))

    def touched_objects(self, arm: int) -> tuple[str, ...]:
        """Objects whose geoms an arm's hand geoms touch now (from the current contacts)."""
        d = self.data
        geoms = d.contact.geom[: d.ncon]
        bodies = self.gripper_bodies_of[self.robot.arms[arm].name]
        hand = np.isin(self.model.geom_bodyid[geoms], bodies)
        found = set()
        for (a, b), (ha, hb) in zip(geoms, hand, strict=True):
            for mine, other in ((ha, b), (hb, a)):
                if mine and self.geom_object[other] >= 0:
                    found.add(self.rigid_names[self.geom_object[other]])
        return tuple(sorted(found))

    def record_grasp(self, arm: int) -> GraspRecord:
        """Log that an arm's hand has just closed: where its TCP is and what it touches."""
        t = float(self.data.time)
        record = GraspRecord(arm, t, self.tcp_pose(arm), self.touched_objects(arm))
        self.grasps.append(record)
        return record

    @property
    def settle_steps(self) -> int:
        return int(round(SETTLE_S / self.model.opt.timestep))

    def integral_action(self) -> IntegralAction | None:
        """The integral term of the arm servos whose robot's controllers are PID (None when
        every servo is PD only); a fresh integrator, for one executor."""
        gains = {joint: (ki, clamp) for joint, ki, clamp in self.robot.servo_integral}
        if not gains:
            return None
        unknown = set(gains) - set(self.robot.arm_joints)
        if unknown:
            raise ValueError(
                f"servo_integral names joints the robot does not plan: {sorted(unknown)}"
            )
        ki, clamp = zip(*(gains.get(j, (0.0, 0.0)) for j in self.robot.arm_joints), strict=True)
        return IntegralAction(self.model, self.arm_act, ki, clamp)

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

    def set_fixture_offset(self, body: str, offset: Pose) -> None:
        """Move a fixture to its scene-file pose shifted by ``offset`` (x, y and yaw about the
        body's origin, in the world): a change of the model, so call it before ``mj_forward``."""
        nominal = self._fixture_nominal[body]
        bid = self.fixture_bodies[body]
        moved = Pose(nominal.pos + offset.pos, offset.quat) @ Pose(np.zeros(3), nominal.quat)
        self.model.body_pos[bid] = moved.pos
        self.model.body_quat[bid] = moved.quat

    def fixture_pose(self, body: str) -> Pose:
        """A fixture's current world pose."""
        bid = self.fixture_bodies[body]
        return Pose(self.data.xpos[bid].copy(), self.data.xquat[bid].copy())

    def set_base_pose(self, pose: Pose) -> None:
        """Put a mobile robot's base at a world pose (x, y and the yaw of ``pose``), at rest,
        its servos holding it there."""
        if not self.robot.base_joints:
            raise ValueError(f"robot {self.robot.name!r} has no mobile base")
        heading = pose.rotation[:, 0]
        q = np.array([pose.pos[0], pose.pos[1], np.arctan2(heading[1], heading[0])])
        n = len(q)
        self.data.qpos[self.arm_qpos[:n]] = q
        self.data.qvel[self.arm_dof[:n]] = 0.0
        self.data.ctrl[self.arm_act[:n]] = q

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
        """How far an arm's hand is open (m): the full stroke when open, 0 when closed (the
        distance between a parallel gripper's pads)."""
        return float(self.stroke - self.data.qpos[self.opening_qpos_of[arm]].sum())

    def hand_released(self, arm: int = 0) -> bool:
        """Has an arm's hand let go, by the hand's own rule (its opening past a threshold)?"""
        return self.gripper_opening(arm) >= self.robot.hand.released_opening

    def set_hand(self, arm: int, posture: str) -> None:
        """Command a named posture of an arm's hand (``open``, ``closed``, a pre-shape)."""
        hand = self.robot.hand
        self.data.ctrl[self.hand_acts[arm]] = hand.posture(posture)
        if hand.posture_force_limits:  # a hand without them keeps whatever its model says now
            self.model.actuator_forcerange[self.hand_acts[arm]] = hand.force_limits(
                posture, self._hand_forcerange[arm]
            )

    def particle_names(self, obj: str) -> list[str]:
        return self.task.object(obj).instances


@cache
def scene_for(task_id: str) -> Scene:
    """The process-wide scene of a task (compiled once; reset per trial)."""
    from lfd_bench.tasks import get_task

    return Scene(get_task(task_id))
