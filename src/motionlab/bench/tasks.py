"""Benchmark tasks: the worlds of an experiment and the function that runs planners on one.

A *run* is one planner on one world and becomes one row of the ``runs``
table. Runs are grouped per world into a :class:`WorldTask` so that the
exact optimum (the ``shortest`` planner) is computed once per world and
stored with every run of that world as ``optimal_length``, and so that a
world's rows are committed together. An engine task is a
:class:`WorldSpan`: a few world indexes, whose worlds the worker draws
itself (:func:`draw_world`) and sends back, as text, with their rows.

Everything that decides a row except its timing is a function of the task
alone: world ids are content hashes, per-world seeds come from
:class:`numpy.random.SeedSequence`, and planners are deterministic. Hence
rows do not depend on the engine, the number of workers or the order in
which tasks finish; only :data:`TIMING_COLUMNS` differ between two runs of
the same experiment.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from motionlab.errors import ParameterError
from motionlab.jsonable import to_jsonable
from motionlab.planners.registry import get_planner, planner_spec, run_planner
from motionlab.planners.result import PlanResult, Status
from motionlab.worlds import World, world_from_dict, world_to_dict
from motionlab.worlds.random import WORLD_KINDS, random_world

__all__ = [
    "ERROR",
    "OPTIMUM_PLANNER",
    "RUN_COLUMNS",
    "TIMING_COLUMNS",
    "WorldRecord",
    "WorldRow",
    "WorldSpan",
    "WorldTask",
    "check_kind",
    "default_params",
    "draw_world",
    "iter_worlds",
    "make_worlds",
    "optimal_length",
    "preload",
    "run_one",
    "run_span",
    "run_world",
    "world_id",
    "world_json",
    "world_seed",
]

# The planner whose length is the optimum every run is compared with.
OPTIMUM_PLANNER = "shortest"

# Status of a run whose planner raised; the row's ``message`` says what it raised.
ERROR = "error"

# Columns of a run row, in table order.
RUN_COLUMNS: tuple[str, ...] = (
    "world_id",
    "planner",
    "status",
    "length",
    "optimal_length",
    "elapsed_s",
    "steps",
    "budget_unit",
    "events",
    "params",
    "message",
)

# Columns that measure wall-clock time and so differ between repetitions.
TIMING_COLUMNS: tuple[str, ...] = ("elapsed_s",)


@dataclass(frozen=True, slots=True)
class WorldRecord:
    """One world of an experiment: its id, the seed it was drawn from, its world file.

    ``parsed`` is the generated :class:`World` itself (not stored); ``text``
    is ``world`` as :func:`world_json` writes it (what the id hashes and the
    database stores), when already written.
    """

    world_id: str
    seed: int
    kind: str
    world: Mapping[str, Any]
    parsed: World | None = field(default=None, compare=False, repr=False)
    text: str | None = field(default=None, compare=False, repr=False)

    @property
    def json_text(self) -> str:
        """``world`` as :func:`world_json` text."""
        return self.text if self.text is not None else world_json(self.world)


@dataclass(frozen=True, slots=True)
class WorldTask:
    """The runs still to do on one world.

    Parameters
    ----------
    world_id : str
    world : mapping
        The world in the world-file schema (DESIGN.md section 6).
    planners : tuple of str
        Registry names of the planners to run, in order.
    parsed : World, optional
        ``world`` already as a :class:`World` (the generator's own object,
        equal to ``world_from_dict(world)``), which spares the worker parsing
        and validating it again.
    """

    world_id: str
    world: Mapping[str, Any]
    planners: tuple[str, ...]
    parsed: World | None = field(default=None, compare=False)


def world_seed(seed: int, index: int) -> int:
    """The seed of world ``index`` of an experiment seeded with ``seed``.

    Spawned from :class:`numpy.random.SeedSequence` so that the worlds are
    independent streams and world ``index`` does not depend on how many
    worlds are asked for (a larger ``worlds`` extends a smaller one).
    """
    state = np.random.SeedSequence(seed, spawn_key=(index,)).generate_state(1, np.uint32)
    return int(state[0])


def world_json(world: Mapping[str, Any]) -> str:
    """A world-file mapping as canonical JSON: sorted keys, no spaces, no NaN.

    Equal worlds give equal text: :func:`world_id` hashes it and the
    ``worlds`` table stores it.
    """
    return json.dumps(world, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _text_id(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def world_id(world: Mapping[str, Any]) -> str:
    """A content hash of a world-file mapping (its :func:`world_json`): equal worlds, equal ids."""
    return _text_id(world_json(world))


def check_kind(kind: str) -> None:
    """Raise :class:`ParameterError` unless ``kind`` is a kind of random world."""
    if kind not in WORLD_KINDS:
        # random_world names the allowed kinds; call it for its message.
        random_world(kind, 0)


def draw_world(kind: str, seed: int, index: int, obstacles: tuple[int, int]) -> WorldRecord:
    """World ``index`` of an experiment, drawn from its own seed (:func:`world_seed`).

    A function of its arguments alone: any process draws the same world,
    with the same id and text.

    Raises
    ------
    ParameterError
        For an unknown ``kind`` or an obstacle density that cannot be met.
    """
    check_kind(kind)
    s = world_seed(seed, index)
    try:
        world = random_world(kind, s, n_obstacles=obstacles)
    except ParameterError as err:
        lo, hi = obstacles
        raise ParameterError(f"obstacles {lo}-{hi}: world {index} (seed {s}): {err}") from None
    data = world_to_dict(world)
    data["name"] = f"random {kind} world {index} of seed {seed}"
    text = world_json(data)
    return WorldRecord(_text_id(text), s, kind, data, world, text)


def iter_worlds(
    kind: str, seed: int, count: int, obstacles: tuple[int, int]
) -> Iterator[WorldRecord]:
    """The ``count`` worlds of an experiment, one at a time (:func:`draw_world`).

    Raises
    ------
    ParameterError
        For an unknown ``kind`` or an obstacle density that cannot be met.
    """
    check_kind(kind)  # before the first world is asked for
    for index in range(count):
        yield draw_world(kind, seed, index, obstacles)


def make_worlds(
    kind: str, seed: int, count: int, obstacles: tuple[int, int]
) -> tuple[WorldRecord, ...]:
    """The ``count`` worlds of an experiment (:func:`iter_worlds`, all at once)."""
    return tuple(iter_worlds(kind, seed, count, obstacles))


def default_params(planner: str) -> dict[str, Any]:
    """Every option of a planner at its declared default (its spec), JSON-ready."""
    defaults: dict[str, Any] = to_jsonable(planner_spec(planner).resolve({}))
    return defaults


def preload(planners: Sequence[str]) -> None:
    """Import the modules of ``planners`` and of the optimum (a worker's start-up work)."""
    for name in (*planners, OPTIMUM_PLANNER):
        get_planner(name)


def _row(
    world_id: str,
    planner: str,
    status: str,
    *,
    length: float | None,
    elapsed_s: float,
    steps: int,
    events: int,
    params: Mapping[str, Any],
    message: str = "",
) -> dict[str, Any]:
    # What one of ``steps`` is (a hit, a line search, a graph edge...): the spec's.
    return {
        "world_id": world_id,
        "planner": planner,
        "status": status,
        "length": length,
        "optimal_length": None,
        "elapsed_s": elapsed_s,
        "steps": steps,
        "budget_unit": planner_spec(planner).budget_unit,
        "events": events,
        "params": json.dumps(params, sort_keys=True),
        "message": message,
    }


def run_one(world_id: str, world: Mapping[str, Any] | World, planner: str) -> dict[str, Any]:
    """Run ``planner`` with its default parameters on one world; one row.

    ``world`` is a world-file mapping or an already parsed :class:`World`.
    A planner that raises gives a row with status ``'error'`` and the
    exception in ``message``, so one failure never stops an experiment; an
    ``ImportError`` (a broken installation, not a property of the world)
    propagates.
    ``optimal_length`` is left ``None`` for :func:`run_world` to fill.
    ``elapsed_s`` is the result's, measured by the registry the same way for
    every planner; a run that raised records the time until it raised.
    """
    params: dict[str, Any] = {}
    began = time.perf_counter()
    try:
        params = default_params(planner)
        parsed = world if isinstance(world, World) else world_from_dict(world)
        began = time.perf_counter()
        result: PlanResult = run_planner(planner, parsed)
    except ImportError:
        raise  # a broken installation is not a property of the world: never a row
    except Exception as err:  # a benchmark records every failure as data
        elapsed = time.perf_counter() - began
        message = " ".join(f"{type(err).__name__}: {err}".split())
        return _row(
            world_id,
            planner,
            ERROR,
            length=None,
            elapsed_s=elapsed,
            steps=0,
            events=0,
            params=params,
            message=message,
        )
    params.update(to_jsonable(dict(result.params)))
    length = result.length if math.isfinite(result.length) else None
    return _row(
        world_id,
        planner,
        result.status.value,
        length=length,
        elapsed_s=result.elapsed_s,
        steps=result.steps,
        events=len(result.events),
        params=params,
    )


def optimal_length(world: Mapping[str, Any] | World) -> float | None:
    """The length of the ``shortest`` planner's path at its defaults; None when it fails.

    The value its run's row would store when it reaches the goal
    (:func:`~motionlab.planners.shortest.shortest_length`, which builds no
    result round the path), else None: no path exists, the budget ran out
    or the world is not valid. An ``ImportError`` propagates, as in
    :func:`run_one`.
    """
    from motionlab.planners.shortest import shortest_length

    try:
        parsed = world if isinstance(world, World) else world_from_dict(world)
        options = planner_spec(OPTIMUM_PLANNER).resolve({})
        length = shortest_length(parsed, **options)
    except ImportError:
        raise
    except Exception:  # no optimum: the runs of the world store None
        return None
    return length if length is not None and math.isfinite(length) else None


def run_world(task: WorldTask) -> list[dict[str, Any]]:
    """All of a world's pending runs, each with the world's exact optimum.

    The world is parsed once and its optimum computed once (the ``shortest``
    planner's length when it reaches the goal, else ``None``: no path
    exists, or the planner failed), then shared by every run.
    """
    world: Mapping[str, Any] | World = task.parsed if task.parsed is not None else task.world
    # A world that does not parse is left as is: each run records the error as data.
    with contextlib.suppress(Exception):
        world = world if isinstance(world, World) else world_from_dict(world)
    rows = {name: run_one(task.world_id, world, name) for name in task.planners}
    optimum_row = rows.get(OPTIMUM_PLANNER)
    if optimum_row is None:
        optimum = optimal_length(world)
    else:
        optimum = optimum_row["length"] if optimum_row["status"] == Status.REACHED.value else None
    for row in rows.values():
        row["optimal_length"] = optimum
    return [rows[name] for name in task.planners]


# A row of the ``worlds`` table: world_id, seed, kind, the world's JSON text.
WorldRow = tuple[str, int, str, str]


@dataclass(frozen=True, slots=True)
class WorldSpan:
    """Worlds of an experiment to draw and run where the task runs (an engine task).

    A few integers travel to the worker instead of the worlds: it draws
    each world itself (:func:`draw_world`, the same world in any process)
    and sends back the world's text with its rows.

    Parameters
    ----------
    kind : str
    seed : int
    obstacles : (int, int)
        The experiment's, as in :func:`draw_world`.
    indexes : sequence of int
        The worlds to draw (a ``range`` for consecutive ones).
    planners : tuple of str
        The planners to run on each world, in order.
    done : mapping of int to tuple of str, optional
        Per world index, the planners whose runs are stored already (a
        resumed experiment): they are not run again.
    """

    kind: str
    seed: int
    obstacles: tuple[int, int]
    indexes: Sequence[int]
    planners: tuple[str, ...]
    done: Mapping[int, tuple[str, ...]] = field(default_factory=dict)


def run_span(span: WorldSpan) -> tuple[list[WorldRow], list[dict[str, Any]]]:
    """Draw each world of ``span`` and run its pending planners: its worlds' rows, its runs' rows.

    Raises
    ------
    ParameterError
        When a world cannot be drawn (:func:`draw_world`).
    """
    worlds: list[WorldRow] = []
    rows: list[dict[str, Any]] = []
    for index in span.indexes:
        record = draw_world(span.kind, span.seed, index, span.obstacles)
        stored = span.done.get(index, ())
        todo = tuple(p for p in span.planners if p not in stored)
        worlds.append((record.world_id, record.seed, record.kind, record.json_text))
        if todo:
            rows.extend(run_world(WorldTask(record.world_id, record.world, todo, record.parsed)))
    return worlds, rows
