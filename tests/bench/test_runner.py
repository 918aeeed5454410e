"""An experiment's configuration is checked before any work; a run stores each world's planners
once, reports what it did, and a second call runs only what is missing."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from motionlab.bench.engines import batch_sizes
from motionlab.bench.runner import (
    MAX_WORLDS,
    BenchConfig,
    BenchSummary,
    experiment_spans,
    run_benchmark,
)
from motionlab.bench.storage import BenchDB
from motionlab.bench.tasks import make_worlds
from motionlab.errors import ParameterError

from .checks import CHEAP_PLANNERS


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"worlds": 0}, f"worlds: must be a whole number from 1 to {MAX_WORLDS}, got 0"),
        ({"worlds": MAX_WORLDS + 1}, "worlds: must be a whole number from 1 to"),
        ({"worlds": True}, "worlds: expected a whole number from 1 to 1000000, got True"),
        ({"worlds": 2.0}, "worlds: expected a whole number from 1 to 1000000, got 2.0"),
        ({"seed": -1}, "seed: must be a whole number >= 0, got -1"),
        ({"seed": False}, "seed: expected a whole number >= 0, got False"),
        ({"planners": ()}, "planners: give at least one planner"),
        ({"planners": ("bug2", "bug2")}, "planners: bug2,bug2 repeats a planner"),
        ({"planners": ("warp",)}, "warp"),
        ({"planners": ("torus-path",)}, "planners: 'torus-path' plans for an arm"),
    ],
)
def test_a_bad_configuration_is_refused_before_any_work(kwargs, needle: str) -> None:
    with pytest.raises(ParameterError, match=re.escape(needle)):
        BenchConfig(**kwargs)


def test_numpy_integers_are_whole_numbers_and_stored_as_ints() -> None:
    config = BenchConfig(worlds=np.int64(3), seed=np.uint8(7))  # type: ignore[arg-type]
    assert (config.worlds, config.seed) == (3, 7)
    assert type(config.worlds) is int and type(config.seed) is int
    with pytest.raises(ParameterError, match=r"^worlds: expected a whole number from 1 to"):
        BenchConfig(worlds=np.float64(3))  # type: ignore[arg-type]


def test_a_run_stores_every_world_and_planner_once_and_resumes(tmp_path: Path) -> None:
    db = tmp_path / "runs.sqlite"
    seen: list[tuple[int, int]] = []
    config = BenchConfig(worlds=6, kind="disk", obstacles=(1, 3), planners=CHEAP_PLANNERS, seed=3)
    first = run_benchmark(config, db, engine="serial", progress=lambda d, t: seen.append((d, t)))
    assert first == BenchSummary(first.experiment_id, 6, 12, 0, 12, 0)
    assert seen[0] == (0, 12) and seen[-1] == (12, 12)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
    with BenchDB(db, readonly=True) as bench:
        rows = bench.runs()
        worlds = bench.worlds()
    assert len(worlds) == 6
    assert sorted((r["world_id"], r["planner"]) for r in rows) == sorted(
        (w, p) for w in worlds for p in CHEAP_PLANNERS
    )

    again = run_benchmark(config, db, engine="serial")
    assert (again.runs_total, again.runs_skipped, again.runs_stored) == (12, 12, 0)
    assert again.experiment_id != first.experiment_id

    more = BenchConfig(
        worlds=6, kind="disk", obstacles=(1, 3), planners=(*CHEAP_PLANNERS, "bug1"), seed=3
    )
    grown = run_benchmark(more, db, engine="serial")
    assert (grown.runs_total, grown.runs_skipped, grown.runs_stored) == (18, 12, 6)
    with BenchDB(db, readonly=True) as bench:
        assert len(bench.runs()) == 18
        assert len(bench.experiments()) == 3


def test_a_bad_engine_fails_before_the_database_is_touched(tmp_path: Path) -> None:
    db = tmp_path / "never.sqlite"
    with pytest.raises(ParameterError):
        run_benchmark(BenchConfig(worlds=1), db, engine="spark")
    assert not db.exists()


def test_the_spans_cover_every_world_once_and_leave_out_what_is_stored() -> None:
    """The engine tasks of a fresh experiment are its worlds in order; a resumed one's, the rest."""
    config = BenchConfig(worlds=100, kind="disk", obstacles=(1, 3), planners=("bug2", "bug1"))
    spans, pending = experiment_spans(config, 2)
    assert [i for s in spans for i in s.indexes] == list(range(100))
    assert [len(s.indexes) for s in spans] == batch_sizes(100, 2)
    assert pending == 200 and all(not s.done for s in spans)
    assert {(s.kind, s.seed, s.obstacles, s.planners) for s in spans} == {
        ("disk", 0, (1, 3), ("bug2", "bug1"))
    }
    records = make_worlds("disk", 0, 100, (1, 3))
    # World 5 fully stored, world 7 half, and a run of a world of another experiment.
    stored = {
        (records[5].world_id, "bug1"),
        (records[5].world_id, "bug2"),
        (records[7].world_id, "bug1"),
        ("0123456789abcdef", "bug2"),
    }
    spans, pending = experiment_spans(config, 2, stored)
    assert [i for s in spans for i in s.indexes] == [i for i in range(100) if i != 5]
    assert pending == 197
    assert [s.done for s in spans if s.done] == [{7: ("bug1",)}]
