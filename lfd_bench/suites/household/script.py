"""Scripts of the glove demonstrator (``scripted_demos/household/*.toml``), validated.

Ehrenmann et al. (2002), §6 and Fig. 10: "in a single demonstration, crockery is placed for one
person"; Fig. 2 shows the record of three pick-and-place actions. A script is that
demonstration as a list of pick-and-place actions of one hand, each with

* ``object``: the object's instance name in the task (``hh_plate`` ...);
* ``grasp``: the grasp type the person uses, a name of Cutkosky's (1989) hierarchy
  (:data:`~.streams.CUTKOSKY`) that this hand performs (:data:`~.human_hand.GRASP_TYPES`);
* ``approach_deg``: heading (world yaw, deg) the hand moves along for the last centimetres of
  the reach (0: along +x);
* ``place``: where the object goes, ``{frame = "<site or object>", pos = [x, y, z] (m),
  yaw_deg}``: its base's position in that frame (a site of the scene such as the dining
  table's ``place_setting``, or another object, read when the person starts the transfer,
  as a person looks where the saucer now is before putting the cup on it); ``yaw_deg`` is
  optional (round objects keep theirs); ``via = [x, y, z]`` (optional, same frame): a point
  the object is carried over first (a shelf between side panels is reached from its open
  front; its z is ignored, the carry height holds);
* ``transfer_height`` (m, default 0.15): how high above the higher of pick and place the
  object is carried; ``approach_distance`` (m, default 0.10): length of the final approach;
* ``grip_height`` (m, optional): where on the object the hand takes it, above its base (a
  side grasp above a tray's walls);
* ``reach_s``, ``transfer_s`` (s): nominal durations of the reach and the carry; the grasp,
  lift, set-down and release take fixed human times (:mod:`.demonstrator`).

Top level: ``task``, ``demonstrator`` (``"glove-human"``), ``version``, ``demonstrations``,
``[person]`` (``rest``: the wrist's rest position [m] in ``rest_frame``; ``camera`` and
``camera_target``: the camera head and where it looks; ``transmitter``: the tracker's
transmitter [m, world]; optional ``robot_park``: [x, y, yaw_deg] of a mobile robot kept out of
the way) and ``[variability]`` (``speed``: range of the demonstration's speed factor,
``via_jitter_mm``: how far off a via point the hand goes, ``tremor_mm``: physiological tremor).

Any problem is one :class:`~lfd_bench.exceptions.InvalidTaskFileError` line naming the file, the
action and what is valid.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lfd_bench.demo.script import demonstration_count, read_script_toml, script_fields
from lfd_bench.exceptions import InvalidTaskFileError
from lfd_bench.suites.household.human_hand import GRASP_TYPES
from lfd_bench.suites.household.streams import CUTKOSKY, DEMONSTRATOR

_TOP = {"task", "demonstrator", "version", "demonstrations", "person", "variability", "action"}
_ACTION = {"object", "grasp", "approach_deg", "place", "transfer_height", "approach_distance",
           "reach_s", "transfer_s", "grip_height"}  # fmt: skip
_PLACE = {"frame", "pos", "yaw_deg", "via"}
_PERSON = {"rest", "rest_frame", "camera", "camera_target", "transmitter", "robot_park"}
_VARIABILITY = {"speed", "via_jitter_mm", "tremor_mm"}


class InvalidScriptError(InvalidTaskFileError):
    """A glove script that cannot be parsed or names something unknown (one line)."""


@dataclass(frozen=True)
class Place:
    frame: str
    pos: tuple[float, float, float]
    yaw_deg: float | None = None
    via: tuple[float, float, float] | None = None
    """A point (same frame, m) the held object is carried over on its way to ``pos``: the side
    a place is open to (a shelf between side panels is reached from its front, not across a
    panel). None: one straight stroke."""


@dataclass(frozen=True)
class PickPlace:
    """One pick-and-place action of the demonstration."""

    object: str
    grasp: str
    approach_deg: float
    place: Place
    transfer_height: float = 0.15
    approach_distance: float = 0.10
    reach_s: float = 1.2
    transfer_s: float = 1.5
    grip_height: float | None = None
    """Where on the object the hand takes it (m above its base; None: the grasp type's own)."""


@dataclass(frozen=True)
class Person:
    rest: tuple[float, float, float]
    rest_frame: str
    camera: tuple[float, float, float]
    camera_target: tuple[float, float, float]
    transmitter: tuple[float, float, float]
    robot_park: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class Variability:
    """How one demonstration differs from another (the same person, another day)."""

    speed: tuple[float, float] = (0.9, 1.1)
    via_jitter_mm: float = 5.0
    """Per-axis standard deviation of where a reach ends before the final approach (mm)."""
    tremor_mm: float = 0.5
    """RMS of the hand's physiological tremor, 8-12 Hz (Elble and Koller 1990, Tremor)."""


@dataclass(frozen=True)
class GloveScript:
    task: str
    demonstrator: str
    version: int
    demonstrations: int
    person: Person
    variability: Variability
    actions: tuple[PickPlace, ...]
    source: Path


def _fail(where: str, what: str) -> InvalidScriptError:
    return InvalidScriptError(f"{where}: {what}")


def _numbers(value: Any, n: int, where: str, name: str) -> tuple[float, ...]:
    if not (
        isinstance(value, list)
        and len(value) == n
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
    ):
        raise _fail(where, f"'{name}' must be {n} numbers, got {value!r}")
    return tuple(float(v) for v in value)


def _positive(raw: dict[str, Any], key: str, where: str, default: float) -> float:
    value = raw.get(key, default)
    if not isinstance(value, int | float) or isinstance(value, bool) or value <= 0:
        raise _fail(where, f"'{key}' must be a number > 0, got {value!r}")
    return float(value)


def _unknown(raw: dict[str, Any], valid: set[str], where: str) -> None:
    extra = set(raw) - valid
    if extra:
        raise _fail(where, f"unknown fields {sorted(extra)}; valid: {', '.join(sorted(valid))}")


def check_grasp(grasp: Any, where: str) -> str:
    """The grasp type if this hand performs it; else the one-line error naming the valid ones."""
    if grasp not in GRASP_TYPES:
        kind = "not performed by the glove demonstrator's hand" if grasp in CUTKOSKY else "unknown"
        raise _fail(
            where, f"grasp type {grasp!r} {kind}; valid grasp types: {', '.join(GRASP_TYPES)}"
        )
    return str(grasp)


def _action(raw: Any, where: str) -> PickPlace:
    if not isinstance(raw, dict):
        raise _fail(where, f"an action must be a table, got {raw!r}")
    _unknown(raw, _ACTION, where)
    for key in ("object", "grasp", "place"):
        if key not in raw:
            raise _fail(where, f"missing required field '{key}'")
    if not isinstance(raw["object"], str):
        raise _fail(where, f"'object' must be a name, got {raw['object']!r}")
    place = raw["place"]
    if not isinstance(place, dict):
        raise _fail(where, "'place' must be a table {frame, pos, yaw_deg, via}")
    _unknown(place, _PLACE, f"{where} place")
    if not isinstance(place.get("frame"), str):
        raise _fail(where, "'place' needs a 'frame' (a site or object name)")
    yaw = place.get("yaw_deg")
    if yaw is not None and (not isinstance(yaw, int | float) or isinstance(yaw, bool)):
        raise _fail(where, f"'yaw_deg' must be a number, got {yaw!r}")
    approach = raw.get("approach_deg", 0.0)
    if not isinstance(approach, int | float) or isinstance(approach, bool):
        raise _fail(where, f"'approach_deg' must be a number, got {approach!r}")
    return PickPlace(
        object=raw["object"],
        grasp=check_grasp(raw["grasp"], where),
        approach_deg=float(approach),
        place=Place(
            place["frame"],
            _numbers(place.get("pos"), 3, where, "place.pos"),  # type: ignore[arg-type]
            None if yaw is None else float(yaw),
            _numbers(place["via"], 3, where, "place.via") if "via" in place else None,  # type: ignore[arg-type]
        ),
        transfer_height=_positive(raw, "transfer_height", where, 0.15),
        approach_distance=_positive(raw, "approach_distance", where, 0.10),
        reach_s=_positive(raw, "reach_s", where, 1.2),
        transfer_s=_positive(raw, "transfer_s", where, 1.5),
        grip_height=_positive(raw, "grip_height", where, 1.0) if "grip_height" in raw else None,
    )


def _person(raw: Any, where: str) -> Person:
    if not isinstance(raw, dict):
        raise _fail(where, "[person] must be a table")
    _unknown(raw, _PERSON, f"{where} [person]")
    for key in ("rest", "camera", "camera_target", "transmitter"):
        if key not in raw:
            raise _fail(where, f"[person] misses '{key}'")
    park = raw.get("robot_park")
    return Person(
        rest=_numbers(raw["rest"], 3, where, "rest"),  # type: ignore[arg-type]
        rest_frame=str(raw.get("rest_frame", "world")),
        camera=_numbers(raw["camera"], 3, where, "camera"),  # type: ignore[arg-type]
        camera_target=_numbers(raw["camera_target"], 3, where, "camera_target"),  # type: ignore[arg-type]
        transmitter=_numbers(raw["transmitter"], 3, where, "transmitter"),  # type: ignore[arg-type]
        robot_park=None if park is None else _numbers(park, 3, where, "robot_park"),  # type: ignore[arg-type]
    )


def parse_glove_script(raw: dict[str, Any], path: Path) -> GloveScript:
    """Validate a script's parsed TOML (see the module docstring)."""
    where = str(path)
    _unknown(raw, _TOP, where)
    with script_fields(where):
        if raw["demonstrator"] != DEMONSTRATOR:
            got = raw["demonstrator"]
            raise _fail(where, f"demonstrator must be {DEMONSTRATOR!r}, got {got!r}")
        var = raw.get("variability", {})
        if not isinstance(var, dict) or set(var) - _VARIABILITY:
            raise _fail(where, f"[variability] takes only {', '.join(sorted(_VARIABILITY))}")
        variability = Variability(
            **{k: tuple(v) if isinstance(v, list) else v for k, v in var.items()}
        )
        lo, hi = variability.speed
        if not 0 < lo <= hi:
            raise _fail(where, f"speed must be 0 < low <= high, got {list(variability.speed)}")
        actions = raw.get("action")
        if not isinstance(actions, list) or not actions:
            raise _fail(where, "a script needs at least one [[action]]")
        return GloveScript(
            task=str(raw["task"]),
            demonstrator=DEMONSTRATOR,
            version=int(raw["version"]),
            demonstrations=demonstration_count(raw, where),
            person=_person(raw.get("person"), where),
            variability=variability,
            actions=tuple(_action(a, f"{where} action[{i}]") for i, a in enumerate(actions)),
            source=path,
        )


def load_glove_script(path: str | Path) -> GloveScript:
    """Parse and validate a script file; any problem is one :class:`InvalidScriptError` line."""
    path = Path(path)
    return parse_glove_script(read_script_toml(path), path)
