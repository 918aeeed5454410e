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

An engine is opened once per experiment (:func:`open_engine`): its workers
start at once with the planners the experiment needs imported, and then
take tasks (spans of worlds that each worker draws itself, sized by
:func:`batch_sizes`) as they are submitted. Results come back per task as
soon as it finishes, in completion order; the order never reaches the
database's content.

Local workers are forked on Linux when this process runs no other Python
thread (:func:`local_start_method`): they start in milliseconds with the
planners already imported. Otherwise (a progress bar's or a Dask client's
threads already running, or no ``fork`` on the platform) they are spawned
and import the planners themselves, about a second of start-up each.
The workers of a Dask cluster this process starts are forked the same way
when it may fork: each serves the cluster's scheduler from its own event
loop (a ``distributed.Worker``, no nanny), so that the cluster is up in a
fraction of a second instead of the seconds that spawning a worker
process, which imports ``distributed`` and the planners, takes each.

Workers this process starts watch it: each runs a thread that exits the
worker as soon as its parent process is gone (killed by any signal), so a
killed benchmark never leaves workers behind. Leaving the engine early
(an exception, Ctrl-C) cancels the tasks not started and ends the workers.
"""

from __future__ import annotations

import functools
import logging
import math
import multiprocessing
import os
import pickle
import queue
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from contextlib import ExitStack, contextmanager, suppress
from typing import Any, Protocol

from motionlab._forking import can_fork, forking_quietly
from motionlab.bench.tasks import preload, run_span
from motionlab.errors import ParameterError
from motionlab.specs import check_whole

__all__ = [
    "ENGINES",
    "MAX_WORKERS",
    "SCHEDULER_TIMEOUT_S",
    "Engine",
    "batch_sizes",
    "check_engine",
    "check_scheduler_address",
    "dask_client",
    "local_start_method",
    "open_engine",
]

# An engine runs one function on each task it is given; it sees neither
# what a task holds nor what the function returns (a batch and its rows, or
# a WorldSpan and its worlds and rows).
TaskFunction = Callable[[Any], Any]

ENGINES = ("serial", "local", "dask")

# How often a worker looks whether its parent is still alive.
PARENT_POLL_S = 0.2


# Worlds per engine task at most, and at least toward the end of a large
# experiment. Each Dask task costs this process (scheduler and client) about
# 9 ms of CPU: 2 000 worlds of Bug2 on 2 workers in 29 tasks instead of 47
# took 0.81-0.92 s instead of 1.03-1.08 s here. The last tasks, of 16
# worlds, take some 40 ms: no worker waits long for another at the end.
MAX_BATCH = 256
MIN_BATCH = 16


def batch_sizes(tasks: int, workers: int) -> list[int]:
    """Worlds per engine task, in submission order (they sum to ``tasks``).

    Guided self-scheduling [1]_: each task takes a quarter of the worlds
    still left per worker, at most :data:`MAX_BATCH`. Early tasks are large,
    so that per-task overhead (pickling, a round trip, a transaction) is
    small beside the planners' work; the last are small, so that no worker
    is still running a large task while the others have none left. The
    smallest is :data:`MIN_BATCH` worlds, or on a small experiment the size
    that gives about 8 tasks per worker (so that its progress shows).

    References
    ----------
    .. [1] C. D. Polychronopoulos and D. J. Kuck, "Guided self-scheduling:
       a practical scheduling scheme for parallel supercomputers", IEEE
       Trans. Computers C-36(12), 1987, doi:10.1109/TC.1987.5009495.
    """
    lanes = max(1, workers)
    smallest = max(1, min(MIN_BATCH, math.ceil(tasks / (8 * lanes))))
    sizes: list[int] = []
    left = tasks
    while left > 0:
        size = min(left, max(smallest, min(MAX_BATCH, math.ceil(left / (4 * lanes)))))
        sizes.append(size)
        left -= size
    return sizes


_WATCH_THREAD = "motionlab-parent-watch"


def _watch_parent(parent: int) -> None:
    """Exit this process as soon as ``parent`` is no longer its parent (it died).

    One watching thread per process, however often this is called.
    """

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL_S)
        os._exit(1)

    if not any(t.name == _WATCH_THREAD for t in threading.enumerate()):
        threading.Thread(target=watch, name=_WATCH_THREAD, daemon=True).start()


def local_start_method() -> str:
    """How the local engine starts its workers: ``'fork'`` when that is safe, else ``'spawn'``.

    Forked while :func:`motionlab._forking.can_fork` (Linux, no Python thread
    but the main one); spawned otherwise.
    """
    return "fork" if can_fork() else "spawn"


def _start_worker(parent: int, planners: Sequence[str]) -> None:
    """A local worker's start: watch the parent, leave Ctrl-C to it, import the planners."""
    import signal

    _watch_parent(parent)
    # The terminal sends Ctrl-C to the whole process group; the parent alone
    # decides what it means (stop, keep what was committed).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # A forked worker inherits the parent's handlers (the command line turns
    # SIGTERM into KeyboardInterrupt); ending a worker must simply end it.
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    # Forked workers have the planners imported already: then this costs nothing.
    preload(planners)


def _dask_worker_start(parent: int, planners: Sequence[str]) -> None:
    """The same start for a worker of a ``LocalCluster`` this process owns."""
    if os.getppid() == parent:
        _watch_parent(parent)
    preload(planners)


class Engine(Protocol):
    """An open engine: submit tasks, then iterate over their results."""

    def submit(self, task: Any) -> None:
        """Queue one task."""

    def results(self) -> Iterator[Any]:
        """Each submitted task's result (its function's value) as tasks finish, until all are."""


class _Serial:
    def __init__(self, function: TaskFunction) -> None:
        self._function = function
        self._queue: list[Any] = []

    def submit(self, task: Any) -> None:
        self._queue.append(task)

    def results(self) -> Iterator[Any]:
        while self._queue:
            yield self._function(self._queue.pop(0))


class _Local:
    """Finished tasks reach this thread through a queue that the pool's thread fills.

    ``concurrent.futures.wait`` would take every pending future's lock in
    turn in this thread; a Ctrl-C (or the command's SIGTERM, raised as
    ``KeyboardInterrupt`` wherever this thread is) between two of those
    acquisitions leaves a lock held, on which the pool's thread then blocks
    for good when it completes that future, and shutting the pool down waits
    for that thread: the interrupted run hangs. A ``SimpleQueue`` is filled
    by each future's done callback (its ``put`` is reentrant and never
    blocks) and read here with no future's lock.
    """

    def __init__(self, pool: ProcessPoolExecutor, function: TaskFunction) -> None:
        self._pool = pool
        self._function = function
        self._pending = 0
        self._finished: queue.SimpleQueue[Future[Any]] = queue.SimpleQueue()

    def submit(self, task: Any) -> None:
        future = self._pool.submit(self._function, task)
        self._pending += 1
        future.add_done_callback(self._finished.put)

    def results(self) -> Iterator[Any]:
        while self._pending:
            future = self._finished.get()
            self._pending -= 1
            yield future.result()


def _run_pickled(function: TaskFunction, task: bytes) -> bytes:
    """``function`` of a pickled task, its result pickled: what a Dask task runs.

    Dask sees one bytes object each way, which it sends as it is, instead
    of walking a batch of worlds and a list of rows to check, measure and
    serialise every object in them (a third of a worker's time on small
    worlds).
    """
    result = function(pickle.loads(task))
    return pickle.dumps(result, protocol=pickle.HIGHEST_PROTOCOL)


class _Dask:
    """Tasks go to the cluster in one ``Client.map`` when their results are first read.

    One graph for all of them: each ``Client.submit`` is a graph of its own
    that the scheduler (in this process, for a cluster the command starts)
    takes in and plans separately (29 trivial tasks on 2 workers: 0.13 s of
    this process's CPU as single submits, 0.10 s as one map), CPU taken from
    the workers on a machine with as many cores as workers.
    """

    def __init__(self, client: Any, function: TaskFunction, starting: int = 0) -> None:
        self._client = client
        self._function = function
        self._payloads: list[bytes] = []
        self._futures: list[Any] = []
        # Workers still registering with the scheduler, waited for before any result.
        self._starting = starting

    def submit(self, task: Any) -> None:
        self._payloads.append(pickle.dumps(task, protocol=pickle.HIGHEST_PROTOCOL))

    def results(self) -> Iterator[Any]:
        distributed = _import_dask()
        if self._payloads:
            payloads, self._payloads = self._payloads, []
            self._futures += self._client.map(
                functools.partial(_run_pickled, self._function), payloads, pure=False
            )
        if self._starting:
            self._client.wait_for_workers(self._starting, timeout=WORKER_START_TIMEOUT_S)
            self._starting = 0
        futures, self._futures = self._futures, []
        # Each result fetched here, in this thread, as its task finishes: a
        # fetch that as_completed(with_results=True) has in flight in the
        # client's thread when a run is interrupted is cut by the closing
        # workers, which then log it with a traceback.
        for future in distributed.as_completed(futures):
            yield pickle.loads(future.result())

    def cancel(self) -> None:
        self._payloads = []
        self._client.cancel(self._futures)


def _end_workers(pool: ProcessPoolExecutor) -> None:
    """End a pool's worker processes now (the tasks they run are abandoned).

    The tasks not started are cancelled by the pool's own thread
    (``cancel_futures``), never from here: a future cancelled here while
    that thread marks the pool broken makes it fail (Python 3.11's
    ``InvalidStateError``) before it closes the task pipe, and the
    process then hangs at exit writing tasks no worker will read.
    """
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        if process.is_alive():
            process.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


@contextmanager
def open_engine(
    engine: str,
    workers: int,
    *,
    scheduler: str | None = None,
    planners: Sequence[str] = (),
    function: TaskFunction = run_span,
    client: Any = None,
) -> Iterator[Engine]:
    """An engine ready for tasks, its workers started and importing ``planners``.

    ``client`` (dask only) is an already connected :func:`dask_client`.
    Leaving the block normally waits for nothing (every result was read);
    leaving it by an exception cancels what is left and ends the workers.
    """
    check_engine(engine, workers, scheduler)
    if engine == "serial":
        yield _Serial(function)
        return
    if engine == "local":
        method = local_start_method()
        if method == "fork":
            # Forked workers run the planners of this process: import them here, once.
            preload(planners)
        pool = ProcessPoolExecutor(
            max_workers=workers,
            mp_context=multiprocessing.get_context(method),
            initializer=_start_worker,
            initargs=(os.getpid(), tuple(planners)),
        )
        local = _Local(pool, function)
        try:
            with forking_quietly():
                # Start every worker now (forked: all at the first submit;
                # spawned: one per submit until there are `workers`).
                for _ in range(workers):
                    pool.submit(os.getpid)
            yield local
        except BaseException:
            _end_workers(pool)
            raise
        pool.shutdown(wait=True)
        return
    # Forked workers start with the planners imported while the caller draws
    # its worlds: the first results wait for them (_Dask.results).
    forked = client is None and scheduler is None and can_fork()
    own = (
        dask_client(workers, scheduler, planners, fork=forked, wait=not forked)
        if client is None
        else _given(client)
    )
    with own as connected:
        if scheduler is not None:
            connected.run(preload, tuple(planners))
        elif not forked:
            connected.run(_dask_worker_start, os.getpid(), tuple(planners))
        remote = _Dask(connected, function, workers if forked else 0)
        try:
            yield remote
        except BaseException:
            remote.cancel()
            raise


@contextmanager
def _given(client: Any) -> Iterator[Any]:
    yield client


def _import_dask() -> Any:
    try:
        import distributed
    except ImportError:
        raise ParameterError(
            "engine 'dask': needs the optional dependency dask[distributed]; "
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
            f"scheduler: {scheduler!r} is not a scheduler address "
            f"(expected [tcp://]HOST:PORT; {err})"
        ) from None


# How long forked Dask workers may take to register with their scheduler.
WORKER_START_TIMEOUT_S = 60.0
# How long a Dask worker may take to exit once its scheduler has closed.
WORKER_EXIT_TIMEOUT_S = 10.0


def _forked_dask_worker(pipe: Any, parent: int) -> None:
    """A forked Dask worker: serve the scheduler whose address arrives on ``pipe``.

    One task at a time (one thread), no nanny. It closes (unregistering
    from its scheduler) when the parent writes to ``pipe`` or closes it,
    exits as soon as the parent is gone and leaves Ctrl-C to the parent,
    as a local worker does.
    """
    import asyncio
    import signal

    import dask

    distributed = _import_dask()
    _watch_parent(parent)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    logging.getLogger("distributed").setLevel(logging.ERROR)
    # Dask's statistical profiler samples the task's stack every 10 ms (its
    # dashboard's flame graph, which nobody watches here): CPU taken from the runs.
    dask.config.set({"distributed.worker.profile.enabled": False})
    try:
        address = pipe.recv()
    except EOFError:  # the parent gave up before its scheduler started
        pipe.close()
        return

    async def serve() -> None:
        async with distributed.Worker(address, nthreads=1, dashboard=False) as worker:
            loop = asyncio.get_running_loop()
            closing: list[asyncio.Task[Any]] = []

            def close() -> None:
                loop.remove_reader(pipe.fileno())
                logging.getLogger("distributed.worker").addFilter(_ClosingHeartbeatFilter())
                closing.append(asyncio.ensure_future(worker.close(reason="motionlab: run ended")))

            # Registered: a close the parent asked for meanwhile is read at once.
            loop.add_reader(pipe.fileno(), close)
            await worker.finished()

    try:
        asyncio.run(serve())
    finally:
        pipe.close()


class _ClosingHeartbeatFilter(logging.Filter):
    """Drops the error a closing Dask worker logs when its close cuts a heartbeat short.

    ``Worker.close`` stops the heartbeat's periodic callback, then closes its
    connections; a heartbeat already waiting for the scheduler's answer then
    fails with a closed stream, which the worker logs with a traceback. The
    worker is closing on purpose (the run ended), so that one record is
    dropped; it is installed only then, and any other record is kept.
    """

    def filter(self, record: logging.LogRecord) -> bool:
        return record.getMessage() != "Failed to communicate with scheduler during heartbeat."


class _ForkedWorkers:
    """The parent's end of forked Dask workers: send them their scheduler, then close them."""

    def __init__(self) -> None:
        self.pipes: list[Any] = []
        self.processes: list[Any] = []

    def connect(self, address: str) -> None:
        """Send every worker the address of the scheduler to register with."""
        for pipe in self.pipes:
            pipe.send(address)

    def close(self, timeout: float = WORKER_EXIT_TIMEOUT_S) -> None:
        """Ask every worker to close and wait (``timeout`` seconds at most) until it has exited.

        Called while the scheduler still runs: each worker unregisters and
        closes its streams first, so the scheduler closes with no worker,
        no registration or heartbeat in flight, and no data to move (which
        ``Client.retire_workers`` would try, between workers that close at
        once). A worker that has not exited by then is terminated.
        """
        for pipe in self.pipes:
            if not pipe.closed:
                # A worker that has exited already (terminated) reads nothing.
                with suppress(OSError):
                    pipe.send("close")
                pipe.close()
        deadline = time.monotonic() + timeout
        for process in self.processes:
            process.join(max(0.0, deadline - time.monotonic()))
            if process.is_alive():
                process.terminate()
                process.join()


@contextmanager
def _forked_dask_workers(workers: int, planners: Sequence[str]) -> Iterator[_ForkedWorkers]:
    """Fork ``workers`` Dask worker processes, the planners imported.

    Forked before any thread starts (the caller checks :func:`can_fork`), so
    that no lock can be held in the children. They wait until
    :meth:`_ForkedWorkers.connect` sends them the scheduler's address.
    Leaving the block normally closes them (the caller closes them earlier,
    while their scheduler still runs); leaving it by an exception ends them
    at once.
    """
    preload(planners)
    context = multiprocessing.get_context("fork")
    forked = _ForkedWorkers()
    try:
        with forking_quietly():
            for _ in range(workers):
                ours, theirs = context.Pipe()
                process = context.Process(
                    target=_forked_dask_worker,
                    args=(theirs, os.getpid()),
                    name="motionlab-dask-worker",
                    daemon=True,
                )
                process.start()
                theirs.close()
                forked.pipes.append(ours)
                forked.processes.append(process)
        yield forked
    except BaseException:
        for process in forked.processes:
            process.terminate()
        for process in forked.processes:
            process.join()
        raise
    finally:
        forked.close()


class _InterruptedSyncFilter(logging.Filter):
    """Drops the error Dask logs when Ctrl-C interrupts one of its blocking calls.

    ``distributed.utils.sync`` answers a ``KeyboardInterrupt`` by scheduling
    a callback that cancels the call's future; interrupted before the
    future exists, the callback raises ``NameError`` and the event loop logs
    it with a traceback (``tornado.application``). The run has been
    interrupted on purpose, so that one record is dropped; any other is kept.
    """

    def filter(self, record: logging.LogRecord) -> bool:
        error = record.exc_info[1] if record.exc_info else None
        return not (
            isinstance(error, NameError)
            and "'future'" in str(error)
            and "sync.<locals>.cancel" in record.getMessage()
        )


# The periodic work of a cluster this process starts, made rarer: each
# server's event-loop health tick (every 20 ms by default, in this process's
# scheduler and client and in every worker), its system monitor (500 ms) and
# a worker's memory check (100 ms). Idle, they took about 0.04 CPU seconds per
# second here and 0.03 in each worker, from runs that last a few seconds;
# once a second still warns of a blocked loop within its 3 s limit and
# catches a worker's memory long before a benchmark's tasks could fill it.
_QUIET_CLUSTER = {
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
}


@contextmanager
def dask_client(
    workers: int,
    scheduler: str | None = None,
    planners: Sequence[str] = (),
    *,
    fork: bool | None = None,
    wait: bool = True,
) -> Iterator[Any]:
    """A connected Dask client: to a new ``LocalCluster``, or to the one at ``scheduler``.

    A new cluster's ``workers`` processes are forked with ``planners``
    imported when ``fork`` (by default: when this process runs no other
    thread, :func:`can_fork`), else spawned by the cluster. Forked workers
    are waited for (at most :data:`WORKER_START_TIMEOUT_S` seconds) unless
    not ``wait``: then the caller submits while they register and waits
    before reading results. Connecting to ``scheduler`` is given
    :data:`SCHEDULER_TIMEOUT_S` seconds. Callers open this before writing
    anything, so that an unreachable scheduler leaves no database behind.

    Raises
    ------
    ParameterError
        When dask is not installed or the scheduler cannot be reached.
    """
    distributed = _import_dask()
    import dask

    forked = scheduler is None and (can_fork() if fork is None else fork)
    with ExitStack() as stack:
        loop_errors = logging.getLogger("tornado.application")
        interrupted = _InterruptedSyncFilter()
        loop_errors.addFilter(interrupted)
        stack.callback(loop_errors.removeFilter, interrupted)
        forked_workers: _ForkedWorkers | None = None
        if scheduler is None:
            # Set before the workers start: forked ones inherit it, the
            # cluster's spawned ones receive it.
            stack.enter_context(dask.config.set(_QUIET_CLUSTER))
            # Forked workers come first: the cluster's event loop starts a thread.
            if forked:
                forked_workers = stack.enter_context(_forked_dask_workers(workers, planners))
            cluster = distributed.LocalCluster(
                n_workers=0 if forked else workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",
                silence_logs=logging.ERROR,
            )
            stack.callback(cluster.close)
            if forked_workers is not None:
                forked_workers.connect(cluster.scheduler_address)
            address: Any = cluster
        else:
            check_scheduler_address(scheduler)
            address = scheduler
        try:
            client = distributed.Client(address, timeout=f"{SCHEDULER_TIMEOUT_S}s")
        # Refused or silent peers give OSError or TimeoutError.
        except (OSError, TimeoutError) as err:
            detail = " ".join(str(err).split())[:200] or type(err).__name__
            raise ParameterError(
                f"scheduler: cannot connect to {scheduler!r} within "
                f"{SCHEDULER_TIMEOUT_S:g} s: {detail}"
            ) from None
        # A peer that is not a Dask scheduler makes the handshake fail with
        # anything (its bytes read as a frame length: a MemoryError).
        except Exception as err:
            raise ParameterError(
                f"scheduler: {scheduler!r} answered, but not as a Dask scheduler does "
                f"({type(err).__name__} in the handshake); give the address of a "
                "Dask scheduler (dask scheduler prints it)"
            ) from None
        with client:
            if forked and wait:
                client.wait_for_workers(workers, timeout=WORKER_START_TIMEOUT_S)
            yield client
            if forked_workers is not None:
                # Before their scheduler closes: a worker still registering or
                # whose heartbeat is in flight then logs an error (a traceback).
                # One still registering closes once it has registered.
                forked_workers.close()


def check_engine(engine: str, workers: int, scheduler: str | None = None) -> None:
    """Raise :class:`ParameterError` for an engine, worker count or scheduler that cannot run."""
    if engine not in ENGINES:
        raise ParameterError(f"engine: unknown engine {engine!r} (allowed: local, dask)")
    check_whole(workers, "workers", minimum=1, maximum=MAX_WORKERS)
    if scheduler is not None and engine != "dask":
        raise ParameterError(f"scheduler: only with engine 'dask', not {engine!r}")
    if engine == "dask":
        _import_dask()
        if scheduler is not None:
            check_scheduler_address(scheduler)
