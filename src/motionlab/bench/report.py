"""Per-planner statistics of a benchmark database, in the spirit of Planner Arena.

For each planner: the number of runs, the success rate (runs that
``reached`` the goal over all runs), the median and 90th percentile of the
path length over the world's exact optimum (over reached runs whose world
has an optimum), and the median planning time (over the runs that did not
raise). Percentiles interpolate linearly between order statistics
(:func:`numpy.percentile`'s default).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from motionlab._arrays import freeze
from motionlab.bench.storage import BenchDB
from motionlab.bench.tasks import ERROR
from motionlab.planners.result import Status

__all__ = ["PlannerStats", "load_stats", "planner_stats", "stats_table"]


@dataclass(frozen=True, slots=True)
class PlannerStats:
    """One planner's figures; ``ratios`` and ``times`` are the samples behind them.

    Parameters
    ----------
    planner : str
        The registry name.
    runs : int
        Runs stored for it.
    reached : int
        Runs that reached the goal.
    success_rate : float
        ``reached / runs``.
    ratio_median, ratio_p90 : float or None
        Median and 90th percentile of length over the exact optimum, over the
        reached runs with an optimum (``None`` without any).
    time_median : float or None
        Median ``elapsed_s`` in seconds (``None`` without runs).
    statuses : mapping of str to int
        Runs per status.
    ratios : tuple of float
        The length ratios behind the figures.
    times : tuple of float
        The times behind the figures.
    """

    planner: str
    runs: int
    reached: int
    success_rate: float
    ratio_median: float | None
    ratio_p90: float | None
    time_median: float | None
    statuses: Mapping[str, int]
    ratios: tuple[float, ...] = field(repr=False)
    times: tuple[float, ...] = field(repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "statuses", freeze(dict(self.statuses)))
        object.__setattr__(self, "ratios", tuple(self.ratios))
        object.__setattr__(self, "times", tuple(self.times))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready figures (without the samples)."""
        return {
            "planner": self.planner,
            "runs": self.runs,
            "reached": self.reached,
            "success_rate": self.success_rate,
            "length_ratio_median": self.ratio_median,
            "length_ratio_p90": self.ratio_p90,
            "time_median_s": self.time_median,
            "statuses": dict(self.statuses),
        }


def _stat(values: Sequence[float], q: float) -> float | None:
    return float(np.percentile(values, q)) if values else None


def planner_stats(rows: Iterable[Mapping[str, Any]]) -> list[PlannerStats]:
    """Figures per planner from run rows (``planner, status, length, optimal_length,
    elapsed_s``), planners in name order."""
    by_planner: dict[str, list[Mapping[str, Any]]] = {}
    for row in rows:
        by_planner.setdefault(row["planner"], []).append(row)
    out = []
    for name in sorted(by_planner):
        runs = by_planner[name]
        reached = [r for r in runs if r["status"] == Status.REACHED.value]
        ratios = tuple(
            r["length"] / r["optimal_length"]
            for r in reached
            if r["optimal_length"] is not None and r["optimal_length"] > 0
        )
        times = tuple(r["elapsed_s"] for r in runs if r["status"] != ERROR)
        statuses: dict[str, int] = {}
        for r in runs:
            statuses[r["status"]] = statuses.get(r["status"], 0) + 1
        out.append(
            PlannerStats(
                planner=name,
                runs=len(runs),
                reached=len(reached),
                success_rate=len(reached) / len(runs),
                ratio_median=_stat(ratios, 50),
                ratio_p90=_stat(ratios, 90),
                time_median=_stat(times, 50),
                statuses=dict(sorted(statuses.items())),
                ratios=ratios,
                times=times,
            )
        )
    return out


def load_stats(db_path: str | Path) -> list[PlannerStats]:
    """:func:`planner_stats` of every run in a benchmark database.

    Parameters
    ----------
    db_path : str or pathlib.Path
        The SQLite file written by :func:`motionlab.bench.run_benchmark`.

    Returns
    -------
    list of PlannerStats
        One per planner, in the order planners were first stored.

    Raises
    ------
    ParameterError
        When the path is a folder, the file does not exist, is empty or is
        not a benchmark database; nothing is ever written.
    """
    with BenchDB(db_path, readonly=True) as db:
        return planner_stats(db.runs())


def _fmt(value: float | None, digits: int) -> str:
    return "-" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def stats_table(stats: Sequence[PlannerStats]) -> str:
    """A plain-text table, one line per planner.

    Parameters
    ----------
    stats : sequence of PlannerStats
        As :func:`load_stats` returns.

    Returns
    -------
    str
        A header line and one line per planner.
    """
    header = (
        f"{'planner':<12} {'runs':>5} {'success':>8} {'len/opt med':>12} "
        f"{'len/opt p90':>12} {'time med s':>11}  statuses"
    )
    lines = [header, "-" * len(header)]
    for s in stats:
        statuses = ", ".join(f"{k} {v}" for k, v in s.statuses.items())
        lines.append(
            f"{s.planner:<12} {s.runs:>5} {s.success_rate:>8.1%} {_fmt(s.ratio_median, 4):>12} "
            f"{_fmt(s.ratio_p90, 4):>12} {_fmt(s.time_median, 4):>11}  {statuses}"
        )
    return "\n".join(lines)
