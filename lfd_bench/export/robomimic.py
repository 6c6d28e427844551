"""robomimic-style HDF5: one file, one ``data/demo_<k>`` group per episode.

Layout (robomimic's "Dataset Structure", https://robomimic.github.io/docs/datasets/overview.html):

- ``data`` attrs: ``total`` (samples in all episodes), ``env_args`` (JSON: ``env_name`` the
  gymnasium id when the file holds one task, ``env_type`` 2 = gym, ``env_kwargs`` the
  perception), ``lfd_bench`` (JSON version stamp: lfd-bench and simulator versions, the task ids
  and versions, the export format version, the run it came from).
- ``data/demo_<k>`` attrs: ``num_samples``, ``lfd_bench_name``, ``kind`` (demonstration or
  trial), ``task``, ``success`` (when known), ``info`` (JSON: seed, learner, failure,
  demonstrator, versions, what the actions are); datasets ``obs/<key>`` (stream names with
  ``/`` written as ``.``: ``robot.qpos``, ``object.block``; the ``obs`` group's ``keys`` attr maps
  them back), ``actions`` (T, A), ``rewards`` (T,), ``dones`` (T,), and for trials ``states``
  (``[time, qpos, qvel]`` of the whole MuJoCo model).
- ``data/demo_<k>/lfd_bench`` (demonstrations only): the raw record, lossless: attr ``header``
  (the demonstration file's JSON header: task, demonstrator, seed, events, meta, versions) and
  ``streams/<i>`` groups (attr ``name``; datasets ``t`` and ``x``), ``truth/*`` included.
  :func:`read_demonstrations` rebuilds the :class:`~lfd_bench.demo.record.Demonstration`\\ s.
- ``mask/<filter>``: robomimic's filter keys (``demonstrations``, ``trials``, ``success``,
  ``failure``, and one per task), each the list of ``demo_<k>`` names.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from lfd_bench.demo.record import Demonstration, demonstration_from
from lfd_bench.exceptions import InvalidDemoFileError
from lfd_bench.export._atomic import atomic_path
from lfd_bench.export._deps import require
from lfd_bench.export.episodes import Episode
from lfd_bench.versions import FORMAT_VERSION

__all__ = ["obs_key", "read_demonstrations", "write_robomimic"]

GYM_ENV_TYPE = 2
"""robomimic's ``EnvType.GYM_TYPE``."""


def obs_key(name: str) -> str:
    """An observation's dataset name: ``/`` would make nested HDF5 groups, so it becomes ``.``."""
    return name.replace("/", ".")


def _raw_header(demo: Demonstration, versions: dict[str, Any]) -> dict[str, Any]:
    return {
        "format": FORMAT_VERSION,
        "task": demo.task,
        "demonstrator": demo.demonstrator,
        "demonstrator_version": demo.demonstrator_version,
        "seed": demo.seed,
        "events": [e.to_dict() for e in demo.events],
        "meta": demo.meta,
        "streams": sorted(demo.streams),
        "versions": versions,
    }


def _put(group: Any, name: str, data: np.ndarray) -> None:
    """A dataset, gzip-compressed when it is large enough to gain (h5py reads it as any)."""
    data = np.asarray(data)
    if data.size >= 1024:
        group.create_dataset(name, data=data, compression="gzip", compression_opts=4)
    else:
        group.create_dataset(name, data=data)


def _write_episode(group: Any, ep: Episode) -> None:
    group.attrs["num_samples"] = ep.length
    group.attrs["lfd_bench_name"] = ep.name
    group.attrs["kind"] = ep.kind
    group.attrs["task"] = ep.task
    if ep.success is not None:
        group.attrs["success"] = bool(ep.success)
    group.attrs["info"] = json.dumps(ep.info, sort_keys=True)
    obs = group.create_group("obs")
    obs.attrs["keys"] = json.dumps({obs_key(n): n for n in ep.obs}, sort_keys=True)
    for name, values in ep.obs.items():
        _put(obs, obs_key(name), np.asarray(values, dtype=np.float64))
    _put(group, "actions", np.asarray(ep.actions, dtype=np.float64))
    group.create_dataset("rewards", data=ep.rewards())
    group.create_dataset("dones", data=ep.dones())
    group.create_dataset("timestamps", data=np.asarray(ep.t, dtype=np.float64))
    if ep.states is not None:
        _put(group, "states", np.asarray(ep.states, dtype=np.float64))
    if ep.demo is not None:
        raw = group.create_group("lfd_bench")
        raw.attrs["header"] = json.dumps(_raw_header(ep.demo, ep.info.get("versions", {})))
        streams = raw.create_group("streams")
        for i, name in enumerate(sorted(ep.demo.streams)):
            s = ep.demo.streams[name]
            g = streams.create_group(f"{i:03d}")
            g.attrs["name"] = name
            _put(g, "t", np.asarray(s.t, dtype=np.float64))
            _put(g, "x", np.asarray(s.x, dtype=np.float64))


def _masks(episodes: list[Episode], names: list[str]) -> dict[str, list[str]]:
    masks: dict[str, list[str]] = {}
    for ep, name in zip(episodes, names, strict=True):
        keys = [f"{ep.kind}s", ep.task.replace("/", ".")]
        if ep.success is not None:
            keys.append("success" if ep.success else "failure")
        for key in keys:
            masks.setdefault(key, []).append(name)
    return masks


def write_robomimic(
    episodes: list[Episode], out: Path, stamp: dict[str, Any], env_kwargs: dict[str, Any]
) -> Path:
    """Write ``episodes`` to the HDF5 file ``out`` (atomically; ``out`` must not exist)."""
    h5py = require("h5py")
    from lfd_bench.envs import env_id

    out = Path(out)
    tasks = sorted({ep.task for ep in episodes})
    env_args = {
        "env_name": env_id(tasks[0]) if len(tasks) == 1 else None,
        "env_type": GYM_ENV_TYPE,
        "env_kwargs": env_kwargs,
        "env_names": {t: env_id(t) for t in tasks},
    }
    names = [f"demo_{k}" for k in range(len(episodes))]
    with atomic_path(out, directory=False) as tmp:
        with h5py.File(tmp, "w") as f:
            data = f.create_group("data")
            data.attrs["total"] = int(sum(ep.length for ep in episodes))
            data.attrs["env_args"] = json.dumps(env_args, sort_keys=True)
            data.attrs["lfd_bench"] = json.dumps(stamp, sort_keys=True)
            for ep, name in zip(episodes, names, strict=True):
                _write_episode(data.create_group(name), ep)
            mask = f.create_group("mask")
            for key, members in _masks(episodes, names).items():
                mask.create_dataset(key, data=np.array(members, dtype="S"))
    return out


def _demo_order(name: str) -> int:
    return int(name.split("_", 1)[1]) if name.split("_", 1)[-1].isdigit() else 1 << 30


def read_demonstrations(path: str | Path) -> list[Demonstration]:
    """The demonstrations of an exported file, rebuilt from their raw records (equal to the
    originals: same streams, events, meta), in file order; trials are skipped."""
    h5py = require("h5py")
    from lfd_bench.demo.record import Stream

    path = Path(path)
    out = []
    try:
        with h5py.File(path, "r") as f:
            data = f["data"]
            for name in sorted(data, key=_demo_order):
                group = data[name]
                if "lfd_bench" not in group:
                    continue
                raw = group["lfd_bench"]
                header = json.loads(raw.attrs["header"])
                streams = {}
                for g in raw["streams"].values():
                    streams[str(g.attrs["name"])] = Stream(g["t"][()], g["x"][()])
                if sorted(streams) != sorted(header["streams"]):
                    raise InvalidDemoFileError(f"{path}: {name} lacks some of its streams")
                out.append(demonstration_from(header, streams))
    except (OSError, KeyError, ValueError) as exc:
        raise InvalidDemoFileError(f"{path}: not an lfd-bench robomimic export ({exc})") from None
    return out
