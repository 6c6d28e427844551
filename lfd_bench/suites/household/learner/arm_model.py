"""The robot's arm with its base parked, as the planners model it: the Cartesian planner, the
collision checkers, the platform's footprint, the tucked arm for driving, the reach test's
geometry and the IK seeds (all cached per process: building one copies the model)."""

from __future__ import annotations

from functools import cache

import mujoco
import numpy as np

from lfd_bench.exceptions import PlanningError
from lfd_bench.geometry import Pose
from lfd_bench.planning.cartesian import CartesianPlanner
from lfd_bench.planning.collision import CollisionChecker
from lfd_bench.planning.ik import robot_ik
from lfd_bench.sim.robots import RobotSpec

ARM_CLEARANCE_M = 0.01
"""Clearance the arm keeps from furniture and objects on free joint-space moves."""
ROBOT_CLEARANCE_M = 0.02
"""Clearance the whole robot (arm, hand, load) keeps from furniture and objects while the base
drives and where it parks (checked in 3D along the drive)."""
PLATFORM_BELOW_M = 0.5
"""Robot geoms reaching below this height (m) make the platform's footprint."""
TUCK_TCPS = ((0.4, 0.0, 1.2), (0.45, 0.0, 1.15), (0.35, 0.0, 1.25), (0.5, 0.0, 1.1))
"""Where (base frame, m) the tucked hand's TCP may be while driving, tried in turn: in front of
the torso, above the counter (0.90 m) and what stands on it (a glass or a jar, 15 cm)."""

# ------------------------------------------------------------------------------------------------
# The robot's arm with its base parked.
# ------------------------------------------------------------------------------------------------


@cache
def _arm_planner(robot_name: str) -> CartesianPlanner:
    """A Cartesian planner of the arm's TCP on the robot alone, base and hand held at the
    reference (set per base pose): the base stands still while the arm works."""
    from lfd_bench.sim.robots import get_robot

    robot = get_robot(robot_name)
    model = robot_ik(robot_name).model
    arm = robot.arms[0]
    return CartesianPlanner(
        model, robot.tcp_site(arm.name), [f"{robot.prefix}/{j}" for j in arm.joints]
    )


def _base_qadr(model: mujoco.MjModel, robot: RobotSpec) -> np.ndarray:
    names = robot.joint_names[: len(robot.base_joints)]
    return np.array([model.jnt_qposadr[model.joint(n).id] for n in names])


def _arm_qadr(model: mujoco.MjModel, robot: RobotSpec) -> np.ndarray:
    names = robot.joint_names[len(robot.base_joints) :]
    return np.array([model.jnt_qposadr[model.joint(n).id] for n in names])


@cache
def _checker(model: mujoco.MjModel, qadr: tuple[int, ...], margin: float,
             ignore: tuple[str, ...] = ()) -> CollisionChecker:  # fmt: skip
    """One collision checker per process of some of the robot's joints in the scene (building
    one copies the model); its reference is set before every use. ``ignore``: objects left out
    (the one the hand carries: the reference still has it where it was seen)."""
    return CollisionChecker(model, qadr, margin=margin, self_margin=0.0,
                            ignore_bodies=[f"{n}/body" for n in ignore])  # fmt: skip


def platform_radius(model: mujoco.MjModel, root: int, arm_qadr: np.ndarray,
                    below: float = PLATFORM_BELOW_M) -> float:  # fmt: skip
    """Radius (m) of the platform about the base's axis: the collision geoms of the robot that
    no arm joint moves and that reach below ``below`` metres (what drives along the floor; the
    arm and the load above it are checked in 3D instead, as they may reach over furniture)."""
    from lfd_bench.sim.bodies import subtree_mask

    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    inside = subtree_mask(model, root)
    moved = np.zeros(model.nbody, dtype=bool)
    for adr in arm_qadr:
        j = int(np.flatnonzero(model.jnt_qposadr == adr)[0])
        moved |= subtree_mask(model, int(model.jnt_bodyid[j]))
    axis = data.xpos[root][:2]
    best = 0.0
    for g in range(model.ngeom):
        b = model.geom_bodyid[g]
        if not inside[b] or moved[b] or (model.geom_contype[g] == 0 and
                                         model.geom_conaffinity[g] == 0):  # fmt: skip
            continue
        if data.geom_xpos[g][2] - model.geom_rbound[g] > below:
            continue
        best = max(best, _horizontal_reach(model, data, g, axis))
    return best


def _horizontal_reach(model: mujoco.MjModel, data: mujoco.MjData, g: int, axis: np.ndarray
                      ) -> float:  # fmt: skip
    """How far (m) from a vertical axis through ``axis`` a geom reaches horizontally: exact for
    boxes (their corners), upright cylinders and spheres, the bounding sphere otherwise."""
    centre = data.geom_xpos[g]
    size = model.geom_size[g]
    kind = int(model.geom_type[g])
    rot = data.geom_xmat[g].reshape(3, 3)
    if kind == int(mujoco.mjtGeom.mjGEOM_BOX):
        signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)])
        corners = centre + (signs * size) @ rot.T
        return float(np.max(np.linalg.norm(corners[:, :2] - axis, axis=1)))
    if kind in (int(mujoco.mjtGeom.mjGEOM_CYLINDER), int(mujoco.mjtGeom.mjGEOM_CAPSULE)):
        ends = centre + np.outer((-1, 1), rot[:, 2] * size[1])
        return float(np.max(np.linalg.norm(ends[:, :2] - axis, axis=1)) + size[0])
    if kind == int(mujoco.mjtGeom.mjGEOM_SPHERE):
        return float(np.linalg.norm(centre[:2] - axis) + size[0])
    return float(np.linalg.norm(centre[:2] - axis) + model.geom_rbound[g])


@cache
def drive_tuck(robot_name: str) -> np.ndarray:
    """The arm's joints while the base drives or parks: the hand pointing down as at home but
    raised above counter and table height (:data:`TUCK_TCPS`, base frame), so the base can
    park close to furniture with the arm over it (the robot's home has the hand below the
    counter top); the first target with a solution clear of the robot's own body."""
    planner = _arm_planner(robot_name)
    robot = planner_robot(robot_name)
    home = robot.home_array[len(robot.base_joints) :]
    planner.set_reference(planner.model.qpos0.copy())
    down = planner.forward(home)
    checker = CollisionChecker(planner.model, planner.qadr, margin=ROBOT_CLEARANCE_M,
                               self_margin=0.0)  # fmt: skip
    checker.set_reference(planner.model.qpos0.copy())
    seeds = [home, *(home + np.eye(len(home))[1] * d for d in (-0.4, -0.8))]
    for target in TUCK_TCPS:
        for seed in seeds:
            try:
                q = planner.solve(Pose(np.asarray(target, dtype=float), down.quat), seed)
            except PlanningError:
                continue
            if checker.is_free(q):
                return q
    raise PlanningError(f"robot {robot_name!r}: no tucked arm pose above the furniture")


@cache
def arm_geometry(robot_name: str) -> tuple[np.ndarray, float, float, float]:
    """For the reach test: the shoulder (the second arm joint's body, base frame), how far the
    wrist centre (the sixth joint's body) sits behind the TCP along the tool axis, and the
    shoulder-to-wrist distance of the stretched arm and of the arm folded as far as its elbow
    (the fourth joint) allows (a 7-DoF arm of the LWR's S-R-S kind)."""
    planner = _arm_planner(robot_name)
    robot = planner_robot(robot_name)
    m = planner.model
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)  # qpos0: the arm stretched straight up
    joints = robot.arms[0].joints
    body = [m.joint(f"{robot.prefix}/{j}").bodyid[0] for j in joints]
    shoulder, elbow = data.xpos[body[1]].copy(), data.xpos[body[3]].copy()
    wrist = data.xpos[body[min(5, len(body) - 1)]].copy()
    tcp = data.site_xpos[m.site(robot.tcp_site(robot.arms[0].name)).id]
    upper, fore = float(np.linalg.norm(elbow - shoulder)), float(np.linalg.norm(wrist - elbow))
    bend = float(np.max(np.abs(m.jnt_range[m.joint(f"{robot.prefix}/{joints[3]}").id])))
    folded = float(np.sqrt(upper**2 + fore**2 - 2 * upper * fore * np.cos(np.pi - bend)))
    return shoulder, float(np.linalg.norm(tcp - wrist)), upper + fore, folded


SEED_TCP = (0.6, 0.0, 1.0)
"""Where (base frame, m) the IK seeds put the TCP: in front of the platform at counter height."""
SEED_FRAMES = (
    np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]),  # fingers down
    np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),  # forward, hand x down
    np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),  # forward, hand x up
    np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]),  # forward, hand y across
)
"""Hand orientations (columns: the hand's x, y, z in the base frame) of the IK seeds."""


@cache
def ik_seeds(robot_name: str) -> tuple[np.ndarray, ...]:
    """Arm postures to start IK from when a target's orientation is far from the arm's: one
    per typical hand orientation (:data:`SEED_FRAMES`) at :data:`SEED_TCP`. Differential IK
    from a hand pointing down seldom finds one pointing forward."""
    from lfd_bench.geometry import mat_to_quat

    planner = _arm_planner(robot_name)
    robot = planner_robot(robot_name)
    home = robot.home_array[len(robot.base_joints) :]
    planner.set_reference(planner.model.qpos0.copy())
    out = []
    for frame in SEED_FRAMES:
        target = Pose(np.asarray(SEED_TCP, dtype=float), mat_to_quat(frame))
        for seed in (home, *out, drive_tuck(robot_name)):
            try:
                out.append(planner.solve(target, seed, max_iters=400))
                break
            except PlanningError:
                continue
    return tuple(out)


@cache
def _hand_sites(robot_name: str) -> dict[str, Pose]:
    """Every site of the first arm's hand (unprefixed names), posed with the arm at its
    model's zero: what relative site poses are read from."""
    planner = _arm_planner(robot_name)
    m = planner.model
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    robot = planner_robot(robot_name)
    prefix = robot.gripper_prefix(robot.arms[0].name)
    out = {}
    for i in range(m.nsite):
        name = m.site(i).name
        if name.startswith(prefix):
            out[name[len(prefix) :]] = Pose.from_matrix(
                data.site_xmat[i].reshape(3, 3), data.site_xpos[i]
            )
    return out


@cache
def tcp_in_palm(robot_name: str) -> Pose:
    """The TCP site's pose in the palm site's frame (power grasps are mapped palm to palm, §4;
    the IK moves the TCP)."""
    sites = _hand_sites(robot_name)
    return sites["palm"].inverse() @ sites[planner_robot(robot_name).hand.tcp_site]


def site_in_tcp(robot_name: str, name: str) -> Pose:
    """A hand site's pose (``circle``: the centre of a circular wrap) in the TCP site's frame,
    for placing a grasp by that site rather than by the TCP."""
    sites = _hand_sites(robot_name)
    return sites[planner_robot(robot_name).hand.tcp_site].inverse() @ sites[name]


def planner_robot(robot_name: str) -> RobotSpec:
    from lfd_bench.sim.robots import get_robot

    return get_robot(robot_name)
