"""Forked worker processes: when forking is safe, and its warning silenced once.

Forked workers inherit the imported library, so they start in milliseconds
instead of importing it again (about a second each). The bench forks on Linux
only while this process runs no Python thread but its main one
(:func:`can_fork`): a fork while another thread may hold a lock (a progress
bar's, a Dask client's) can deadlock the child. The demo forks whenever
:func:`fork_supported`: its parts start from a process that runs no library
threads of its own. Elsewhere (macOS, where system libraries may not survive
a fork, and Windows, which cannot fork) callers spawn workers or stay in
process.
"""

from __future__ import annotations

import sys
import threading
import warnings
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["can_fork", "fork_supported", "forking_quietly"]


def fork_supported() -> bool:
    """True where workers may be forked at all: on Linux."""
    return sys.platform.startswith("linux")


def can_fork() -> bool:
    """True on Linux while this process runs no Python thread but its main one."""
    return fork_supported() and threading.active_count() == 1


@contextmanager
def forking_quietly() -> Iterator[None]:
    """Forks inside this block do not raise Python 3.12+'s fork-with-threads warning.

    The warning counts the process's OS threads, which here are only NumPy's
    idle BLAS threads (OpenBLAS re-creates its pool in a forked child); no
    Python thread runs (:func:`can_fork`), so no Python lock can be held.
    """
    with warnings.catch_warnings():
        warnings.filterwarnings(
            "ignore",
            message=r".*use of fork\(\) may lead to deadlocks",
            category=DeprecationWarning,
        )
        yield
