"""``motionlab bench`` run as a real command: bad flags, a killed run, resuming, the report."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import time
from pathlib import Path

import pytest

from motionlab.bench.storage import BenchDB
from motionlab.cli import main

from ..bench.checks import CHEAP_PLANNERS, check_lengths
from ..cli_run import command, environment, run


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--worlds", "0"], "--worlds: must be >= 1"),
        (["--worlds", "2.5"], "--worlds: expected a whole number"),
        (["--worlds", "1e12"], "--worlds: must be at most 1000000, got '1e12'"),
        (["--worlds", "nan"], "--worlds: expected a finite number, got 'nan'"),
        (["--workers", "1e9"], "--workers: must be at most 512"),
        (["--workers", "-2"], "--workers: must be >= 1, got '-2'"),
        (["--seed", "inf"], "--seed: expected a finite number"),
        (["--obstacles", "5-2"], "--obstacles: need 0 <= MIN <= MAX"),
        (["--obstacles", "a-b"], "--obstacles: expected MIN-MAX"),
        (["--obstacles", "40-40"], "--obstacles 40-40: world 0"),
        (["--planners", "bug1,warp"], "--planners: unknown planner warp"),
        (["--planners", "bug1,bug1"], "repeats a planner"),
        (["--kind", "torus"], "--kind: invalid choice"),
        (["--engine", "spark"], "--engine: invalid choice"),
        (["--workers", "0"], "--workers: must be >= 1"),
        (["--seed", "-1"], "--seed: must be >= 0"),
        (["--scheduler", "tcp://127.0.0.1:8786"], "--scheduler: only with engine 'dask'"),
        (["--db", "out.txt"], "--db: 'out.txt' must end in .sqlite"),
        (["--db", "missing/out.sqlite"], "does not exist"),
        (["--wolds=3"], "unrecognized arguments: --wolds=3"),
        (["report"], "the following arguments are required: --db"),
        (["report", "--db", "none.sqlite"], "no such file"),
        (["report", "--db", "x.sqlite", "--plot", "a.gif"], "--plot: 'a.gif' must end in"),
    ],
)
def test_bad_flags_exit_2_with_one_line_and_write_nothing(
    tmp_path, monkeypatch, capsys, args, needle
) -> None:
    # Every planner named must exist in this build; the exact one always does.
    extra = [] if "--planners" in args or args[0] == "report" else ["--planners", "shortest"]
    monkeypatch.chdir(tmp_path)
    assert main(["bench", *args, *extra]) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], err
    assert out == ""
    assert list(tmp_path.iterdir()) == []


def test_the_real_command_exits_2_without_a_traceback(tmp_path) -> None:
    for args in (["--worlds", "0"], ["--engine", "spark"], ["report", "--db", "none.sqlite"]):
        done = run("bench", *args, cwd=tmp_path)
        assert done.returncode == 2 and done.stdout == ""
        assert len(done.stderr.splitlines()) == 1 and "Traceback" not in done.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("scheduler", "needle"),
    [
        ("tcp://127.0.0.1:1", "--scheduler: cannot connect to 'tcp://127.0.0.1:1' within 3 s"),
        ("nonsense", "--scheduler: 'nonsense' is not a scheduler address"),
        ("inproc://x", "expected [tcp://]HOST:PORT"),
    ],
)
def test_an_unreachable_scheduler_fails_fast_in_one_line(tmp_path, scheduler, needle) -> None:
    """Nothing listens on port 1: one line naming the 3 s timeout, exit 2, no database."""
    pytest.importorskip("distributed")
    done = run(
        "bench",
        "--worlds", "2", "--planners", "bug2", "--engine", "dask", "--scheduler", scheduler,
        cwd=tmp_path,
    )  # fmt: skip
    assert done.returncode == 2 and done.stdout == "", done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], done.stderr
    assert list(tmp_path.iterdir()) == []


def _count(db: Path) -> int:
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5) as conn:
            return int(conn.execute("SELECT COUNT(*) FROM runs").fetchone()[0])
    except sqlite3.OperationalError:  # not created yet
        return 0


def test_a_killed_run_leaves_a_consistent_database_and_resumes(
    tmp_path,
) -> None:
    worlds, planners = 150, ",".join(CHEAP_PLANNERS)
    db = tmp_path / "killed.sqlite"
    args = ["--worlds", str(worlds), "--planners", planners, "--seed", "9", "--db", db.name]
    # Its own session, so that the run and its worker processes die together.
    proc = subprocess.Popen(
        command("bench", *args, "--workers", "1"),
        cwd=tmp_path,
        env=environment(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 120
        while _count(db) == 0 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    total = worlds * len(CHEAP_PLANNERS)
    stored = _count(db)
    assert 0 < stored < total

    conn = sqlite3.connect(db)
    assert conn.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
    assert conn.execute("PRAGMA foreign_key_check").fetchall() == []
    # A world's runs are committed together: no world is half done.
    per_world = conn.execute("SELECT COUNT(*) FROM runs GROUP BY world_id").fetchall()
    assert {n for (n,) in per_world} == {len(CHEAP_PLANNERS)}
    # A world is committed with its runs: every stored world has all of them.
    assert conn.execute("SELECT world_id FROM worlds ORDER BY world_id").fetchall() == (
        conn.execute("SELECT DISTINCT world_id FROM runs ORDER BY world_id").fetchall()
    )
    (finished,) = conn.execute("SELECT finished FROM experiments").fetchone()
    assert finished is None
    before = conn.execute("SELECT * FROM runs ORDER BY world_id, planner").fetchall()
    conn.close()

    done = run("bench", *args, "--workers", "2", "--no-progress", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert f"{total - stored} runs stored, {stored} already stored" in done.stdout
    with BenchDB(db) as bench:
        rows = bench.runs((*bench.comparable_runs()[0].keys(), "elapsed_s", "experiment_id"))
        assert len(rows) == total
        assert len({(r["world_id"], r["planner"]) for r in rows}) == total
        assert len(bench.worlds()) == worlds
        assert [e["finished"] is not None for e in bench.experiments()] == [False, True]
        assert check_lengths(rows, bench.worlds()) >= worlds
    conn = sqlite3.connect(db)
    kept = conn.execute(
        "SELECT * FROM runs WHERE experiment_id = 1 ORDER BY world_id, planner"
    ).fetchall()
    assert kept == before
    conn.close()
    again = run("bench", *args, "--no-progress", cwd=tmp_path)
    assert again.returncode == 0 and f"0 runs stored, {total} already stored" in again.stdout


def _no_runs_table(path: Path) -> None:
    with BenchDB(path):
        pass
    conn = sqlite3.connect(path)
    conn.execute("DROP TABLE runs")
    conn.commit()
    conn.close()


@pytest.mark.parametrize("action", ["bench", "report"])
@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (_no_runs_table, "is not a motionlab benchmark database (no runs table"),
        (
            lambda p: sqlite3.connect(p).execute("CREATE TABLE notes (x)").connection.commit(),
            "is not a motionlab benchmark database",
        ),
    ],
)
def test_a_foreign_or_damaged_database_is_one_line_exit_2(
    tmp_path, monkeypatch, capsys, action, make, needle
) -> None:
    db = tmp_path / "x.sqlite"
    make(db)
    before = db.read_bytes()
    monkeypatch.chdir(tmp_path)
    args = ["report", "--db", db.name] if action == "report" else ["--db", db.name]
    extra = [] if action == "report" else ["--worlds", "2", "--planners", "bug2"]
    assert main(["bench", *args, *extra]) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and needle in lines[0], err
    assert db.read_bytes() == before


def test_a_report_never_writes_and_names_a_folder(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    empty = tmp_path / "empty.sqlite"
    empty.touch()
    assert main(["bench", "report", "--db", empty.name]) == 2
    assert "is an empty file" in capsys.readouterr().err
    assert empty.read_bytes() == b""  # no schema installed
    (tmp_path / "folder.sqlite").mkdir()
    assert main(["bench", "report", "--db", "folder.sqlite"]) == 2
    err = capsys.readouterr().err
    assert "'folder.sqlite' is a folder" in err and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty.sqlite", "folder.sqlite"]


def test_a_non_dask_server_as_scheduler_is_named_so(tmp_path) -> None:
    """A plain TCP server that answers garbage: not a scheduler, in one line."""
    pytest.importorskip("distributed")
    import socket
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    port = server.getsockname()[1]

    def answer() -> None:
        while True:
            try:
                conn, _ = server.accept()
            except OSError:
                return
            with conn:
                conn.sendall(b"HTTP/1.0 200 OK\r\n\r\n" + b"\xff" * 64)
                time.sleep(0.5)

    threading.Thread(target=answer, daemon=True).start()
    try:
        done = run(
            "bench", "--worlds", "2", "--planners", "bug2", "--engine", "dask",
            "--scheduler", f"tcp://127.0.0.1:{port}", cwd=tmp_path,
        )  # fmt: skip
    finally:
        server.close()
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert "not as a Dask scheduler does" in lines[0] or "cannot connect" in lines[0]
    assert "EiB" not in lines[0] and "allocate" not in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_a_concurrent_run_counts_the_runs_another_process_stored(tmp_path) -> None:
    from motionlab.bench.runner import BenchConfig, run_benchmark
    from motionlab.bench.tasks import make_worlds, run_world

    config = BenchConfig(worlds=4, planners=("bug2",), seed=2)
    db = tmp_path / "shared.sqlite"

    # Another process stores every run while this one computes (simulated:
    # the rows go in just after this run has read what was stored).
    original = BenchDB.stored_runs_in

    def read_then_race(path):  # type: ignore[no-untyped-def]
        done = original(path)
        with BenchDB(path) as other:
            eid = other.start_experiment("other", {})
            records = make_worlds(config.kind, config.seed, config.worlds, config.obstacles)
            other.add_worlds(records)
            for r in records:
                from motionlab.bench.tasks import WorldTask

                other.add_runs(run_world(WorldTask(r.world_id, r.world, ("bug2",))), eid)
        return done

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(BenchDB, "stored_runs_in", staticmethod(read_then_race))
        summary = run_benchmark(config, db, engine="serial")
    assert (summary.runs_stored, summary.runs_skipped, summary.runs_taken) == (0, 0, 4)


def test_a_dask_run_prints_its_summary_and_nothing_on_stderr(tmp_path) -> None:
    """Forked Dask workers close before their scheduler: no worker log, no traceback."""
    pytest.importorskip("distributed")
    args = ["--worlds", "40", "--planners", "bug2", "--engine", "dask", "--workers", "2"]
    done = run("bench", *args, "--no-progress", "--db", "dask.sqlite", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""
    assert "40 runs stored, 0 already stored" in done.stdout
