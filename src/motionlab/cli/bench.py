"""``motionlab bench``: planners compared on random worlds; ``motionlab bench report``.

Rows go to SQLite (default ``bench.sqlite``). Rerunning the same command
resumes: runs already stored are skipped. Rows do not depend on the engine
or the number of workers, except the timing column ``elapsed_s``.
"""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from motionlab.cli.common import (
    CommandError,
    OneLineParser,
    check_output,
    emit_json,
    flag_errors,
    parse_number,
)
from motionlab.planners.registry import WORKSPACE_PLANNERS
from motionlab.worlds.random import WORLD_KINDS

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add the ``bench`` subcommand and its ``report`` action."""
    parser = sub.add_parser(
        "bench",
        help="compare planners on random worlds (results in SQLite)",
        description="Run every planner on every random world with its default parameters and "
        "store each run, with the world's exact optimum, in SQLite. Rerunning the same command "
        "resumes. 'motionlab bench report --db FILE' summarises a database.",
    )
    parser.add_argument("--worlds", metavar="N", default="20", help="number of worlds (20)")
    parser.add_argument(
        "--kind", choices=WORLD_KINDS, default="disk", help="disk (circles) or polygons (box)"
    )
    parser.add_argument(
        "--obstacles", metavar="MIN-MAX", default="2-6", help="obstacles per world (2-6)"
    )
    parser.add_argument(
        "--planners",
        metavar="LIST",
        default=",".join(WORKSPACE_PLANNERS),
        help=f"comma-separated planners (default: {','.join(WORKSPACE_PLANNERS)})",
    )
    parser.add_argument("--seed", metavar="S", default="0", help="experiment seed (0)")
    parser.add_argument("--workers", metavar="W", default="1", help="parallel workers (1)")
    parser.add_argument(
        "--engine", choices=("local", "dask"), default="local", help="local processes or Dask"
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="existing Dask scheduler, [tcp://]HOST:PORT (with --engine dask); a scheduler "
        "that does not answer within 3 s is an error (exit 2)",
    )
    parser.add_argument("--db", metavar="FILE", default="bench.sqlite", help="SQLite file")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    parser.set_defaults(run=run)
    actions = parser.add_subparsers(
        dest="bench_action", metavar="ACTION", parser_class=OneLineParser
    )
    report = actions.add_parser(
        "report",
        help="summarise a benchmark database",
        description="Per planner: success rate, median and 90th-percentile path length over "
        "the optimum, median time; optionally box plots.",
    )
    report.add_argument("--db", dest="report_db", metavar="FILE", required=True)
    report.add_argument("--plot", metavar="FILE", help="box plots (PNG, SVG or PDF)")
    report.add_argument("--json", action="store_true", help="print one JSON object")
    report.set_defaults(run=run_report)


def _int(text: str, flag: str, minimum: int, maximum: int | None = None) -> int:
    try:
        value = int(text)  # exact, where float() would round a large seed
    except ValueError:
        value = int(parse_number(text, flag, minimum=minimum, strict=False, integer=True))
    if value < minimum:
        raise CommandError(f"{flag}: must be >= {minimum}, got {text!r}")
    if maximum is not None and value > maximum:
        raise CommandError(f"{flag}: must be at most {maximum}, got {text!r}")
    return value


def _obstacles(text: str) -> tuple[int, int]:
    lo, sep, hi = text.partition("-")
    try:
        pair = (int(lo), int(hi) if sep else int(lo))
    except ValueError:
        raise CommandError(
            f"--obstacles: expected MIN-MAX or N (whole numbers >= 0), got {text!r}"
        ) from None
    if pair[0] < 0 or pair[0] > pair[1]:
        raise CommandError(f"--obstacles: need 0 <= MIN <= MAX, got {text!r}")
    return pair


# Library parameters that bench's flags of the same name set (see flag_errors).
_FLAG_PARAMETERS = (
    "worlds",
    "obstacles",
    "planners",
    "seed",
    "engine",
    "workers",
    "scheduler",
    "db",
)


def _planners(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    unknown = [n for n in names if n not in WORKSPACE_PLANNERS]
    if unknown or not names:
        raise CommandError(
            f"--planners: unknown planner {', '.join(unknown) or repr(text)} "
            f"(allowed: {', '.join(WORKSPACE_PLANNERS)})"
        )
    return names


def run(args: argparse.Namespace) -> int:
    """Parse every flag, then run or resume the experiment."""
    from motionlab.bench.engines import MAX_WORKERS
    from motionlab.bench.runner import MAX_WORLDS, BenchConfig, run_benchmark

    db = check_output(args.db, "--db", (".sqlite", ".sqlite3", ".db"))
    assert db is not None
    with flag_errors(*_FLAG_PARAMETERS):
        config = BenchConfig(
            worlds=_int(args.worlds, "--worlds", 1, MAX_WORLDS),
            kind=args.kind,
            obstacles=_obstacles(args.obstacles),
            planners=_planners(args.planners),
            seed=_int(args.seed, "--seed", 0),
        )
    workers = _int(args.workers, "--workers", 1, MAX_WORKERS)
    bar: Any = None
    finished = 0

    def progress(done: int, total: int) -> None:
        nonlocal bar, finished
        finished = done
        if args.no_progress:
            return
        if bar is None:
            from tqdm import tqdm

            bar = tqdm(total=total, unit="run", desc="bench", file=sys.stderr)
        bar.update(done - bar.n)

    try:
        with _sigterm_as_interrupt(), flag_errors(*_FLAG_PARAMETERS):
            summary = run_benchmark(
                config,
                db,
                engine=args.engine,
                workers=workers,
                scheduler=args.scheduler,
                progress=progress,
            )
    except KeyboardInterrupt:
        # Every committed batch stays; rerunning the command resumes.
        if bar is not None:
            bar.close()
            bar = None
        print(
            f"{db}: interrupted; the {finished} runs finished so far are stored "
            "(rerun the same command to resume)",
            file=sys.stderr,
        )
        raise
    finally:
        if bar is not None:
            bar.close()
    taken = (
        f", {summary.runs_taken} stored meanwhile by another process" if summary.runs_taken else ""
    )
    print(
        f"{db}: experiment {summary.experiment_id}: {summary.worlds} worlds, "
        f"{summary.runs_stored} runs stored, {summary.runs_skipped} already stored{taken}"
    )
    return 0


@contextmanager
def _sigterm_as_interrupt() -> Iterator[None]:
    """SIGTERM ends the run as Ctrl-C does: workers stopped, committed runs kept."""

    def interrupt(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, interrupt)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def run_report(args: argparse.Namespace) -> int:
    """Print the per-planner table (or JSON) and draw the box plots."""
    from motionlab.bench.report import load_stats, stats_table

    plot = check_output(args.plot, "--plot", (".png", ".svg", ".pdf"))
    with flag_errors("db"):
        stats = load_stats(args.report_db)
    if args.json:
        emit_json({"db": args.report_db, "planners": [s.to_dict() for s in stats]})
    else:
        print(stats_table(stats))
    if plot is not None:
        from motionlab.plotting.bench import plot_bench

        plot_bench(stats, plot, title=f"motionlab bench: {args.report_db}")
    return 0
