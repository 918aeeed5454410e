"""The benchmark database: SQLite, in the spirit of OMPL's benchmark logs.

Three tables:

``experiments(experiment_id, version, machine, started, finished, arguments)``
    One row per invocation of ``motionlab bench`` (a resumed run is a new
    experiment; its runs point at it).
``worlds(world_id, seed, kind, world)``
    Every world, as JSON in the world-file schema, so that any row can be
    replayed with ``motionlab plan``.
``runs(world_id, planner, status, length, optimal_length, elapsed_s, steps, events, params,
message, experiment_id)``
    One row per planner per world, ``UNIQUE(world_id, planner)``.

Writes happen in transactions (one per world's batch of runs), so a
process killed at any moment leaves a consistent database: a world's runs
are either all stored or none are. Resuming skips the runs already stored.
"""

from __future__ import annotations

import json
import os
import platform
import sqlite3
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager, suppress
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from motionlab.bench.tasks import RUN_COLUMNS, TIMING_COLUMNS, WorldRecord, WorldRow
from motionlab.errors import ParameterError
from motionlab.planners.registry import PLANNERS

__all__ = ["SCHEMA_VERSION", "BenchDB", "machine_description", "now"]

SCHEMA_VERSION = 2
"""2 added ``runs.budget_unit``; a version-1 database is still read (and upgraded
in place when opened for writing), its units filled in from the planners' specs."""

_SCHEMA = """
CREATE TABLE IF NOT EXISTS experiments (
    experiment_id INTEGER PRIMARY KEY AUTOINCREMENT,
    version TEXT NOT NULL,
    machine TEXT NOT NULL,
    started TEXT NOT NULL,
    finished TEXT,
    arguments TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS worlds (
    world_id TEXT PRIMARY KEY,
    seed INTEGER NOT NULL,
    kind TEXT NOT NULL,
    world TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS runs (
    world_id TEXT NOT NULL REFERENCES worlds(world_id),
    planner TEXT NOT NULL,
    status TEXT NOT NULL,
    length REAL,
    optimal_length REAL,
    elapsed_s REAL NOT NULL,
    steps INTEGER NOT NULL,
    budget_unit TEXT NOT NULL DEFAULT '',
    events INTEGER NOT NULL,
    params TEXT NOT NULL,
    message TEXT NOT NULL,
    experiment_id INTEGER NOT NULL REFERENCES experiments(experiment_id),
    UNIQUE (world_id, planner)
);
"""


def machine_description() -> str:
    """Host, OS, Python and CPU count, as one line for the ``experiments`` table."""
    return (
        f"{platform.node()}; {platform.platform()}; Python {platform.python_version()}; "
        f"{os.cpu_count()} CPUs"
    )


def now() -> str:
    """The time now (UTC, ISO 8601, seconds): how the ``experiments`` table stamps times."""
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


_TABLES = frozenset({"experiments", "worlds", "runs"})


# The schema version before ``runs.budget_unit`` existed.
_WITHOUT_BUDGET_UNIT = 1


class _NoTables(ParameterError):
    """A SQLite file without any table, opened read-only (nothing to read)."""


class BenchDB:
    """An open benchmark database (a context manager that closes it).

    Parameters
    ----------
    path : str or Path
        The SQLite file; created with the schema when it does not exist
        (or is empty), unless ``readonly``.
    readonly : bool
        Open for reading only (a report): nothing is ever written, and a
        missing or empty file is an error instead of a new database.

    Raises
    ------
    ParameterError
        When the path is a folder, the file is not a SQLite database or holds
        another schema (or lacks one of its tables), or, ``readonly``, when
        it does not exist or is empty.
    """

    def __init__(self, path: str | Path, *, readonly: bool = False) -> None:
        self.path = Path(path)
        self._legacy = False  # a version-1 file read without upgrading it
        name = str(self.path)
        if self.path.is_dir():
            raise ParameterError(f"db: {name!r} is a folder, expected a SQLite file")
        if readonly and not self.path.exists():
            raise ParameterError(f"db: {name!r}: no such file")
        if readonly and self.path.stat().st_size == 0:
            raise ParameterError(
                f"db: {name!r} is an empty file, not a motionlab benchmark database "
                "(a benchmark run writes one)"
            )
        try:
            if readonly:
                uri = f"{self.path.resolve().as_uri()}?mode=ro"
                self._conn = sqlite3.connect(uri, uri=True, isolation_level=None)
            else:
                # Autocommit mode: every write below opens its own explicit transaction.
                self._conn = sqlite3.connect(self.path, isolation_level=None)
        except sqlite3.DatabaseError as err:
            raise ParameterError(f"db: {name!r}: {err}") from None
        try:
            self._prepare(name, readonly)
        except BaseException:
            self._conn.close()
            raise

    def _prepare(self, name: str, readonly: bool) -> None:
        """Check the schema (install it in a new database); one-line errors."""
        try:
            if not readonly:
                self._conn.execute("PRAGMA foreign_keys = ON")
                # In WAL mode NORMAL still commits atomically (a killed process never
                # leaves a partial transaction) but skips an fsync per commit.
                self._conn.execute("PRAGMA synchronous = NORMAL")
            version = self._conn.execute("PRAGMA user_version").fetchone()[0]
            tables = {
                r[0]
                for r in self._conn.execute("SELECT name FROM sqlite_master WHERE type='table'")
            } - {"sqlite_sequence"}
            fresh = version == 0 and not tables
            known = version in (_WITHOUT_BUDGET_UNIT, SCHEMA_VERSION)
            if not fresh and (not known or not _TABLES.issubset(tables)):
                missing = sorted(_TABLES - tables)
                why = f"no {', '.join(missing)} table" if missing else f"schema {version}"
                raise ParameterError(
                    f"db: {name!r} is not a motionlab benchmark database "
                    f"({why}; tables {sorted(tables)})"
                )
            if fresh and readonly:
                raise _NoTables(
                    f"db: {name!r} holds no motionlab benchmark (no tables; "
                    "a benchmark run writes one)"
                )
            if fresh:
                # WAL lets readers (a report, a test) look while a run writes.
                self._conn.execute("PRAGMA journal_mode = WAL")
                self._conn.executescript(
                    f"BEGIN; {_SCHEMA} PRAGMA user_version = {SCHEMA_VERSION}; COMMIT;"
                )
            self._legacy = version == _WITHOUT_BUDGET_UNIT
            if self._legacy and not readonly:
                self._upgrade()
        except sqlite3.DatabaseError as err:
            raise ParameterError(f"db: {name!r}: {err}") from None

    @classmethod
    def stored_runs_in(cls, path: str | Path) -> set[tuple[str, str]]:
        """:meth:`stored_runs` of the database at ``path`` without writing to it.

        A missing or empty file has none. Raises :class:`ParameterError` as
        the constructor does for a file that is not a benchmark database.
        """
        p = Path(path)
        if not p.is_dir() and (not p.exists() or p.stat().st_size == 0):
            return set()
        try:
            with cls(p, readonly=True) as db:
                return db.stored_runs()
        except _NoTables:
            return set()

    def __enter__(self) -> BenchDB:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the connection."""
        self._conn.close()

    def _upgrade(self) -> None:
        """Version 1 to 2: add ``runs.budget_unit``, filled in from the specs."""
        with self._transaction():
            # Another process may have upgraded the file since it was opened.
            if self._conn.execute("PRAGMA user_version").fetchone()[0] == _WITHOUT_BUDGET_UNIT:
                self._conn.execute(
                    "ALTER TABLE runs ADD COLUMN budget_unit TEXT NOT NULL DEFAULT ''"
                )
                self._conn.executemany(
                    "UPDATE runs SET budget_unit = ? WHERE planner = ?",
                    [(spec.budget_unit, name) for name, spec in PLANNERS.items()],
                )
                self._conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
        self._legacy = False

    @contextmanager
    def _transaction(self) -> Iterator[None]:
        """One explicit transaction: committed whole, or rolled back whole.

        A signal that interrupts the ``with`` statement right after ``BEGIN``
        skips its exit; the database is then closed with the transaction
        open, which rolls it back, and the suspended block, collected later,
        has nothing left to roll back.
        """
        self._conn.execute("BEGIN IMMEDIATE")
        try:
            yield
        except BaseException:
            with suppress(sqlite3.ProgrammingError):  # closed: rolled back already
                self._conn.execute("ROLLBACK")
            raise
        self._conn.execute("COMMIT")

    def start_experiment(
        self, version: str, arguments: Mapping[str, Any], started: str | None = None
    ) -> int:
        """Record a new experiment; return its id.

        ``started`` is its start time as :func:`now` gave it (by default, now).
        """
        with self._transaction():
            cursor = self._conn.execute(
                "INSERT INTO experiments (version, machine, started, arguments) VALUES (?,?,?,?)",
                (
                    version,
                    machine_description(),
                    started if started is not None else now(),
                    json.dumps(arguments, sort_keys=True),
                ),
            )
        assert cursor.lastrowid is not None
        return cursor.lastrowid

    def finish_experiment(self, experiment_id: int) -> None:
        """Stamp the experiment's end time."""
        with self._transaction():
            self._conn.execute(
                "UPDATE experiments SET finished = ? WHERE experiment_id = ?",
                (now(), experiment_id),
            )

    def add_worlds(self, records: Iterable[WorldRecord]) -> None:
        """Store the worlds not stored yet (an id is a content hash: same id, same world)."""
        with self._transaction():
            self._insert_worlds((r.world_id, r.seed, r.kind, r.json_text) for r in records)

    def _insert_worlds(self, rows: Iterable[WorldRow]) -> None:
        self._conn.executemany(
            "INSERT OR IGNORE INTO worlds (world_id, seed, kind, world) VALUES (?,?,?,?)", rows
        )

    def stored_runs(self) -> set[tuple[str, str]]:
        """``(world_id, planner)`` of every stored run."""
        return {(w, p) for w, p in self._conn.execute("SELECT world_id, planner FROM runs")}

    def add_runs(
        self,
        rows: Sequence[Mapping[str, Any]],
        experiment_id: int,
        worlds: Iterable[WorldRow] = (),
    ) -> int:
        """Store one batch of runs in one transaction; return how many were new.

        A run already stored (another process on the same file got there
        first) is kept and the new one dropped, so no run is ever duplicated.
        ``worlds`` (``worlds`` table rows: id, seed, kind, JSON text) are
        stored first in the same transaction, those not stored yet, so that
        a batch's runs never lack their worlds.
        """
        columns = (*RUN_COLUMNS, "experiment_id")
        sql = (
            f"INSERT INTO runs ({', '.join(columns)}) "
            f"VALUES ({', '.join('?' * len(columns))}) "
            # Only the (world, planner) key may conflict quietly; NOT NULL and
            # foreign-key violations still raise (OR IGNORE would hide them).
            "ON CONFLICT (world_id, planner) DO NOTHING"
        )
        with self._transaction():
            self._insert_worlds(worlds)
            before = self._conn.total_changes
            self._conn.executemany(
                sql, [(*(row[c] for c in RUN_COLUMNS), experiment_id) for row in rows]
            )
            return self._conn.total_changes - before

    def runs(self, columns: Sequence[str] = RUN_COLUMNS) -> list[dict[str, Any]]:
        """Every run as a dict of ``columns``, ordered by world and planner."""
        unknown = [c for c in columns if c not in (*RUN_COLUMNS, "experiment_id")]
        if unknown:
            raise ParameterError(f"columns: unknown run columns {unknown}")
        if self._legacy and "budget_unit" in columns:
            # A version-1 file opened read-only: the unit is the planner's spec's.
            selected = [c if c != "budget_unit" else "planner AS unit_of" for c in columns]
            cursor = self._conn.execute(
                f"SELECT {', '.join(selected)} FROM runs ORDER BY world_id, planner"
            )
            units = {name: spec.budget_unit for name, spec in PLANNERS.items()}
            return [
                {
                    c: (units.get(v, "") if c == "budget_unit" else v)
                    for c, v in zip(columns, r, strict=True)
                }
                for r in cursor
            ]
        cursor = self._conn.execute(
            f"SELECT {', '.join(columns)} FROM runs ORDER BY world_id, planner"
        )
        return [dict(zip(columns, r, strict=True)) for r in cursor]

    def comparable_runs(self) -> list[dict[str, Any]]:
        """Every run without its timing columns: what two runs of one experiment share.

        Rows do not depend on the engine, the number of workers or on
        resuming, except ``elapsed_s`` (:data:`~motionlab.bench.tasks.TIMING_COLUMNS`)
        and the ``experiment_id`` bookkeeping; two databases of the same
        experiment have equal ``comparable_runs()``.
        """
        return self.runs(tuple(c for c in RUN_COLUMNS if c not in TIMING_COLUMNS))

    def worlds(self) -> dict[str, dict[str, Any]]:
        """world_id -> world-file mapping."""
        return {
            w: json.loads(t) for w, t in self._conn.execute("SELECT world_id, world FROM worlds")
        }

    def experiments(self) -> list[dict[str, Any]]:
        """Every experiment row, oldest first."""
        cursor = self._conn.execute(
            "SELECT experiment_id, version, machine, started, finished, arguments "
            "FROM experiments ORDER BY experiment_id"
        )
        names = [d[0] for d in cursor.description]
        return [dict(zip(names, r, strict=True)) for r in cursor]
