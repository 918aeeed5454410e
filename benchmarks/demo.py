"""``motionlab demo``: wall time with its parts side by side and one after the other.

Prints one JSON object:

- ``demo``: the whole ``motionlab demo`` command (a fresh process each run,
  imports and report files included) with ``--workers 2`` (the default on a
  2-core machine) beside ``--workers 1``, ``REPEATS`` runs each, taken in turn
  (2, 1, 2, 1, ...) so that a minute in which the host is slower slows both
  alike. Per worker count: every run's wall time (``wall_s_each``) and the
  median run (by wall time) in full: each part's time and CPU time from the
  report's ``results.json``, the CPU time of all the command's processes
  (``process_cpu_s``; what lies outside the parts is start-up, each
  process's imports and the report). ``time_ratio`` is the ratio of the
  median wall times;
- ``save``: the demo's costliest figure (problem 4.2's surfaces and descents
  for three kappas) saved by :func:`motionlab.plotting.world.save_figure`
  (drawn once, cropped) beside matplotlib's ``savefig(bbox_inches="tight")``
  (drawn twice), medians of 3 in this process.

Other processes' load lengthens every wall time on a shared machine, so the
JSON records the load average at the start and at the end. Run:
``python benchmarks/demo.py``.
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
from pathlib import Path
from typing import Any


def run_demo(workers: int, folder: Path) -> dict[str, Any]:
    """One ``motionlab demo`` in a fresh process; its wall time and its parts' times."""
    out = folder / f"workers-{workers}"
    command = [sys.executable, "-m", "motionlab", "demo", "--out", str(out)]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    began = time.perf_counter()
    proc = subprocess.run(
        [*command, "--workers", str(workers)],
        capture_output=True,
        text=True,
        check=False,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    wall = time.perf_counter() - began
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu_all = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    if proc.returncode != 0:
        raise SystemExit(f"motionlab demo --workers {workers} failed:\n{proc.stderr}")
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    parts = {key: s["elapsed_s"] for key, s in data["sections"].items()}
    cpu = {key: s["cpu_s"] for key, s in data["sections"].items()}
    return {
        "wall_s": wall,
        "parts_s": parts,
        "parts_sum_s": sum(parts.values()),
        "parts_cpu_s": cpu,
        "parts_cpu_sum_s": sum(cpu.values()),
        # The command's processes together: the parts, and what they do
        # outside them (start-up, each process's imports, writing the report).
        "process_cpu_s": cpu_all,
        "outside_parts_cpu_s": cpu_all - sum(cpu.values()),
    }


def bench_save(folder: Path) -> dict[str, Any]:
    """save_figure beside savefig(bbox_inches="tight") on the demo's 4.2 three-kappa figure."""
    from motionlab.demo.sections import DESCENT_BUDGET, example_world
    from motionlab.fields.navigation import navigation_critical_points
    from motionlab.planners.registry import run_planner
    from motionlab.plotting.navigation import plot_navigation_kappas
    from motionlab.plotting.world import SAVE_DPI, save_figure

    world = example_world("problem4_2_2")
    kappas = (1.0, 2.0, 1.4)
    results = [run_planner("navigation", world, kappa=k, max_steps=DESCENT_BUDGET) for k in kappas]
    critical = [navigation_critical_points(world, k).points for k in kappas]
    fig = plot_navigation_kappas(world, kappas, results=results, critical=critical)

    def median(save: Any) -> float:
        times = []
        for _ in range(3):
            began = time.perf_counter()
            save()
            times.append(time.perf_counter() - began)
        return statistics.median(times)

    ours = median(lambda: save_figure(fig, folder / "once.png"))
    tight = median(lambda: fig.savefig(folder / "tight.png", dpi=SAVE_DPI, bbox_inches="tight"))
    return {
        "figure": "4.2_2_kappas.png",
        "save_figure_s": ours,
        "savefig_tight_s": tight,
        "time_ratio": tight / ours,
        "bytes": (folder / "once.png").stat().st_size,
        "bytes_savefig_tight": (folder / "tight.png").stat().st_size,
    }


# Runs per worker count (the median is the figure).
REPEATS = 3


def median_run(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The run of median wall time, with every run's wall time beside it."""
    ranked = sorted(runs, key=lambda r: r["wall_s"])
    return {**ranked[len(ranked) // 2], "wall_s_each": [r["wall_s"] for r in runs]}


def main() -> None:
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        runs: dict[int, list[dict[str, Any]]] = {2: [], 1: []}
        for _ in range(REPEATS):
            for workers, done in runs.items():
                done.append(run_demo(workers, folder))
        two, one = median_run(runs[2]), median_run(runs[1])
        save = bench_save(folder)
    out = {
        "benchmark": "demo",
        "cpus": os.cpu_count(),
        "load_average_1min": load,
        "demo": {
            "workers_2": two,
            "workers_1": one,
            "time_ratio": one["wall_s"] / two["wall_s"],
            "target_wall_s": 10.0,
        },
        "save": save,
        "load_average_1min_end": os.getloadavg()[0],
    }
    json.dump(out, sys.stdout, indent=2)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
