"""Engines: a real Dask LocalCluster and a local process pool give the same rows."""

from __future__ import annotations

import itertools
import sys

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motionlab.bench.engines import MAX_BATCH, MIN_BATCH, batch_sizes, check_engine
from motionlab.bench.runner import BenchConfig, run_benchmark
from motionlab.bench.storage import BenchDB
from motionlab.errors import ParameterError

from .checks import ACCEPTANCE_PLANNERS, check_lengths


def test_serial_local_and_dask_store_identical_rows(tmp_path) -> None:
    """Issue 8's acceptance command in small: the same planners, every engine, equal rows."""
    planners = ACCEPTANCE_PLANNERS
    config = BenchConfig(worlds=5, kind="disk", obstacles=(2, 6), planners=planners, seed=5)
    LocalCluster = pytest.importorskip("distributed").LocalCluster

    results = {}
    # An existing scheduler, as a user scaling past one machine would give with --scheduler.
    with LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster:
        for engine, workers, scheduler in (
            ("serial", 1, None),
            ("local", 2, None),
            ("dask", 2, None),
            ("scheduler", 1, cluster.scheduler_address),
        ):
            path = tmp_path / f"{engine}.sqlite"
            seen: list[tuple[int, int]] = []
            summary = run_benchmark(
                config,
                path,
                engine="dask" if scheduler else engine,
                workers=workers,
                scheduler=scheduler,
                progress=lambda d, t, seen=seen: seen.append((d, t)),
            )
            total = config.worlds * len(planners)
            assert (summary.runs_total, summary.runs_stored, summary.runs_skipped) == (
                total,
                total,
                0,
            )
            assert seen[0] == (0, total) and seen[-1] == (total, total)
            with BenchDB(path) as db:
                results[engine] = (db.comparable_runs(), db.worlds(), db.experiments())
    rows, worlds, _ = results["serial"]
    assert len(rows) == config.worlds * len(planners)
    for engine in ("local", "dask", "scheduler"):
        assert results[engine][0] == rows
        assert results[engine][1] == worlds
        (experiment,) = results[engine][2]
        assert (
            f'"engine": "{"dask" if engine == "scheduler" else engine}"' in experiment["arguments"]
        )
    assert check_lengths(rows, worlds) >= 3 * config.worlds
    assert {r["planner"] for r in rows} == set(planners)
    # Bug1 and Bug2 are complete: in every disk world they reach the goal.
    for planner in ("bug1", "bug2"):
        statuses = [r["status"] for r in rows if r["planner"] == planner]
        assert statuses == ["reached"] * config.worlds, planner


@given(st.integers(1, 20_000), st.integers(1, 64))
def test_batches_cover_every_world_and_shrink_toward_the_end(tasks: int, workers: int) -> None:
    sizes = batch_sizes(tasks, workers)
    assert sum(sizes) == tasks and min(sizes) >= 1
    assert max(sizes) <= MAX_BATCH
    # Guided: never larger than the one before, and at most a quarter of each
    # worker's share of what is left (or the floor).
    assert all(b <= a for a, b in itertools.pairwise(sizes))
    floor = min(MIN_BATCH, -(-tasks // (8 * workers)))
    left = tasks
    for size in sizes:
        assert size <= max(floor, -(-left // (4 * workers)))
        left -= size
    if tasks >= 8 * MIN_BATCH * workers:
        # A large experiment ends on small tasks: no worker is left with a long one.
        assert sizes[-2] == MIN_BATCH and sizes[0] == min(MAX_BATCH, -(-tasks // (4 * workers)))


def test_engine_flags_are_checked(monkeypatch) -> None:
    with pytest.raises(ParameterError, match="allowed: local, dask"):
        check_engine("spark", 1)
    with pytest.raises(ParameterError, match=r"^workers: must be a whole number from 1 to 512"):
        check_engine("local", 0)
    with pytest.raises(ParameterError, match=r"^scheduler: only with engine 'dask', not 'local'$"):
        check_engine("local", 1, scheduler="tcp://127.0.0.1:8786")
    # Without the optional dependency the dask engine says how to install it.
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ParameterError, match=r"pip install 'motionlab\[dask\]'"):
        check_engine("dask", 1)


def test_local_workers_are_forked_only_while_no_other_thread_runs() -> None:
    import threading

    from motionlab.bench.engines import local_start_method

    alone = threading.active_count() == 1
    assert local_start_method() == (
        "fork" if sys.platform.startswith("linux") and alone else "spawn"
    )
    ready, release = threading.Event(), threading.Event()
    other = threading.Thread(target=lambda: (ready.set(), release.wait(10)))
    other.start()
    try:
        ready.wait(10)
        assert local_start_method() == "spawn"
    finally:
        release.set()
        other.join()


@pytest.mark.parametrize(
    "method",
    [
        pytest.param(
            "fork",
            marks=pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forks on Linux"),
        ),
        "spawn",
    ],
)
def test_forked_and_spawned_workers_store_the_rows_of_a_one_worker_run(
    tmp_path, monkeypatch, method: str
) -> None:
    """Two workers, however started, store exactly the rows one worker stores."""
    import motionlab.bench.engines as engines

    config = BenchConfig(worlds=24, kind="disk", obstacles=(2, 6), planners=("bug2",), seed=3)
    run_benchmark(config, tmp_path / "one.sqlite", engine="serial", workers=1)
    monkeypatch.setattr(engines, "local_start_method", lambda: method)
    summary = run_benchmark(config, tmp_path / "two.sqlite", engine="local", workers=2)
    assert summary.runs_stored == 24
    with BenchDB(tmp_path / "one.sqlite") as one, BenchDB(tmp_path / "two.sqlite") as two:
        assert two.comparable_runs() == one.comparable_runs()
        assert two.worlds() == one.worlds()
        assert [r["status"] for r in one.runs()] == ["reached"] * 24


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forks on Linux")
def test_forked_dask_workers_store_the_rows_of_a_serial_run_and_exit(tmp_path, monkeypatch) -> None:
    """A LocalCluster whose two workers are forked: the serial run's rows, no process left."""
    import multiprocessing

    pytest.importorskip("distributed")
    import motionlab.bench.engines as engines

    config = BenchConfig(worlds=12, kind="disk", obstacles=(2, 6), planners=("bug2",), seed=4)
    run_benchmark(config, tmp_path / "one.sqlite", engine="serial")
    forked: list[tuple[object, ...]] = []
    original = engines._forked_dask_workers

    def spy(*args: object):  # type: ignore[no-untyped-def]
        forked.append(args)
        return original(*args)  # type: ignore[arg-type]

    # The test process may run other threads (pytest's); this run forks regardless.
    monkeypatch.setattr(engines, "can_fork", lambda: True)
    monkeypatch.setattr(engines, "_forked_dask_workers", spy)
    summary = run_benchmark(config, tmp_path / "two.sqlite", engine="dask", workers=2)
    assert forked == [(2, ("bug2",))]
    assert summary.runs_stored == 12
    with BenchDB(tmp_path / "one.sqlite") as one, BenchDB(tmp_path / "two.sqlite") as two:
        assert two.comparable_runs() == one.comparable_runs()
        assert two.worlds() == one.worlds()
    assert [p.name for p in multiprocessing.active_children()] == []


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="forks on Linux")
def test_an_error_while_forked_dask_workers_run_is_the_error_raised(monkeypatch) -> None:
    """Ended at once by the error, the workers are not asked to close (a broken pipe)."""
    import multiprocessing

    pytest.importorskip("distributed")
    import motionlab.bench.engines as engines

    with pytest.raises(KeyboardInterrupt), engines._forked_dask_workers(2, ("bug2",)) as forked:
        assert len(forked.processes) == 2
        raise KeyboardInterrupt
    assert [p.exitcode for p in forked.processes] == [-15, -15]
    assert multiprocessing.active_children() == []


def test_only_the_error_of_an_interrupted_dask_call_is_dropped() -> None:
    """distributed.utils.sync's cancel callback, run before its future exists, is not logged."""
    import logging

    from motionlab.bench.engines import _InterruptedSyncFilter

    def record(error: BaseException, message: str) -> logging.LogRecord:
        return logging.LogRecord(
            "tornado.application", logging.ERROR, __file__, 1, message, None,
            (type(error), error, None),
        )  # fmt: skip

    unbound = NameError(
        "cannot access free variable 'future' where it is not associated with a value"
    )
    callback = "Exception in callback functools.partial(<function sync.<locals>.cancel at 0x1>)"
    keep = _InterruptedSyncFilter().filter
    assert not keep(record(unbound, callback))
    assert keep(record(NameError("name 'x' is not defined"), callback))
    assert keep(record(unbound, "Exception in callback functools.partial(<function other>)"))
    assert keep(record(RuntimeError("boom"), callback))


def test_only_the_heartbeat_a_closing_worker_cuts_short_is_dropped() -> None:
    """A forked worker closing at the end of a run: its cut heartbeat's error alone goes."""
    import logging

    from motionlab.bench.engines import _ClosingHeartbeatFilter

    def record(message: str) -> logging.LogRecord:
        return logging.LogRecord(
            "distributed.worker", logging.ERROR, __file__, 1, message, None, None
        )

    keep = _ClosingHeartbeatFilter().filter
    assert not keep(record("Failed to communicate with scheduler during heartbeat."))
    assert keep(record("Unexpected exception during heartbeat. Closing worker."))
    assert keep(record("Failed to communicate with scheduler during heartbeat. (other)"))
