"""An experiment: make its worlds, skip the runs already stored, run the rest, store them."""

from __future__ import annotations

from collections.abc import Callable, Sequence, Set
from contextlib import ExitStack
from dataclasses import asdict, dataclass
from pathlib import Path

from motionlab.bench.engines import batch_sizes, check_engine, open_engine
from motionlab.bench.storage import BenchDB, now
from motionlab.bench.tasks import OPTIMUM_PLANNER, WorldSpan, draw_world, iter_worlds, run_span
from motionlab.errors import ParameterError
from motionlab.planners.registry import WORKSPACE_PLANNERS, get_planner
from motionlab.specs import check_whole

__all__ = ["MAX_WORLDS", "BenchConfig", "BenchSummary", "experiment_spans", "run_benchmark"]

# A budget, so that a typo such as 1e12 is an error instead of an endless run.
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


def experiment_spans(
    config: BenchConfig, workers: int, done: Set[tuple[str, str]] = frozenset()
) -> tuple[list[WorldSpan], int]:
    """The engine tasks of an experiment (in submission order) and how many runs they hold.

    Each task is a :class:`~motionlab.bench.tasks.WorldSpan` of worlds that
    its worker draws itself, sized by :func:`~motionlab.bench.engines.batch_sizes`.
    ``done`` holds the ``(world_id, planner)`` runs stored already: only
    then are the worlds drawn here too, to learn their ids, and a world
    whose every run is stored is left out. Otherwise only the first world
    is drawn here, as a check: an obstacle density that cannot be met is
    an error before any worker starts.

    Raises
    ------
    ParameterError
        For an unknown kind, or a world drawn here that cannot be drawn.
    """
    planners = config.planners
    indexes: Sequence[int] = range(config.worlds)
    stored: dict[int, tuple[str, ...]] = {}
    pending = config.worlds * len(planners)
    if not done:
        draw_world(config.kind, config.seed, 0, config.obstacles)
    else:
        left: list[int] = []
        worlds = iter_worlds(config.kind, config.seed, config.worlds, config.obstacles)
        for index, r in enumerate(worlds):
            ran = tuple(p for p in planners if (r.world_id, p) in done)
            pending -= len(ran)
            if len(ran) < len(planners):
                left.append(index)
                if ran:
                    stored[index] = ran
        indexes = left
    spans: list[WorldSpan] = []
    lo = 0
    for size in batch_sizes(len(indexes), workers):
        part = indexes[lo : lo + size]
        spans.append(
            WorldSpan(
                config.kind,
                config.seed,
                config.obstacles,
                part,
                planners,
                {i: stored[i] for i in part if i in stored},
            )
        )
        lo += size
    return spans, pending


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
    this process submits the tasks (:func:`experiment_spans`: each worker
    draws its own worlds). Each finished task's worlds and rows are stored
    in one transaction as it arrives, while the workers go on. Killing the
    process at any point leaves a consistent database, and calling this
    again with the same ``config`` runs only what is missing. The database
    is first written when the first task's rows arrive: a world that a
    worker cannot draw (a density met by the first world but not by a
    later one) fails the run with the runs of the tasks before it stored.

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
        On bad parameters, before anything is written; when a world cannot
        be drawn.
    """
    from motionlab import __version__

    check_engine(engine, workers, scheduler)
    # Read-only: an unreadable database must fail before anything is written.
    done = BenchDB.stored_runs_in(db_path)
    spans, pending = experiment_spans(config, workers, done)
    started = now()
    arguments = {
        **asdict(config),
        "engine": engine,
        "workers": workers,
        "scheduler": scheduler,
    }
    total = config.worlds * len(config.planners)
    stored = finished = 0
    with ExitStack() as stack:
        db: BenchDB | None = None
        experiment = 0

        def open_db() -> BenchDB:
            nonlocal experiment
            opened = stack.enter_context(BenchDB(db_path))
            experiment = opened.start_experiment(__version__, arguments, started)
            return opened

        with open_engine(
            engine, workers, scheduler=scheduler, planners=config.planners, function=run_span
        ) as running:
            for span in spans:
                running.submit(span)
            if progress is not None:
                progress(0, pending)
            for worlds, rows in running.results():
                db = db or open_db()
                stored += db.add_runs(rows, experiment, worlds)
                finished += len(rows)
                if progress is not None:
                    progress(finished, pending)
        db = db or open_db()
        db.finish_experiment(experiment)
    return BenchSummary(
        experiment, config.worlds, total, total - pending, stored, finished - stored
    )
