"""Run the real ``motionlab`` command in a subprocess, as a user would.

The one home for every test that runs the command: ``run`` for a finished
process, ``command`` and ``environment`` for a test that needs a ``Popen``,
``serving`` for a running ``motionlab serve`` stopped with Ctrl-C,
``assert_one_line_error`` for the bad-input contract (exit 2, one line),
``unprivileged`` to run it where file permissions stop it even as root.
"""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"


def command(*args: str) -> list[str]:
    """The argument vector of ``python -m motionlab ARGS`` with this interpreter."""
    return [sys.executable, "-m", "motionlab", *args]


def environment(env: Mapping[str, str] | None = None) -> dict[str, str]:
    """The inherited environment, with ``env`` over it and the source tree first on
    ``PYTHONPATH``.

    The source tree goes first by absolute path so that a relative
    ``PYTHONPATH=src`` (or none, with an installed package) works from any
    working folder.
    """
    merged = {**os.environ, **(env or {})}
    merged["PYTHONPATH"] = os.pathsep.join(p for p in (str(SRC), merged.get("PYTHONPATH")) if p)
    return merged


@dataclass
class Served:
    """A running ``motionlab serve``: its URL, and after the block its exit and stderr."""

    url: str
    process: subprocess.Popen[str]
    stderr: str = ""


@contextmanager
def serving(
    argv: list[str], env: Mapping[str, str], cwd: Path | None = None, timeout: float = 60
) -> Iterator[Served]:
    """Start ``argv`` (a ``motionlab serve``), yield once it prints its URL, then Ctrl-C it.

    After the block, ``stderr`` holds what the server wrote and
    ``process.returncode`` how it ended; a server still alive after
    ``timeout`` seconds (or after a failing block) is killed.
    """
    proc = subprocess.Popen(
        argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=dict(env), cwd=cwd
    )
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        assert line.startswith("motionlab playground on http://127.0.0.1:"), line
        served = Served(line.split()[3], proc)
        yield served
        proc.send_signal(signal.SIGINT)
        _, served.stderr = proc.communicate(timeout=timeout)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


# linux/prctl.h and linux/capability.h: the capabilities that let root write
# where the permission bits say no.
_PR_CAPBSET_DROP = 24
_CAP_DAC_OVERRIDE = 1
_CAP_DAC_READ_SEARCH = 2


def _drop_permission_overrides() -> None:
    """In the child before ``exec``: give up root's right to ignore permission bits.

    Dropped from the bounding set, the capabilities are gone after ``exec`` too,
    so the command meets read-only files and folders as any user does. Raises
    ``OSError`` where the process may not drop them.
    """
    libc = ctypes.CDLL(None, use_errno=True)
    for capability in (_CAP_DAC_OVERRIDE, _CAP_DAC_READ_SEARCH):
        if libc.prctl(_PR_CAPBSET_DROP, capability, 0, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP) refused")


def unprivileged() -> Callable[[], None] | None:
    """What ``run(..., unprivileged=True)`` does before ``exec``, or ``None`` if not needed.

    ``None`` for a user that is not root (permissions already apply); for root
    on Linux, :func:`_drop_permission_overrides`. Raises ``OSError`` where root
    cannot drop them (then permissions cannot be tested here at all).
    """
    if os.geteuid() != 0:
        return None
    if not sys.platform.startswith("linux"):
        raise OSError("root outside Linux: cannot give up the permission overrides")
    probe = subprocess.run(
        [sys.executable, "-c", "pass"], preexec_fn=_drop_permission_overrides, check=False
    )
    if probe.returncode != 0:
        raise OSError("root cannot give up the permission overrides here")
    return _drop_permission_overrides


def run(
    *args: str,
    cwd: Path | None = None,
    timeout: float | None = 300,
    env: Mapping[str, str] | None = None,
    as_unprivileged: bool = False,
) -> subprocess.CompletedProcess[str]:
    """``python -m motionlab ARGS`` in ``cwd`` (default: the current folder).

    Parameters
    ----------
    *args
        The command line after ``motionlab``.
    cwd
        Working folder of the command.
    timeout
        Seconds before the command is killed and ``subprocess.TimeoutExpired``
        raised; ``None`` waits for ever.
    env
        Variables set over the inherited environment (see ``environment``).
    as_unprivileged
        Run the command so that permission bits stop it even when the tests run
        as root (see ``unprivileged``).

    Returns
    -------
    subprocess.CompletedProcess[str]
        Exit code and the captured stdout and stderr as text.
    """
    return subprocess.run(
        command(*args),
        capture_output=True,
        text=True,
        cwd=cwd,
        env=environment(env),
        timeout=timeout,
        check=False,
        preexec_fn=unprivileged() if as_unprivileged else None,
    )


def assert_one_line_error(proc: subprocess.CompletedProcess[str], words: tuple[str, ...]) -> None:
    """The bad-input contract: exit 2, one stderr line holding every word, nothing on stdout."""
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    for word in words:
        assert word in lines[0], (word, lines[0])
    assert proc.stdout == ""
