"""The glove wearer's grasp calibration session: labelled grasps recorded apart from the task.

Ehrenmann et al. (2002), §3, classify grasps with the group's classifiers trained on recorded
grasps (Friedrich, Grossmann, Ehrenmann, Rogalla, Zöllner and Dillmann 1999, "Towards cognitive
elementary operators: grasp classification using neural network classifiers"): a data glove is
calibrated per user, since its readings depend on the hand and on how the glove sits (Dipietro,
Sabatini and Dario 2008, §III). This module is that session for the suite's glove person: the
SAME hand model (:mod:`..human_hand`), the same person's motion and the same sensor error models
(:mod:`..demonstrator`'s ``record_on_stage``: glove offsets, drift and noise, FSR gains), but

* a separate recording: its own seed (so another wearing of the glove: other per-sensor offsets,
  another speed, other jitter), derived from the demonstration's with :data:`CALIBRATION_STREAM`;
* other objects: plain MuJoCo primitives on a bench, two sizes for each grasp type the hand
  forms (:data:`~..human_hand.GRASP_TYPES`), none of the task's crockery or groceries
  (:data:`CALIBRATION_OBJECTS`); each object is picked and put down :data:`REPETITIONS` times,
  the person told which grasp to use (the labels are the session's ``truth/actions``).

The session is analysed exactly as a task demonstration is (preprocess, segment, grasp phases,
mean static-grasp glove angles and contacts: :func:`.analysis.analyse`), and each found grasp
matched to the grasp the person was asked for becomes one labelled sample of
:class:`.grasp_types.CalibratedClassifier`. Types the session does not cover (12 of Cutkosky's
16: the hand model forms only four) stay in the output space but no grasp can be classified as
one of them.

Recording takes a few seconds (a small scene: a bench, eight objects and the hand): it is done
once per calibration seed and process and kept in memory (:func:`calibration_for_seed`), never
written to disk.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

import mujoco
import numpy as np
from dm_control import mjcf

from lfd_bench.demo.record import Demonstration
from lfd_bench.suites.household.learner.grasp_types import CalibratedClassifier, Sample

if TYPE_CHECKING:
    from lfd_bench.suites.household.script import GloveScript

CALIBRATION_STREAM = 0xCA1
"""Seed of the calibration session for a demonstration of seed ``s``:
``SeedSequence([s, CALIBRATION_STREAM])`` (another wearing, another day, the same person)."""
REPETITIONS = 1
"""Grasps recorded per calibration object (two objects per type: two samples per type). A
second grasp of the same object in the same wearing reads within a degree of the first (seed 1:
0.3 deg RMS): another object tells the classifier more than a repetition."""
MAX_OFF_S = 0.3
"""A found grasp is a calibration sample only where it begins within this of the requested
grasp's instant and moved the requested object (a grasp that slipped off, or a touch on the
release, is no sample of the type)."""
BENCH_TOP = 0.80
"""The bench the calibration objects stand on (m): a little lower than the counter, as a
calibration desk."""
SPACING = 0.30
"""Distance between neighbouring objects on the bench (m): the hand is 19 cm long and its
fingers spread about 18 cm (Garrett 1971), so a grasp never touches the neighbour (at 24 cm, a
wrap round the bottle set down towards the flask knocked it over: seed 1)."""
FIRST_SLOT = -3.5
"""Where the first object stands, in :data:`SPACING` from the person's midline (to the left):
eight objects :data:`SPACING` apart then stand centred in front of the person."""
GAP = 0.17
"""Least clear gap between neighbouring objects' sides (m): what :data:`SPACING` leaves between
the widest of the small objects (0.30 - 2 x 0.065); a wider object (the platter) is spaced so
that the same gap remains."""
PLATTER_FOOT = (0.08, 0.012)
"""A platter's foot ring (radius, height, m)."""
PLATTER_WELL_TOP = 0.017
"""Height of the top of a platter's flat well (m), 5 mm thick."""
PLATTER_RIM = (0.032, 0.015, 0.029, 0.005, 30)
"""A platter's rim (radial width, height at its inner and its outer end, thickness, m; number of
box segments): rising outwards from the well to the edge, so a fingertip hooked under it sits
in the wedge between its underside and the bench (2.2-2.6 cm clear near the edge), where a
flat board's edge let it slide out (a flat 32 cm tray, thumb on a lip, index under the board,
dropped out of the hook at the start of the carry on seed 1: the index's pad slid along the
board's underside)."""
SHIFT_M = 0.08
"""Each put-down stands the object this far towards the person (-y) of where it was: away
from its neighbours."""


@dataclass(frozen=True)
class CalibrationObject:
    """A primitive calibration object: ``shape`` "cylinder" (``size`` = radius, half height),
    "box" (half sizes x, y, z) or "platter" (radius, half height: a round dish with a foot, a
    flat well and a rim rising to its edge, :func:`_platter_geoms`); the grasp type it is taken
    with; its mass (kg) and grip height above its base (m, None: the hand's own for the type, as
    in a task script)."""

    name: str
    grasp: str
    shape: str
    size: tuple[float, ...]
    mass: float
    grip_height: float | None = None

    @property
    def height(self) -> float:
        return 2.0 * self.size[-1]

    @property
    def radius(self) -> float:
        """Half its footprint's width along the bench (m)."""
        return float(self.size[0])


CALIBRATION_OBJECTS: tuple[CalibrationObject, ...] = (
    # Two-finger precision (thumb-index): small squat tins pinched across from above (a spice
    # tin, a pill box); a rim hook is :data:`PLATTER` (not in the default session, see there).
    CalibrationObject("spice_tin", "thumb_index", "cylinder", (0.018, 0.018), 0.06, 0.024),
    CalibrationObject("pill_box", "thumb_index", "cylinder", (0.022, 0.016), 0.08, 0.020),
    # Tripod: flat discs taken across their side by thumb, index and middle (a coaster stack,
    # a tin lid), 11-13 cm across against the task saucer's 15 cm.
    CalibrationObject("coaster", "tripod", "cylinder", (0.055, 0.012), 0.12),
    CalibrationObject("lid", "tripod", "cylinder", (0.065, 0.011), 0.12),
    # Circular power from above, all five fingers round the wall (a tumbler, a tub).
    CalibrationObject("tumbler", "power_sphere", "cylinder", (0.036, 0.045), 0.20),
    CalibrationObject("tub", "power_sphere", "cylinder", (0.046, 0.050), 0.25),
    # Prismatic power from the side (medium wrap): a slim bottle and a flask. (A carton is no
    # sample: this hand's wrap is solved round a circle through the box's corners, and its
    # fingers closed short of a 6 cm carton's faces, thumb alone touching: seed 1, 3.4 N.)
    CalibrationObject("bottle", "medium_wrap", "cylinder", (0.028, 0.070), 0.30),
    CalibrationObject("flask", "medium_wrap", "cylinder", (0.032, 0.050), 0.25),
)
"""Our choice of objects: everyday things of other sizes than the task's, as a calibration
protocol asks for each grasp on a few objects (Friedrich et al. 1999 recorded each grasp type
on several objects)."""

PLATTER = CalibrationObject("platter", "thumb_index", "platter", (0.16, 0.0155), 0.30, 0.014)
"""A wide flat dish taken by its near rim as a person takes a plate: a melamine serving platter,
32 cm across against the task plate's 26 cm, 0.3 kg against its 0.4, with a plate-like rim
(:data:`PLATTER_RIM`); the thumb on top of the rim, the index hooked under it (the hand's rim
hook, a two-finger precision pinch, Cutkosky 1989). Its index pad is aimed 14 mm over the bench
(a plate's 18: RIM_UNDER_Z). Held and carried like the plate (seed 1 alone: 40 deg of sag,
thumb 25-60 N, index 16-27 N).

Not in :data:`CALIBRATION_OBJECTS` yet: segmentation (:func:`.segmentation.segment`) looks for
a grasp's closing motion where the summed flexion rate is positive, and a rim hook closes with
the thumb and index EXTENDING (flexion rate -1 to -2.6 rad/s at the grasp), so its grasp is
found at the set-down or not at all and gave a sample on 1 of seeds 1-10 (7). With it in
the session the eight small objects' later draws change and the wraps lost both samples on 2
seeds (1, 6: glass and can then read power_sphere); lay-table grasp accuracy on seeds 1-10
went 30/40 -> 29/40, unpack-groceries 29/30 -> 26/30. Where it was a sample (seed 7; seed 2 in
a centred layout) the plate WAS recognised as thumb_index. :data:`WITH_PLATTER` is the session
with it, for when segmentation finds a rim hook's grasp."""
WITH_PLATTER: tuple[CalibrationObject, ...] = (*CALIBRATION_OBJECTS, PLATTER)
"""The calibration objects and :data:`PLATTER` last, at the bench's far end (the others keep
their places)."""

PERSON = {
    "rest": [0.0, -0.35, 1.05],
    "camera": [0.0, 1.6, 2.0],
    "camera_target": [0.0, 0.0, 0.9],
    "transmitter": [0.0, -0.2, 1.1],
}
"""The person stands south of the bench (hand at rest in front of the hip), the camera head
across the bench looking down at it (:func:`_person` sets it back for a longer bench), the
tracker's transmitter between person and bench."""


def calibration_seed(seed: int) -> int:
    """The calibration session's seed for a demonstration recorded with ``seed``."""
    ss = np.random.SeedSequence([int(seed) % 2**32, CALIBRATION_STREAM])
    return int(ss.generate_state(1, dtype=np.uint32)[0])


CAMERA_SPAN_M = 2.1
"""The longest row of objects (first to last, m) the camera of :data:`PERSON` sees whole: in its
60 deg field from 1.9 m an object 1.1 m out lies at the field's edge (seed 1: unseen)."""


def _person(objects: Sequence[CalibrationObject]) -> dict[str, list[float]]:
    """The person of the session: :data:`PERSON`, with the camera head set back (2.7 m from the
    bench's middle) where the objects stand in a row longer than :data:`CAMERA_SPAN_M`."""
    xs = _xs(objects)
    if xs[-1] - xs[0] <= CAMERA_SPAN_M + 1e-9:
        return PERSON
    mid = 0.5 * (xs[0] + xs[-1])
    return {**PERSON, "camera": [mid, 2.2, 2.4], "camera_target": [mid, 0.0, 0.9]}


def _xs(objects: Sequence[CalibrationObject]) -> list[float]:
    """Where along the bench (x, m) each object stands: the first at :data:`FIRST_SLOT`, then
    :data:`SPACING` apart, further where two neighbours' sides would come closer than
    :data:`GAP` (eight small objects stand where they always did, to the bit)."""
    first = FIRST_SLOT
    xs, surplus = [first * SPACING], 0.0
    for k, (a, b) in enumerate(zip(objects[:-1], objects[1:], strict=True), start=1):
        surplus += max(0.0, a.radius + b.radius + GAP - SPACING)
        xs.append((k + first) * SPACING + surplus)
    return xs


def _platter_geoms(body: mjcf.Element, o: CalibrationObject) -> None:
    """A round platter's geoms: a foot ring (:data:`PLATTER_FOOT`), a flat well and a rim of
    box segments rising to its edge (:data:`PLATTER_RIM`), the edge at ``o.size[0]``. The rim's
    segments outnumber the other geoms, so the demonstrator's size estimate (the median radial
    extent of an object's geoms) reads the platter's radius, as it reads a plate's."""
    radius = float(o.size[0])
    foot_r, foot_h = PLATTER_FOOT
    width, z_in, z_out, thick, n = PLATTER_RIM
    kw = {"contype": 3, "conaffinity": 3, "condim": 4, "friction": [0.7, 0.005, 0.0001]}
    r_in = radius - width
    body.add("geom", name=f"{o.name}_foot", type="cylinder", size=[foot_r, foot_h / 2],
             pos=[0, 0, foot_h / 2], mass=0.25 * o.mass, **kw)  # fmt: skip
    body.add("geom", name=o.name, type="cylinder", size=[r_in + 0.002, 0.0025],
             pos=[0, 0, PLATTER_WELL_TOP - 0.0025], mass=0.45 * o.mass, **kw)  # fmt: skip
    slope = float(np.arctan2(z_out - z_in, width))
    half_len = 0.5 * float(np.hypot(width, z_out - z_in))
    r_mid, z_mid = r_in + width / 2, 0.5 * (z_in + z_out)
    half_t = 1.05 * np.pi * r_mid / n  # segments meet round the circle
    for k in range(n):
        a = 2 * np.pi * k / n
        # yaw a about z, then the rim's rise (its +x end up) about the segment's own y
        yaw = np.array([np.cos(a / 2), 0.0, 0.0, np.sin(a / 2)])
        rise = np.array([np.cos(-slope / 2), 0.0, np.sin(-slope / 2), 0.0])
        w1, v1, w2, v2 = yaw[0], yaw[1:], rise[0], rise[1:]
        quat = [w1 * w2 - v1 @ v2, *(w1 * v2 + w2 * v1 + np.cross(v1, v2))]
        body.add(
            "geom", name=f"{o.name}_rim{k}", type="box", size=[half_len, half_t, thick / 2],
            pos=[r_mid * np.cos(a), r_mid * np.sin(a), z_mid], quat=quat,
            mass=0.30 * o.mass / n, **kw,
        )  # fmt: skip


def build_model(objects: Sequence[CalibrationObject] = CALIBRATION_OBJECTS) -> mujoco.MjModel:
    """The calibration bench, its objects and the person's hand, compiled (options as the
    household room's: 2 ms, implicitfast, elliptic cones, impratio 10)."""
    from lfd_bench.suites.household import demonstrator, human_hand

    arena = mjcf.RootElement(model="grasp_calibration")
    arena.compiler.angle = "radian"
    arena.option.timestep = 0.002
    arena.option.integrator = "implicitfast"
    arena.option.cone = "elliptic"
    arena.option.impratio = 10
    xs = _xs(objects)
    lo = xs[0] - max(objects[0].radius, SPACING / 2) - 0.1
    hi = xs[-1] + max(objects[-1].radius, SPACING / 2) + 0.1
    arena.worldbody.add(
        "geom", name="bench", type="box", size=[0.5 * (hi - lo), 0.3, 0.02],
        pos=[0.5 * (hi + lo), 0.0, BENCH_TOP - 0.02], contype=3, conaffinity=3, condim=4,
        friction=[0.8, 0.005, 0.0001],
    )  # fmt: skip
    for k, o in enumerate(objects):
        child = mjcf.RootElement(model=o.name)
        body = child.worldbody.add("body", name="body")
        half = o.size[-1]
        if o.shape == "platter":
            _platter_geoms(body, o)
        else:
            body.add(
                "geom", name=o.name, type=o.shape, size=list(o.size), pos=[0.0, 0.0, half],
                mass=o.mass, contype=3, conaffinity=3, condim=4, friction=[0.7, 0.005, 0.0001],
            )  # fmt: skip
        frame = arena.attach(child)
        frame.pos = [xs[k], 0.0, BENCH_TOP]
        frame.add("freejoint")
    human_hand.add_hand(arena, park=demonstrator.PARK)
    return mjcf.Physics.from_mjcf_model(arena).model.ptr


def _script(objects: Sequence[CalibrationObject]) -> GloveScript:
    """The session as a glove script: each object picked and put down :data:`REPETITIONS`
    times with its grasp, from the side the person stands on (+y)."""
    from lfd_bench.suites.household.script import parse_glove_script

    actions = []
    for o, x in zip(objects, _xs(objects), strict=True):
        for r in range(REPETITIONS):
            action = {
                "object": o.name,
                "grasp": o.grasp,
                "approach_deg": 90.0,
                "place": {"frame": "world", "pos": [x, -SHIFT_M * (r + 1), BENCH_TOP]},
                "transfer_height": 0.06,
                "reach_s": 1.0,
                "transfer_s": 0.8,
            }
            if o.grip_height is not None:
                action["grip_height"] = o.grip_height
            actions.append(action)
    raw = {
        "task": "household/grasp-calibration",
        "demonstrator": "glove-human",
        "version": 1,
        "demonstrations": 1,
        "person": _person(objects),
        "variability": {"speed": [0.9, 1.1], "via_jitter_mm": 4.0, "tremor_mm": 0.5},
        "action": actions,
    }
    return parse_glove_script(raw, Path("grasp-calibration (lfd_bench.suites.household)"))


def record_session(
    seed: int, objects: Sequence[CalibrationObject] = CALIBRATION_OBJECTS
) -> Demonstration:
    """Record the calibration session with ``seed`` (the person's motion and the sensors' draws
    both from it, as for a task demonstration) on ``objects``."""
    from lfd_bench.suites.household.demonstrator import Stage, record_on_stage

    model = build_model(objects)
    data = mujoco.MjData(model)
    stage = Stage(model, data, [o.name for o in objects])
    stage.hand.park(data)
    mujoco.mj_forward(model, data)
    # the objects settle on the bench before the person starts
    mujoco.mj_step(model, data, nstep=50)
    return record_on_stage(stage, _script(objects), seed)


def samples_of(session: Demonstration) -> list[Sample]:
    """The labelled samples of a calibration session: each found grasp matched one to one
    (:func:`.segmentation.match`) to a grasp the person was asked for, with that grasp's type.
    Found grasps no request matches, requests no grasp was found for, and grasps off by more
    than :data:`MAX_OFF_S` or that moved another object (or none) give no sample."""
    from lfd_bench.suites.household.learner.analysis import analyse
    from lfd_bench.suites.household.learner.segmentation import match

    an = analyse(session, classifier=None, calibrate=False)
    truth = session.meta["truth/actions"]
    found = [{"t_grasp": a.interval.t_grasp, "t_release": a.interval.t_release}
             for a in an.actions]  # fmt: skip
    out = []
    for i, j in match(found, truth):
        a = an.actions[i]
        asked = truth[j]
        if (
            abs(a.interval.t_grasp - float(asked["t_grasp"])) > MAX_OFF_S
            or a.obj != asked["object"]
        ):
            continue
        out.append(Sample(str(truth[j]["grasp_type"]), a.mean_glove.copy(),
                          np.asarray(a.contacts, dtype=bool), str(truth[j]["object"])))  # fmt: skip
    return out


@cache
def calibration_for_seed(seed: int) -> CalibratedClassifier:
    """The classifier trained on the calibration session of ``seed`` (recorded once per
    process; the samples are small, the recording is not kept)."""
    return CalibratedClassifier(tuple(samples_of(record_session(seed))), seed)


def calibration_for(demo: Demonstration) -> CalibratedClassifier | None:
    """The calibration of the person who recorded ``demo``: the session of
    :func:`calibration_seed` of its seed, when the suite's glove person of the same version
    recorded it (this code can then have the same person calibrate); None otherwise (a record
    of another person or version: no calibration session can be recorded for it)."""
    from lfd_bench.suites.household.demonstrator import GlovePerson

    person = GlovePerson()
    if demo.demonstrator != person.name or demo.demonstrator_version != person.version:
        return None
    return calibration_for_seed(calibration_seed(demo.seed))
