"""The SQLite store: schema, transactions that roll back whole, no duplicate runs."""

from __future__ import annotations

import hashlib
import json
import sqlite3

import pytest

from motionlab.bench.storage import SCHEMA_VERSION, BenchDB
from motionlab.bench.tasks import RUN_COLUMNS, make_worlds, world_json
from motionlab.errors import ParameterError
from motionlab.planners.registry import PLANNERS


def _row(world_id: str, planner: str, status: str | None = "reached") -> dict:
    return {
        "world_id": world_id,
        "planner": planner,
        "status": status,
        "length": 18.5,
        "optimal_length": 18.0,
        "elapsed_s": 0.01,
        "steps": 3,
        "budget_unit": PLANNERS[planner].budget_unit,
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
    # The stored text is the canonical JSON the id hashes (written once per world).
    for wid, text in conn.execute("SELECT world_id, world FROM worlds"):
        assert hashlib.sha256(text.encode()).hexdigest()[:16] == wid
        assert text == world_json(json.loads(text))
    conn.close()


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


def test_a_transaction_left_open_by_a_signal_is_rolled_back_by_close(tmp_path) -> None:
    # A signal between BEGIN and the with block's start skips the block's exit:
    # the database closes with the transaction open, and the suspended block,
    # collected later, must end quietly (no "Exception ignored" traceback).
    records = make_worlds("disk", 0, 1, (1, 2))
    path = tmp_path / "b.sqlite"
    with BenchDB(path) as db:
        eid = db.start_experiment("0.1.0", {})
        db.add_worlds(records)
        block = db._transaction()
        block.__enter__()
        db._conn.execute(
            "INSERT INTO experiments (version, machine, started, arguments) VALUES (?,?,?,?)",
            ("0.1.0", "m", "t", "{}"),
        )
    with pytest.raises(GeneratorExit):
        block.gen.throw(GeneratorExit)
    with BenchDB(path) as db:
        assert [e["experiment_id"] for e in db.experiments()] == [eid]


def test_foreign_files_are_refused(tmp_path) -> None:
    text = tmp_path / "notes.sqlite"
    text.write_text("not a database at all, just some text that is long enough" * 20)
    with pytest.raises(ParameterError, match=r"notes\.sqlite"):
        BenchDB(text)
    other = tmp_path / "other.sqlite"
    sqlite3.connect(other).execute("CREATE TABLE t (x)").connection.commit()
    with pytest.raises(ParameterError, match="not a motionlab benchmark database"):
        BenchDB(other)


# The runs table of schema version 1, before budget_unit (as motionlab 0.1.0 wrote it).
_V1_SCHEMA = """
CREATE TABLE experiments (experiment_id INTEGER PRIMARY KEY AUTOINCREMENT,
    version TEXT NOT NULL, machine TEXT NOT NULL, started TEXT NOT NULL, finished TEXT,
    arguments TEXT NOT NULL);
CREATE TABLE worlds (world_id TEXT PRIMARY KEY, seed INTEGER NOT NULL, kind TEXT NOT NULL,
    world TEXT NOT NULL);
CREATE TABLE runs (world_id TEXT NOT NULL REFERENCES worlds(world_id), planner TEXT NOT NULL,
    status TEXT NOT NULL, length REAL, optimal_length REAL, elapsed_s REAL NOT NULL,
    steps INTEGER NOT NULL, events INTEGER NOT NULL, params TEXT NOT NULL,
    message TEXT NOT NULL,
    experiment_id INTEGER NOT NULL REFERENCES experiments(experiment_id),
    UNIQUE (world_id, planner));
PRAGMA user_version = 1;
"""


def _version_1_database(path, world_id: str) -> None:
    conn = sqlite3.connect(path)
    conn.executescript(_V1_SCHEMA)
    conn.execute("INSERT INTO experiments VALUES (1, '0.1.0', 'm', 't', 't', '{}')")
    conn.execute("INSERT INTO worlds VALUES (?, 0, 'disk', '{}')", (world_id,))
    for planner in ("bug2", "shortest"):
        old = {k: v for k, v in _row(world_id, planner).items() if k != "budget_unit"}
        conn.execute(
            f"INSERT INTO runs ({', '.join(old)}, experiment_id) VALUES "
            f"({', '.join('?' * len(old))}, 1)",
            list(old.values()),
        )
    conn.commit()
    conn.close()


def test_a_version_1_database_is_read_and_upgraded_with_the_budget_units(tmp_path) -> None:
    path = tmp_path / "old.sqlite"
    _version_1_database(path, "w0")
    expected = [_row("w0", "bug2"), _row("w0", "shortest")]
    # Read-only (a report): nothing is written, the units come from the specs.
    with BenchDB(path, readonly=True) as db:
        assert db.runs() == expected
        assert [r["budget_unit"] for r in db.runs(("planner", "budget_unit"))] == [
            PLANNERS["bug2"].budget_unit,
            PLANNERS["shortest"].budget_unit,
        ]
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == 1
    assert "budget_unit" not in [r[1] for r in conn.execute("PRAGMA table_info(runs)")]
    conn.close()
    # Opened for writing: upgraded in place to the current schema, rows kept.
    with BenchDB(path) as db:
        assert db.runs() == expected
        eid = db.start_experiment("0.1.0", {})
        assert db.add_runs([_row("w0", "bug1")], eid) == 1
    conn = sqlite3.connect(path)
    assert conn.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
    stored = conn.execute("SELECT planner, budget_unit FROM runs ORDER BY planner").fetchall()
    assert stored == [(p, PLANNERS[p].budget_unit) for p in ("bug1", "bug2", "shortest")]
    conn.close()


def test_a_batch_stores_its_worlds_with_its_runs_or_neither(tmp_path) -> None:
    records = make_worlds("disk", 0, 2, (1, 2))
    worlds = [(r.world_id, r.seed, r.kind, r.json_text) for r in records]
    first, second = (r.world_id for r in records)
    with BenchDB(tmp_path / "b.sqlite") as db:
        eid = db.start_experiment("0.1.0", {}, "2026-01-02T03:04:05+00:00")
        with pytest.raises(sqlite3.IntegrityError):
            db.add_runs([_row(first, "bug1"), _row(second, "bug1", status=None)], eid, worlds)
        assert db.worlds() == {} and db.runs() == []
        assert db.add_runs([_row(first, "bug1"), _row(second, "bug1")], eid, worlds) == 2
        # Worlds stored already are kept; the count is of new runs only.
        assert db.add_runs([_row(first, "bug2")], eid, worlds[:1]) == 1
        assert db.worlds() == {r.world_id: dict(r.world) for r in records}
        (experiment,) = db.experiments()
        assert experiment["started"] == "2026-01-02T03:04:05+00:00"
