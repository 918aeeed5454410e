"""Compute the demo's parts side by side: this process and forked workers share one queue.

The workers are forked at once, before the parts' modules are imported, and
this process computes parts too. Every process imports what its next part
uses and readies drawing once (:class:`Readiness`) just before its first
part, so that the imports and the drawing set-up, about 2 s of the demo, run
while the other processes already compute instead of one after the other
ahead of every part. Each process takes the parts in the given order (the
costly ones first): process ``p`` starts with part ``p``, then each takes the
next part no process has taken (a shared counter), so that no process is
left with a long part at the end while the others wait.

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
from collections.abc import Callable, Iterator, Sequence
from typing import TYPE_CHECKING, Any

from motionlab._forking import forking_quietly

if TYPE_CHECKING:
    from multiprocessing.connection import Connection

    from motionlab.demo.report import Section, SectionSpec

__all__ = ["Readiness", "compute_side_by_side"]


class Readiness:
    """What one process has readied for the parts: their modules, drawing once.

    Calling it with a part imports the modules the part names
    (``SectionSpec.imports``; already imported ones cost nothing) and, before
    the process's first part, runs ``prepare`` (such as readying a plotting
    library's fonts). What a process has imported lives as long as it:
    the cycle collector is told not to walk it again (``gc.freeze``).
    """

    def __init__(self, prepare: Callable[[], None] | None) -> None:
        self._prepare = prepare

    def __call__(self, spec: SectionSpec) -> None:
        for name in spec.imports:
            importlib.import_module(name)
        if self._prepare is not None:
            prepare, self._prepare = self._prepare, None
            prepare()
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
    ready: Readiness,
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
            ready(order[index])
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
        Run once in each process before its first part (:class:`Readiness`).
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

    try:
        with forking_quietly():
            for first in range(1, processes):
                ours, theirs = context.Pipe(duplex=False)
                worker = context.Process(
                    target=_work,
                    args=(first, counter, order, build, Readiness(prepare), theirs),
                    daemon=True,
                )
                worker.start()
                theirs.close()
                workers.append(worker)
                ends.append(ours)
        listening.extend(ends)
        ready = Readiness(prepare)
        for index in _claims(0, counter, total):
            started.append(index)
            report(order[index].key)
            ready(order[index])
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
