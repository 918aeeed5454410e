"""``motionlab bench --workers 2`` killed by a signal: no process left behind, commits kept."""

from __future__ import annotations

import importlib.util
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ..cli_run import command, environment, run

pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="reads /proc for child processes")

ARGS = ("--worlds", "600", "--planners", "shortest,bug2", "--seed", "13", "--workers", "2")


def _children(pid: int) -> list[int]:
    """Every live descendant of ``pid``: psutil when installed, else a walk of /proc."""
    try:
        import psutil
    except ImportError:
        parents: dict[int, list[int]] = {}
        for entry in Path("/proc").iterdir():
            if entry.name.isdigit():
                try:
                    ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
                except (OSError, IndexError, ValueError):
                    continue
                parents.setdefault(ppid, []).append(int(entry.name))
        out, todo = [], [pid]
        while todo:
            for child in parents.get(todo.pop(), []):
                out.append(child)
                todo.append(child)
        return out
    try:
        return [p.pid for p in psutil.Process(pid).children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


def _alive(pid: int) -> bool:
    """Running (a zombie waiting for a reaper has already exited)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


def _runs(db: Path) -> int:
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5) as conn:
            return int(conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0])
    except sqlite3.OperationalError:  # not created yet
        return 0


ENGINES = [
    "local",
    pytest.param(
        "dask",
        marks=pytest.mark.skipif(
            importlib.util.find_spec("distributed") is None, reason="needs dask[distributed]"
        ),
    ),
]


def _start(
    tmp_path: Path, db: Path, engine: str = "local"
) -> tuple[subprocess.Popen[bytes], list[int]]:
    """The run in its own session, once it has stored runs and has both workers.

    Its output goes to files, not pipes: a worker left behind would hold a
    pipe open and hang the test instead of failing it.
    """
    with (tmp_path / "stdout.txt").open("wb") as out, (tmp_path / "stderr.txt").open("wb") as err:
        proc = subprocess.Popen(
            command("bench", *ARGS, "--db", db.name, "--no-progress", "--engine", engine),
            cwd=tmp_path,
            env=environment(),
            stdout=out,
            stderr=err,
            start_new_session=True,
        )
    deadline = time.monotonic() + 180
    workers: list[int] = []
    while time.monotonic() < deadline and proc.poll() is None:
        workers = _children(proc.pid)
        if _runs(db) > 0 and len(workers) >= 2:
            return proc, workers
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    pytest.fail(f"the run did not start storing with two workers (exit {proc.returncode})")


def _gone_within(pids: list[int], seconds: float) -> list[int]:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        left = [p for p in pids if _alive(p)]
        if not left:
            return []
        time.sleep(0.05)
    return [p for p in pids if _alive(p)]


def _consistent(db: Path, planners: int) -> int:
    conn = sqlite3.connect(db)
    try:
        assert conn.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
        per_world = conn.execute("SELECT COUNT(*) FROM runs GROUP BY world_id").fetchall()
        assert {n for (n,) in per_world} <= {planners}
        return int(conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0])
    finally:
        conn.close()


@pytest.mark.parametrize("engine", ENGINES)
def test_sigkill_of_the_parent_leaves_no_worker_behind(tmp_path, engine: str) -> None:
    db = tmp_path / "killed.sqlite"
    proc, workers = _start(tmp_path, db, engine)
    try:
        # The parent alone: nothing else tells the workers (no process group kill).
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        left = _gone_within(workers, 5.0)
    finally:
        for pid in _children(proc.pid) + workers:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
    assert proc.returncode == -signal.SIGKILL
    assert left == [], f"workers {left} outlived their parent"
    assert 0 < _consistent(db, 2) < 1200


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("how", ["sigterm", "ctrl-c"])
def test_sigterm_and_ctrl_c_end_the_run_cleanly_and_keep_what_was_committed(
    tmp_path, how: str, engine: str
) -> None:
    db = tmp_path / f"{how}.sqlite"
    proc, workers = _start(tmp_path, db, engine)
    try:
        if how == "sigterm":
            os.kill(proc.pid, signal.SIGTERM)
        else:
            # A terminal sends Ctrl-C to the whole foreground process group.
            os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=60)
        left = _gone_within(workers, 5.0)
    finally:
        for pid in _children(proc.pid) + workers:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
    text = (tmp_path / "stderr.txt").read_text()
    assert proc.returncode == 130, text
    assert "Traceback" not in text
    assert "interrupted" in text and "runs finished so far are stored" in text
    assert left == [], f"workers {left} outlived the run"
    stored = _consistent(db, 2)
    assert 0 < stored < 1200
    # What was committed is kept, and the same command resumes from it.
    done = run("bench", *ARGS, "--db", db.name, "--no-progress", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert f"{1200 - stored} runs stored, {stored} already stored" in done.stdout
