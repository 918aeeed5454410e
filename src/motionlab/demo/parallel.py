"""Compute the demo's parts side by side: this process and forked workers share one queue.

What every process's first part imports, and the drawing set-up (``prepare``),
are done here once before the workers are forked: the workers inherit them
(their pages are shared) instead of each doing them again, about 1.5 s of CPU
for the demo's two processes. The rest is imported by each process just before
the part that names it (:func:`ready`), so that a module only some parts use
is imported while the other processes already compute, and only by the
processes that need it. Each process takes the parts in the given order (the
costly ones first): process ``p`` starts with part ``p``, then each takes the
next part no process has taken (a shared counter), so that no process is left
with a long part at the end while the others wait.

Workers send what happens back over a pipe: ``("start", index)`` when they
begin a part, ``("done", index, section)`` when it is built, ``("error",
index, exception)`` when it raised. An error in any part is raised here, and
the other workers are ended.
"""

from __future__ import annotations

import gc
import importlib
import os
import signal
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

from motionlab._forking import forking_quietly

if TYPE_CHECKING:
    from multiprocessing.connection import Connection

    from motionlab.demo.report import Section, SectionSpec

__all__ = ["compute_side_by_side", "ready"]


def ready(modules: Iterable[str]) -> None:
    """Import ``modules`` (a part's ``SectionSpec.imports``) in this process.

    Already imported ones cost nothing. What a process has imported lives as
    long as it: the cycle collector is told not to walk it again
    (``gc.freeze``).
    """
    for name in modules:
        importlib.import_module(name)
    gc.freeze()


def _claims(first: int, counter: Any, total: int) -> Iterator[int]:
    """The part indices one process computes: ``first``, then the next untaken ones."""
    index = first
    while index < total:
        yield index
        with counter.get_lock():
            index = counter.value
            counter.value += 1


def _work(
    first: int,
    counter: Any,
    order: Sequence[SectionSpec],
    build: Callable[[SectionSpec], Section],
    conn: Connection,
) -> None:
    """A worker's loop: claim parts, build them, send each back (or the error)."""
    # Ctrl-C reaches the whole process group: the parent ends the workers.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = os.getppid()
    index = first
    try:
        for index in _claims(first, counter, len(order)):
            if os.getppid() != parent:
                return  # the parent was killed: no one reads what comes next
            conn.send(("start", index))
            ready(order[index].imports)
            conn.send(("done", index, build(order[index])))
    except Exception as exc:  # sent to the parent, which raises it
        try:
            conn.send(("error", index, exc))
        except Exception:  # an exception that does not pickle
            conn.send(("error", index, RuntimeError(f"demo part {order[index].key}: {exc!r}")))
    finally:
        conn.close()


def compute_side_by_side(
    order: Sequence[SectionSpec],
    build: Callable[[SectionSpec], Section],
    *,
    processes: int,
    context: Any,
    prepare: Callable[[], None] | None = None,
    progress: Callable[[int, int, str], None] | None = None,
) -> dict[str, Section]:
    """Build every part of ``order`` in this process and ``processes - 1`` forked ones.

    Parameters
    ----------
    order : sequence of SectionSpec
        The parts, in the order they are to start (costly ones first).
    build : callable
        Computes one part (``build(spec)``), in whichever process takes it.
    processes : int
        Processes computing parts, this one included (at least 2).
    context : multiprocessing context
        A ``fork`` context: the workers inherit ``order`` and ``build``.
    prepare : callable, optional
        Run once, here, before the workers are forked, after the modules
        that the first part of every process imports (the workers inherit
        both).
    progress : callable, optional
        Called as ``progress(done, total, key)`` before each part this
        process starts and as parts finish, ``key`` a part being computed.

    Returns
    -------
    dict
        Each part's :class:`~motionlab.demo.report.Section` by key.

    Raises
    ------
    Exception
        The first error a part raised, in any process; or ``RuntimeError``
        when a worker ended before its parts were done.
    """
    from multiprocessing.connection import wait

    total = len(order)
    counter = context.Value("i", processes)
    done: dict[str, Section] = {}
    started: list[int] = []
    workers: list[Any] = []
    ends: list[Connection] = []
    listening: list[Connection] = []

    def report(key: str | None = None) -> None:
        if progress is not None:
            waiting = [i for i in (*started, *range(total)) if order[i].key not in done]
            progress(len(done), total, key or order[waiting[0]].key)

    def receive(conn: Any) -> None:
        """The messages a worker has sent; its end is dropped once it closed it."""
        while conn.poll():
            try:
                message = conn.recv()
            except EOFError:
                listening.remove(conn)
                return
            if message[0] == "start":
                started.append(message[1])
            elif message[0] == "done":
                done[order[message[1]].key] = message[2]
                if len(done) < total:
                    report()
            else:
                raise message[2]

    # Shared by every process: imported and readied once, before the fork.
    report(order[0].key)
    firsts = [set(spec.imports) for spec in order[:processes]]
    ready(name for name in order[0].imports if all(name in f for f in firsts))
    if prepare is not None:
        prepare()
        gc.freeze()
    try:
        with forking_quietly():
            for first in range(1, processes):
                ours, theirs = context.Pipe(duplex=False)
                worker = context.Process(
                    target=_work,
                    args=(first, counter, order, build, theirs),
                    daemon=True,
                )
                worker.start()
                theirs.close()
                workers.append(worker)
                ends.append(ours)
        listening.extend(ends)
        for index in _claims(0, counter, total):
            started.append(index)
            report(order[index].key)
            ready(order[index].imports)
            done[order[index].key] = build(order[index])
            # What the workers finished meanwhile (an error is raised here).
            for conn in wait(listening, timeout=0):
                receive(conn)
        while listening:
            for conn in wait(listening):
                receive(conn)
        if len(done) < total:
            for worker in workers:
                worker.join()
            codes = [worker.exitcode for worker in workers]
            raise RuntimeError(
                f"a demo worker process ended (exit codes {codes}) before its parts were done"
            )
        return done
    finally:
        for worker in workers:
            if worker.is_alive():
                worker.terminate()
            worker.join()
        for conn in ends:
            conn.close()
