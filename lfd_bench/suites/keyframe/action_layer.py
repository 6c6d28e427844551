"""The action layer: ten motion-captured takes of each of Table 1's 14 action primitives.

Cui et al. (2024), §4.2-§4.3: before any task is taught, the demonstrator performs every
primitive of the library (Table 1) ten times and the takes are recorded; the library is built
from them (:mod:`.learner.library`). The takes here are played by the same person and capture
system as the tasks (:mod:`.demonstrator`): each take is a one-stroke :class:`.script.MocapScript`
built from ``scripted_demos/keyframe/action-primitives.toml`` (the file documents its fields),
recorded with :func:`.demonstrator.record` into the repository's demonstration format.

Each take differs from the others of its primitive by more than the person's speed, via-point
scatter and tremor: its amplitude steps from the small to the large end of the primitive's
range over the ten takes, and its start and end are moved within ``spread_mm``, so the library
sees its class, not one motion repeated. The primitive's name is kept as truth only
(``meta["truth/primitive"]``), for scoring the matching; the learner reads the acting arm
(``meta["action_layer/arm"]``, which the operator knows) and the streams.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from lfd_bench._resources import data_dir
from lfd_bench.demo.record import Demonstration, Stream
from lfd_bench.demo.script import demonstration_count, read_script_toml, script_fields
from lfd_bench.exceptions import InvalidTaskFileError
from lfd_bench.suites.keyframe.demonstrator import GRIP_S, record
from lfd_bench.suites.keyframe.person import ARMS
from lfd_bench.suites.keyframe.script import (
    DEMONSTRATOR,
    MocapScript,
    SceneObject,
    Variability,
    Via,
)

TASK = "keyframe/action-primitives"
"""The demonstrations' task field: the action layer is no task of the registry."""
EVENTS = ("open", "close", "keyframe")
MAX_ARC_STEP_DEG = 45.0
"""Pass-through via points along an arc at most this far apart: the person's minimum-jerk
spline through them stays within about 1 % of the radius of the circle."""
LEAD_S = 1.0
"""The hand rests this long at S before the stroke (and at E after it)."""
BLOCK_MM = 40.0
"""The block a jaw take closes on or opens from: the paper's 4 cm blocks (Table 6)."""
_TOP = {"kind", "demonstrator", "version", "seed", "arm", "euler", "demonstrations",
        "variability", "rest", "primitive"}  # fmt: skip
_PRIMITIVE = {"name", "start", "end", "start_euler", "end_euler", "chord_mm", "radius_mm",
              "spread_mm", "sweep_deg", "bend_toward", "turn_deg", "duration_s",
              "event"}  # fmt: skip


@dataclass(frozen=True)
class PrimitiveSpec:
    """How the person performs one primitive (mm, deg, s); ranges are (first take, last)."""

    name: str
    start: np.ndarray
    end: np.ndarray
    start_euler: np.ndarray
    end_euler: np.ndarray
    chord_mm: tuple[float, float] | None
    radius_mm: tuple[float, float] | None
    spread_mm: float
    sweep_deg: tuple[float, float]
    bend_toward: np.ndarray
    turn_deg: tuple[float, float]
    duration_s: tuple[float, float]
    event: str | None


@dataclass(frozen=True)
class ActionLayerScript:
    demonstrator: str
    version: int
    seed: int
    arm: str
    demonstrations: int
    variability: Variability
    rest: Via
    primitives: tuple[PrimitiveSpec, ...]
    source: Path

    @property
    def primitive_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.primitives)


def _fail(where: str, what: str) -> InvalidTaskFileError:
    return InvalidTaskFileError(f"{where}: {what}")


def _vec3(raw: Any, where: str, key: str) -> np.ndarray:
    v = raw.get(key) if isinstance(raw, dict) else None
    if not (isinstance(v, list) and len(v) == 3 and all(isinstance(x, int | float) for x in v)):
        raise _fail(where, f"'{key}' must be three numbers, got {v!r}")
    return np.array(v, dtype=float)


def _pair(
    raw: dict[str, Any], key: str, where: str, default: tuple[float, float] | None
) -> tuple[float, float] | None:
    v = raw.get(key)
    if v is None:
        return default
    if not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, int | float) for x in v)):
        raise _fail(where, f"'{key}' must be two numbers [first take, last take], got {v!r}")
    return float(v[0]), float(v[1])


def _primitive(raw: Any, where: str) -> PrimitiveSpec:
    if not isinstance(raw, dict) or not isinstance(raw.get("name"), str):
        raise _fail(where, "a [[primitive]] needs a 'name'")
    unknown = set(raw) - _PRIMITIVE
    if unknown:
        valid = ", ".join(sorted(_PRIMITIVE))
        raise _fail(where, f"unknown fields {sorted(unknown)}; valid: {valid}")
    event = raw.get("event")
    if event is not None and event not in EVENTS:
        raise _fail(where, f"event must be one of {', '.join(EVENTS)}, got {event!r}")
    start_euler = _vec3(raw, where, "start_euler") if "start_euler" in raw else None
    end_euler = _vec3(raw, where, "end_euler") if "end_euler" in raw else start_euler
    duration = _pair(raw, "duration_s", where, None)
    if duration is None or not 0 < duration[0] <= duration[1]:
        raise _fail(where, "'duration_s' must be [low, high] seconds, 0 < low <= high")
    return PrimitiveSpec(
        name=raw["name"],
        start=_vec3(raw, where, "start"),
        end=_vec3(raw, where, "end"),
        start_euler=start_euler if start_euler is not None else np.full(3, np.nan),
        end_euler=end_euler if end_euler is not None else np.full(3, np.nan),
        chord_mm=_pair(raw, "chord_mm", where, None),
        radius_mm=_pair(raw, "radius_mm", where, None),
        spread_mm=float(raw.get("spread_mm", 0.0)),
        sweep_deg=_pair(raw, "sweep_deg", where, (0.0, 0.0)),
        bend_toward=_vec3(raw, where, "bend_toward") if "bend_toward" in raw else np.zeros(3),
        turn_deg=_pair(raw, "turn_deg", where, (0.0, 0.0)),
        duration_s=duration,
        event=event,
    )


def load_action_script(path: str | Path | None = None) -> ActionLayerScript:
    """Parse and validate the action-layer script (the shipped one by default); any problem is
    one :class:`InvalidTaskFileError` line."""
    path = Path(path) if path is not None else default_script_path()
    where = str(path)
    raw = read_script_toml(path)
    unknown = set(raw) - _TOP
    if unknown:
        raise _fail(where, f"unknown fields {sorted(unknown)}")
    with script_fields(where):
        if raw["kind"] != "action-layer" or raw["demonstrator"] != DEMONSTRATOR:
            raise _fail(where, f"not an action-layer script of the {DEMONSTRATOR} demonstrator")
        if raw["arm"] not in ARMS:
            raise _fail(where, f"arm must be one of {', '.join(ARMS)}, got {raw['arm']!r}")
        rest = raw["rest"]
        rest_via = Via(tuple(_vec3(rest, where, "pos")), tuple(_vec3(rest, where, "euler")), 0.0)
        prims = tuple(_primitive(p, f"{where} primitive[{i}]")
                      for i, p in enumerate(raw["primitive"]))  # fmt: skip
        names = [p.name for p in prims]
        if len(set(names)) != len(names):
            raise _fail(where, "primitive names must be unique")
        euler = _vec3(raw, where, "euler")  # a primitive naming none keeps this attitude
        prims = tuple(
            replace(p, start_euler=euler, end_euler=euler) if np.isnan(p.start_euler).any() else p
            for p in prims
        )
        return ActionLayerScript(
            demonstrator=DEMONSTRATOR,
            version=int(raw["version"]),
            seed=int(raw["seed"]),
            arm=str(raw["arm"]),
            demonstrations=demonstration_count(raw, where),
            variability=Variability(**{k: tuple(v) if isinstance(v, list) else v
                                       for k, v in raw.get("variability", {}).items()}),
            rest=rest_via,
            primitives=prims,
            source=path,
        )  # fmt: skip


def default_script_path() -> Path:
    return data_dir("scripted_demos") / "keyframe" / "action-primitives.toml"


def _step(rng_pair: tuple[float, float], i: int, n: int) -> float:
    """The i-th of n values stepping evenly from the pair's first to its second."""
    a, b = rng_pair
    return a if n == 1 else a + (b - a) * i / (n - 1)


def _arc_points(s: np.ndarray, e: np.ndarray, sweep_deg: float, bend: np.ndarray) -> np.ndarray:
    """Points along the circular arc from S to E of ``sweep_deg``, bulging towards ``bend``
    (its component across SE), at most :data:`MAX_ARC_STEP_DEG` apart; S and E included."""
    chord = e - s
    length = float(np.linalg.norm(chord))
    across = bend - (bend @ chord) / max(length**2, 1e-12) * chord
    if sweep_deg <= 0 or length < 1e-9 or np.linalg.norm(across) < 1e-9:
        return np.array([s, e])
    n = across / np.linalg.norm(across)
    half = np.radians(sweep_deg) / 2.0
    r = length / (2.0 * np.sin(half))
    centre = (s + e) / 2.0 - n * r * np.cos(half)  # M sits at r (1 - cos(half)) towards n
    u, v = (s - centre) / r, n  # the arc runs from S over M (the n side) to E
    k = int(np.ceil(np.degrees(2 * half) / MAX_ARC_STEP_DEG))
    w = (v - np.cos(half) * u) / np.sin(half)  # in-plane, so that phi = half gives M
    phis = np.linspace(0.0, 2 * half, k + 1)
    return centre + r * (np.cos(phis)[:, None] * u + np.sin(phis)[:, None] * w)


def take_script(spec: ActionLayerScript, prim: PrimitiveSpec, i: int, rng: np.random.Generator
                ) -> tuple[MocapScript, float]:  # fmt: skip
    """Take ``i`` of a primitive as a one-stroke mocap script, and the lead time (s) cut from
    the recording's start (an opening take starts with the block already held)."""
    n = spec.demonstrations
    s = prim.start + rng.uniform(-prim.spread_mm, prim.spread_mm, 3)
    e = prim.end + rng.uniform(-prim.spread_mm, prim.spread_mm, 3)
    sweep = _step(prim.sweep_deg, i, n)
    if prim.radius_mm is not None:
        chord = 2.0 * _step(prim.radius_mm, i, n) * np.sin(np.radians(sweep) / 2.0)
    elif prim.chord_mm is not None:
        chord = _step(prim.chord_mm, i, n)
    else:
        chord = None
    if chord is not None:
        d = prim.end - prim.start
        d = d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-9 else _unit(rng.normal(size=3))
        e = s + chord * d
    pts = _arc_points(s, e, sweep, prim.bend_toward)
    r0 = Rotation.from_euler("ZYX", prim.start_euler, degrees=True)
    r1 = Rotation.from_euler("ZYX", prim.end_euler, degrees=True)
    turn = _step(prim.turn_deg, i, n)
    r1 = r1 * Rotation.from_euler("x", turn, degrees=True)  # about the tool's approach axis
    wobble = [Rotation.from_rotvec(np.radians(1.5) * rng.normal(size=3)) for _ in range(2)]
    r0, r1 = wobble[0] * r0, wobble[1] * r1
    eu0 = tuple(float(x) for x in r0.as_euler("ZYX", degrees=True))
    eu1 = tuple(float(x) for x in r1.as_euler("ZYX", degrees=True))
    total = float(rng.uniform(*prim.duration_s))
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    share = seg / seg.sum() if seg.sum() > 1e-9 else np.full(len(seg), 1.0 / len(seg))
    lead = LEAD_S + GRIP_S + 0.2 if prim.event == "open" else 0.0
    objects: tuple[SceneObject, ...] = ()
    first = Via(tuple(pts[0]), eu0, 0.0 if prim.event == "open" else 0.4,
                pause=LEAD_S + lead, grasp="block" if prim.event == "open" else None)  # fmt: skip
    if prim.event in ("open", "close"):
        at = pts[0] if prim.event == "open" else pts[-1]
        objects = (SceneObject("block", tuple(float(x) for x in at), BLOCK_MM),)
    vias = [first]
    for k, p in enumerate(pts[1:], start=1):
        last = k == len(pts) - 1
        vias.append(Via(tuple(p), eu1 if last else _slerp_euler(r0, r1, k / (len(pts) - 1)),
                        max(total * share[k - 1], 0.05), pause=LEAD_S if last else 0.0,
                        keyframe=last and prim.event == "keyframe",
                        grasp="block" if last and prim.event == "close" else None,
                        release="block" if last and prim.event == "open" else None))  # fmt: skip
    rest = spec.rest
    script = MocapScript(
        task=TASK,
        demonstrator=DEMONSTRATOR,
        version=spec.version,
        demonstrations=1,
        variability=spec.variability,
        objects=objects,
        arms={spec.arm: tuple(vias), _other(spec.arm): (rest,)},
        source=spec.source,
    )
    return script, lead


def _slerp_euler(r0: Rotation, r1: Rotation, u: float) -> tuple[float, float, float]:
    r = r0 * Rotation.from_rotvec(u * (r0.inv() * r1).as_rotvec())
    return tuple(float(x) for x in r.as_euler("ZYX", degrees=True))  # type: ignore[return-value]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _other(arm: str) -> str:
    return ARMS[1 - ARMS.index(arm)]


def crop(demo: Demonstration, lead_s: float) -> Demonstration:
    """The recording from ``lead_s`` on (the capture operator starts the take late), on the same
    clock shifted to start at 0; the meta's frame count and truth times follow."""
    if lead_s <= 0:
        return demo
    hz = float(demo.meta["frame_hz"])
    k = int(round(lead_s * hz))
    t0 = k / hz
    streams = {}
    for name, s in demo.streams.items():
        keep = s.t >= t0 - 1e-9
        streams[name] = Stream(np.round((s.t[keep] - t0) * hz) / hz, s.x[keep])
    meta = dict(demo.meta, frames=int(demo.meta["frames"]) - k)
    for arm in ARMS:
        kfs = meta[f"truth/keyframes/{arm}"]
        meta[f"truth/keyframes/{arm}"] = [t - t0 for t in kfs if t >= t0]
        meta[f"truth/jaw_events/{arm}"] = [[t - t0, *rest] for t, *rest in
                                           meta[f"truth/jaw_events/{arm}"] if t >= t0]  # fmt: skip
    return replace(demo, streams=streams, meta=meta)


def take_seed(spec: ActionLayerScript, p: int, i: int) -> int:
    """Independent seed of take ``i`` of primitive ``p``."""
    return int(np.random.SeedSequence([spec.seed, p, i]).generate_state(1, dtype=np.uint32)[0])


def record_take(spec: ActionLayerScript, p: int, i: int) -> Demonstration:
    """Record take ``i`` of primitive ``p``, its name kept as truth."""
    seed = take_seed(spec, p, i)
    prim = spec.primitives[p]
    script, lead = take_script(spec, prim, i, np.random.default_rng([seed, 1]))
    demo = crop(record(script, seed), lead)
    meta = dict(demo.meta, **{"truth/primitive": prim.name, "action_layer/arm": spec.arm,
                              "action_layer/take": i})  # fmt: skip
    return replace(demo, meta=meta)


def record_action_layer(path: str | Path | None = None) -> list[Demonstration]:
    """Every take of every primitive of the script (14 x 10 for the shipped one)."""
    spec = load_action_script(path)
    return [record_take(spec, p, i)
            for p in range(len(spec.primitives)) for i in range(spec.demonstrations)]  # fmt: skip


@cache
def shipped_action_layer() -> tuple[Demonstration, ...]:
    """The shipped script's takes, recorded once per process (about 20 s on one core)."""
    return tuple(record_action_layer())


def matching_report(test_per_primitive: int = 3) -> str:
    """The held-out confusion matrix of Table 1's library over the shipped action layer
    (:func:`.learner.library.held_out_confusion`), with and without the S and E positions."""
    from lfd_bench.suites.keyframe.learner import library

    demos = shipped_action_layer()
    takes = [library.take_of(d) for d in demos]
    names = [str(d.meta["truth/primitive"]) for d in demos]
    out = []
    for title, weights in (
        ("S, E positions in 200 mm units (the learner's)", library.DEFAULT_WEIGHTS),
        ("|SE|, bend (R) and pose change alone (§4.5)",
         replace(library.DEFAULT_WEIGHTS, position_weight=0.0)),
    ):  # fmt: skip
        c = library.held_out_confusion(takes, names, test_per_primitive, weights)
        folds = f"{test_per_primitive} consecutive takes of each primitive held out per fold"
        out += [f"{title}; {folds}", c.format(), ""]
    return "\n".join(out)


if __name__ == "__main__":  # python -m lfd_bench.suites.keyframe.action_layer
    print(matching_report())
