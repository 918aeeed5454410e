"""``plot_bench``: the success bars, length-ratio and time boxes drawn from the stats."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

from motionlab.bench.report import planner_stats
from motionlab.plotting.bench import plot_bench


def _rows() -> list[dict[str, object]]:
    rows: list[dict[str, object]] = []
    for k in range(4):
        rows.append(
            {
                "planner": "bug2",
                "status": "reached",
                "length": 10.0 + k,
                "optimal_length": 10.0,
                "elapsed_s": 0.01 * (k + 1),
            }
        )
    rows.append(
        {
            "planner": "potential",
            "status": "local_minimum",
            "length": 3.0,
            "optimal_length": 10.0,
            "elapsed_s": 0.5,
        }
    )
    rows.append(
        {
            "planner": "potential",
            "status": "reached",
            "length": 12.5,
            "optimal_length": 10.0,
            "elapsed_s": 0.2,
        }
    )
    return rows


def test_the_panels_show_each_planners_figures(tmp_path: Path) -> None:
    stats = planner_stats(_rows())
    out = tmp_path / "bench.png"
    fig = plot_bench(stats, out, title="60 worlds")
    ax_ok, ax_len, ax_time = fig.axes
    heights = [bar.get_height() for bar in ax_ok.patches]
    assert heights == [100.0, 50.0]
    assert [t.get_text() for t in ax_ok.texts] == ["4/4", "1/2"]
    assert [t.get_text() for t in ax_len.get_xticklabels()] == ["bug2", "potential"]
    # the box plots' medians are the stats' medians (ratios 1.0..1.3 and 1.25)
    # (a median line spans the whole box, 0.6 wide; caps and whiskers do not)
    spans = [(ln, np.ptp(ln.get_xdata())) for ln in ax_len.lines if len(ln.get_xdata())]
    medians = [ln.get_ydata()[0] for ln, span in spans if span == pytest.approx(0.6)]
    assert medians == pytest.approx([np.median([1.0, 1.1, 1.2, 1.3]), 1.25])
    assert ax_time.get_yscale() == "log"
    assert fig._suptitle.get_text() == "60 worlds"  # type: ignore[attr-defined]
    # saved: the three panels side by side, a 15 x 5 inch figure cropped tight
    height, width, _ = mpimg.imread(out).shape
    assert 2.0 < width / height < 3.5


def test_a_planner_without_reached_runs_keeps_its_slot() -> None:
    rows = [
        {
            "planner": "bug1",
            "status": "max_steps",
            "length": 1.0,
            "optimal_length": 2.0,
            "elapsed_s": 0.1,
        }
    ]
    rows += _rows()
    fig = plot_bench(planner_stats(rows))
    ax_len = fig.axes[1]
    assert [t.get_text() for t in ax_len.get_xticklabels()] == ["bug1", "bug2", "potential"]
    assert ax_len.get_xlim() == pytest.approx((0.4, 3.6))
