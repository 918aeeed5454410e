"""Throughput of ``motionlab bench``: runs per second with 1 and 2 workers on each engine.

Prints one JSON object. The workload is issue 13's: 2 000 random disk worlds
(``BENCH_WORLDS`` overrides the count) with Bug2, each run stored with its
world's exact optimum. The baseline is the same tasks run one after another
in this process (no engine, no database): each task draws its worlds and runs
them, as a worker does. For each engine and worker count:

- ``end_to_end_runs_per_s``: runs over the whole ``run_benchmark`` call, including
  drawing the worlds, starting the pool or the Dask cluster and writing SQLite,
  each measured in a fresh interpreter (as ``motionlab bench`` runs: no thread or
  worker of an earlier measurement left, so workers start as the command's do).
  Only the imports of motionlab's bench modules and, for Dask, of ``distributed``
  come before the clock (``import_s``: the time of the latter, which the command
  adds to a Dask run; ``end_to_end_with_import_runs_per_s`` counts it);
- ``steady_runs_per_s``: the same tasks on a fresh engine
  (:func:`~motionlab.bench.engines.open_engine`, no database): every run over
  the time from the moment the first task starts in a worker to the moment
  the last one ends (the workers' start-up excluded, whatever the tasks'
  sizes; marks from the last task's rows would credit the work that the
  other workers did before the first rows came). The median of
  ``STEADY_REPEATS`` such runs (``steady_runs_per_s_each``), taken in turn with
  the other worker count's (1, 2, 1, 2, ...), so that a minute in which the
  host is slower lowers both counts' figures alike;
- ``vs_serial``: steady throughput over the serial baseline.

``scaling`` per engine is the median steady throughput with 2 workers over
that with 1 (2.0 is perfect scaling; other processes on the machine lower it,
so the JSON records the load average at the start and at the end);
``scaling_each`` is each 2-worker run over the 1-worker run just before it.

``machine_scaling`` is the same ratio for a fixed pure-Python loop that
touches almost no memory, run in 1 and in 2 forked processes at once (the
median of 3 rates each, taken in turn, before the engines): how two CPU-bound
processes scale on this machine when they share nothing but its CPUs (a host
that shares a core between the two, or is busy, gives less than 2.0; noise,
a little more). A workload that shares the caches and the memory bus gets
less: compare ``cpu_s_per_run`` with 1 and 2 workers. ``scaling_vs_machine``
per engine is ``scaling`` over it.

``workload_scaling`` is the same ratio for the benchmark's own tasks with no
engine at all: all of them in 1 forked process, then half in each of 2 at
once (medians of 3, in turn). It is what the tasks themselves get from a
second process on this machine at this time (memory, caches and the host's
sharing of its cores included); ``scaling_vs_workload`` per engine is
``scaling`` over it, the share of that the engine keeps.

``cpu_s_per_run`` is the CPU time of the measuring process and of the workers
it started (user + system, from ``getrusage``) over the end-to-end call, per
run: on a machine shared with other jobs it is what a run costs end to end,
and with 2 workers ``cpus / cpu_s_per_run`` bounds the rate the machine's cores
could give if nothing else ran. ``main_cpu_s_per_run`` is the measuring
process's share (submitting, storing, and for Dask the scheduler and client).
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from motionlab.bench.engines import open_engine
from motionlab.bench.runner import BenchConfig, experiment_spans, run_benchmark
from motionlab.bench.tasks import WorldSpan, run_span

CONFIG = BenchConfig(
    worlds=int(os.environ.get("BENCH_WORLDS", "2000")),
    kind="disk",
    obstacles=(2, 6),
    planners=("bug2",),
    seed=1,
)


# The first world alone: run untimed, so that a process's imports fall outside
# the figures (the steady figures leave the workers' start-up out too).
FIRST_WORLD = WorldSpan(CONFIG.kind, CONFIG.seed, CONFIG.obstacles, range(1), CONFIG.planners)


def timed_spans(spans: list[WorldSpan]) -> tuple[float, float, int]:
    """:func:`run_span` of each of ``spans`` in turn: when they began and ended, and the runs.

    ``time.monotonic`` is one clock for every process of the machine.
    """
    began = time.monotonic()
    runs = sum(len(run_span(span)[1]) for span in spans)
    return began, time.monotonic(), runs


def timed_span(span: WorldSpan) -> tuple[float, float, int]:
    """:func:`timed_spans` of one span: what a worker runs for the steady figures."""
    return timed_spans([span])


def spans_rate(results: list[tuple[float, float, int]]) -> float:
    """Runs per second of :func:`timed_spans` results, over the time from the first
    one's start to the last one's end (whichever processes ran them)."""
    return sum(n for _, _, n in results) / (
        max(e for _, e, _ in results) - min(b for b, _, _ in results)
    )


def steady(engine: str, workers: int) -> float:
    """Runs per second from the first task's start in a worker to the last task's end."""
    spans, _ = experiment_spans(CONFIG, workers)
    with open_engine(engine, workers, planners=CONFIG.planners, function=timed_span) as running:
        for span in spans:
            running.submit(span)
        return spans_rate(list(running.results()))


# Iterations of machine_loop: about 0.3 s on this project's 2-core machine.
MACHINE_LOOP = 3_000_000


def machine_loop(_: int = 0) -> float:
    """A fixed pure-Python float loop; returns its rate (iterations per second)."""
    began = time.perf_counter()
    x = 0.0
    for i in range(MACHINE_LOOP):
        x = x * 0.5 + i
    return MACHINE_LOOP / (time.perf_counter() - began)


def machine_scaling() -> float:
    """Total loop rate of 2 forked processes at once over that of 1 (medians of 3, in turn)."""
    return two_process_scaling(machine_loop, 0, [0], [0, 1])


def workload_scaling() -> float:
    """The tasks' own scaling, with no engine: every task in 1 forked process, then
    half of them in each of 2 at once (the rate of both over their common span);
    medians of 3, in turn."""
    spans, _ = experiment_spans(CONFIG, 2)
    # In turn, as an engine hands them out: two halves of about the same work.
    halves = [spans[0::2], spans[1::2]]
    return two_process_scaling(timed_spans, [FIRST_WORLD], [spans], halves, rate=spans_rate)


def two_process_scaling(
    work: Callable[[Any], Any],
    warm: Any,
    one: list[Any],
    two: list[Any],
    *,
    rate: Callable[[list[Any]], float] = sum,
) -> float:
    """``rate`` of ``work`` over ``two`` (one item in each of 2 forked processes, at
    once) over its rate over ``one`` (one item, in one of them): medians of 3, in turn.
    Each process runs ``work`` on ``warm`` first, untimed (its imports)."""
    import multiprocessing

    ones, twos = [], []
    with multiprocessing.get_context("fork").Pool(2) as pool:
        pool.map(work, [warm, warm], chunksize=1)
        for _ in range(3):
            ones.append(rate(pool.map(work, one, chunksize=1)))
            # One item each: both processes work at once.
            twos.append(rate(pool.map(work, two, chunksize=1)))
    return statistics.median(twos) / statistics.median(ones)


def serial_baseline() -> float:
    """Runs per second of the tasks run in this process, one after another."""
    spans, runs = experiment_spans(CONFIG, 1)
    run_span(FIRST_WORLD)
    began = time.perf_counter()
    for span in spans:
        run_span(span)
    return runs / (time.perf_counter() - began)


def cpu_s() -> float:
    """CPU seconds of this process and of its finished (waited-for) child processes."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def end_to_end(engine: str, workers: int, db: Path) -> dict[str, Any]:
    """One fresh experiment on ``engine`` in this interpreter, timed round ``run_benchmark``."""
    began = time.perf_counter()
    if engine == "dask":
        import distributed  # noqa: F401  (the command imports it before any work too)
    imported = time.perf_counter() - began
    cpu_began, main_began = cpu_s(), time.process_time()
    began = time.perf_counter()
    summary = run_benchmark(CONFIG, db, engine=engine, workers=workers)
    elapsed = time.perf_counter() - began
    return {
        "runs": summary.runs_stored,
        "end_to_end_s": elapsed,
        "end_to_end_runs_per_s": summary.runs_stored / elapsed,
        "cpu_s_per_run": (cpu_s() - cpu_began) / summary.runs_stored,
        "main_cpu_s_per_run": (time.process_time() - main_began) / summary.runs_stored,
        "import_s": imported,
        # What the command takes, Dask's import included.
        "end_to_end_with_import_runs_per_s": summary.runs_stored / (elapsed + imported),
    }


# Steady runs per engine and worker count (their median is the figure).
STEADY_REPEATS = 5


def measure(engine: str, folder: Path) -> dict[str, dict[str, Any]]:
    """Per worker count (1, 2): one fresh experiment on ``engine`` end to end (in a
    new interpreter), and ``STEADY_REPEATS`` steady runs taken in turn with the other
    count's."""
    figures: dict[str, dict[str, Any]] = {}
    for workers in (1, 2):
        db = folder / f"{engine}-{workers}.sqlite"
        child = [sys.executable, __file__, "--end-to-end", engine, str(workers), str(db)]
        done = subprocess.run(child, capture_output=True, text=True, check=True)
        figures[str(workers)] = {**json.loads(done.stdout), "steady_runs_per_s_each": []}
    for _ in range(STEADY_REPEATS):
        for workers in (1, 2):
            figures[str(workers)]["steady_runs_per_s_each"].append(steady(engine, workers))
    for f in figures.values():
        f["steady_runs_per_s"] = statistics.median(f["steady_runs_per_s_each"])
    return figures


def main() -> None:
    ceiling = machine_scaling()
    own = workload_scaling()
    baseline = serial_baseline()
    out: dict[str, Any] = {
        "workload": {
            "worlds": CONFIG.worlds,
            "kind": CONFIG.kind,
            "planners": list(CONFIG.planners),
            "runs": CONFIG.worlds * len(CONFIG.planners),
            "cpus": os.cpu_count(),
            # Other processes' load lowers the 2-worker figures on a shared machine.
            "load_average_1min": os.getloadavg()[0],
        },
        "serial_runs_per_s": baseline,
        "machine_scaling": ceiling,
        "workload_scaling": own,
    }
    with tempfile.TemporaryDirectory() as tmp:
        for engine in ("local", "dask"):
            figures = measure(engine, Path(tmp))
            for f in figures.values():
                f["vs_serial"] = f["steady_runs_per_s"] / baseline
            one, two = figures["1"]["steady_runs_per_s"], figures["2"]["steady_runs_per_s"]
            pairs = zip(
                figures["1"]["steady_runs_per_s_each"],
                figures["2"]["steady_runs_per_s_each"],
                strict=True,
            )
            out[engine] = {
                "workers": figures,
                "scaling": two / one,
                "scaling_each": [b / a for a, b in pairs],
                "scaling_vs_machine": two / one / ceiling,
                "scaling_vs_workload": two / one / own,
            }
    out["workload"]["load_average_1min_end"] = os.getloadavg()[0]
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    if sys.argv[1:2] == ["--end-to-end"]:
        _, _, engine, workers, db = sys.argv
        json.dump(end_to_end(engine, int(workers), Path(db)), sys.stdout)
    else:
        main()
