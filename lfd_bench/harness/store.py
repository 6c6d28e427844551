"""The run directory: ``run.json``, ``trials.jsonl`` written as trials finish, ``summary.json``.

Trials can take minutes each, so a run must survive being killed: every finished trial is one JSON
line that is flushed and fsynced before the next one is reported, and ``--resume`` picks the run
up where it stopped. The store never overwrites results: reusing a directory needs ``--resume``,
and resuming is refused when the configuration that decides the results has changed, since
mixing two configurations in one table would be silently wrong.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from lfd_bench.exceptions import InvalidArgumentError
from lfd_bench.harness.results import TrialResult, json_safe

__all__ = ["RESULT_CONFIG_KEYS", "TrialStore", "atomic_write_json", "atomic_write_text"]

RUN_FILE = "run.json"
TRIALS_FILE = "trials.jsonl"
SUMMARY_FILE = "summary.json"

#: ``run.json`` keys that change what a trial produces; a resumed run must agree on all of them.
#: (``trials`` and ``workers`` are absent on purpose: resuming with more trials extends a run, and
#: the worker count never changes results.)
RESULT_CONFIG_KEYS: tuple[str, ...] = (
    "suite",
    "task",
    "tasks",
    "learner",
    "learners",
    "seed",
    "split",
    "perception",
    "position_noise",
    "skill_sha256",
    "demos",
)

_MISSING = object()


def _fsync_dir(path: Path) -> None:
    """Make a rename durable; best effort, as not every platform can open a directory."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` so that readers see the old file or the new, never half.

    The text goes to a temporary file in the same directory (``os.replace`` is atomic only within
    one file system), is fsynced, then renamed over ``path``. Parent directories are created.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)


def atomic_write_json(path: Path, data: Any) -> None:
    """Write ``data`` as JSON to ``path`` atomically (:func:`atomic_write_text`); non-finite
    floats become ``null``."""
    atomic_write_text(path, json.dumps(json_safe(data), indent=2, allow_nan=False) + "\n")


def _config_differences(stored: Mapping, current: Mapping, keys: Iterable[str]) -> list[str]:
    diffs = []
    for key in keys:
        old, new = stored.get(key, _MISSING), current.get(key, _MISSING)
        if old != new:
            show = ["(unset)" if v is _MISSING else json.dumps(v) for v in (old, new)]
            diffs.append(f"{key}: {show[0]} -> {show[1]}")
    return diffs


class TrialStore:
    """Results of one run, kept in ``out_dir`` (docs/design.md §5).

    ``TrialStore(out_dir, run_config, resume=False)`` starts a run and refuses a directory that
    already holds trials. With ``resume=True`` it loads the trials already there (dropping a final
    line cut short by a kill), checks that ``run_config`` agrees with the stored ``run.json`` on
    ``compare_keys``, and the harness then skips :attr:`done_keys`. ``run.json`` is (re)written
    with ``run_config`` once these checks pass, never before.
    """

    def __init__(
        self,
        out_dir: str | os.PathLike[str],
        run_config: dict,
        resume: bool,
        *,
        compare_keys: Iterable[str] = RESULT_CONFIG_KEYS,
    ) -> None:
        self.out_dir = Path(out_dir)
        self.run_config = dict(run_config)
        self.run_path = self.out_dir / RUN_FILE
        self.trials_path = self.out_dir / TRIALS_FILE
        self.summary_path = self.out_dir / SUMMARY_FILE
        self._results: list[TrialResult] = []
        self._keys: set[tuple[str, str, int]] = set()
        if self.out_dir.exists() and not self.out_dir.is_dir():
            raise InvalidArgumentError(f"--out {self.out_dir} exists and is not a directory")
        has_trials = self.trials_path.is_file() and self.trials_path.stat().st_size > 0
        if has_trials and not resume:
            raise InvalidArgumentError(
                f"{self.out_dir} already holds results ({TRIALS_FILE}); "
                "pass --resume to continue that run or choose another --out"
            )
        if resume and has_trials:
            self._check_config(tuple(compare_keys))
            self._load()
        self.out_dir.mkdir(parents=True, exist_ok=True)
        atomic_write_json(self.run_path, self.run_config)

    # -- resuming ----------------------------------------------------------------------------------

    def _check_config(self, keys: tuple[str, ...]) -> None:
        try:
            stored = json.loads(self.run_path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise InvalidArgumentError(
                f"cannot resume {self.out_dir}: {RUN_FILE} is missing, so its trials cannot be "
                "matched to a configuration; choose another --out"
            ) from None
        except (OSError, ValueError) as e:
            raise InvalidArgumentError(f"cannot resume {self.out_dir}: bad {RUN_FILE} ({e})") from e
        if not isinstance(stored, dict):
            raise InvalidArgumentError(f"cannot resume {self.out_dir}: {RUN_FILE} is not an object")
        diffs = _config_differences(stored, self.run_config, keys)
        if diffs:
            raise InvalidArgumentError(
                f"cannot resume {self.out_dir}: the run was made with other settings "
                f"({'; '.join(diffs)}); rerun with the original settings or choose another --out"
            )

    def _load(self) -> None:
        """Read ``trials.jsonl``; cut back a final line that a kill left without its newline."""
        data = self.trials_path.read_bytes()
        end = data.rfind(b"\n") + 1  # length of the complete lines
        for lineno, line in enumerate(data[:end].splitlines(), start=1):
            if line.strip():
                self._add(self._parse(line, lineno))
        tail = data[end:]
        if not tail:
            return
        last = self._parse_tail(tail)
        with self.trials_path.open("r+b") as f:
            if last is None:
                f.truncate(end)
            else:
                self._add(last)
                f.seek(0, os.SEEK_END)
                f.write(b"\n")
            _sync(f)

    @staticmethod
    def _parse_tail(tail: bytes) -> TrialResult | None:
        """Return the record in a final line without newline, or ``None`` if it was cut short.

        Each record is written with its newline in one call, so such a line was cut mid-write. A
        record is one JSON object, so no proper prefix of it parses: if the tail parses, it is
        whole.
        """
        try:
            return TrialResult.from_dict(json.loads(tail))
        except (ValueError, InvalidArgumentError):
            return None

    def _parse(self, line: bytes, lineno: int) -> TrialResult:
        try:
            return TrialResult.from_dict(json.loads(line))
        except (ValueError, InvalidArgumentError) as e:
            raise InvalidArgumentError(
                f"{self.trials_path} line {lineno} is not a trial record ({e}); "
                "the file is damaged, choose another --out"
            ) from None

    def _add(self, result: TrialResult) -> None:
        if result.key in self._keys:
            raise InvalidArgumentError(
                f"{self.trials_path} holds trial {result.trial} of {result.learner} on "
                f"{result.task} twice; the file is damaged, choose another --out"
            )
        self._keys.add(result.key)
        self._results.append(result)

    # -- the public surface ------------------------------------------------------------------------

    @property
    def done_keys(self) -> set[tuple[str, str, int]]:
        """``(task, learner, trial)`` of every trial already stored; the harness skips these."""
        return set(self._keys)

    def append(self, result: TrialResult) -> None:
        """Store one finished trial: one line, flushed and fsynced before returning.

        Raises ``ValueError`` when the trial is already stored (a harness bug: it would count
        twice).
        """
        if result.key in self._keys:
            raise ValueError(f"trial {result.key} is already stored in {self.trials_path}")
        line = (result.to_json_line() + "\n").encode("utf-8")
        with self.trials_path.open("ab") as f:
            f.write(line)
            _sync(f)
        self._keys.add(result.key)
        self._results.append(result)

    def results(self) -> list[TrialResult]:
        """Every trial stored so far (loaded on resume, then appended), in file order."""
        return list(self._results)

    def write_summary(self, summary: dict, extra_path: Path | None = None) -> None:
        """Write ``summary.json`` in the run directory and, if given, ``extra_path`` (``--json``).

        Both writes are atomic, so a reader (or a CI step) never sees half a summary.
        """
        atomic_write_json(self.summary_path, summary)
        if extra_path is not None:
            atomic_write_json(Path(extra_path), summary)


def _sync(f: Any) -> None:
    f.flush()
    os.fsync(f.fileno())
