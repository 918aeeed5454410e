"""Forked worker processes: when forking is safe, and its warning silenced once.

Forked workers inherit the imported library, so they start in milliseconds
instead of importing it again (about a second each). Forking is used on Linux
only while this process runs no Python thread but its main one: a fork while
another thread may hold a lock (a progress bar's, a Dask client's) can
deadlock the child. Elsewhere (macOS, where system libraries may not survive
a fork, and Windows, which cannot fork) callers spawn workers or stay in
process.
"""

from __future__ import annotations

import sys
import threading
import warnings
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["can_fork", "forking_quietly"]


def can_fork() -> bool:
    """True on Linux while this process runs no Python thread but its main one."""
    return sys.platform.startswith("linux") and threading.active_count() == 1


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
