"""The report equals an independent computation from the rows; Bug1/Bug2 on disk worlds."""

from __future__ import annotations

import json
import statistics

import pytest
from PIL import Image

from motionlab.bench.report import load_stats, stats_table
from motionlab.bench.runner import BenchConfig, run_benchmark
from motionlab.bench.storage import BenchDB
from motionlab.cli import main

from .checks import CHEAP_PLANNERS, check_lengths


@pytest.fixture
def bench_db(tmp_path):
    path = tmp_path / "r.sqlite"
    config = BenchConfig(worlds=12, kind="disk", obstacles=(2, 6), planners=CHEAP_PLANNERS, seed=4)
    run_benchmark(config, path, engine="serial")
    return path


def _p(values: list[float], q: int) -> float:
    # statistics' 'inclusive' quantiles interpolate between order statistics
    # (Hyndman & Fan type 7), the definition the report promises.
    return statistics.quantiles(values, n=100, method="inclusive")[q - 1]


def test_report_numbers_equal_an_independent_computation(bench_db, capsys) -> None:
    with BenchDB(bench_db) as db:
        rows = db.runs()
    assert main(["bench", "report", "--db", str(bench_db), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    planners = sorted({r["planner"] for r in rows})
    assert [p["planner"] for p in report["planners"]] == planners
    for entry in report["planners"]:
        mine = [r for r in rows if r["planner"] == entry["planner"]]
        reached = [r for r in mine if r["status"] == "reached"]
        ratios = [r["length"] / r["optimal_length"] for r in reached]
        assert entry["runs"] == len(mine) and entry["reached"] == len(reached)
        assert entry["success_rate"] == len(reached) / len(mine)
        assert entry["length_ratio_median"] == pytest.approx(statistics.median(ratios), rel=1e-12)
        assert entry["length_ratio_p90"] == pytest.approx(_p(ratios, 90), rel=1e-12)
        times = [r["elapsed_s"] for r in mine]
        assert entry["time_median_s"] == pytest.approx(statistics.median(times), rel=1e-12)
        assert sum(entry["statuses"].values()) == len(mine)
    shortest = next(p for p in report["planners"] if p["planner"] == "shortest")
    assert shortest["length_ratio_median"] == shortest["length_ratio_p90"] == 1.0
    table = stats_table(load_stats(bench_db))
    assert all(p in table for p in planners) and "len/opt p90" in table


def test_report_plot_is_a_picture(bench_db, tmp_path, capsys) -> None:
    out = tmp_path / "arena.png"
    assert main(["bench", "report", "--db", str(bench_db), "--plot", str(out)]) == 0
    assert "success" in capsys.readouterr().out
    with Image.open(out) as image:
        assert image.format == "PNG" and image.width > 1000 and image.height > 300
        # Not blank: box plots and bars leave many distinct colours.
        assert len(image.convert("RGB").getcolors(maxcolors=1 << 16) or []) > 20


@pytest.mark.parametrize("kind", ["disk", "polygons"])
def test_bug1_and_bug2_reach_the_goal_in_every_world(tmp_path, kind) -> None:
    config = BenchConfig(
        worlds=25, kind=kind, obstacles=(2, 7), planners=("bug1", "bug2", "shortest"), seed=8
    )
    run_benchmark(config, tmp_path / "bugs.sqlite", engine="serial")
    with BenchDB(tmp_path / "bugs.sqlite") as db:
        rows, worlds = db.runs(), db.worlds()
    assert len(rows) == 75
    assert {r["status"] for r in rows} == {"reached"}, [r for r in rows if r["status"] != "reached"]
    assert check_lengths(rows, worlds) == 75
