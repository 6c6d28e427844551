"""Running many trials: serially or on a process pool, with progress, into a results store.

Work units are :class:`~lfd_bench.harness.trial.TrialSpec` (plain data). Trials already in the
store are skipped, so ``--resume`` continues a killed run; each finished trial is appended (and
fsynced) before the next is reported, so a kill loses at most the trials in flight. Results do
not depend on the worker count: every trial resets its scene and draws only from its own seed.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
import traceback
from collections.abc import Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager

from tqdm import tqdm

from lfd_bench.exceptions import LfdBenchError
from lfd_bench.harness.results import TrialResult
from lfd_bench.harness.store import TrialStore
from lfd_bench.harness.trial import TrialSpec, run_trial_worker

_PR_SET_PDEATHSIG = 1
"""``prctl`` option (Linux): the signal a process gets when its parent dies."""
STOP_GRACE_S = 5.0
"""How long stopped workers get to exit after SIGTERM before they are killed."""


def _worker_init(parent_pid: int) -> None:
    """Set up a pool worker so that only the parent decides when it stops.

    Ctrl-C reaches the whole process group; a worker that took it would die mid-trial with a
    traceback of its own while the parent is still winding down, so workers ignore SIGINT and
    the parent stops them (:func:`worker_pool`). If the parent dies without doing so (SIGKILL,
    out of memory), Linux sends the worker SIGTERM (``PR_SET_PDEATHSIG``) instead of leaving it
    running trials nobody will collect; should the parent already be gone, it exits at once.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)
        except (OSError, AttributeError):  # no prctl: the parent's own stop is all there is
            pass
    if os.getppid() != parent_pid:
        os._exit(1)


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now, running trials included, and wait until its processes are gone.

    ``shutdown(cancel_futures=True)`` only drops queued work: running workers would finish (or,
    with the parent gone, keep computing) their trials. Python before 3.14 has no public way to
    end them, so this terminates the processes the executor keeps in ``_processes``.
    """
    processes = list((getattr(pool, "_processes", None) or {}).values())
    # Held before the first shutdown: shutdown(wait=False) forgets it, and a later
    # shutdown(wait=True) then has nothing to wait for.
    manager = getattr(pool, "_executor_manager_thread", None)
    for p in processes:
        if p.is_alive():
            p.terminate()
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        p.join(STOP_GRACE_S)
        if p.is_alive():
            p.kill()
            p.join(STOP_GRACE_S)
    # With its workers gone the executor's manager thread fails their running futures and ends;
    # wait for it, so every future is done when the pool is left (not a moment later).
    if manager is not None:
        manager.join(STOP_GRACE_S)
    pool.shutdown(wait=True)


@contextmanager
def worker_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """A process pool whose workers do not outlive the work: used by every parallel stage.

    Workers start with ``spawn`` (renderers, EGL, do not survive ``fork``). Leaving the block
    normally waits for the pool as usual; leaving it by an exception (KeyboardInterrupt from
    Ctrl-C or, via the CLI's handler, SIGTERM; a failed trial; a broken pool) terminates the
    workers first, so a stopped run leaves no process behind.
    """
    ctx = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=_worker_init, initargs=(os.getpid(),)
    )
    try:
        yield pool
    except BaseException:
        _stop_workers(pool)
        raise
    pool.shutdown(wait=True)


def safe_trial(spec: TrialSpec) -> TrialResult:
    """Run a trial; an unexpected exception becomes a recorded failure naming the error."""
    try:
        return run_trial_worker(spec)
    except Exception as exc:  # noqa: BLE001 - a bug in one trial must not lose the others
        last = traceback.extract_tb(exc.__traceback__)[-1]
        where = f"{last.filename.rsplit('/', 1)[-1]}:{last.lineno}"
        return TrialResult(
            task=spec.task,
            learner=spec.learner,
            trial=spec.trial,
            seed=spec.seed,
            success=False,
            failure=f"internal error: {type(exc).__name__}: {exc} ({where})",
            metrics={},
            sim_steps=0,
            wall_s=0.0,
        )


def _postfix(bar: tqdm, done: list[TrialResult]) -> None:
    if done:
        bar.set_postfix_str(f"success {sum(r.success for r in done)}/{len(done)}")


EXECUTORS = ("process", "ray")
"""Where trials run: ``process``, a pool of local processes (:func:`worker_pool`); ``ray``, Ray
tasks on a local instance or a cluster (:mod:`.ray_executor`)."""


def run_trials(
    specs: Sequence[TrialSpec],
    store: TrialStore,
    workers: int = 1,
    desc: str = "trials",
    quiet: bool = False,
    executor: str = "process",
    address: str | None = None,
) -> list[TrialResult]:
    """Run the specs not yet in ``store``; returns every stored result of these specs.

    ``executor`` picks where (:data:`EXECUTORS`); ``address`` is the Ray cluster to join
    (``auto``, ``HOST:PORT``; None starts a local instance of ``workers`` CPUs).
    """
    if executor not in EXECUTORS:
        raise LfdBenchError(f"unknown executor {executor!r}; valid: {', '.join(EXECUTORS)}")
    wanted = {(s.task, s.learner, s.trial) for s in specs}
    done_keys = store.done_keys
    todo = [s for s in specs if (s.task, s.learner, s.trial) not in done_keys]
    finished = [r for r in store.results() if r.key in wanted]
    bar = tqdm(
        total=len(specs),
        initial=len(specs) - len(todo),
        desc=desc,
        unit="trial",
        disable=quiet,
        dynamic_ncols=True,
    )
    _postfix(bar, finished)

    def keep(result: TrialResult) -> None:
        store.append(result)
        finished.append(result)
        bar.update(1)
        _postfix(bar, finished)

    try:
        if executor == "ray" and todo:
            from lfd_bench.harness.ray_executor import ray_results

            for result in ray_results(todo, workers, address):
                keep(result)
        elif workers <= 1 or len(todo) <= 1:
            for spec in todo:
                keep(safe_trial(spec))
        else:
            with worker_pool(workers) as pool:
                futures = [pool.submit(safe_trial, s) for s in todo]
                try:
                    for future in as_completed(futures):
                        keep(future.result())
                except BrokenProcessPool:
                    # A worker killed from outside (out of memory, a signal): keep what finished.
                    raise LfdBenchError(
                        "a worker process died (out of memory or killed); finished trials are "
                        "kept, continue with --resume"
                    ) from None
    finally:
        bar.close()
    return sorted(finished, key=lambda r: (r.task, r.learner, r.trial))
