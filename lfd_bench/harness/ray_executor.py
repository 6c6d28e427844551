"""Trials as Ray tasks: ``--executor ray [--address auto|HOST:PORT]`` (extra ``lfd-bench[ray]``).

The process pool (:mod:`.runner`) stops at one machine; Ray spreads the same work units, plain
:class:`~lfd_bench.harness.trial.TrialSpec` data, over a cluster. Nothing about a trial changes:
each task runs the same :func:`~lfd_bench.harness.runner.safe_trial` a pool worker runs, and only
the driver writes the results store, appending each record as its task completes, so resume,
progress and failure semantics are the pool's:

* a worker that dies mid-trial (killed, out of memory, its node lost) is a *system* failure to
  Ray, which reruns that task once (``max_retries=1``); the store only ever sees the one result
  that came back, so nothing is duplicated. A trial whose worker dies twice is recorded as
  failed with the reason, and the run goes on;
* an exception inside a trial is already a recorded failure (``safe_trial``), never retried;
* Ctrl-C or SIGTERM cancels the tasks in flight, keeps what finished, and the run can be
  resumed with ``--resume``.

Without ``--address`` a local Ray instance with ``--workers`` CPUs is started (and stopped after
the run); with ``--address auto`` or ``HOST:PORT`` the run joins a running cluster, whose nodes
must have lfd-bench (and ``MUJOCO_GL`` for any rendering perception) installed like this one.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from lfd_bench.exceptions import InvalidArgumentError
from lfd_bench.harness.results import TrialResult
from lfd_bench.harness.trial import TrialSpec

__all__ = ["RAY_TASK_NAME", "check_address", "ray_results"]

RAY_TASK_NAME = "lfd_bench_trial"
"""Name of the Ray task (its workers show as ``ray::lfd_bench_trial`` while they run one)."""
LOST_TWICE = "worker lost twice (Ray reran the trial once after its worker died)"


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise InvalidArgumentError(
            "--executor ray needs Ray: pip install 'lfd-bench[ray]'"
        ) from None
    return ray


def _run(spec: TrialSpec) -> TrialResult:
    from lfd_bench.harness.runner import safe_trial

    return safe_trial(spec)


def check_address(address: str | None) -> None:
    """Refuse a ``HOST:PORT`` nobody listens on at once, with one line: Ray itself would retry
    for a minute or more before giving up. (``auto`` and None are left to Ray.)"""
    import socket

    _ray()
    if address is None or address == "auto":
        return
    host, sep, port = address.rpartition(":")
    if not sep or not host or not port.isdigit():
        raise InvalidArgumentError(f"--address {address!r}: expected auto or HOST:PORT")
    try:
        with socket.create_connection((host, int(port)), timeout=3.0):
            pass
    except OSError as exc:
        raise InvalidArgumentError(
            f"--address {address}: no Ray cluster answers there ({exc.strerror or exc})"
        ) from None


@contextmanager
def _connected(address: str | None, workers: int) -> Iterator[Any]:
    """Join ``address``, or start a local instance of ``workers`` CPUs; leave it as found."""
    ray = _ray()
    started = not ray.is_initialized()
    if started:
        check_address(address)
    if started:
        env = {"env_vars": {"MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}}
        options: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False,
                                   "runtime_env": env}  # fmt: skip
        try:
            if address is None:
                ray.init(num_cpus=workers, **options)
            else:
                ray.init(address=address, **options)
        except (ConnectionError, ValueError, RuntimeError) as exc:
            raise InvalidArgumentError(f"--address {address}: cannot join Ray ({exc})") from None
    try:
        yield ray
    finally:
        if started:
            ray.shutdown()


def ray_results(
    todo: Sequence[TrialSpec], workers: int, address: str | None = None
) -> Iterator[TrialResult]:
    """Run ``todo`` as Ray tasks; yield each result as it completes (in completion order)."""
    with _connected(address, workers) as ray:
        remote = ray.remote(max_retries=1, num_cpus=1)(_run).options(name=RAY_TASK_NAME)
        pending = {remote.remote(spec): spec for spec in todo}
        try:
            while pending:
                done, _ = ray.wait(list(pending), num_returns=1)
                for ref in done:
                    spec = pending.pop(ref)
                    try:
                        yield ray.get(ref)
                    except ray.exceptions.WorkerCrashedError:
                        yield TrialResult(spec.task, spec.learner, spec.trial, spec.seed, False,
                                          LOST_TWICE, {}, 0, 0.0)  # fmt: skip
        finally:
            for ref in pending:  # stopped early (Ctrl-C, SIGTERM, an error): drop the rest
                ray.cancel(ref, force=True)
