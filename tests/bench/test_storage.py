"""The SQLite store: schema, transactions that roll back whole, no duplicate runs."""

from __future__ import annotations

import sqlite3

import pytest

from motionlab.bench.storage import SCHEMA_VERSION, BenchDB
from motionlab.bench.tasks import RUN_COLUMNS, make_worlds
from motionlab.errors import ParameterError


def _row(world_id: str, planner: str, status: str | None = "reached") -> dict:
    return {
        "world_id": world_id,
        "planner": planner,
        "status": status,
        "length": 18.5,
        "optimal_length": 18.0,
        "elapsed_s": 0.01,
        "steps": 3,
        "events": 2,
        "params": "{}",
        "message": "",
    }


def test_schema_and_round_trip(tmp_path) -> None:
    path = tmp_path / "b.sqlite"
    records = make_worlds("disk", 0, 2, (1, 2))
    with BenchDB(path) as db:
        eid = db.start_experiment("0.1.0", {"worlds": 2})
        db.add_worlds(records)
        db.add_worlds(records)  # storing again is a no-op
        assert db.add_runs([_row(records[0].world_id, "bug1")], eid) == 1
        db.finish_experiment(eid)
        assert db.stored_runs() == {(records[0].world_id, "bug1")}
        assert db.worlds() == {r.world_id: dict(r.world) for r in records}
        (exp,) = db.experiments()
        assert exp["finished"] is not None and exp["arguments"] == '{"worlds": 2}'
        assert db.runs() == [_row(records[0].world_id, "bug1")]
        assert "elapsed_s" not in db.comparable_runs()[0]
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
    columns = [r[1] for r in conn.execute("PRAGMA table_info(runs)")]
    assert columns == [*RUN_COLUMNS, "experiment_id"]
    assert {r[1] for r in conn.execute("PRAGMA table_info(worlds)")} == {
        "world_id",
        "seed",
        "kind",
        "world",
    }


def test_a_failing_batch_is_rolled_back_whole_and_duplicates_are_dropped(tmp_path) -> None:
    records = make_worlds("disk", 0, 1, (1, 2))
    wid = records[0].world_id
    with BenchDB(tmp_path / "b.sqlite") as db:
        eid = db.start_experiment("0.1.0", {})
        db.add_worlds(records)
        with pytest.raises(sqlite3.IntegrityError):
            db.add_runs([_row(wid, "bug1"), _row(wid, "bug2", status=None)], eid)
        assert db.runs() == []
        assert db.add_runs([_row(wid, "bug1"), _row(wid, "bug2")], eid) == 2
        changed = {**_row(wid, "bug1"), "length": 99.0}
        assert db.add_runs([changed], eid) == 0
        assert [r["length"] for r in db.runs()] == [18.5, 18.5]
        with pytest.raises(sqlite3.IntegrityError):  # runs must name a stored world
            db.add_runs([_row("no-such-world", "bug1")], eid)


def test_foreign_files_are_refused(tmp_path) -> None:
    text = tmp_path / "notes.sqlite"
    text.write_text("not a database at all, just some text that is long enough" * 20)
    with pytest.raises(ParameterError, match=r"notes\.sqlite"):
        BenchDB(text)
    other = tmp_path / "other.sqlite"
    sqlite3.connect(other).execute("CREATE TABLE t (x)").connection.commit()
    with pytest.raises(ParameterError, match="not a motionlab benchmark database"):
        BenchDB(other)
