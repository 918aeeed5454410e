"""Benchmark tasks: deterministic worlds and ids, rows with the optimum, errors as rows."""

from __future__ import annotations

import dataclasses
import json

import pytest

from motionlab.bench import tasks
from motionlab.bench.tasks import (
    RUN_COLUMNS,
    WorldSpan,
    WorldTask,
    default_params,
    draw_world,
    make_worlds,
    optimal_length,
    run_one,
    run_span,
    run_world,
    world_id,
    world_json,
    world_seed,
)
from motionlab.errors import ParameterError
from motionlab.planners.registry import PLANNERS, get_planner, run_planner
from motionlab.worlds import default_world, world_from_dict


def test_world_seeds_are_stable_distinct_and_independent_of_count() -> None:
    seeds = [world_seed(5, i) for i in range(50)]
    assert len(set(seeds)) == 50
    assert seeds == [world_seed(5, i) for i in range(50)]
    assert world_seed(6, 0) != world_seed(5, 0)
    few, many = make_worlds("disk", 5, 3, (2, 4)), make_worlds("disk", 5, 6, (2, 4))
    assert many[:3] == few


def test_world_records_are_valid_content_addressed_world_files() -> None:
    records = make_worlds("polygons", 2, 4, (1, 3))
    for r in records:
        world = world_from_dict(r.world)
        assert 1 <= len(world.obstacles) <= 3
        assert r.world_id == world_id(r.world)
        # The id hashes the canonical JSON: key order does not matter, content does.
        shuffled = json.loads(json.dumps(dict(reversed(list(r.world.items())))))
        assert world_id(shuffled) == r.world_id
        # The text written with the record is the one a record without it writes.
        assert r.json_text == world_json(r.world) == dataclasses.replace(r, text=None).json_text
    assert len({r.world_id for r in records}) == 4
    with pytest.raises(ParameterError, match="allowed: disk, polygons"):
        make_worlds("sphere", 0, 1, (1, 2))


def test_run_world_matches_direct_planner_calls_and_stores_the_optimum() -> None:
    (record,) = make_worlds("disk", 11, 1, (3, 3))
    rows = run_world(WorldTask(record.world_id, record.world, ("shortest",)))
    assert [tuple(r) for r in rows] == [RUN_COLUMNS]
    (row,) = rows
    direct = run_planner("shortest", world_from_dict(record.world))
    assert row["status"] == direct.status.value == "reached"
    assert row["length"] == direct.length == row["optimal_length"]
    assert row["steps"] == direct.steps and row["events"] == len(direct.events)
    assert json.loads(row["params"])["max_steps"] == default_params("shortest")["max_steps"]


def test_a_planner_that_raises_becomes_an_error_row(monkeypatch) -> None:
    (record,) = make_worlds("disk", 3, 1, (2, 2))
    good = run_one(record.world_id, record.world, "shortest")

    def explode(name: str, world, **options):
        raise RuntimeError("boom\nsecond line")

    monkeypatch.setattr(tasks, "run_planner", explode)
    error = run_one(record.world_id, record.world, "shortest")
    assert error["status"] == "error" and error["message"] == "RuntimeError: boom second line"
    assert error["length"] is None and error["steps"] == 0 and error["events"] == 0
    assert json.loads(error["params"]) == default_params("shortest")
    # Without an optimum every run of the world stores optimal_length None.
    (row,) = run_world(WorldTask(record.world_id, record.world, ("shortest",)))
    assert row["status"] == "error" and row["optimal_length"] is None
    assert good["status"] == "reached" and good["optimal_length"] is None


def test_a_planner_that_cannot_be_imported_is_not_a_row(monkeypatch) -> None:
    # A broken installation is reported as it is (the ImportError propagates from
    # the registry and from bench), never stored as an error row of a world; its
    # declared defaults are still known (the spec does not need the module).
    (record,) = make_worlds("disk", 3, 1, (2, 2))
    ghost_spec = dataclasses.replace(PLANNERS["shortest"], name="ghost", module="no.such")
    monkeypatch.setitem(PLANNERS, "ghost", ghost_spec)
    assert default_params("ghost") == default_params("shortest")
    with pytest.raises(ModuleNotFoundError, match="'no'"):
        get_planner("ghost")
    with pytest.raises(ModuleNotFoundError, match="'no'"):
        run_planner("ghost", default_world())
    with pytest.raises(ModuleNotFoundError, match="'no'"):
        run_one(record.world_id, record.world, "ghost")
    # An unknown name is a one-line ParameterError listing every known planner.
    with pytest.raises(ParameterError) as err:
        run_planner("nope", default_world())
    message = str(err.value)
    assert "\n" not in message
    assert message == f"planner: unknown planner 'nope' (allowed: {', '.join(PLANNERS)})"


def test_the_optimum_is_computed_when_not_asked_for(monkeypatch) -> None:
    (record,) = make_worlds("disk", 3, 1, (2, 2))
    optimum = run_one(record.world_id, record.world, "shortest")["length"]
    # A second name for the exact planner stands in for any other planner.
    monkeypatch.setitem(PLANNERS, "alias", dataclasses.replace(PLANNERS["shortest"], name="alias"))
    (row,) = run_world(WorldTask(record.world_id, record.world, ("alias",)))
    assert row["planner"] == "alias" and row["status"] == "reached"
    assert row["optimal_length"] == optimum == row["length"]


def test_params_hold_every_keyword_default() -> None:
    params = default_params("shortest")
    assert isinstance(params["max_steps"], int) and params["max_steps"] > 0


def test_the_optimum_of_every_world_is_the_shortest_rows_length() -> None:
    """optimal_length (no result built round the path) stores what the planner's row would."""
    for kind in ("disk", "polygons"):
        for record in make_worlds(kind, 8, 30, (2, 6)):
            row = run_one(record.world_id, record.world, "shortest")
            assert row["status"] == "reached"
            assert optimal_length(record.world) == row["length"]
            assert optimal_length(record.parsed) == row["length"]
    # A world that does not parse has no optimum: its runs store None.
    assert optimal_length({"obstacles": "nonsense"}) is None


def test_a_span_draws_the_experiments_worlds_and_runs_what_is_not_stored() -> None:
    """A worker's task: the worlds make_worlds draws, each world's rows as run_world gives them."""
    records = make_worlds("disk", 6, 5, (2, 4))
    span = WorldSpan("disk", 6, (2, 4), range(1, 4), ("shortest", "bug2"))
    worlds, rows = run_span(span)
    assert worlds == [(r.world_id, r.seed, r.kind, world_json(r.world)) for r in records[1:4]]
    expected = [
        row
        for r in records[1:4]
        for row in run_world(WorldTask(r.world_id, r.world, ("shortest", "bug2")))
    ]
    timing = set(tasks.TIMING_COLUMNS)
    assert [{k: v for k, v in row.items() if k not in timing} for row in rows] == [
        {k: v for k, v in row.items() if k not in timing} for row in expected
    ]
    # Runs stored already (a resumed experiment) are not run again; the world still comes back.
    done = WorldSpan(
        "disk", 6, (2, 4), [0, 2], ("shortest", "bug2"), {0: ("bug2",), 2: ("bug2", "shortest")}
    )
    worlds, rows = run_span(done)
    assert [w[0] for w in worlds] == [records[0].world_id, records[2].world_id]
    assert [(r["world_id"], r["planner"]) for r in rows] == [(records[0].world_id, "shortest")]
    assert draw_world("disk", 6, 4, (2, 4)) == records[4]
    with pytest.raises(
        ParameterError, match=r"^obstacles 40-40: world 3 \(seed \d+\): n_obstacles"
    ):
        run_span(WorldSpan("disk", 6, (40, 40), range(3, 4), ("bug2",)))
