"""An experiment: make its worlds, skip the runs already stored, run the rest, store them."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

from motionlab.bench.engines import batch_sizes, check_engine, open_engine
from motionlab.bench.storage import BenchDB
from motionlab.bench.tasks import OPTIMUM_PLANNER, WorldRecord, WorldTask, iter_worlds
from motionlab.errors import ParameterError
from motionlab.planners.registry import WORKSPACE_PLANNERS, get_planner
from motionlab.specs import check_whole

__all__ = ["MAX_WORLDS", "BenchConfig", "BenchSummary", "run_benchmark"]

# Worlds are generated (and stored) up front: a budget, so that a typo such as
# 1e12 is an error instead of an endless generation.
MAX_WORLDS = 1_000_000
# Called after each stored batch with (runs finished so far, runs to do in this invocation).
Progress = Callable[[int, int], None]


@dataclass(frozen=True, slots=True)
class BenchConfig:
    """What decides an experiment's rows (engine and workers do not).

    Parameters
    ----------
    worlds : int
        Number of random worlds.
    kind : {'disk', 'polygons'}
    obstacles : (int, int)
        Inclusive range of the number of obstacles per world.
    planners : tuple of str
        Registry names, each run with its default parameters.
    seed : int
        The experiment's seed; world ``i`` is drawn from ``world_seed(seed, i)``.
    """

    worlds: int = 20
    kind: str = "disk"
    obstacles: tuple[int, int] = (2, 6)
    planners: tuple[str, ...] = WORKSPACE_PLANNERS
    seed: int = 0

    def __post_init__(self) -> None:
        # NumPy integers are whole numbers too; stored as ints (rows and JSON need them so).
        object.__setattr__(
            self, "worlds", check_whole(self.worlds, "worlds", minimum=1, maximum=MAX_WORLDS)
        )
        object.__setattr__(self, "seed", check_whole(self.seed, "seed", minimum=0))
        if not self.planners:
            raise ParameterError("planners: give at least one planner")
        if len(set(self.planners)) != len(self.planners):
            raise ParameterError(f"planners: {','.join(self.planners)} repeats a planner")
        for name in (*self.planners, OPTIMUM_PLANNER):
            get_planner(name)  # unknown or missing planners fail before any work
            if name not in WORKSPACE_PLANNERS:
                raise ParameterError(
                    f"planners: {name!r} plans for an arm, not on random worlds "
                    f"(allowed: {', '.join(WORKSPACE_PLANNERS)})"
                )


@dataclass(frozen=True, slots=True)
class BenchSummary:
    """What one invocation did.

    Parameters
    ----------
    experiment_id : int
        The ``experiments`` row of this invocation.
    worlds : int
        Worlds of the experiment.
    runs_total : int
        Runs the experiment has (worlds times planners).
    runs_skipped : int
        Runs stored before it started.
    runs_stored : int
        Runs it stored.
    runs_taken : int
        Runs it computed but found stored meanwhile by another process writing
        the same database (they are kept once, not duplicated).
    """

    experiment_id: int
    worlds: int
    runs_total: int
    runs_skipped: int
    runs_stored: int
    runs_taken: int = 0


def run_benchmark(
    config: BenchConfig,
    db_path: str | Path,
    *,
    engine: str = "local",
    workers: int = 1,
    scheduler: str | None = None,
    progress: Progress | None = None,
) -> BenchSummary:
    """Run (or resume) an experiment and store every run in the database at ``db_path``.

    The engine starts first, so that its workers import the planners while
    the worlds are generated here; each batch of worlds goes to the workers
    as soon as it is drawn. Once every world is drawn (a world that cannot
    be drawn is an error before anything is written), the worlds are stored,
    then each finished batch's rows in one transaction. Killing the process
    at any point leaves a consistent database, and calling this again with
    the same ``config`` runs only what is missing.

    Parameters
    ----------
    config : BenchConfig
        Worlds, planners and seed of the experiment.
    db_path : str or pathlib.Path
        The SQLite file (created with its schema when missing).
    engine : {'local', 'dask'}
        A local process pool or a Dask cluster.
    workers : int
        Worker processes (local engine, or a local Dask cluster).
    scheduler : str, optional
        A Dask scheduler's address (Dask engine only).
    progress : callable, optional
        Called as ``progress(done, total)`` as runs finish.

    Returns
    -------
    BenchSummary
        The experiment's id, how many worlds, and how many runs were stored
        now or had been stored before.

    Raises
    ------
    ParameterError
        On bad parameters, before anything is written.
    """
    from motionlab import __version__

    check_engine(engine, workers, scheduler)
    # Read-only: an unreadable database must fail before anything is written.
    done = BenchDB.stored_runs_in(db_path)
    # Sizes of the tasks as they fill (a resumed experiment has fewer worlds to do).
    sizes = iter(batch_sizes(config.worlds, workers))
    size = next(sizes)
    with open_engine(engine, workers, scheduler=scheduler, planners=config.planners) as running:
        records: list[WorldRecord] = []
        batch: list[WorldTask] = []
        pending = 0
        for r in iter_worlds(config.kind, config.seed, config.worlds, config.obstacles):
            records.append(r)
            todo = tuple(p for p in config.planners if (r.world_id, p) not in done)
            if todo:
                batch.append(WorldTask(r.world_id, r.world, todo, r.parsed))
                pending += len(todo)
            if len(batch) == size:
                running.submit(tuple(batch))
                batch = []
                size = next(sizes, size)
        if batch:
            running.submit(tuple(batch))
        total = len(records) * len(config.planners)
        arguments = {
            **asdict(config),
            "engine": engine,
            "workers": workers,
            "scheduler": scheduler,
        }
        with BenchDB(db_path) as db:
            experiment = db.start_experiment(__version__, arguments)
            db.add_worlds(records)
            stored = finished = 0
            if progress is not None:
                progress(0, pending)
            for rows in running.results():
                stored += db.add_runs(rows, experiment)
                finished += len(rows)
                if progress is not None:
                    progress(finished, pending)
            db.finish_experiment(experiment)
    return BenchSummary(experiment, len(records), total, total - pending, stored, finished - stored)
