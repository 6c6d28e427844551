"""The demonstration record and its file format.

A :class:`Demonstration` is what a demonstrator produced: named streams, each a ``(T, ...)`` float
array with its own timestamps, and a list of time-stamped events (button presses, gripper
commands). On disk it is one ``.npz`` file written and read with ``allow_pickle=False``: a JSON
header (task, demonstrator and its version, seed, events, versions) stored as a string array,
and two arrays per stream, ``<name>:t`` and ``<name>:x``. Loading validates everything and raises
:class:`~lfd_bench.exceptions.InvalidDemoFileError` with one line saying what is wrong.
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.versions import FORMAT_VERSION, versions

_HEADER = "header"


@dataclass(frozen=True)
class Stream:
    """One recorded signal: timestamps (T,) and values (T, ...)."""

    t: np.ndarray
    x: np.ndarray


@dataclass(frozen=True)
class Event:
    """Something that happened at time ``t``: a button press, a gripper command."""

    t: float
    kind: str
    info: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"t": self.t, "kind": self.kind, **self.info}


@dataclass(frozen=True)
class Demonstration:
    """A recorded demonstration of one task by one (synthetic) demonstrator.

    ``demonstrator`` is the name in the demonstrator registry (and in the task file): it says
    how the task was demonstrated and so which streams and events the record holds."""

    task: str
    demonstrator: str
    demonstrator_version: int
    seed: int
    streams: dict[str, Stream]
    events: tuple[Event, ...]
    meta: dict[str, Any] = field(default_factory=dict)

    def stream(self, name: str) -> Stream:
        try:
            return self.streams[name]
        except KeyError:
            raise InvalidDemoFileError(
                f"demonstration of {self.task} has no stream {name!r}; "
                f"it has {sorted(self.streams)}"
            ) from None

    @property
    def duration(self) -> float:
        return max(float(s.t[-1]) for s in self.streams.values())

    def save(self, path: str | Path) -> Path:
        """Write the demonstration to ``path`` (.npz); returns the path written."""
        path = Path(path)
        header = {
            "format": FORMAT_VERSION,
            "task": self.task,
            "demonstrator": self.demonstrator,
            "demonstrator_version": self.demonstrator_version,
            "seed": self.seed,
            "events": [e.to_dict() for e in self.events],
            "meta": self.meta,
            "streams": sorted(self.streams),
            "versions": versions(),
        }
        arrays: dict[str, np.ndarray] = {_HEADER: np.array(json.dumps(header))}
        for name, s in self.streams.items():
            arrays[f"{name}:t"] = np.asarray(s.t, dtype=np.float64)
            arrays[f"{name}:x"] = np.asarray(s.x, dtype=np.float64)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        with open(tmp, "wb") as f:
            np.savez_compressed(f, **arrays)
        tmp.replace(path)
        return path


def _fail(path: Path, what: str) -> InvalidDemoFileError:
    return InvalidDemoFileError(f"{path}: not a valid demonstration file: {what}")


def _read_header(path: Path, files: Any) -> dict[str, Any]:
    if _HEADER not in files:
        raise _fail(path, "no header")
    raw = files[_HEADER]
    if raw.dtype.kind != "U" or raw.shape != ():
        raise _fail(path, "header is not a string")
    try:
        header = json.loads(str(raw))
    except json.JSONDecodeError as exc:
        raise _fail(path, f"header is not JSON ({exc.msg})") from None
    if not isinstance(header, dict):
        raise _fail(path, "header is not a JSON object")
    required = (
        "format",
        "task",
        "demonstrator",
        "demonstrator_version",
        "seed",
        "events",
        "streams",
    )
    missing = [k for k in required if k not in header]
    if missing:
        raise _fail(path, f"header misses {missing}")
    if header["format"] != FORMAT_VERSION:
        raise _fail(
            path, f"format version {header['format']} (this lfd-bench reads {FORMAT_VERSION})"
        )
    return header


def _read_stream(path: Path, files: Any, name: str) -> Stream:
    keys = (f"{name}:t", f"{name}:x")
    for key in keys:
        if key not in files:
            raise _fail(path, f"stream {name!r} lacks array {key!r}")
    t, x = (files[k] for k in keys)
    for key, arr in zip(keys, (t, x), strict=True):
        if arr.dtype.kind not in "fiu":
            raise _fail(path, f"array {key!r} is not numeric (dtype {arr.dtype})")
        if not np.all(np.isfinite(arr)):
            raise _fail(path, f"array {key!r} contains NaN or infinite values")
    if t.ndim != 1 or x.ndim < 1 or x.shape[0] != t.shape[0] or t.shape[0] < 2:
        raise _fail(path, f"stream {name!r} has timestamps {t.shape} for values {x.shape}")
    if np.any(np.diff(t) <= 0):
        raise _fail(path, f"stream {name!r} timestamps are not increasing")
    return Stream(t.astype(np.float64), x.astype(np.float64))


def load_demonstration(path: str | Path) -> Demonstration:
    """Read and validate a demonstration file written by :meth:`Demonstration.save`."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as files:
            header = _read_header(path, files)
            streams = {n: _read_stream(path, files, n) for n in header["streams"]}
    except InvalidDemoFileError:
        raise
    except FileNotFoundError:
        raise InvalidDemoFileError(f"{path}: no such demonstration file") from None
    except (OSError, ValueError, zipfile.BadZipFile, EOFError, KeyError) as exc:
        raise _fail(path, f"cannot read it ({type(exc).__name__}: {exc})") from None
    _check_shapes(path, streams)
    try:
        return demonstration_from(header, streams)
    except (TypeError, KeyError, ValueError, AttributeError) as exc:
        raise _fail(path, f"malformed header ({type(exc).__name__}: {exc})") from None


_POSE_WIDTH = 7
"""Pose streams are (T, 7): position and (w, x, y, z) quaternion."""


def _check_shapes(path: Path, streams: dict[str, Stream]) -> None:
    """The widths the learners rely on: (T, joints) for joints, (T, 7) for poses."""
    for name, s in streams.items():
        if name.endswith("pose") and s.x.shape[1:] != (_POSE_WIDTH,):
            raise _fail(path, f"stream {name!r} must be (T, 7) poses, got {s.x.shape}")
        if name == "robot/qpos" and s.x.ndim != 2:
            raise _fail(path, f"stream {name!r} must be (T, joints), got {s.x.shape}")


def demonstration_from(header: dict[str, Any], streams: dict[str, Stream]) -> Demonstration:
    """A demonstration from a validated header and its streams (the file reader's last step;
    exporters that keep the raw record rebuild it with this too)."""
    events = tuple(
        Event(float(e["t"]), str(e["kind"]), {k: v for k, v in e.items() if k not in ("t", "kind")})
        for e in header["events"]
    )
    return Demonstration(
        task=str(header["task"]),
        demonstrator=str(header["demonstrator"]),
        demonstrator_version=int(header["demonstrator_version"]),
        seed=int(header["seed"]),
        streams=streams,
        events=events,
        meta=dict(header.get("meta", {})),
    )
