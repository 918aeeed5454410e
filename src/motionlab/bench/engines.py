"""Engines: where the tasks of an experiment run. All run the same task function.

``serial``
    In this process, one task after another (the baseline of the throughput benchmark).
``local``
    A :class:`concurrent.futures.ProcessPoolExecutor` of ``workers`` processes.
``dask``
    A Dask distributed cluster: a ``LocalCluster`` of ``workers`` single-threaded
    processes started for the run, or an existing scheduler at ``scheduler``
    (whose workers must be able to import motionlab), given
    :data:`SCHEDULER_TIMEOUT_S` seconds to answer. This is how a benchmark
    scales past one machine.

Every engine yields each task's rows as soon as the task finishes, in
completion order; the order never reaches the database's content.
"""

from __future__ import annotations

import logging
import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from contextlib import ExitStack, contextmanager
from typing import Any

from motionlab.bench.tasks import WorldTask, run_world
from motionlab.errors import ParameterError

__all__ = [
    "ENGINES",
    "MAX_WORKERS",
    "SCHEDULER_TIMEOUT_S",
    "check_engine",
    "check_scheduler_address",
    "dask_client",
    "run_dask",
    "run_local",
    "run_serial",
    "run_tasks",
]

Rows = list[dict[str, Any]]
TaskFunction = Callable[[WorldTask], Rows]


def run_serial(
    tasks: Sequence[WorldTask], workers: int = 1, *, function: TaskFunction = run_world
) -> Iterator[Rows]:
    """Run the tasks here, in order (``workers`` is ignored)."""
    for task in tasks:
        yield function(task)


def run_local(
    tasks: Sequence[WorldTask], workers: int, *, function: TaskFunction = run_world
) -> Iterator[Rows]:
    """Run the tasks on a pool of ``workers`` processes on this machine."""
    if not tasks:
        return
    # Spawned (not forked) workers: forking a process that already runs threads
    # (a progress bar, a Dask client) can deadlock.
    context = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context)
    try:
        pending = {pool.submit(function, task) for task in tasks}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                yield future.result()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _import_dask() -> Any:
    try:
        import distributed
    except ImportError:
        raise ParameterError(
            "--engine dask: needs the optional dependency dask[distributed]; "
            "install it with: pip install 'motionlab[dask]'"
        ) from None
    return distributed


# Each worker is a process (local pool or LocalCluster): a bound that keeps a
# typo from forking thousands of them.
MAX_WORKERS = 512

# How long a connection to an existing scheduler may take before the run gives
# up with a one-line error (Dask's own default, 30 s, looks like a hang).
SCHEDULER_TIMEOUT_S = 3.0


def check_scheduler_address(scheduler: str) -> None:
    """Raise :class:`ParameterError` unless ``scheduler`` is a Dask ``[protocol://]host:port``."""
    from distributed.comm import get_address_host_port

    try:
        get_address_host_port(scheduler)
    except ValueError as err:
        raise ParameterError(
            f"--scheduler: {scheduler!r} is not a scheduler address "
            f"(expected [tcp://]HOST:PORT; {err})"
        ) from None


@contextmanager
def dask_client(workers: int, scheduler: str | None = None) -> Iterator[Any]:
    """A connected Dask client: to a new ``LocalCluster``, or to the one at ``scheduler``.

    Connecting to ``scheduler`` is given :data:`SCHEDULER_TIMEOUT_S` seconds.
    Callers open this before writing anything, so that an unreachable
    scheduler leaves no database behind.

    Raises
    ------
    ParameterError
        When dask is not installed or the scheduler cannot be reached.
    """
    distributed = _import_dask()
    cluster = None
    if scheduler is None:
        cluster = distributed.LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=logging.ERROR,
        )
        address: Any = cluster
    else:
        check_scheduler_address(scheduler)
        address = scheduler
    try:
        try:
            client = distributed.Client(address, timeout=f"{SCHEDULER_TIMEOUT_S}s")
        # Refused or silent peers give OSError or TimeoutError; a peer that is
        # not a Dask scheduler can make the handshake fail with anything.
        except Exception as err:
            detail = " ".join(str(err).split())[:200] or type(err).__name__
            raise ParameterError(
                f"--scheduler: cannot connect to {scheduler!r} within "
                f"{SCHEDULER_TIMEOUT_S:g} s: {detail}"
            ) from None
        with client:
            yield client
    finally:
        if cluster is not None:
            cluster.close()


def run_dask(
    tasks: Sequence[WorldTask],
    workers: int,
    *,
    scheduler: str | None = None,
    function: TaskFunction = run_world,
    client: Any = None,
) -> Iterator[Rows]:
    """Run the tasks on a Dask cluster: ``client``'s, else a new one (:func:`dask_client`)."""
    if not tasks:
        return
    with ExitStack() as stack:
        if client is None:
            client = stack.enter_context(dask_client(workers, scheduler))
        distributed = _import_dask()
        futures = client.map(function, list(tasks), pure=False)
        try:
            for future in distributed.as_completed(futures):
                yield future.result()
        finally:
            client.cancel(futures)


ENGINES: dict[str, Callable[..., Iterator[Rows]]] = {
    "serial": run_serial,
    "local": run_local,
    "dask": run_dask,
}


def run_tasks(
    engine: str,
    tasks: Sequence[WorldTask],
    workers: int,
    *,
    scheduler: str | None = None,
    function: TaskFunction = run_world,
    client: Any = None,
) -> Iterator[Rows]:
    """Run ``tasks`` on ``engine`` with ``workers`` workers; yield each task's rows.

    ``client`` (dask only) is an already connected :func:`dask_client`.
    """
    check_engine(engine, workers, scheduler)
    if engine == "dask":
        return run_dask(tasks, workers, scheduler=scheduler, function=function, client=client)
    return ENGINES[engine](tasks, workers, function=function)


def check_engine(engine: str, workers: int, scheduler: str | None = None) -> None:
    """Raise :class:`ParameterError` for an engine, worker count or scheduler that cannot run."""
    if engine not in ENGINES:
        raise ParameterError(f"--engine: unknown engine {engine!r} (allowed: local, dask)")
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
        raise ParameterError(
            f"--workers: must be a whole number from 1 to {MAX_WORKERS}, got {workers!r}"
        )
    if scheduler is not None and engine != "dask":
        raise ParameterError(f"--scheduler: only with --engine dask, not --engine {engine}")
    if engine == "dask":
        _import_dask()
        if scheduler is not None:
            check_scheduler_address(scheduler)
