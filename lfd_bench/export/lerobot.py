"""The LeRobot dataset layout, codebase version v2.0 (one parquet file per episode).

A LeRobot dataset has one feature schema, so the export writes one dataset per (kind, task):
``OUT/demonstrations/<suite>.<name>-vN/`` and ``OUT/trials/<suite>.<name>-vN/``, each with

- ``meta/info.json``: ``codebase_version`` "v2.0", ``robot_type``, ``fps`` 25, ``features``
  (dtype, shape, names of ``observation.state``, ``action``, ``timestamp``, ``frame_index``,
  ``episode_index``, ``index``, ``task_index``, ``next.reward``, ``next.done``),
  ``total_episodes``, ``total_frames``, ``total_tasks``, ``total_videos`` (0: no camera frames
  are exported), ``total_chunks``, ``chunks_size``, ``splits``, ``data_path``, ``video_path``
  (null), and ``lfd_bench`` (the version stamp and, per episode, seed, learner, success, failure);
- ``meta/episodes.jsonl`` (``episode_index``, ``tasks``, ``length``), ``meta/tasks.jsonl``
  (``task_index``, ``task``), ``meta/stats.json`` (``mean``, ``std``, ``min``, ``max`` per
  numeric feature);
- ``data/chunk-000/episode_000000.parquet``: one row per 25 Hz frame.

``observation.state`` is the episode's observations concatenated in sorted name order
(``info.json`` names every element, e.g. ``qpos[0]``, ``object/block[3]``). An observed human's
demonstration has no robot actions: ``action`` then has shape [0] (empty lists). An episode
with no frames (a trial whose plan failed never moved) is left out and listed under
``lfd_bench.empty_episodes``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from lfd_bench.export._atomic import atomic_path
from lfd_bench.export._deps import require
from lfd_bench.export.episodes import CONTROL_HZ, Episode
from lfd_bench.harness.results import json_safe

__all__ = ["CODEBASE_VERSION", "write_lerobot"]

CODEBASE_VERSION = "v2.0"
CHUNKS_SIZE = 1000
DATA_PATH = "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet"


def _state(ep: Episode) -> tuple[np.ndarray, list[str]]:
    cols, names = [], []
    for key in sorted(ep.obs):
        x = np.asarray(ep.obs[key], dtype=np.float64).reshape(ep.length, -1)
        cols.append(x)
        names += [f"{key}[{i}]" for i in range(x.shape[1])]
    return np.concatenate(cols, axis=1), names


def _stats(values: np.ndarray) -> dict[str, list[float]]:
    v = values.reshape(len(values), -1).astype(np.float64)
    if v.shape[1] == 0 or len(v) == 0:
        return {"mean": [], "std": [], "min": [], "max": []}
    return {
        "mean": v.mean(0).tolist(),
        "std": v.std(0).tolist(),
        "min": v.min(0).tolist(),
        "max": v.max(0).tolist(),
    }


def _robot_type(task: str) -> str:
    from lfd_bench.tasks import get_task

    return get_task(task).robot


def _write_dataset(root: Path, episodes: list[Episode], stamp: dict[str, Any]) -> dict[str, Any]:
    pa = require("pyarrow")
    pq = require("pyarrow.parquet")
    kept = [ep for ep in episodes if ep.length]
    tasks = sorted({ep.task for ep in kept})
    task_index = {t: i for i, t in enumerate(tasks)}
    (root / "meta").mkdir(parents=True)
    state_names: list[str] | None = None
    action_dim = kept[0].actions.shape[1] if kept else 0
    index = 0
    all_state, all_action, all_t = [], [], []
    episode_lines, episode_info = [], []
    for k, ep in enumerate(kept):
        state, names = _state(ep)
        if state_names is None:
            state_names = names
        elif names != state_names or ep.actions.shape[1] != action_dim:
            raise ValueError(f"episode {ep.name} has other observations or actions than the rest")
        n = ep.length
        t = (np.asarray(ep.t) - ep.t[0]).astype(np.float32)
        done = np.zeros(n, dtype=bool)
        done[-1] = True
        table = pa.table(
            {
                "observation.state": pa.array(
                    list(state.astype(np.float32)), type=pa.list_(pa.float32())
                ),
                "action": pa.array(
                    list(ep.actions.astype(np.float32)), type=pa.list_(pa.float32())
                ),
                "timestamp": pa.array(t, type=pa.float32()),
                "frame_index": pa.array(np.arange(n), type=pa.int64()),
                "episode_index": pa.array(np.full(n, k), type=pa.int64()),
                "index": pa.array(np.arange(index, index + n), type=pa.int64()),
                "task_index": pa.array(np.full(n, task_index[ep.task]), type=pa.int64()),
                "next.reward": pa.array(ep.rewards().astype(np.float32), type=pa.float32()),
                "next.done": pa.array(done, type=pa.bool_()),
            }
        )
        path = root / DATA_PATH.format(episode_chunk=k // CHUNKS_SIZE, episode_index=k)
        path.parent.mkdir(parents=True, exist_ok=True)
        pq.write_table(table, path)
        index += n
        all_state.append(state)
        all_action.append(ep.actions)
        all_t.append(t)
        episode_lines.append({"episode_index": k, "tasks": [ep.task], "length": n})
        episode_info.append({"episode_index": k, "name": ep.name, "success": ep.success, **ep.info})
    features = {
        "observation.state": {
            "dtype": "float32",
            "shape": [len(state_names or [])],
            "names": state_names or [],
        },
        "action": {"dtype": "float32", "shape": [action_dim], "names": _action_names(kept)},
        "timestamp": {"dtype": "float32", "shape": [1], "names": None},
        "frame_index": {"dtype": "int64", "shape": [1], "names": None},
        "episode_index": {"dtype": "int64", "shape": [1], "names": None},
        "index": {"dtype": "int64", "shape": [1], "names": None},
        "task_index": {"dtype": "int64", "shape": [1], "names": None},
        "next.reward": {"dtype": "float32", "shape": [1], "names": None},
        "next.done": {"dtype": "bool", "shape": [1], "names": None},
    }
    info = {
        "codebase_version": CODEBASE_VERSION,
        "robot_type": _robot_type(tasks[0]) if tasks else None,
        "total_episodes": len(kept),
        "total_frames": index,
        "total_tasks": len(tasks),
        "total_videos": 0,
        "total_chunks": (len(kept) + CHUNKS_SIZE - 1) // CHUNKS_SIZE,
        "chunks_size": CHUNKS_SIZE,
        "fps": int(CONTROL_HZ),
        "splits": {"train": f"0:{len(kept)}"},
        "data_path": DATA_PATH,
        "video_path": None,
        "features": features,
        "lfd_bench": {
            **stamp,
            "episodes": episode_info,
            "empty_episodes": [ep.name for ep in episodes if not ep.length],
        },
    }
    cat = np.concatenate
    stats = {}
    if kept:
        stats = {
            "observation.state": _stats(cat(all_state)),
            "action": _stats(cat(all_action)),
            "timestamp": _stats(cat(all_t)),
        }
    _write_json(root / "meta" / "info.json", info)
    _write_json(root / "meta" / "stats.json", stats)
    _write_jsonl(root / "meta" / "episodes.jsonl", episode_lines)
    _write_jsonl(
        root / "meta" / "tasks.jsonl", [{"task_index": i, "task": t} for i, t in enumerate(tasks)]
    )
    return info


def _action_names(episodes: list[Episode]) -> list[str]:
    if not episodes:
        return []
    return list(episodes[0].info.get("action_names", []))


def _write_json(path: Path, data: Any) -> None:
    text = json.dumps(json_safe(data), indent=2, allow_nan=False)
    path.write_text(text + "\n", encoding="utf-8")


def _write_jsonl(path: Path, rows: list[dict[str, Any]]) -> None:
    path.write_text("".join(json.dumps(json_safe(r)) + "\n" for r in rows), encoding="utf-8")


def dataset_dir(kind: str, task: str) -> str:
    return f"{kind}s/{task.replace('/', '.')}"


def write_lerobot(episodes: list[Episode], out: Path, stamp: dict[str, Any]) -> list[Path]:
    """Write one LeRobot v2.0 dataset per (kind, task) under the folder ``out`` (atomically:
    all or nothing; ``out`` must not exist or be empty). Returns the dataset roots."""
    require("pyarrow.parquet")
    out = Path(out)
    groups: dict[str, list[Episode]] = {}
    for ep in episodes:
        groups.setdefault(dataset_dir(ep.kind, ep.task), []).append(ep)
    with atomic_path(out, directory=True) as tmp:
        for sub, group in sorted(groups.items()):
            _write_dataset(tmp / sub, group, stamp)
    return [out / sub for sub in sorted(groups)]
