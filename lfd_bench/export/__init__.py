"""Data out: demonstrations and executed trials in the formats people train on.

Two formats, from their public documentation:

- **robomimic-style HDF5** (one ``.hdf5`` file; robomimic's dataset structure,
  https://robomimic.github.io/docs/datasets/overview.html): a ``data`` group with attrs ``total``
  and ``env_args`` (a JSON string), one ``data/demo_<k>`` group per episode with attr
  ``num_samples`` and datasets ``obs/<key>``, ``actions``, ``rewards``, ``dones`` and, for
  trials, ``states``; ``mask/<filter>`` filter keys. See :mod:`lfd_bench.export.robomimic`.
- **LeRobot dataset, v2.0 layout** (a folder; https://github.com/huggingface/lerobot, the
  ``LeRobotDataset`` format before v3.0): ``meta/info.json`` (``codebase_version``, ``fps``,
  ``features`` with dtype/shape/names, ``total_episodes``, ``total_frames``, ``chunks_size``,
  the ``data_path`` template), ``meta/episodes.jsonl``, ``meta/tasks.jsonl``,
  ``meta/stats.json``, and ``data/chunk-000/episode_000000.parquet`` with the columns
  ``observation.state``, ``action``, ``timestamp``, ``frame_index``, ``episode_index``,
  ``index``, ``task_index``, ``next.reward``, ``next.done``. See :mod:`lfd_bench.export.lerobot`.

Demonstrations are put on a 25 Hz clock by zero-order hold (:mod:`lfd_bench.export.episodes`),
``truth/*`` streams left out of the observations; the robomimic file also keeps each raw record
so :func:`read_demonstrations` gives back the very :class:`~lfd_bench.demo.record.Demonstration`.
Executed trials are rerun from their run folder (:mod:`lfd_bench.export.runs`). Version stamps
(lfd-bench and simulator versions, task ids and versions, :data:`EXPORT_FORMAT`) travel in
``data.attrs["lfd_bench"]`` and in ``meta/info.json["lfd_bench"]``.

h5py and pyarrow are optional (``pip install lfd-bench[export]``) and imported only when used.
"""

from lfd_bench.export.episodes import (
    CONTROL_HZ,
    EXPORT_FORMAT,
    Episode,
    demo_episode,
    resample_zoh,
)
from lfd_bench.export.lerobot import CODEBASE_VERSION, write_lerobot
from lfd_bench.export.robomimic import read_demonstrations, write_robomimic
from lfd_bench.export.runs import FORMATS, WHAT, export_run, read_run, rerun_trials

__all__ = [
    "CODEBASE_VERSION",
    "CONTROL_HZ",
    "EXPORT_FORMAT",
    "FORMATS",
    "WHAT",
    "Episode",
    "demo_episode",
    "export_run",
    "read_demonstrations",
    "read_run",
    "rerun_trials",
    "resample_zoh",
    "write_lerobot",
    "write_robomimic",
]
