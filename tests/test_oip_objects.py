"""Object models of the oip suite (PR2 at a table): settling, origin convention, nesting, grasps.

Menagerie-style model tests of ``assets/objects/{chips_canister, cup, bowl, tennis_ball, plate,
box_steady, box_pushed, skillet, stir_tool, nest_cup}.xml``, each attached to the ``pr2_table``
scene (its simulation options) with dm_control.mjcf and a free joint:

* resting on the table from rest for 2 s: no MuJoCo warning, settled (< 1 mm/s), upright (within
  5 deg; not the ball), origin where the file says (bottom face on the table top; ball centre
  one radius up);
* two nest_cup copies, one dropped into the other, settle at the ``nest`` site's offset and the
  upper one comes out when lifted straight up;
* a PR2 gripper (assets/robots/pr2_gripper.xml) closes on each graspable object at the grasp in
  ``GRASPS``, lifts it 15 cm and shakes it along x, y and z (+-5 cm at 2 Hz, 0.8 g peak): the
  object slips < 5 mm in the gripper; with the jaws left open the same motion lifts nothing, and
  a grip just strong enough for the lift loses the object in the shake (the shake bites).

The gripper floats instead of riding on the PR2 (faster, and independent of arm IK): its palm
is mounted on a gravity-compensated carrier body with x/y/z slide joints driven by stiff
position servos; the orientation is fixed by the mount, so the pinch frame is exactly the
designed one. Grasp poses are given as the pinch site's position relative to the object's origin
and the pinch frame's rotation in the world (gripper frame: z out of the palm, jaws close
along x).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import mujoco
import numpy as np
import pytest
from dm_control import mjcf
from model_checks import warnings_raised

from lfd_bench._resources import data_dir

TABLE_TOP_Z = 0.75
SPOT = np.array([0.65, 0.0])  # table centre
SETTLE_S = 2.0
MAX_SETTLED_SPEED = 1e-3  # m/s
MAX_TILT = np.deg2rad(5.0)
ORIGIN_TOL = 3e-3  # m
DROP_GAP = 5e-4  # m, objects start this far above their resting place

# Height of the origin above the table top when resting (bottom-face origin, except the ball).
OBJECTS = {
    "chips_canister": 0.0,
    "cup": 0.0,
    "bowl": 0.0,
    "tennis_ball": 0.033,
    "plate": 0.0,
    "box_steady": 0.0,
    "box_pushed": 0.0,
    "skillet": 0.0,
    "stir_tool": 0.0,
    "nest_cup": 0.0,
}
UPRIGHT = set(OBJECTS) - {"tennis_ball"}

# Pinch frame rotations (columns: jaw-closing axis x, y, tool axis z out of the palm).
# Top grasp, jaws closing along world y (the PR2 tests' POINT_DOWN).
DOWN_JAWS_Y = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
# Top grasp, jaws closing along world x (radially, on the bowl's wall 0 at +x).
DOWN_JAWS_X = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
# Side grasp: tool axis along world +x (approaching from the robot), jaws closing along world y.
SIDE_JAWS_Y = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


@dataclass(frozen=True)
class Grasp:
    pinch: tuple[float, float, float]  # pinch site relative to the object origin (world axes)
    rot: np.ndarray  # pinch frame in the world
    width: float  # expected pad gap once closed (m)


NEST_TAPER = 0.12  # nest_cup: outer apothem 0.03 + 0.12 z
GRASPS = {
    "chips_canister": Grasp((0.0, 0.0, 0.115), SIDE_JAWS_Y, 0.074),
    "cup": Grasp((0.0, 0.0, 0.06), SIDE_JAWS_Y, 0.07),
    "tennis_ball": Grasp((0.0, 0.0, 0.0), DOWN_JAWS_Y, 0.066),
    # Wall 0 of the bowl: centre line at x = 0.07 - 0.002; pinch 2 cm below the 0.055 m rim.
    "bowl": Grasp((0.068, 0.0, 0.035), DOWN_JAWS_X, 0.004),
    "box_steady": Grasp((0.0, 0.0, 0.08), DOWN_JAWS_Y, 0.06),
    "stir_tool": Grasp((0.0, 0.0, 0.19), SIDE_JAWS_Y, 0.022),
    # The tilted walls meet the vertical pads at the pads' upper edge (11 mm above the pinch).
    "nest_cup": Grasp((0.0, 0.0, 0.07), SIDE_JAWS_Y, 2 * (0.03 + NEST_TAPER * 0.081)),
}

TOOL = 0.18  # palm to pinch along the tool axis (pr2_gripper.xml)
RIG_MASS = 1.0  # kg, carrier body (the gripper adds 1.01 kg; all gravity-compensated)
RIG_KP = 20000.0  # N/m per axis
RIG_KV = 400.0  # N s/m, about critical for ~2.3 kg
PAD_TRAVEL = 0.045  # per jaw

SETTLE_OPEN_S = 0.3
CLOSE_S = 0.6
LIFT_M = 0.15
LIFT_S = 1.0
HOLD_S = 0.2
SHAKE_AMPLITUDE_M = 0.05
SHAKE_HZ = 2.0
SHAKE_CYCLES = 2
SHAKE_EASE_S = 0.25
MAX_SLIP_M = 0.005


# --------------------------------------------------------------------------------------------
# Composition
# --------------------------------------------------------------------------------------------


def _load(kind: str, stem: str) -> mjcf.RootElement:
    return mjcf.from_path(str(data_dir("assets") / kind / f"{stem}.xml"))


def _rot_quat(rot: np.ndarray) -> np.ndarray:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rot).ravel())
    return quat


def compose(
    objects: list[tuple[str, str, np.ndarray]], gripper_at: tuple[np.ndarray, np.ndarray] | None
) -> mujoco.MjModel:
    """pr2_table with objects (stem, model name, origin position) on free joints and, optionally,
    a floating PR2 gripper whose pinch site starts at ``gripper_at`` = (position, rotation)."""
    arena = _load("scenes", "pr2_table")
    for stem, name, pos in objects:
        model = _load("objects", stem)
        model.model = name
        frame = arena.worldbody.attach(model)
        frame.pos = pos
        frame.add("freejoint")
    if gripper_at is not None:
        pinch, rot = gripper_at
        carrier = arena.worldbody.add(
            "body", name="carrier", pos=pinch - rot @ [0.0, 0.0, TOOL], gravcomp=1
        )
        carrier.add("inertial", pos=[0, 0, 0], mass=RIG_MASS, diaginertia=[1e-3] * 3)
        for axis, vec in zip("xyz", np.eye(3), strict=True):
            carrier.add("joint", name=f"slide_{axis}", type="slide", axis=vec, damping=RIG_KV)
            arena.actuator.add(
                "position", name=f"move_{axis}", joint=f"slide_{axis}", kp=RIG_KP,
                ctrlrange=[-0.5, 0.5],
            )  # fmt: skip
        mount = carrier.add("site", name="mount", quat=_rot_quat(rot))
        mount.attach(_load("robots", "pr2_gripper"))
    return mujoco.MjModel.from_xml_string(arena.to_xml_string(), assets=arena.get_assets())


def resting_pos(stem: str, xy=SPOT) -> np.ndarray:
    return np.array([*xy, TABLE_TOP_Z + OBJECTS[stem] + DROP_GAP])


def body_id(m: mujoco.MjModel, name: str) -> int:
    return m.body(f"{name}/body").id


def speed(m: mujoco.MjModel, d: mujoco.MjData, name: str) -> float:
    """Linear speed of the body's origin (m/s)."""
    vel = np.zeros(6)
    mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, body_id(m, name), vel, 0)
    return float(np.linalg.norm(vel[3:]))


def tilt(d: mujoco.MjData, bid: int) -> float:
    return float(np.arccos(np.clip(d.xmat[bid].reshape(3, 3)[2, 2], -1.0, 1.0)))


# --------------------------------------------------------------------------------------------
# Resting on the table
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("stem", list(OBJECTS))
def test_object_settles_upright_on_its_origin(stem: str) -> None:
    m = compose([(stem, stem, resting_pos(stem))], None)
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, nstep=int(round(SETTLE_S / m.opt.timestep)))
    assert warnings_raised(d) == {}
    bid = body_id(m, stem)
    assert speed(m, d, stem) < MAX_SETTLED_SPEED, f"{stem} still moves at the end"
    if stem in UPRIGHT:
        assert tilt(d, bid) < MAX_TILT, f"{stem} tilted {np.rad2deg(tilt(d, bid)):.1f} deg"
    assert d.xpos[bid][2] == pytest.approx(TABLE_TOP_Z + OBJECTS[stem], abs=ORIGIN_TOL)
    np.testing.assert_allclose(d.xpos[bid][:2], SPOT, atol=ORIGIN_TOL, err_msg=f"{stem} wandered")


def test_object_masses_are_explicit() -> None:
    """Every colliding geom carries mass (none at MuJoCo's density default), visual ones none."""
    for stem in OBJECTS:
        root = _load("objects", stem)
        for geom in root.find_all("geom"):
            assert geom.mass is not None, f"{stem}/{geom.name}: no explicit mass"
            if geom.contype == 0 and geom.conaffinity == 0:
                assert geom.mass == 0, f"{stem}/{geom.name}: visual geom with mass"


# --------------------------------------------------------------------------------------------
# Nesting cups
# --------------------------------------------------------------------------------------------


@cache
def nest_offset() -> float:
    m = mujoco.MjModel.from_xml_path(str(data_dir("assets") / "objects" / "nest_cup.xml"))
    return float(m.site("nest").pos[2])


def nested_objects(drop: float = 0.005) -> list[tuple[str, str, np.ndarray]]:
    """Two nest_cup copies, the upper one ``drop`` above its nest."""
    low = resting_pos("nest_cup")
    high = low + [0.0, 0.0, nest_offset() + drop - DROP_GAP]
    return [("nest_cup", "lower", low), ("nest_cup", "upper", high)]


def test_nest_cups_stack_at_the_documented_offset() -> None:
    m = compose(nested_objects(), None)
    d = mujoco.MjData(m)
    lower, upper = body_id(m, "lower"), body_id(m, "upper")
    steps = int(round(SETTLE_S / m.opt.timestep))
    late_speed = 0.0
    for i in range(steps):
        mujoco.mj_step(m, d)
        if i >= steps - int(0.25 / m.opt.timestep):  # no jitter over the last 0.25 s
            late_speed = max(late_speed, speed(m, d, "upper"), speed(m, d, "lower"))
    assert warnings_raised(d) == {}
    assert late_speed < MAX_SETTLED_SPEED, f"nested cups still move ({late_speed * 1e3:.2f} mm/s)"
    for bid in (lower, upper):
        assert tilt(d, bid) < MAX_TILT
    assert d.xpos[lower][2] == pytest.approx(TABLE_TOP_Z, abs=ORIGIN_TOL)
    rel = d.xpos[upper] - d.xpos[lower]
    np.testing.assert_allclose(rel[:2], 0.0, atol=1e-3)
    assert rel[2] == pytest.approx(nest_offset(), abs=3e-3), f"nested at {rel[2]:.4f} m"


# --------------------------------------------------------------------------------------------
# Grasp, lift, shake with a floating gripper
# --------------------------------------------------------------------------------------------


def grasp_path(dt: float, close: float, shake: bool) -> tuple[np.ndarray, np.ndarray, list]:
    """Carrier displacement (N, 3) and gripper command (N,) for settle, close, lift, shake, hold;
    plus the step index at which each phase ends."""
    segments, grips, marks = [], [], {}

    def add(name: str, offsets: np.ndarray, grip: float) -> None:
        segments.append(offsets)
        grips.append(np.full(len(offsets), grip))
        marks[name] = sum(len(s) for s in segments)

    def hold(name: str, seconds: float, at: np.ndarray, grip: float) -> None:
        add(name, np.tile(at, (int(round(seconds / dt)), 1)), grip)

    zero = np.zeros(3)
    hold("settle", SETTLE_OPEN_S, zero, 0.0)
    hold("close", CLOSE_S, zero, close)
    n = int(round(LIFT_S / dt))
    u = 0.5 - 0.5 * np.cos(np.pi * np.arange(1, n + 1) / n)
    top = np.array([0.0, 0.0, LIFT_M])
    add("lift", u[:, None] * top, close)
    hold("lifted", HOLD_S, top, close)
    if shake:
        period = SHAKE_CYCLES / SHAKE_HZ + 2 * SHAKE_EASE_S
        t = np.arange(1, int(round(period / dt)) + 1) * dt
        ease = np.clip(np.minimum(t, period - t) / SHAKE_EASE_S, 0.0, 1.0)
        envelope = 0.5 - 0.5 * np.cos(np.pi * ease)
        wave = SHAKE_AMPLITUDE_M * envelope * np.sin(2 * np.pi * SHAKE_HZ * (t - SHAKE_EASE_S))
        for axis in range(3):
            add(f"shake_{'xyz'[axis]}", top + wave[:, None] * np.eye(3)[axis], close)
        hold("end", 0.3, top, close)
    return np.concatenate(segments), np.concatenate(grips), marks


@dataclass
class GraspRun:
    opening: float  # pad gap once closed (m)
    rise: float  # object height gained by the end of the lift (m)
    moved: dict[str, float]  # each object's displacement by the end of the lift (m)
    slip: float  # largest move of the object in the pinch frame after closing (m)
    shake_span: np.ndarray  # peak-to-peak pinch travel per world axis during the shake (m)


def run_grasp(
    objects: list[tuple[str, str, np.ndarray]], target: str, grasp: Grasp, close: float,
    shake: bool, settle_s: float = 0.0, tendon_force: float | None = None,
) -> GraspRun:  # fmt: skip
    """Gripper open at the grasp pose on ``target``, close, lift, shake; ``settle_s`` of
    simulation before the gripper's part (the gripper waiting open). ``tendon_force`` overrides
    the gripper's force limit (each jaw gets half of it)."""
    origin = dict((n, p) for _, n, p in objects)[target] - [0.0, 0.0, DROP_GAP]
    pinch_at = origin + np.asarray(grasp.pinch)
    m = compose(objects, (pinch_at, grasp.rot))
    d = mujoco.MjData(m)
    dt = m.opt.timestep
    slides = [m.actuator(f"move_{a}").id for a in "xyz"]
    fingers = m.actuator("pr2_gripper/fingers").id
    if tendon_force is not None:
        m.actuator_forcerange[fingers] = [-tendon_force, tendon_force]
    jaws = [m.jnt_qposadr[m.joint(f"pr2_gripper/{s}_finger").id] for s in ("left", "right")]
    site = m.site("pr2_gripper/pinch").id
    obj = body_id(m, target)
    lead = RIG_KV / RIG_KP  # velocity feed-forward: a damped servo lags by (kv / kp) * speed
    mujoco.mj_step(m, d, nstep=int(round(settle_s / dt)))
    mujoco.mj_forward(m, d)
    path, grip, marks = grasp_path(dt, close, shake)
    vel = np.gradient(path, dt, axis=0)
    start = d.xpos[obj].copy()

    def in_pinch() -> np.ndarray:
        return d.site_xmat[site].reshape(3, 3).T @ (d.xpos[obj] - d.site_xpos[site])

    names = [n for _, n, _ in objects]
    starts = {n: d.xpos[body_id(m, n)].copy() for n in names}
    held, slip, opening, rise, moved = None, 0.0, 0.0, 0.0, {}
    low, high = np.full(3, np.inf), np.full(3, -np.inf)
    for i in range(len(path)):
        d.ctrl[slides] = path[i] + lead * vel[i]
        d.ctrl[fingers] = grip[i]
        mujoco.mj_step(m, d)
        if i + 1 == marks["close"]:
            held = in_pinch()
            opening = 0.09 - float(d.qpos[jaws].sum())
        elif held is not None:
            slip = max(slip, float(np.linalg.norm(in_pinch() - held)))
        if i + 1 == marks["lifted"]:
            rise = float(d.xpos[obj][2] - start[2])
            moved = {n: float(np.linalg.norm(d.xpos[body_id(m, n)] - starts[n])) for n in names}
        if i + 1 > marks["lifted"]:
            low, high = np.minimum(low, d.site_xpos[site]), np.maximum(high, d.site_xpos[site])
    assert warnings_raised(d) == {}
    return GraspRun(opening, rise, moved, slip, high - low)


@pytest.mark.parametrize("stem", list(GRASPS))
def test_closed_gripper_holds_object_through_shake(stem: str) -> None:
    grasp = GRASPS[stem]
    run = run_grasp([(stem, stem, resting_pos(stem))], stem, grasp, close=1.0, shake=True)
    # Closed on the object itself, not on air.
    assert run.opening == pytest.approx(grasp.width, abs=2e-3), f"pads {run.opening * 1e3:.1f} mm"
    assert run.rise > LIFT_M - 0.01, f"{stem} was not lifted ({run.rise:.3f} m)"
    # The shake happened: the hand travelled the full +-5 cm on each axis (less servo lag).
    assert (run.shake_span > 2 * SHAKE_AMPLITUDE_M * 0.9).all(), run.shake_span
    assert run.slip < MAX_SLIP_M, f"{stem} moved {run.slip * 1e3:.1f} mm in the hand"


@pytest.mark.parametrize("stem", list(GRASPS))
def test_open_gripper_lifts_nothing(stem: str) -> None:
    run = run_grasp([(stem, stem, resting_pos(stem))], stem, GRASPS[stem], close=0.0, shake=False)
    assert run.opening > 0.085, "the gripper should have stayed open"
    assert run.moved[stem] < 3e-3, f"{stem} moved {run.moved[stem] * 1e3:.1f} mm, jaws open"


def test_upper_nest_cup_comes_out_when_lifted() -> None:
    """Side grasp of the upper copy just above the lower one's rim, lift straight up: the upper
    copy comes with the gripper, the lower one stays on the table."""
    objects = nested_objects(drop=DROP_GAP)
    grasp = Grasp((0.0, 0.0, 0.088), SIDE_JAWS_Y, 2 * (0.03 + NEST_TAPER * 0.099))
    run = run_grasp(objects, "upper", grasp, close=1.0, shake=False, settle_s=0.5)
    assert run.rise > LIFT_M - 0.01, f"upper cup rose {run.rise:.3f} m"
    assert run.slip < MAX_SLIP_M
    assert run.moved["lower"] < 3e-3, f"the lower cup moved {run.moved['lower'] * 1e3:.1f} mm"


def test_weak_grip_holds_the_lift_but_not_the_shake() -> None:
    """Negative control: the shake finds a grasp that a plain lift does not (box_steady, top
    grasp). Two pads hold it while 2 mu F_pad > m |a - g|: a squeeze of 1.15 m g / (2 mu) per pad
    carries the box up, the vertical shake's 0.8 g peak needs 1.8 m g / (2 mu)."""
    stem = "box_steady"
    objects = [(stem, stem, resting_pos(stem))]
    m = compose(objects, None)
    mass = float(m.body_subtreemass[body_id(m, stem)])
    pad_force = 1.15 * mass * 9.81 / (2 * 1.0)  # pad friction 1.0 (pr2_gripper.xml, priority)
    force = 2 * pad_force  # tendon force, split between the jaws
    weak = run_grasp(objects, stem, GRASPS[stem], close=1.0, shake=False, tendon_force=force)
    assert weak.rise > LIFT_M - 0.01 and weak.slip < MAX_SLIP_M, "weak grip lost it in the lift"
    weak = run_grasp(objects, stem, GRASPS[stem], close=1.0, shake=True, tendon_force=force)
    assert weak.slip > MAX_SLIP_M, "the shake did not shake a weak grasp loose"
