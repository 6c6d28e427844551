"""Running many trials: serially or on a process pool, with progress, into a results store.

Work units are :class:`~lfd_bench.harness.trial.TrialSpec` (plain data). Trials already in the
store are skipped, so ``--resume`` continues a killed run; each finished trial is appended (and
fsynced) before the next is reported, so a kill loses at most the trials in flight. Results do
not depend on the worker count: every trial resets its scene and draws only from its own seed.
"""

from __future__ import annotations

import multiprocessing
import traceback
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool

from tqdm import tqdm

from lfd_bench.exceptions import LfdBenchError
from lfd_bench.harness.results import TrialResult
from lfd_bench.harness.store import TrialStore
from lfd_bench.harness.trial import TrialSpec, run_trial_worker


def _safe_worker(spec: TrialSpec) -> TrialResult:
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


def run_trials(
    specs: Sequence[TrialSpec],
    store: TrialStore,
    workers: int = 1,
    desc: str = "trials",
    quiet: bool = False,
) -> list[TrialResult]:
    """Run the specs not yet in ``store``; returns every stored result of these specs."""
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
    try:
        if workers <= 1 or len(todo) <= 1:
            for spec in todo:
                result = _safe_worker(spec)
                store.append(result)
                finished.append(result)
                bar.update(1)
                _postfix(bar, finished)
        else:
            ctx = multiprocessing.get_context("spawn")  # renderers (EGL) do not survive fork
            with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
                futures = [pool.submit(_safe_worker, s) for s in todo]
                try:
                    for future in as_completed(futures):
                        result = future.result()
                        store.append(result)
                        finished.append(result)
                        bar.update(1)
                        _postfix(bar, finished)
                except BrokenProcessPool:
                    # A worker killed from outside (out of memory, a signal): keep what finished.
                    raise LfdBenchError(
                        "a worker process died (out of memory or killed); finished trials are "
                        "kept, continue with --resume"
                    ) from None
                except BaseException:
                    for f in futures:
                        f.cancel()
                    raise
    finally:
        bar.close()
    return sorted(finished, key=lambda r: (r.task, r.learner, r.trial))
