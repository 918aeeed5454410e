"""Worker processes that run the API's computations under a time limit.

A computation that runs past its request's time limit cannot be stopped
inside a thread, so each runs in a worker process: on time-out the process is
killed and replaced, and the request gets a 400 naming the limit. Workers are
started with ``spawn`` (never ``fork``: the server has threads) and import
the library once, so a request pays only for pickling its data; a reply
comes back as the bytes of its JSON response.
"""

from __future__ import annotations

import asyncio
import json
import multiprocessing
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any

from motionlab.errors import MotionlabError

__all__ = ["ComputeError", "TimeLimitError", "WorkerPool"]


class ComputeError(MotionlabError):
    """A computation raised a :class:`MotionlabError`: bad input, as one line."""


class TimeLimitError(MotionlabError):
    """A computation ran past its time limit."""


def render_json(value: Any) -> bytes:
    """``value`` as the bytes of a JSON response, exactly as Starlette's ``JSONResponse`` renders.

    Rendered in the worker, so that the server passes bytes on instead of
    unpickling a nested reply and serialising it again on its event loop.
    """
    return json.dumps(
        value, ensure_ascii=False, allow_nan=False, indent=None, separators=(",", ":")
    ).encode("utf-8")


def _loop(conn: Connection) -> None:
    """The worker's body: run ``compute.<name>(**kwargs)`` for each message."""
    from motionlab.serve import compute

    functions: dict[str, Callable[..., Any]] = {
        "check": compute.check,
        "plan": compute.plan,
        "field": compute.field,
        "cspace": compute.cspace,
    }
    conn.send("ready")
    while True:
        try:
            name, kwargs = conn.recv()
        except (EOFError, OSError):
            return
        try:
            reply: tuple[str, Any] = ("ok", render_json(functions[name](**kwargs)))
        except MotionlabError as err:
            reply = ("error", str(err))
        except Exception as err:  # a bug, reported as one line, never a traceback
            reply = ("internal", f"{type(err).__name__}: {err}")
        conn.send(reply)


class _Worker:
    def __init__(self) -> None:
        context = multiprocessing.get_context("spawn")
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_loop, args=(child,), daemon=True)
        self.process.start()
        child.close()
        # Imports happen before "ready", so they never count against a time limit.
        if self.conn.recv() != "ready":
            raise RuntimeError("a worker process did not start")

    def stop(self) -> None:
        self.conn.close()
        self.process.kill()
        self.process.join()


class WorkerPool:
    """``size`` worker processes; :meth:`run` takes a free one, waiting if none is.

    The server's event loop waits on a worker's pipe directly (no thread in
    between), so a request costs two process switches.

    Parameters
    ----------
    size : int
        Number of worker processes (computations that run at once).
    """

    def __init__(self, size: int = 2) -> None:
        self._size = size
        self._idle: asyncio.Queue[_Worker] | None = None
        self._all: list[_Worker] = []

    async def start(self) -> None:
        """Start the workers (their imports run in threads, off the event loop)."""
        self._idle = asyncio.Queue()
        for _ in range(self._size):
            await self._add()

    async def _add(self) -> None:
        worker = await asyncio.to_thread(_Worker)
        self._all.append(worker)
        assert self._idle is not None
        self._idle.put_nowait(worker)

    async def run(self, name: str, kwargs: dict[str, Any], time_limit: float) -> Any:
        """``compute.<name>(**kwargs)`` in a worker, killed after ``time_limit`` seconds.

        Returns
        -------
        bytes
            The result as the body of a JSON response (:func:`render_json`).

        Raises
        ------
        ComputeError
            The computation's own one-line :class:`MotionlabError` message.
        TimeLimitError
            When it ran past ``time_limit`` (the worker is replaced).
        RuntimeError
            For a bug in the computation (one line, no traceback).
        """
        if self._idle is None:
            await self.start()
        assert self._idle is not None
        worker = await self._idle.get()
        loop = asyncio.get_running_loop()
        ready: asyncio.Future[None] = loop.create_future()
        fd = worker.conn.fileno()
        try:
            worker.conn.send((name, kwargs))

            def wake() -> None:
                if not ready.done():
                    ready.set_result(None)

            loop.add_reader(fd, wake)
            try:
                await asyncio.wait_for(ready, time_limit)
            except asyncio.TimeoutError:
                raise TimeLimitError(
                    f"budget: time limit: the computation ran past {time_limit:g} s"
                ) from None
            finally:
                loop.remove_reader(fd)
            status, value = worker.conn.recv()
        except BaseException:
            # Killed mid-computation (time limit, or the request was dropped): replace it.
            worker.stop()
            self._all.remove(worker)
            await self._add()
            raise
        self._idle.put_nowait(worker)
        if status == "error":
            raise ComputeError(value)
        if status == "internal":
            raise RuntimeError(value)
        return value

    def close(self) -> None:
        """Stop every worker."""
        workers, self._all = self._all, []
        for worker in workers:
            worker.stop()
